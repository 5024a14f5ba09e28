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
  s.choice("turbulence.implicit", {"j-lines", "adi"},
           "Implicit SA update: tridiagonal solves along the wall-normal j lines (i neighbours "
           "lagged), or approximately factored j lines then i lines (docs/viscous.md)")
      .def("j-lines");

  s.section("transition",
            "Forced laminar-turbulent transition by Cebeci's intermittency on the eddy viscosity "
            "(SPEC §10); without xtr keys the flow is fully turbulent.");
  s.add("transition.xtr_upper", OptType::Real,
        "Forced transition at this body-frame x/c on the upper surface (Cebeci's x is the arc "
        "length from the stagnation point)")
      .optional()
      .range(0.0, 1.0);
  s.add("transition.xtr_lower", OptType::Real, "Forced transition x/c on the lower surface")
      .optional()
      .range(0.0, 1.0);
  s.add("transition.update_interval", OptType::Int,
        "Cycles between updates of the intermittency from the current wall pressure")
      .def(25)
      .range(1, 1000000);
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
  if (c.has("transition.xtr_upper")) o.transition.xtr_upper = c.real("transition.xtr_upper");
  if (c.has("transition.xtr_lower")) o.transition.xtr_lower = c.real("transition.xtr_lower");
  o.transition.interval = static_cast<int>(c.integer("transition.update_interval"));
  if (o.transition.active() && !o.turbulent())
    throw InputError(c.source() + ": [transition] keys need flow.model = \"rans-sa\"");
  return o;
}

}  // namespace osprey::driver
