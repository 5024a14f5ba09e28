// Unsteady runs (SPEC §7-9): BDF2 dual time stepping of the flow on a rigidly
// moving grid (DualTimeFlow), and the real-time loop that couples it to a
// structural model of the structure library (UnsteadyRun): a prescribed
// sinusoidal pitch/heave, the seed's release procedure, or the free section,
// strongly coupled inside the pseudo-time iterations of every real step.
//
// One real step n -> n+1 (tau -> tau + dtau, flow time dt = dtau / (dtau/dt_flow)):
//   motion = structure.begin_step()             predicted section state at n+1
//   set the BDF source on the finest level and 3/(2 dt) on all levels
//   repeat multigrid cycles (FAS; the BDF term is restricted like a residual):
//     every structure_interval cycles: loads (C_m about the moving elastic
//     axis) -> structure.update(loads) -> move the grid of every level
//   until the density residual of R* dropped inner_drop orders (or inner_max cycles)
//   structure.update(final loads), accept; W^(n-1) = W^n, W^n = W
// RANS-SA: rho nu~ of the finest level (the only level that solves SA) has
// its own history and BDF source with the same weights (TurbulenceFields::tsrc).
// Free transition (quasi-steady, SPEC §10): after every real step the e^N
// prediction is made from the step's converged flow in the moved body frame,
// and its gamma_tr holds during the next step.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "driver/flow_solver.hpp"
#include "driver/steady_run.hpp"
#include "driver/unsteady_options.hpp"
#include "kernels/grid_motion.hpp"
#include "structure/response.hpp"
#include "structure/response_analysis.hpp"
#include "structure/structural_model.hpp"

namespace osprey {
class Config;
}

namespace osprey::driver {

// Dual time stepping of a FlowSolver on a grid in rigid motion about (pivot_x, pivot_y):
// the mean-flow state W and, for RANS-SA, rho nu~ of the finest level.
class DualTimeFlow {
 public:
  DualTimeFlow(FlowSolver& s, double pivot_x, double pivot_y);
  // Moves every level to `m` (pivot as given at construction) with its grid velocities.
  void move(const structure::RigidGridMotion& m);
  // Starts the history at the current state: W^n = W^(n-1) = W (a steady state),
  // likewise rho nu~.
  void reset_history();
  // Opens a real step of `dt` flow time units: BDF2 or backward Euler weights
  // (mean flow and SA alike).
  void begin_step(double dt, bool bdf2);
  // A batch (FlowSolver::cases() > 1, Euler): every case c moves with
  // motions[c] (pivots as at construction), and opens its step of dt[c].
  void move_cases(const std::vector<structure::RigidGridMotion>& motions);
  void begin_step_cases(const std::vector<double>& dt, bool bdf2);
  // Closes it: W^(n-1) = W^n, W^n = W (and rho nu~).
  void end_step();
  // W = W^n (and rho nu~): the state the open step started from, to redo it.
  void restore_step_start();
  // Back to steady pseudo-time iterations (no time terms).
  void stop();
  FlowSolver& solver() { return s_; }
  const Field4& wn() const { return wn_; }
  const Field4& wnm1() const { return wnm1_; }
  // rho nu~ at n and n-1 (RANS-SA only; unallocated otherwise).
  const Field4& sa_n() const { return san_; }
  const Field4& sa_nm1() const { return sanm1_; }
  const structure::RigidGridMotion& motion() const { return motion_; }

 private:
  FlowSolver& s_;
  std::vector<ReferenceGeometry> ref_;
  // Viscous flow: the auxiliary-cell centroids of every level (ViscousFields::xv,
  // the viscous and SA face gradients) in the reference position; they move too.
  std::vector<Field4> xv_ref_;
  Field4 wn_, wnm1_;
  Field4 san_, sanm1_;
  structure::RigidGridMotion motion_;
};

struct StepReport {
  long step = 0;
  double tau = 0;
  int cycles = 0;
  double drop = 0;      // orders of the density residual of R* below the step's first cycle
  double residual = 0;  // last measured density residual (RMS of R*/vol)
  // RANS-SA: orders of the SA residual (rho nu~ equation) below the step's
  // first cycle; a step is converged only when both drops reach inner_drop.
  double drop_sa = 0;
  bool converged = false;
  // Tries of this step that broke and were redone at a quarter of the CFL
  // number each (unsteady.cfl_retries): the step ran at 4^-retries of it.
  int retries = 0;
};

// Real-time step, run length and limit-cycle check interval of a coupled run
// (UnsteadyRun; each case of a batch, batch_run.hpp).
struct RunTiming {
  double omega_ref = 1, dtau = 0;
  long total_steps = 0, lco_interval = 1;
};
RunTiming unsteady_timing(const structure::TypicalSection& section,
                          const structure::MotionSpec& motion, const UnsteadySettings& u);
// One line of steps.csv (Euler columns; the SA and x_tr columns follow it).
std::string steps_csv_line(const StepReport& r, const structure::FlowUnits& units,
                           const structure::SectionMotion& m, const structure::AeroLoads& loads,
                           const double* drop_sa);

class UnsteadyRun {
 public:
  UnsteadyRun(FlowSolver& s, const structure::TypicalSection& section,
              const structure::MotionSpec& motion, structure::StartMethod start,
              const UnsteadySettings& u);

