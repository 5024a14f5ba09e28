#include "driver/case_options.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "driver/unsteady_options.hpp"
#include "driver/viscous_options.hpp"
#include "mesh/grid_options.hpp"

namespace osprey::driver {

void declare_case_options(Schema& s) {
  // The defaults of the solver's options are those of its structs (one place,
  // flow_solver.hpp); CaseOptions.DefaultsAreTheStructDefaults checks the map.
  const SolverOptions d{};
  s.section("case", "What the case is.");
  s.add("case.name", OptType::String, "Name used in outputs and messages").def("");
  s.choice("case.type", {"steady", "forced", "aeroelastic"},
           "Kind of run: steady (pseudo-time to a steady state), forced (prescribed sinusoidal "
           "pitch/heave from the steady state) or aeroelastic (the typical section coupled to "
           "the flow; [unsteady], [structure], [motion])")
      .def("steady");

  s.section("flow", "Free-stream conditions and the flow model (SPEC §2, §4).");
  s.add("flow.mach", OptType::Real, "Free-stream Mach number").min(0.0, true).max(5.0);
  s.add("flow.alpha_deg", OptType::Real, "Angle of attack").def(0.0).range(-90, 90).unit("deg");
  s.add("flow.gamma", OptType::Real, "Ratio of specific heats")
      .def(d.gas.gamma)
      .min(1.0, true)
      .max(2.0);
  s.choice("flow.model", {"euler", "laminar", "rans-sa"},
           "Flow equations: euler (inviscid), laminar (Navier-Stokes) or rans-sa "
           "(Reynolds-averaged, Spalart-Allmaras; docs/viscous.md)")
      .def("euler");
  declare_viscous_options(s);  // [flow] viscous keys, [turbulence], [transition]

  mesh::declare_grid_options(s);

  s.section("numerics", "Spatial scheme and pseudo-time stepping (SPEC §5, §6).");
  s.add("numerics.cfl", OptType::Real, "CFL number of the local time step")
      .def(d.cfl)
      .min(0.0, true)
      .max(50.0);
  s.choice("numerics.smoother", {"rk", "lusgs", "lusgs-lines"},
           "Pseudo-time smoother of every grid level: the hybrid Runge-Kutta step (SPEC §6), "
           "LU-SGS (Yoon & Jameson 1988; Euler, laminar and RANS-SA with the viscous spectral "
           "radii in its operator; for cells too thin for an explicit scheme, docs/lusgs.md) or "
           "LU-SGS with the j-lines (wall-normal on C-grids) solved exactly as block-tridiagonal "
           "systems (thin wall cells, dual time)")
      .def(!d.lusgs.enabled       ? "rk"
           : d.lusgs.params.lines ? "lusgs-lines"
                                  : "lusgs");
  s.add("numerics.lusgs_cfl", OptType::Real, "LU-SGS: CFL number after the ramp")
      .def(d.lusgs.cfl)
      .min(0.0, true)
      .max(1.0e12);
  s.add("numerics.lusgs_cfl_start", OptType::Real, "LU-SGS: CFL number of the first cycle")
      .def(d.lusgs.cfl_start)
      .min(0.0, true)
      .max(1.0e12);
  s.add("numerics.lusgs_ramp", OptType::Int,
        "LU-SGS: cycles over which the CFL number grows geometrically to numerics.lusgs_cfl")
      .def(d.lusgs.ramp)
      .range(0, 1000000);
  s.add("numerics.lusgs_sa_cfl", OptType::Real,
        "LU-SGS, RANS-SA: largest CFL number of the SA pseudo step (times turbulence.cfl_ratio)")
      .def(d.lusgs.sa_cfl)
      .min(0.0, true)
      .max(1e12);
  s.add("numerics.lusgs_sa_cfl_unsteady", OptType::Real,
        "LU-SGS, RANS-SA: the same in the inner iterations of dual time stepping")
      .def(d.lusgs.sa_cfl_unsteady)
      .min(0.0, true)
      .max(1e12);
  s.add("numerics.lusgs_sa_max_decrease", OptType::Real,
        "LU-SGS, RANS-SA: largest fraction of nu~ that one SA update may remove (1: only the "
        "clip at zero, as with RK)")
      .def(d.lusgs.sa_max_decrease)
      .min(0.0, true)
      .max(1.0);
  s.add("numerics.lusgs_omega", OptType::Real,
        "LU-SGS: factor on the spectral radii of the split Jacobians (>= 1 keeps the "
        "sweeps diagonally dominant)")
      .def(d.lusgs.params.omega)
      .range(1.0, 4.0);
  s.add("numerics.lusgs_max_change", OptType::Real,
        "LU-SGS: largest relative change of density and pressure of a cell in one step")
      .def(d.lusgs.params.max_change)
      .min(0.0, true)
      .max(10.0);
  s.add("numerics.rk_alpha", OptType::RealList,
        "Runge-Kutta stage coefficients alpha_m (seed table 2.1, central scheme)")
      .def(d.rk.alpha)
      .range(0.0, 1.0);
  s.add("numerics.rk_beta", OptType::RealList,
        "Hybrid-scheme dissipation weights beta_m (0: reuse the previous R_d; first must be 1)")
      .def(d.rk.beta)
      .range(0.0, 1.0);
  s.add("numerics.k2", OptType::Real, "Scale of the pressure switch in eps2")
      .def(d.diss.jst.k2)
      .range(0, 10);
  s.add("numerics.alpha1", OptType::Real, "Upper bound of eps2 (seed (2.50))")
      .def(d.diss.jst.alpha1)
      .range(0, 2);
  s.add("numerics.beta1", OptType::Real, "4th-difference coefficient beta_1")
      .def(d.diss.jst.beta1)
      .range(0, 1);
  s.add("numerics.beta2", OptType::Real, "Reduction of eps4 by eps2, beta_2")
      .def(d.diss.jst.beta2)
      .range(0, 100);
  s.choice("numerics.dissipation_scaling", {"sum", "martinelli"},
           "Spectral-radius scaling of the dissipation: sum of both directions (SPEC §5) or "
           "Martinelli's anisotropic lambda (1 + r^sigma)")
      .def(d.diss.martinelli ? "martinelli" : "sum");
  s.add("numerics.martinelli_sigma", OptType::Real, "Exponent sigma of Martinelli's scaling")
      .def(d.diss.sigma)
      .range(0.0, 1.0);
  s.add("numerics.dissipate_enthalpy", OptType::Bool,
        "Dissipate rho H instead of rho E in the energy equation (keeps H constant in steady "
        "inviscid flow)")
      .def(d.diss.enthalpy);
  s.choice("numerics.smoothing", {"off", "constant", "variable"},
           "Implicit residual smoothing: off, constant or variable (Jameson) coefficients")
      .def(d.smoothing.mode == Smoothing::Off
               ? "off"
               : (d.smoothing.mode == Smoothing::Variable ? "variable" : "constant"));
  s.add("numerics.smoothing_eps", OptType::Real, "Constant smoothing coefficient")
      .def(d.smoothing.eps)
      .range(0, 10);
  s.add("numerics.smoothing_cfl_ratio", OptType::Real,
        "Variable smoothing: CFL over the unsmoothed stability limit")
      .def(d.smoothing.cfl_ratio)
      .range(1, 20);
  s.choice("numerics.wall_pressure", {"linear", "constant"},
           "Wall pressure: linear extrapolation from the first two cells, or the first cell's")
      .def(d.bc.linear_wall_pressure ? "linear" : "constant");
  s.add("numerics.farfield_vortex", OptType::Bool,
        "Point-vortex correction of the far-field state (circulation from the current C_l)")
      .def(d.bc.far.vortex);

  s.section("multigrid", "FAS multigrid (SPEC §6).");
  s.add("multigrid.levels", OptType::Int, "Grid levels (1 = single grid)")
      .def(d.mg.levels)
      .range(1, 6);
  s.choice("multigrid.cycle", {"V", "W"}, "Cycle type").def(d.mg.gamma == 2 ? "W" : "V");
  s.add("multigrid.pre_smooth", OptType::Int, "RK steps on a level before restricting")
      .def(d.mg.pre_smooth)
      .range(1, 10);
  s.add("multigrid.post_smooth", OptType::Int,
        "RK steps on a level after prolonging (0: the sawtooth cycle; docs/multigrid.md)")
      .def(d.mg.post_smooth)
      .range(0, 10);
  s.add("multigrid.coarsest_smooth", OptType::Int,
        "RK steps per visit of the coarsest level (docs/multigrid.md)")
      .def(d.mg.coarsest_smooth)
      .range(1, 50);
  s.add("multigrid.coarse_cfl", OptType::Real, "CFL on coarse levels (0: the fine CFL)")
      .def(std::max(d.mg.coarse_cfl, 0.0))
      .range(0, 50);
  s.add("multigrid.coarse_eps2", OptType::Real,
        "Constant 2nd-difference dissipation coefficient on coarse levels (-1: auto, 0.03 for "
        "Euler, 0.0625 for laminar and RANS; docs/multigrid.md)")
      .def(d.diss.coarse_eps2)
      .range(-1, 2);
  s.add("multigrid.smooth_corrections", OptType::Bool,
        "Implicit smoothing of prolonged corrections")
      .def(d.mg.smooth_corrections);
  s.add("multigrid.correction_eps", OptType::Real, "Smoothing coefficient of prolonged corrections")
      .def(d.mg.correction_eps)
      .range(0, 5);
  s.add("multigrid.fmg_cycles", OptType::Int,
        "Full-multigrid start: cycles on each coarser level before the finest (0: off)")
      .def(d.mg.fmg_cycles)
      .range(0, 10000);

  s.section("run", "Iteration control, checkpoints and restart.");
  s.add("run.max_iterations", OptType::Int, "Maximum cycles (RK steps on a single grid)")
      .def(2000)
      .range(1, 100000000);
  s.add("run.residual_drop", OptType::Real,
        "Stop when the density residual has dropped by this many orders")
      .def(10.0)
      .range(0.1, 20);
  s.add("run.history_interval", OptType::Int, "Iterations between rows of history.csv")
      .def(1)
      .range(1, 1000000);
  s.add("run.checkpoint_interval", OptType::Int,
        "Iterations between checkpoints (0: only at the end)")
      .def(0)
      .range(0, 100000000);
  s.add("run.restart", OptType::File, "Checkpoint (or flow.h5) to start from").optional();

  s.section("output", "What is written where.");
  s.add("output.directory", OptType::String, "Output folder when -o is not given").def("");
  s.add("output.flow_file", OptType::Bool, "Write flow.h5 and flow.xdmf").def(true);
  s.add("output.plots", OptType::Bool, "Write PNG plots of C_p and the convergence history")
      .def(true);
  s.add("output.moment_x", OptType::Real, "Moment reference point x/c").def(d.xref);
  s.add("output.moment_y", OptType::Real, "Moment reference point y/c").def(d.yref);

  declare_unsteady_options(s);  // [unsteady], [structure], [motion]
}

SolverOptions solver_options(const Config& c) {
  SolverOptions o;
  o.gas.gamma = c.real("flow.gamma");
  FreeStream& fs = o.bc.far.fs;
  fs.mach = c.real("flow.mach");
  fs.alpha = c.real("flow.alpha_deg") * M_PI / 180.0;
  fs.rho = 1.0;
  fs.p = 1.0 / o.gas.gamma;
  o.bc.gas = o.gas;
  o.bc.far.vortex = c.boolean("numerics.farfield_vortex");
  if (o.bc.far.vortex && fs.mach >= 1.0)
    throw InputError(c.source() + ": key 'numerics.farfield_vortex': needs a subsonic free stream");
  o.bc.linear_wall_pressure = c.string("numerics.wall_pressure") == "linear";
  o.cfl = c.real("numerics.cfl");
  o.lusgs.enabled = c.string("numerics.smoother") != "rk";
  o.lusgs.params.lines = c.string("numerics.smoother") == "lusgs-lines";
  o.lusgs.cfl = c.real("numerics.lusgs_cfl");
  o.lusgs.cfl_start = c.real("numerics.lusgs_cfl_start");
  o.lusgs.ramp = static_cast<int>(c.integer("numerics.lusgs_ramp"));
  o.lusgs.sa_cfl = c.real("numerics.lusgs_sa_cfl");
  o.lusgs.sa_cfl_unsteady = c.real("numerics.lusgs_sa_cfl_unsteady");
  o.lusgs.sa_max_decrease = c.real("numerics.lusgs_sa_max_decrease");
  o.lusgs.params.omega = c.real("numerics.lusgs_omega");
  o.lusgs.params.max_change = c.real("numerics.lusgs_max_change");
  o.rk.alpha = c.reals("numerics.rk_alpha");
  o.rk.beta = c.reals("numerics.rk_beta");
  if (o.rk.alpha.size() != o.rk.beta.size())
    throw InputError(c.source() + ": keys 'numerics.rk_alpha' and 'numerics.rk_beta' have " +
                     std::to_string(o.rk.alpha.size()) + " and " +
                     std::to_string(o.rk.beta.size()) + " entries; they must match");
  if (o.rk.beta.empty() || o.rk.beta[0] != 1.0)
    throw InputError(c.source() + ": key 'numerics.rk_beta': the first entry must be 1");
  o.diss.jst.k2 = c.real("numerics.k2");
  o.diss.jst.alpha1 = c.real("numerics.alpha1");
  o.diss.jst.beta1 = c.real("numerics.beta1");
  o.diss.jst.beta2 = c.real("numerics.beta2");
  o.diss.enthalpy = c.boolean("numerics.dissipate_enthalpy");
  o.diss.martinelli = c.string("numerics.dissipation_scaling") == "martinelli";
  o.diss.sigma = c.real("numerics.martinelli_sigma");
  const std::string sm = c.string("numerics.smoothing");
  o.smoothing.mode =
      sm == "off" ? Smoothing::Off : (sm == "variable" ? Smoothing::Variable : Smoothing::Constant);
  o.smoothing.eps = c.real("numerics.smoothing_eps");
  o.smoothing.cfl_ratio = c.real("numerics.smoothing_cfl_ratio");
  o.mg.levels = static_cast<int>(c.integer("multigrid.levels"));
  o.mg.gamma = c.string("multigrid.cycle") == "W" ? 2 : 1;
  o.mg.pre_smooth = static_cast<int>(c.integer("multigrid.pre_smooth"));
  const double ccfl = c.real("multigrid.coarse_cfl");
  o.mg.coarse_cfl = ccfl > 0 ? ccfl : -1.0;
  o.mg.smooth_corrections = c.boolean("multigrid.smooth_corrections");
  o.mg.correction_eps = c.real("multigrid.correction_eps");
  o.mg.fmg_cycles = static_cast<int>(c.integer("multigrid.fmg_cycles"));
  o.viscous = viscous_options(c, fs.mach, o.gas.gamma);
  o.mg.post_smooth = static_cast<int>(c.integer("multigrid.post_smooth"));
  o.mg.coarsest_smooth = static_cast<int>(c.integer("multigrid.coarsest_smooth"));
  o.diss.coarse_eps2 = c.real("multigrid.coarse_eps2");  // < 0: auto (FlowSolver)
  matrix_dissipation_options(c, o.diss);
  o.bc.no_slip_walls = o.viscous.viscous();
  o.xref = c.real("output.moment_x");
  o.yref = c.real("output.moment_y");
  return o;
}

RunControl run_control(const Config& c) {
  RunControl r;
  r.name = c.string("case.name");
  // The name becomes the folder out/<name>: a path ("../../x", "/tmp/x") would
  // write outside out/. Given, it must be one plain file-name component.
  if (c.has("case.name")) {
    const std::string& n = r.name;
    const char* why = n.empty()                                     ? "is empty"
                      : n == "." || n == ".."                       ? "is not a name"
                      : n.find_first_of("/\\") != std::string::npos ? "contains a path separator"
                      : n.find('\0') != std::string::npos           ? "contains a NUL character"
                                                                    : nullptr;
    if (why)
      throw InputError(c.origin("case.name") + ": key 'case.name': '" + n + "' " + why +
                       "; it must be a plain file name (the outputs go to out/<name>)");
  }
  r.max_iterations = c.integer("run.max_iterations");
  r.target_drop = c.real("run.residual_drop");
  r.history_interval = c.integer("run.history_interval");
  r.checkpoint_interval = c.integer("run.checkpoint_interval");
  if (c.has("run.restart")) r.restart_file = c.file("run.restart");
  return r;
}

}  // namespace osprey::driver
