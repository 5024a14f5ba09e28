// The CFD aerodynamic model of the flutter-boundary search (structure::AeroModel):
// each evaluation at (Mach, V_F) is a coupled aeroelastic run of a case file
// (UnsteadyRun: steady start, release, free response) with flow.mach and
// structure.vf set, and the section parameters of the boundary file. The
// response goes to the search's peak-fit analysis like the analytic
// time-domain model's.
#pragma once
#include <string>
#include <vector>

#include "structure/flutter.hpp"

namespace osprey::driver {

class CfdAeroModel : public structure::AeroModel {
 public:
  // `case_file`: an aeroelastic case; `section`: replaces its [structure] values;
  // `out_dir`: each run writes response.csv and steps.csv to out_dir/m<M>_vf<V>/ (empty: none).
  // `extra_sets`: further `--set`-style overrides of the case (applied first).
  CfdAeroModel(std::string case_file, const structure::SectionParams& section, std::string out_dir,
               bool quiet, std::vector<std::string> extra_sets = {});
  std::string name() const override { return "cfd:" + case_file_; }
  structure::StabilityEvaluation evaluate(double mach, double vf) override;

 private:
  std::string case_file_;
  structure::SectionParams section_;
  std::string out_dir_;
  bool quiet_;
  std::vector<std::string> extra_;
};

}  // namespace osprey::driver
