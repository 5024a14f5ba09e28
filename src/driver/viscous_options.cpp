// [flow] viscous keys, [turbulence] and [transition] (see viscous_options.hpp).
#include "driver/viscous_options.hpp"

#include "core/error.hpp"

namespace osprey::driver {

void declare_viscous_options(Schema& s) {
  s.add("flow.reynolds", OptType::Real,
        "Reynolds number rho_inf |u_inf| c / mu_inf with the grid's length unit c (per unit "
        "length for the flat plate); required by `laminar` and `rans-sa`")
      .optional()
      .positive();
  s.add("flow.temperature", OptType::Real,
        "Free-stream static temperature (Sutherland's law, SPEC §2; TMR cases: 540 R = 300 K)")
      .def(288.15)
      .positive()
      .unit("K");
  s.choice("flow.viscosity_law", {"sutherland", "constant"},
           "Laminar viscosity: Sutherland's law (S = 110.4 K) or constant (verification cases)")
      .def("sutherland");
  s.add("flow.prandtl", OptType::Real, "Laminar Prandtl number").def(0.72).positive();
  s.add("flow.prandtl_turbulent", OptType::Real, "Turbulent Prandtl number").def(0.9).positive();
  s.add("flow.viscous_time_step_factor", OptType::Real,
        "Factor C of the viscous spectral radius in the local time step, dt = CFL vol / "
        "(lam_i + lam_j + C (lv_i + lv_j)) (Blazek eq. 6.22)")
      .def(4.0)
      .range(0.0, 100.0);

  s.choice("numerics.dissipation_type", {"auto", "scalar", "matrix"},
           "Artificial dissipation: scalar JST (spectral-radius scaling) or matrix (Swanson & "
           "Turkel 1992, |A| with limited eigenvalues; conserved variables; coarse levels: "
           "multigrid.coarse_dissipation); `auto`: scalar for Euler, matrix for laminar and "
           "RANS (the scalar scheme's acoustic-speed dissipation thickens boundary layers, "
           "docs/viscous.md)")
      .def("auto");
  s.choice("multigrid.coarse_dissipation", {"scalar", "matrix"},
           "Dissipation of the coarse multigrid levels with numerics.dissipation_type = "
           "\"matrix\": first-order scalar or first-order matrix (both with the constant "
           "multigrid.coarse_eps2)")
      .def("scalar");
  s.add("numerics.matrix_vn", OptType::Real,
        "Matrix dissipation: lower limit of the acoustic eigenvalues over |V_n| + c")
      .def(0.25)
      .range(0.0, 1.0);
  s.add("numerics.matrix_vl", OptType::Real,
        "Matrix dissipation: lower limit of the convective eigenvalue over |V_n| + c")
      .def(0.025)
      .range(0.0, 1.0);

  s.section("turbulence",
            "Spalart-Allmaras model of `flow.model = \"rans-sa\"` (SPEC §4; docs/viscous.md).");
  s.choice("turbulence.variant", {"sa", "sa-neg"},
           "Standard SA without trip term (nu~ clipped at 0) or SA-neg (Allmaras, Johnson & "
           "Spalart, ICCFD7-1902, 2012)")
      .def("sa");
  s.add("turbulence.farfield_ratio", OptType::Real,
        "Far-field nu~ / nu_inf (TMR: 3 to 5); also the initial value")
      .def(3.0)
      .positive();
  s.add("turbulence.cfl_ratio", OptType::Real,
        "Pseudo time step of the line-implicit SA update over the mean-flow local time step "
        "(larger values feed an SA / mean-flow oscillation in the wall rows, docs/viscous.md)")
      .def(6.0)
      .positive();
  s.choice("turbulence.implicit", {"auto", "j-lines", "adi", "sgs"},
           "Implicit SA update: tridiagonal solves along the wall-normal j lines (i neighbours "
           "lagged), approximately factored j lines then i lines (docs/viscous.md), or the j "
           "lines as a symmetric Gauss-Seidel sweep in i (docs/lusgs.md); auto: sgs with "
           "numerics.smoother = \"lusgs-lines\", else j-lines")
      .def("auto");
  s.add("turbulence.sgs_relaxation", OptType::Real,
        "turbulence.implicit = \"sgs\": fraction of the SA increment applied per update")
      .def(0.7)
      .min(0.0, true)
      .max(1.0);

  s.section("transition",
            "Laminar-turbulent transition of `rans-sa` by Cebeci's intermittency on the eddy "
            "viscosity (SPEC §10; docs/transition.md): fully turbulent, forced at given x/c, or "
            "free (e^N prediction from the current wall pressure).");
  s.choice("transition.mode", {"turbulent", "forced", "free"},
           "Fully turbulent, forced at xtr_upper/xtr_lower, or free: every update_interval "
           "cycles (steady, from first_update on) or every real step (unsteady) the IBL and e^N "
           "march on the current wall pressure predicts x_tr per surface, under-relaxed "
           "(docs/transition.md §11); default: forced if an xtr key is given, else turbulent")
      .optional();
  s.add("transition.xtr_upper", OptType::Real,
        "Forced transition at this body-frame x/c on the upper surface (Cebeci's x is the arc "
        "length from the stagnation point); with mode = \"free\" a trip (free transition "
        "ahead of it wins)")
      .optional()
      .range(0.0, 1.0);
  s.add("transition.xtr_lower", OptType::Real,
        "Forced transition (or, free mode, trip) x/c on the lower surface")
      .optional()
      .range(0.0, 1.0);
  s.add("transition.update_interval", OptType::Int,
        "Cycles between updates of the intermittency from the current wall pressure")
      .def(25)
      .range(1, 1000000);
  s.add("transition.ncrit", OptType::Real,
        "Free transition: critical amplification N_crit of the e^N method (the seed uses 7, "
        "the classic e^9 method 9)")
      .def(9.0)
      .range(0.5, 20.0);
  s.choice("transition.model", {"xfoil", "drela1987", "sturdza"},
           "Free transition: IBL closure and envelope as `osprey ibl --model`: XFOIL 6.99's, "
           "Drela & Giles 1987's, or DG87 with Sturdza's T_w/T_e factors (adiabatic wall)")
      .def("xfoil");
  s.choice("transition.closure", {"xfoil", "drela1987"},
           "Free transition: override the model's closure")
      .optional();
  s.choice("transition.envelope", {"xfoil", "drela1987", "sturdza"},
           "Free transition: override the model's amplification envelope")
      .optional();
  s.choice("transition.laminar_separation", {"transition", "bubble"},
           "Free transition: a laminar separation before N_crit sets transition there (the "
           "seed's direct method), or the laminar march continues through the bubble")
      .def("transition");
  s.choice("transition.no_laminar_solution", {"interval_start", "extrapolated"},
           "Free transition: where an interval without a laminar solution (the direct "
           "method's Goldstein singularity) puts the separation that sets x_tr: at its start, "
           "the last converged laminar station (steps from face to face as the pressure "
           "changes), or inside it where C_f^2 of the last two laminar stations extrapolates "
           "to 0 (continuous in the pressure)")
      .def("interval_start");
  s.add("transition.relaxation", OptType::Real,
        "Free transition, steady runs: under-relaxation omega of x_tr, x_tr += omega "
        "(predicted - x_tr) at every update")
      .def(0.5)
      .min(0.0, true)
      .max(1.0);
  s.add("transition.first_update", OptType::Int,
        "Free transition, steady runs: cycle of the first prediction (before it x_tr = "
        "xtr_initial); then every update_interval cycles")
      .def(100)
      .range(1, 1000000);
  s.add("transition.xtr_initial", OptType::Real,
        "Free transition: x/c of transition on both surfaces until the first prediction (0: "
        "fully turbulent start)")
      .def(0.0)
      .range(0.0, 1.0);
  s.add("transition.xtr_tolerance", OptType::Real,
        "Free transition, steady runs: the run has converged when, beside run.residual_drop, "
        "x_tr moved less than this (x/c) on both surfaces over the last 10 updates and at "
        "least settle_cycles cycles")
      .def(5e-4)
      .positive();
  s.add("transition.settle_cycles", OptType::Int,
        "Free transition, steady runs: the shortest window (cycles) of the xtr_tolerance test "
        "(x_tr creeps with the slow modes of the flow; docs/transition.md §11.3)")
      .def(250)
      .range(1, 1000000);
  s.add("transition.unsteady_relaxation", OptType::Real,
        "Free transition, unsteady runs: under-relaxation of the update made after every real "
        "step (1: quasi-steady transition, no lag)")
      .def(1.0)
      .min(0.0, true)
      .max(1.0);
}

void matrix_dissipation_options(const Config& c, DissipationParams& d) {
  const std::string t = c.string("numerics.dissipation_type");
  d.matrix = t == "matrix" || (t == "auto" && c.string("flow.model") != "euler");
  d.vn = c.real("numerics.matrix_vn");
  d.vl = c.real("numerics.matrix_vl");
  d.matrix_coarse = d.matrix && c.string("multigrid.coarse_dissipation") == "matrix";
}

ViscousOptions viscous_options(const Config& c, double mach, double gamma) {
  ViscousOptions o;
  const std::string m = c.string("flow.model");
  o.model =
      m == "laminar" ? FlowModel::Laminar : (m == "rans-sa" ? FlowModel::RansSa : FlowModel::Euler);
  if (!o.viscous()) return o;
  if (!c.has("flow.reynolds"))
    throw InputError(c.source() + ": key 'flow.reynolds' is required for flow.model = \"" + m +
                     "\"");
  o.reynolds = c.real("flow.reynolds");
  o.t_inf = c.real("flow.temperature");
  Transport& t = o.transport;
  t.gamma = gamma;
  t.mu_inf = mach / o.reynolds;  // rho_inf = 1, |u_inf| = M, c = 1 (SPEC §2)
  t.sutherland = c.string("flow.viscosity_law") == "sutherland";
  t.sutherland_s = 110.4 / o.t_inf;
  t.prandtl = c.real("flow.prandtl");
  t.prandtl_t = c.real("flow.prandtl_turbulent");
  o.c_visc = c.real("flow.viscous_time_step_factor");
  o.sa.negative = c.string("turbulence.variant") == "sa-neg";
  o.sa.nut_inf = c.real("turbulence.farfield_ratio") * t.mu_inf;  // nu_inf = mu_inf / rho_inf
  o.sa.cfl_ratio = c.real("turbulence.cfl_ratio");
  o.sa.adi = c.string("turbulence.implicit") == "adi";
  o.sa.sgs_relaxation = c.real("turbulence.sgs_relaxation");
  o.sa.sgs =
      c.string("turbulence.implicit") == "sgs" ||
      (c.string("turbulence.implicit") == "auto" && c.string("numerics.smoother") == "lusgs-lines");
  transition_options(c, o);
  return o;
}

void transition_options(const Config& c, ViscousOptions& o) {
  namespace tr = osprey::transition;
  TransitionForcing& t = o.transition;
  if (c.has("transition.xtr_upper")) t.xtr_upper = c.real("transition.xtr_upper");
  if (c.has("transition.xtr_lower")) t.xtr_lower = c.real("transition.xtr_lower");
  t.interval = static_cast<int>(c.integer("transition.update_interval"));
  const bool trips = t.xtr_upper || t.xtr_lower;
  const std::string mode =
      c.has("transition.mode") ? c.string("transition.mode") : (trips ? "forced" : "turbulent");
  t.mode = mode == "free"     ? TransitionMode::Free
           : mode == "forced" ? TransitionMode::Forced
                              : TransitionMode::Turbulent;
  if (t.mode == TransitionMode::Forced && !trips)
    throw InputError(c.origin("transition.mode") +
                     ": transition.mode = \"forced\" needs transition.xtr_upper or xtr_lower");
  if (t.mode == TransitionMode::Turbulent && trips)
    throw InputError(c.origin("transition.mode") +
                     ": transition.mode = \"turbulent\" with transition.xtr_upper/xtr_lower "
                     "given (use mode = \"forced\", or \"free\" to make them trips)");
  // The free-transition keys do nothing in the other modes. Without a mode
  // they say that "free" was meant and forgotten; with the mode chosen (a
  // free case run fully turbulent for comparison) they are left unused.
  if (!c.has("transition.mode"))
    for (const char* k :
         {"transition.ncrit", "transition.model", "transition.closure", "transition.envelope",
          "transition.laminar_separation", "transition.no_laminar_solution",
          "transition.relaxation", "transition.first_update", "transition.xtr_initial",
          "transition.unsteady_relaxation", "transition.xtr_tolerance"})
      if (c.has(k))
        throw InputError(c.origin(k) + ": key '" + k +
                         "' applies to transition.mode = \"free\" only, and transition.mode "
                         "is not given (it would be \"" +
                         mode + "\")");
  if (t.active() && !o.turbulent())
    throw InputError(c.source() + ": [transition] keys need flow.model = \"rans-sa\"");
  if (t.mode != TransitionMode::Free) return;
  if (c.string("grid.source") == "flatplate")
    throw InputError(c.origin("transition.mode") +
                     ": transition.mode = \"free\" needs an airfoil (a stagnation point and two "
                     "surfaces); grid.source = \"flatplate\" has neither");
  tr::TransitionOptions& p = t.coupling.prediction;
  tr::BoundaryLayerModel& m = p.model;
  const std::string model = c.string("transition.model");
  // Presets as `osprey ibl --model`; closure and envelope override their half.
  m.closure = model == "xfoil" ? tr::ClosureModel::Xfoil699 : tr::ClosureModel::DrelaGiles1987;
  m.envelope = model == "xfoil"       ? tr::EnvelopeModel::Xfoil699
               : model == "drela1987" ? tr::EnvelopeModel::DrelaGiles1987
                                      : tr::EnvelopeModel::Sturdza;
  if (c.has("transition.closure"))
    m.closure = c.string("transition.closure") == "xfoil" ? tr::ClosureModel::Xfoil699
                                                          : tr::ClosureModel::DrelaGiles1987;
  if (c.has("transition.envelope")) {
    const std::string e = c.string("transition.envelope");
    m.envelope = e == "xfoil"       ? tr::EnvelopeModel::Xfoil699
                 : e == "drela1987" ? tr::EnvelopeModel::DrelaGiles1987
                                    : tr::EnvelopeModel::Sturdza;
  }
  m.n_crit = c.real("transition.ncrit");
  m.laminar_bubbles = c.string("transition.laminar_separation") == "bubble";
  m.extrapolate_singular_separation = c.string("transition.no_laminar_solution") == "extrapolated";
  m.viscosity = tr::ViscosityLaw::Sutherland;  // as the flow solver's laminar viscosity
  p.forced_xtr_upper = t.xtr_upper;
  p.forced_xtr_lower = t.xtr_lower;
  t.coupling.relaxation = c.real("transition.relaxation");
  t.first_update = static_cast<int>(c.integer("transition.first_update"));
  t.xtr_initial = c.real("transition.xtr_initial");
  t.unsteady_relaxation = c.real("transition.unsteady_relaxation");
  t.xtr_tolerance = c.real("transition.xtr_tolerance");
  t.settle_cycles = static_cast<int>(c.integer("transition.settle_cycles"));
}

}  // namespace osprey::driver
