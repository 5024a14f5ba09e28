// The case-file schema of `osprey run` and its translation into solver options.
// Every module declares its own section; this file gathers them (the option
// reference docs/options.md is generated from the result).
#pragma once
#include <string>

#include "core/config.hpp"
#include "driver/flow_solver.hpp"

namespace osprey::driver {

// [case], [flow], [numerics], [multigrid], [run], [output] plus the sections of
// the other modules ([grid], ...).
void declare_case_options(Schema& s);

// Solver options from a validated case configuration.
SolverOptions solver_options(const Config& c);

struct RunControl {
  std::string name;
  long max_iterations = 0;
  double target_drop = 0;  // orders of magnitude of the density residual
  long history_interval = 1;
  long checkpoint_interval = 0;
  std::string restart_file;  // empty: start from the free stream
  double vortex_relaxation = 1.0;
};
RunControl run_control(const Config& c);

}  // namespace osprey::driver

namespace osprey::driver {
// Markdown reference of all case-file schemas (docs/options.md).
std::string options_reference();
}  // namespace osprey::driver
