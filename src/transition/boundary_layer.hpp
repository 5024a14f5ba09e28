// Integral boundary layer along one surface, direct method (SPEC.md §10,
// seed 5.1): the compressible momentum and kinetic-energy shape-parameter
// equations with the closures of closure.hpp, and the envelope amplification
// equation of amplification.hpp while laminar (the shear-lag equation once
// turbulent). Each station is solved by Newton with under-relaxation, marching
// downstream from a similarity station next to the stagnation point.
//
// Discretisation (IBL_CLOSURE.md §3, the two-point scheme of XFOIL): log
// differences of xi, U_e, theta and H* between stations, arithmetic means of H,
// M_e^2, H*, H**, U_s, Re_theta, delta and delta*, a mid-interval C_f in the
// momentum equation, upwind-weighted C_f xi/theta, 𝒟 xi/theta, S and C_tau,EQ
// in the KE and shear-lag equations. A transition interval is split at the
// transition point: laminar equations before it, turbulent after, summed.
#pragma once
#include <optional>
#include <vector>

#include "transition/amplification.hpp"
#include "transition/closure.hpp"
#include "transition/edge_state.hpp"

namespace osprey::transition {

// Physical model of the boundary layer and its transition.
struct BoundaryLayerModel {
  ClosureModel closure = ClosureModel::Xfoil699;
  EnvelopeModel envelope = EnvelopeModel::Xfoil699;
  ViscosityLaw viscosity = ViscosityLaw::Sutherland;
  double n_crit = 9.0;
  // Sturdza's T_w/T_e: a fixed ratio when > 0; otherwise the adiabatic wall
  // 1 + r (gamma-1)/2 M_e^2 of each station with recovery factor r.
  double tw_te = 0.0;
  double recovery = 0.848528137423857;  // sqrt(Pr), Pr = 0.72 (laminar recovery)
  LagConstants lag;
  // Falkner-Skan exponent m (U_e ~ xi^m) assumed at the first station: 1 is
  // the Hiemenz stagnation flow; 0 starts a flat plate at its leading edge.
  double similarity_m = 1.0;
  // Above this H_k the turbulent march with prescribed U_e nears the
  // separation singularity; it then switches to the inverse mode (H_k held).
  double turbulent_hk_max = 3.0;
  // Laminar separation: false (the seed's direct method) sets transition at
  // the separation point; true marches the laminar layer on through a
  // separation bubble until N reaches N_crit, as XFOIL does (only meaningful
  // when U_e already carries the bubble's displacement, e.g. XFOIL's own).
  bool laminar_bubbles = false;
  // An interval without a laminar solution (the direct method's Goldstein
  // singularity): false puts the separation at the interval start (the last
  // converged laminar station); true inside the interval, where C_f^2 of the
  // last two laminar stations extrapolates linearly to 0 (Goldstein's
  // C_f ~ (xi_s - xi)^(1/2) near separation), at most its end: a location that
  // moves continuously with U_e instead of from station to station.
  bool extrapolate_singular_separation = false;
};

// Numerical controls of the station Newton iterations.
struct MarchControls {
  int max_iterations = 40;
  double tolerance = 1e-10;
  double max_relative_step = 0.3;  // under-relaxation: largest relative change per step
};

enum class Regime { Laminar, Turbulent };
enum class TransitionKind { None, Free, Forced, LaminarSeparation };

// Solution at one station (one wall face).
struct BlStation {
  double xi = 0.0;     // arc length from the stagnation point [chord]
  double ue = 0.0;     // U_e/U_inf used by the equations (the input unless inverse)
  double theta = 0.0;  // momentum thickness
  double dstar = 0.0;  // displacement thickness
  double n = 0.0;      // amplification N (frozen at its transition value downstream)
  double s = 0.0;      // sqrt(C_tau) (turbulent stations; 0 while laminar)
  double h = 0.0, hk = 0.0, hstar = 0.0;
  double cf = 0.0;        // skin friction on edge conditions
  double re_theta = 0.0;  // rho_e U_e theta / mu_e
  double me2 = 0.0;       // M_e^2
  double nu = 0.0;        // nu_e in c U_inf units
  double tw_te = 1.0;     // wall/edge temperature ratio used by the envelope
  Regime regime = Regime::Laminar;
  bool inverse = false;   // solved with H_k prescribed (separation region)
  bool converged = true;  // false: Newton failed, the state is the fallback
};

struct SideProblem {
  std::vector<double> xi;  // strictly increasing, > 0
  std::vector<double> ue;  // U_e/U_inf, > 0
  FreeStream fs;
  std::optional<double> xi_forced;  // forced transition (trip) at this xi
};

struct SideSolution {
  std::vector<BlStation> stations;
  TransitionKind kind = TransitionKind::None;
  int transition_station = -1;     // transition lies in (station-1, station]
  double transition_weight = 0.0;  // (xi_tr - xi_{k-1}) / (xi_k - xi_{k-1})
  double xi_tr = 0.0;
  double n_tr = 0.0, re_theta_tr = 0.0, ue_tr = 0.0, nu_tr = 0.0;
  std::optional<double> xi_laminar_separation;
  // The laminar separation was the Goldstein singularity: no laminar solution
  // of the interval exists (the layer cannot follow the prescribed
  // deceleration), so transition is at the interval start.
  bool laminar_singular = false;
  std::optional<double> xi_turbulent_separation;
  int newton_failures = 0;
  int inverse_stations = 0;
};

// Marches one surface from the stagnation point to the trailing edge. Throws
// InputError on unusable input (fewer than 2 stations, xi not increasing).
SideSolution march_side(const SideProblem& problem, const BoundaryLayerModel& model,
                        const MarchControls& controls = {});

}  // namespace osprey::transition
