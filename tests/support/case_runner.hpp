// Runs a case file of inputs/ through the solver (as `osprey run` does, without
// the outputs), with `--set`-style overrides, for regression tests.
#pragma once
#include <string>
#include <vector>

#include "core/config.hpp"
#include "driver/case_options.hpp"
#include "driver/steady_run.hpp"
#include "mesh/grid_options.hpp"

namespace osprey::testing {

struct CaseResult {
  driver::SteadyResult run;
  long cells = 0;
  int levels = 0;
  double work_units = 0;
};

inline std::string input_path(const std::string& name) {
  return std::string(OSPREY_SOURCE_DIR) + "/inputs/" + name;
}

inline CaseResult run_case(const std::string& name, const std::vector<std::string>& sets = {}) {
  Schema schema;
  driver::declare_case_options(schema);
  const Config cfg = Config::load(schema, input_path(name), sets);
  const mesh::Grid grid = mesh::build_grid(cfg);
  driver::FlowSolver solver(grid, driver::solver_options(cfg));
  const driver::RunControl rc = driver::run_control(cfg);
  CaseResult r;
  r.run = driver::run_steady(solver, rc.max_iterations, rc.target_drop);
  r.cells = solver.cells();
  r.levels = solver.levels();
  r.work_units = solver.work_units();
  return r;
}

}  // namespace osprey::testing
