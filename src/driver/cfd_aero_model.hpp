// The CFD aerodynamic model of the flutter-boundary search (structure::AeroModel):
// each evaluation at (Mach, V_F) is a coupled aeroelastic run of a case file
// (UnsteadyRun: steady start, release, free response) with flow.mach and
// structure.vf set, and the section parameters of the boundary file. The
// response goes to the search's peak-fit analysis like the analytic
// time-domain model's. A batch of evaluations (evaluate_all) is spread over
// groups of MPI ranks (driver/ensemble.hpp): each group runs whole cases from a
// shared queue on its own communicator and every rank gets every response, so
// the search goes on identically on all ranks.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "structure/flutter.hpp"

namespace osprey {
class Config;
}

namespace osprey::driver {

class Ensemble;

// One `--set`-style override of the case: in every run, or at one Mach number only.
struct CaseOverride {
  std::string set;                  // "KEY=VALUE"
  std::optional<double> mach;       // unset: every run
  bool applies_at(double m) const;  // mach unset, or within 1e-9 of m
};
std::vector<CaseOverride> every_run(const std::vector<std::string>& sets);

class CfdAeroModel : public structure::AeroModel {
 public:
  // `case_file`: an aeroelastic case; `section`: replaces its [structure] values;
  // `out_dir`: each run writes response.csv, steps.csv and evaluation.json to
  // out_dir/m<M>_vf<V>/ (empty: none).
  // `overrides`: further `--set`-style overrides of the case, in this order, each
  // in every run or at its Mach number only (applied before the run's own Mach
  // number, speed index and section).
  // `group_size`: MPI ranks per run in evaluate_all (the world is split into groups).
  CfdAeroModel(std::string case_file, const structure::SectionParams& section, std::string out_dir,
               bool quiet, std::vector<CaseOverride> overrides = {}, int group_size = 1);
  ~CfdAeroModel() override;
  std::string name() const override { return "cfd:" + case_file_; }
  structure::StabilityEvaluation evaluate(double mach, double vf) override;
  // dtau > 0 replaces the case's real time step (unsteady.dtau).
  bool sets_time_step() const override { return true; }
  structure::StabilityEvaluation evaluate_at_step(double mach, double vf, double dtau) override;
  std::vector<structure::StabilityEvaluation> evaluate_all(
      const std::vector<structure::MachVf>& points) override;
  int groups() const;
  // The overrides a run at `mach` gets from `overrides`, in order.
  std::vector<std::string> case_sets(double mach) const;
  // Loads the case as a run at `mach` would (InputError naming the key if an
  // override does not fit the case's schema), without running it.
  void check_case(double mach) const;
  // The case as a run at (mach, vf) loads it, with the case's own real step.
  Config run_config(double mach, double vf) const;
  // Evaluations run by each group so far (the load balance of the queue).
  const std::vector<long>& runs_per_group() const { return runs_per_group_; }
  // Resume a stopped search: take a run's finished evaluation from its folder,
  // or continue a stopped run from its checkpoint, when the folder's case
  // matches (cfd_aero_model.cpp). A SIGTERM/SIGINT ends a run after its current
  // real step with a checkpoint and osprey::Interrupted.
  void set_resume(bool r) { resume_ = r; }
  // `--batch K` (driver/batch_run.hpp): evaluate_all runs the points of one
  // Mach number and real step as batches of up to K cases in one solver
  // (each case equal to its own run bit for bit); 1: one run at a time.
  void set_batch(int k) { batch_ = k < 1 ? 1 : k; }
  int batch() const { return batch_; }

  // What a run at (mach, vf, dtau) is set up with, for the statement of each
  // viscous or inviscid result (grid, step, inner convergence): the resolved
  // case's grid (built again: generated or read), flow model, real step and
  // inner-iteration limits, and the run's folder ("" without out_dir).
  struct RunSetup {
    std::string grid;  // "NI x NJ" per block, "+" between blocks
    long long cells = 0;
    std::string grid_description;
    std::string flow_model;
    double dtau = 0.0;               // unsteady.dtau of the run (0: from steps_per_period)
    long long steps_per_period = 0;  // unsteady.steps_per_period
    int inner_min = 0, inner_max = 0;
    double inner_drop = 0.0;  // orders of the density residual that converge a real step
    std::string dir;
  };
  RunSetup run_setup(double mach, double vf, double dtau) const;
  // The folder of the run at (mach, vf, dtau) ("" without out_dir), cheaply.
  std::string run_folder(double mach, double vf, double dtau) const {
    return out_dir_.empty() ? "" : run_dir(mach, vf, dtau);
  }

 private:
  // The evaluations of `points` (one Mach number and real step) as one batch;
  // failed[k]: point k is to be run on its own (its flow broke in the batch).
  std::vector<structure::StabilityEvaluation> evaluate_batch(
      const std::vector<structure::MachVf>& points, std::vector<char>& failed);
  // A finished evaluation of a stopped search in `dir` (resume), if any.
  // Taken when its case_crc32 is `key`, or when its resolved case (the "case"
  // text kept since December 2026) differs from cfg's only by options added
  // since, at their defaults (diff_resolved_cases); said either way.
  bool resumed(const std::string& dir, const std::string& key, const Config& cfg, double mach,
               double vf, structure::StabilityEvaluation& e) const;
  // response.csv (its text: with free transition x_tr per sample, as `osprey
  // run` writes it), steps.csv and evaluation.json of a finished run in `dir`.
  void write_run(const std::string& dir, const std::string& key, const Config& cfg,
                 const structure::StabilityEvaluation& e, const std::string& response_csv,
                 const std::string& steps_csv) const;
  int batch_ = 1;
  Config case_config(double mach, double vf, double dtau) const;
  std::string run_dir(double mach, double vf, double dtau) const;
  bool resume_ = false;
  std::string case_file_;
  structure::SectionParams section_;
  std::string out_dir_;
  bool quiet_;
  std::vector<CaseOverride> overrides_;
  std::unique_ptr<Ensemble> ensemble_;
  std::vector<long> runs_per_group_;
};

}  // namespace osprey::driver