  double dtau() const { return dtau_; }
  double dt_flow() const { return dt_flow_; }
  long total_steps() const { return total_steps_; }
  double reference_omega() const { return omega_ref_; }  // omega / omega_alpha
  long steps_done() const { return step_; }
  // The run has its total_steps, or (unsteady.stop_at_lco) its free response has
  // settled on a limit cycle: the analysis' criterion, checked every half period
  // of the reference frequency, also after reading a checkpoint.
  bool done() const { return step_ >= total_steps_ || lco_reached_; }
  bool stopped_at_lco() const { return lco_reached_; }
  double free_from() const;  // end of the forced phase (0 free, infinity forced)

  // Converges the steady state at the initial position of the motion (grid at
  // rest) and starts the real-time history there.
  SteadyResult start(long max_iterations, double target_drop);
  // Throws DivergenceError with the step, cycle and cell once the step broke
  // unsteady.cfl_retries + 1 times.
  StepReport step();

  const structure::ResponseSeries& response() const { return response_; }
  // response.csv: the series' columns, and with free transition the applied
  // x_tr of each sample (xtr_upper, xtr_lower; `osprey analyze` reads past them).
  std::string response_csv() const;
  const std::string& steps_csv() const { return steps_csv_; }
  structure::StructuralModel& structure() { return *model_; }
  const structure::AeroLoads& loads() const { return loads_; }
  long total_cycles() const { return total_cycles_; }
  long unconverged_steps() const { return unconverged_; }
  // Steps redone at a smaller CFL number (unsteady.cfl_retries).
  long retried_steps() const { return retried_steps_; }
  // For a log: "" for a step that did not break, else what the redone step
  // `r` (just returned by step()) ran at and where its last broken try broke.
  std::string retry_note(const StepReport& r) const;
  // "step N / M, C inner cycles, U steps unconverged": the progress of a long
  // run for a log (the ROM's excitation runs, flutter-boundary's coupled runs).
  std::string progress() const;
  structure::ResponseSummary analyze() const;
  // Where the flow broke, after step() threw DivergenceError (the solver then
  // holds the state the failing cycle started from).
  const StateFault& fault() const { return fault_; }

  // Whole state (flow W, W^n, W^(n-1), for RANS-SA rho nu~ with its history
  // and gamma_tr, the cycle count, structure, response, step log) to a binary
  // file with a checksum, the fields in the layout of the undivided grid,
  // written atomically by rank 0; reading it back continues the run
  // bit-identically on any rank count. Both are collective. Formats 1-2
  // (one process's views) are read on one rank (unsteady_run.cpp).
  void write_checkpoint(const std::string& path) const;
  void read_checkpoint(const std::string& path);

 private:
  // One try of step(); `may_retry`: a try whose inner iterations end above
  // their first cycle's residual throws DivergenceError instead of being taken.
  StepReport advance(bool may_retry);
  structure::AeroLoads current_loads();
  structure::RigidGridMotion rigid(const structure::SectionMotion& m) const;
  void record(const StepReport& r);
  // Free transition: the body frame of the moved airfoil and, after a real
  // step, the quasi-steady update from its converged flow.
  void set_frame(const structure::RigidGridMotion& m);
  void update_transition();
  structure::ResponseAnalysisOptions analysis_options() const;
  void check_limit_cycle();

  FlowSolver& s_;
  structure::TypicalSection section_;
  structure::MotionSpec motion_spec_;
  UnsteadySettings u_;
  structure::SectionGeometry geo_;
  structure::FlowUnits units_;
  std::unique_ptr<structure::StructuralModel> model_;
  DualTimeFlow flow_;
  double omega_ref_ = 1, dtau_ = 0, dt_flow_ = 0;
  long total_steps_ = 0, step_ = 0, total_cycles_ = 0, unconverged_ = 0;
  long retried_steps_ = 0;
  std::string last_retry_;
  structure::AeroLoads loads_;
  structure::ResponseSeries response_;
  std::string steps_csv_;
  bool sa_column_ = false;    // steps.csv has the drop_sa column (RANS-SA)
  bool xtr_columns_ = false;  // steps.csv has xtr_upper, xtr_lower (free transition)
  std::vector<double> xtr_upper_, xtr_lower_;  // free transition: per response sample
  long lco_interval_ = 1;  // real steps between limit-cycle checks (half a period)
  bool lco_reached_ = false;
  StateFault fault_;
};

// `osprey run` of a case with case.type = forced | aeroelastic: writes
// response.csv, steps.csv, summary.json, checkpoint.bin, surface.csv and plots in `out`.
int run_unsteady_case(const Config& cfg, const std::string& case_file, const std::string& out,
                      bool quiet);

}  // namespace osprey::driver
