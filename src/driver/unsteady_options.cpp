#include "driver/unsteady_options.hpp"

#include "core/error.hpp"
#include "structure/structure_options.hpp"

namespace osprey::driver {

void declare_unsteady_options(Schema& s) {
  s.section("unsteady",
            "Real-time runs (case.type = forced | aeroelastic): dual time stepping with BDF2 "
            "(SPEC §7) on a rigidly moving grid, the structure strongly coupled inside the "
            "pseudo-time iterations (docs/unsteady.md). Time is tau = omega_alpha t.");
  s.add("unsteady.dtau", OptType::Real,
        "real time step in tau units (0: one period of the reference frequency / steps_per_period)")
      .def(0.0)
      .min(0.0);
  s.add("unsteady.steps_per_period", OptType::Int,
        "real steps per period of the reference frequency (forced motion, release frequency, "
        "or mode 1 of a free run)")
      .def(64)
      .range(4, 100000);
  s.add("unsteady.periods", OptType::Real,
        "run length in periods of the reference frequency (release periods included)")
      .def(5.0)
      .positive();
  s.add("unsteady.inner_max", OptType::Int, "multigrid cycles per real step at most (cap)")
      .def(50)
      .range(1, 100000);
  s.add("unsteady.inner_min", OptType::Int, "multigrid cycles per real step at least")
      .def(2)
      .range(1, 100000);
  s.add("unsteady.inner_drop", OptType::Real,
        "a real step is converged when the density residual of R* dropped this many orders")
      .def(3.0)
      .range(0.1, 16.0);
  s.add("unsteady.structure_interval", OptType::Int,
        "cycles between structure updates inside a step (1: after every cycle)")
      .def(1)
      .range(1, 1000);
  s.add("unsteady.cfl_retries", OptType::Int,
        "times a real step whose inner iterations break (a non-physical state, or residuals "
        "ending above the step's first cycle's: docs/reliability.md) is redone from its start, "
        "each time at a quarter of the pseudo-time CFL number of the try before; the next step "
        "starts at the case's CFL again (0: the first break stops the run)")
      .def(3)
      .range(0, 10);
  s.choice("unsteady.first_step", {"backward_euler", "bdf2"},
           "first real step of the flow: backward Euler (keeps 2nd order when the motion "
           "starts with a non-zero rate), or BDF2 with W^-1 = W^0 (exact only for a motion "
           "that starts at rest)")
      .def("backward_euler");
  s.add("unsteady.checkpoint_interval", OptType::Int,
        "real steps between checkpoints (0: at the end only)")
      .def(0)
      .range(0, 100000000);
  s.add("unsteady.surface_interval", OptType::Int,
        "real steps between surface snapshots surface_<step>.csv (0: only the final surface.csv)")
      .def(0)
      .range(0, 100000000);
  s.add("unsteady.restart", OptType::File, "unsteady checkpoint (checkpoint.bin) to continue from")
      .optional();
  s.add("unsteady.leading_edge_x", OptType::Real,
        "x of the leading edge of the undeflected airfoil in the grid (chords)")
      .def(0.0);
  s.add("unsteady.leading_edge_y", OptType::Real, "y of that leading edge").def(0.0);
  s.add("unsteady.fit_tau0", OptType::Real,
        "start of the growth-rate fit (absolute tau); unset: skip_cycles after the release")
      .optional();
  s.add("unsteady.fit_h0", OptType::Real, "h_0/b of the fit; unset: |peak at tau0|").optional();
  s.add("unsteady.skip_cycles", OptType::Int, "automatic tau0: cycles skipped after the release")
      .def(2)
      .range(0, 1000);
  s.add("unsteady.stop_at_lco", OptType::Bool,
        "aeroelastic runs: stop before `periods` once the free response has settled on a "
        "limit cycle (the last three cycles of |h/b| peaks within 2 %, above 1.2 x the first "
        "free peak: the analysis' `lco`), checked every half period")
      .def(false);
  structure::declare_structure_options(s);
  structure::declare_motion_options(s);
}

UnsteadySettings unsteady_settings(const Config& c) {
  UnsteadySettings u;
  u.dtau = c.real("unsteady.dtau");
  u.steps_per_period = static_cast<int>(c.integer("unsteady.steps_per_period"));
  u.periods = c.real("unsteady.periods");
  u.inner_max = static_cast<int>(c.integer("unsteady.inner_max"));
  u.inner_min = static_cast<int>(c.integer("unsteady.inner_min"));
  if (u.inner_min > u.inner_max)
    throw InputError(c.source() + ": key 'unsteady.inner_min': " + std::to_string(u.inner_min) +
                     " exceeds unsteady.inner_max = " + std::to_string(u.inner_max));
  u.inner_drop = c.real("unsteady.inner_drop");
  u.structure_interval = static_cast<int>(c.integer("unsteady.structure_interval"));
  u.cfl_retries = static_cast<int>(c.integer("unsteady.cfl_retries"));
  u.first_step_bdf2 = c.string("unsteady.first_step") == "bdf2";
  u.checkpoint_interval = c.integer("unsteady.checkpoint_interval");
  u.surface_interval = c.integer("unsteady.surface_interval");
  if (c.has("unsteady.restart")) u.restart = c.file("unsteady.restart");
  u.x_le = c.real("unsteady.leading_edge_x");
  u.y_le = c.real("unsteady.leading_edge_y");
  if (c.has("unsteady.fit_tau0")) u.fit_tau0 = c.real("unsteady.fit_tau0");
  if (c.has("unsteady.fit_h0")) u.fit_h0 = c.real("unsteady.fit_h0");
  u.skip_cycles = static_cast<int>(c.integer("unsteady.skip_cycles"));
  u.stop_at_lco = c.boolean("unsteady.stop_at_lco");
  const std::string type = c.string("case.type");
  const std::string kind = c.string("motion.kind");
  if (type == "forced" && kind != "sinusoidal" && kind != "excitation")
    throw InputError(c.source() +
                     ": key 'motion.kind': case.type = \"forced\" needs "
                     "motion.kind = \"sinusoidal\" or \"excitation\", not \"" +
                     kind + "\"");
  if (type == "aeroelastic" && (kind == "sinusoidal" || kind == "excitation"))
    throw InputError(c.source() +
                     ": key 'motion.kind': case.type = \"aeroelastic\" needs "
                     "\"release\" or \"free\" (a prescribed motion is case.type = \"forced\")");
  return u;
}

}  // namespace osprey::driver
