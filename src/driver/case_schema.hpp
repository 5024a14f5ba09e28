// The case-file schema of `osprey run` and the run control it gives, without
// the solver: host-only code (option reference, input checks, tests that read
// TOML) includes this header and stays free of Kokkos (docs/gpu.md).
#pragma once
#include <string>

#include "core/config.hpp"

namespace osprey::driver {

// [case], [flow], [numerics], [multigrid], [run], [output] plus the sections of
// the other modules ([grid], ...).
void declare_case_options(Schema& s);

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

// Markdown reference of all case-file schemas (docs/options.md).
std::string options_reference();

}  // namespace osprey::driver
