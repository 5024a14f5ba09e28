// Case-file options of unsteady runs (`case.type = "forced"` or
// "aeroelastic"): the [unsteady] section (real time step, inner pseudo-time
// stopping, checkpoints, growth-rate fit), plus the structure library's
// [structure] and [motion] sections. Real time is tau = omega_alpha t
// (SPEC §8); the step is given directly or as steps per period of the run's
// reference frequency (the forced motion, the release frequency, or mode 1 of a
// free run).
#pragma once
#include <limits>
#include <string>

#include "core/config.hpp"

namespace osprey::driver {

void declare_unsteady_options(Schema& s);

struct UnsteadySettings {
  double dtau = 0.0;  // 0: from steps_per_period
  int steps_per_period = 64;
  double periods = 5.0;  // run length, in periods of the reference frequency
  int inner_max = 50;    // multigrid cycles per real step (cap)
  int inner_min = 2;
  double inner_drop = 3.0;     // orders of the density residual of R* within a step
  int structure_interval = 1;  // cycles between structure updates (strong coupling)
  // Times a real step whose inner iterations break is redone from its start,
  // each time at a quarter of the pseudo-time CFL number of the try before.
  int cfl_retries = 3;
  bool first_step_bdf2 = false;   // false: backward Euler on the first step
  long checkpoint_interval = 0;   // real steps (0: at the end only)
  long surface_interval = 0;      // real steps between surface_<step>.csv snapshots (0: none)
  std::string restart;            // unsteady checkpoint to continue from
  double x_le = 0.0, y_le = 0.0;  // leading edge of the undeflected airfoil in the grid
  double fit_tau0 = std::numeric_limits<double>::quiet_NaN();  // NaN: automatic
  double fit_h0 = std::numeric_limits<double>::quiet_NaN();
  int skip_cycles = 2;
  bool stop_at_lco = false;  // aeroelastic: stop once the response is a limit cycle
};

// Throws InputError naming the key for inconsistent input.
UnsteadySettings unsteady_settings(const Config& c);

}  // namespace osprey::driver
