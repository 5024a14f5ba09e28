// Free transition coupled to a flow solver (SPEC §10 "Coupling with RANS"):
// one update turns the wall surface of the current flow into new transition
// locations and the intermittency that goes with them.
//
//   WallSurface (p_w of the current flow, body frame)
//     -> predict_transition: stagnation point, IBL + e^N on each surface
//     -> the rules below give the predicted x_tr of each surface
//     -> x_tr += omega (predicted - x_tr)          (under-relaxation)
//     -> apply_intermittency at the relaxed x_tr   (gamma_tr per wall face)
//
// Rules (stated in docs/transition.md §11; SPEC §10):
//  * Laminar separation before N_crit: transition at the separation point
//    (the seed's direct method); with no laminar solution at all (Goldstein
//    singularity of the direct method) at the last laminar station. Both are
//    flagged, not hidden.
//  * A shock: U_e from the isentropic relation is valid only ahead of it. If
//    the laminar layer reaches the sonic point of the first shock (M_e falling
//    through 1) without transition, transition is set there.
//  * A failing prediction (unusable surface, non-finite result): the state is
//    kept as it was (x_tr does not move, gamma_tr is not recomputed) and the
//    failure is counted and described.
//  * The stagnation point is located anew at every update (it moves with the
//    motion and with the lift); x_tr is carried as body-frame x/c, so its
//    relaxation does not depend on where the arc length starts. A prediction
//    or a stagnation point that moves by more than `jump` between two updates
//    is counted and reported (never a silent jump).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "transition/transition.hpp"

namespace osprey::transition {

// What fixed the predicted x_tr of a surface at one update.
enum class XtrSource {
  None,               // laminar to the trailing edge: x_tr = 1
  Free,               // N reached N_crit
  Forced,             // a trip came first
  LaminarSeparation,  // laminar C_f fell to zero before N_crit: transition there
  NoLaminarSolution,  // Goldstein singularity: transition at the last laminar station
  Shock,              // the laminar layer reached the sonic point of a shock
};
const char* source_name(XtrSource s);

struct CouplingOptions {
  TransitionOptions prediction;  // model, N_crit, trips
  double relaxation = 0.5;       // omega in (0, 1]
  double jump = 0.05;            // x/c (x_tr) or chords of arc length (stagnation point)
};

// Carried between updates, per surface.
struct SurfaceCoupling {
  double x_tr = 0.0;                // applied (relaxed) body-frame x/c
  std::optional<double> predicted;  // of the last successful update
  XtrSource source = XtrSource::None;
  double n_tr = 0.0;
};

struct CouplingState {
  SurfaceCoupling upper, lower;
  long updates = 0;                      // successful updates
  long failures = 0;                     // updates whose prediction failed (state kept)
  long laminar_separations = 0;          // surface updates set by laminar separation (either kind)
  long shocks = 0;                       // surface updates set by the shock rule
  long jumps = 0;                        // predictions that moved by more than `jump`
  long stagnation_jumps = 0;             // stagnation points that moved by more than `jump`
  std::optional<double> stagnation_s;    // arc length from face 0, last successful update
  std::optional<double> stagnation_x_c;  // body-frame x/c, last successful update
};

struct SurfaceUpdate {
  XtrSource source = XtrSource::None;
  double march_x_tr = 1.0;  // the boundary-layer march's x_tr
  double predicted = 1.0;   // after the shock rule
  double previous = 0.0;    // applied x_tr before this update
  double applied = 0.0;     // relaxed
  double n_tr = 0.0;        // N at the predicted x_tr
  bool laminar_separation = false;
  std::optional<double> x_separation;  // first separation (x/c), laminar or turbulent
  std::optional<double> x_shock;       // sonic point of the first shock
  bool jump = false;
};

struct CouplingUpdate {
  bool ok = false;
  std::string failure;      // why the prediction failed (ok false)
  TransitionResult result;  // per face, gamma for the applied x_tr (ok only)
  SurfaceUpdate upper, lower;
  double stagnation_move = 0.0;  // arc length since the last successful update
  bool stagnation_jump = false;
};

// One coupling update from `wall` (state.upper/lower.x_tr hold the current
// applied values; set them to the initial estimate before the first update).
// Never throws for a bad surface: the failure is returned and counted.
CouplingUpdate couple_transition(const WallSurface& wall, const CouplingOptions& options,
                                 CouplingState& state);

// Body-frame x/c of the sonic point of the first shock on a surface: where
// M_e^2 of the stations falls through 1 (linear between stations) after
// having exceeded it; none on a subsonic surface.
std::optional<double> first_shock(const SurfaceResult& s, const std::vector<FaceResult>& faces);

// N of the laminar stations of a surface at body-frame x/c (linear between
// stations; N_tr beyond transition).
double amplification_at(const SurfaceResult& s, const std::vector<FaceResult>& faces, double x_c);

}  // namespace osprey::transition
