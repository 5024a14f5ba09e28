// Viscous flow in the steady flow solver (SPEC §4-§6, §10): the options of the
// laminar Navier-Stokes and RANS-SA models, the per-level viscous and
// turbulence fields, and the steps that FlowSolver's hooks call.
//
// Multigrid (SPEC §6). Mean-flow equations on every level, viscous fluxes
// included on every level (laminar viscosity from the level's own state). For
// RANS the eddy viscosity is frozen on the coarse levels: it is restricted
// (volume-weighted) from the finest level at each restriction, and the SA
// equation is solved on the finest level only (one line-implicit step per
// fine-level Runge-Kutta step, turbulence.hpp). In a full-multigrid start the
// finest level of each shortened hierarchy solves SA, and nu~ is interpolated
// up with the mean flow.
//
// Stages (SPEC §6). Viscous fluxes are physical dissipation: they are added to
// the dissipative fluxes and evaluated at the stages with beta > 0. mu_T is
// computed once per Runge-Kutta step from nu~ at its start; the SA update uses
// the mass fluxes and gradients of the first stage (the state at the start of
// the step).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "kernels/reductions.hpp"
#include "kernels/turbulence.hpp"
#include "transition/coupling.hpp"

namespace osprey {
struct Decomposition;  // kernels/halo.hpp
}

namespace osprey::driver {

enum class FlowModel { Euler, Laminar, RansSa };

// Laminar-turbulent transition of RANS-SA (SPEC §10): fully turbulent,
// forced (Cebeci's intermittency from a given x/c on each surface of every
// wall segment on a JMin side: C-grid airfoil, flat plate; none on a surface:
// fully turbulent there) or free (e^N prediction from the current wall
// pressure, driver/free_transition.hpp; the xtr keys are then trips).
enum class TransitionMode { Turbulent, Forced, Free };

struct TransitionForcing {
  TransitionMode mode = TransitionMode::Turbulent;
  std::optional<double> xtr_upper, xtr_lower;
  int interval = 25;  // cycles between updates of gamma_tr from the current wall pressure
  // Free transition: the IBL/e^N model, N_crit, trips and the relaxation of
  // steady updates; the first steady update comes at cycle `first_update`
  // (before it x_tr = xtr_initial on both surfaces); unsteady runs update
  // once per real step with `unsteady_relaxation`.
  transition::CouplingOptions coupling;
  int first_update = 100;
  double xtr_initial = 0.0;
  double unsteady_relaxation = 1.0;
  // A steady free-transition run has converged when, beside the residual
  // drop, x_tr moved less than this (x/c) over the last 10 updates ...
  double xtr_tolerance = 5e-4;
  // ... over at least this many cycles (and 10 updates).
  int settle_cycles = 250;
  bool active() const { return mode != TransitionMode::Turbulent; }
  bool free() const { return mode == TransitionMode::Free; }
};

struct ViscousOptions {
  FlowModel model = FlowModel::Euler;
  Real reynolds = 0.0;  // rho_inf |u_inf| c / mu_inf
  Real t_inf = 288.15;  // free-stream temperature [K] (Sutherland's law)
  Transport transport;
  SaParams sa;
  Real c_visc = 4.0;  // factor of the viscous spectral radius in the time step
  TransitionForcing transition;
  bool viscous() const { return model != FlowModel::Euler; }
  bool turbulent() const { return model == FlowModel::RansSa; }
};

struct ViscousLevel {
  ViscousFields v;
  TurbulenceFields t;  // RANS only
};

ViscousLevel make_viscous_level(const Geometry& g, const ViscousOptions& o);

// rho nu~ = rho_inf nu~_inf everywhere (ghosts included).
void set_turbulence_freestream(const Geometry& g, const ViscousLevel& L, const ViscousOptions& o);

// Boundary conditions of the SA variable (after the mean-flow ones).
void turbulence_boundaries(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                           const ViscousOptions& o);

// Cell state and laminar viscosity (after the boundary conditions).
void viscous_state(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                   const ViscousOptions& o);

// mu_T from nu~ and gamma_tr on the level that solves SA (after viscous_state).
void update_eddy_viscosity(const Geometry& g, const ViscousLevel& L, const ViscousOptions& o);

// Viscous face and wall fluxes added to di, dj (after dissipation_fluxes and
// wall_fluxes); computes the node states, and the cell states unless
// `state_current` (viscous_state already ran on the same W).
void add_physical_dissipation(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                              const ViscousOptions& o, bool state_current = false);

// Local time step with the viscous spectral radius (after compute_cell_aux and viscous_state).
void viscous_time_step(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                       const ViscousOptions& o, Real cfl);

// One SA step (turbulence.hpp) from the fluxes of the current stage; returns
// the rms of its residual.
Real turbulence_step(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                     const ViscousOptions& o);

// Coarse-level eddy viscosity: volume-weighted restriction of the finer level's.
void restrict_eddy_viscosity(const Geometry& fine, const ViscousLevel& lf, const Geometry& coarse,
                             const ViscousLevel& lc);

// Wall distance of a level (exact on the finest level; `fine` given: restricted from it).
void set_wall_distance(const Geometry& g, const ViscousLevel& L, const Geometry* fine = nullptr,
                       const ViscousLevel* lf = nullptr);

// Intermittency of the finest level for forced transition: Cebeci's gamma_tr
// (transition/intermittency.hpp) on every surface, from the wall pressure of
// the current state (edge speed by the isentropic relation of SPEC §10, arc
// length from the stagnation point), or, when `geometric` or when the wall
// pressure has no usable stagnation point yet, with the surfaces split at the
// leading edge (smallest x) and U_e = U_inf. Cells above a wall face take its
// gamma, wake and other cells 1. Returns a one-line description.
// `wd`: the wall faces in the order and indexing of the undivided grid
// (FlowSolver::wall_faces: gathered from every rank when decomposed); `d`:
// the decomposition of this rank's level (null on one rank); x/c in the body
// frame `frame` (a pitching airfoil's, FlowSolver::body_frame). Every rank
// computes the gamma of the whole wall and keeps its pieces' cells.
std::string update_intermittency(const Geometry& g, const WallFaceData& wd, const ViscousLevel& L,
                                 const ViscousOptions& o, const BoundaryParams& bp,
                                 const Decomposition* d, std::optional<double> xtr_upper,
                                 std::optional<double> xtr_lower,
                                 const transition::BodyFrame& frame, bool geometric);

// gamma_tr of the finest level from one value per wall face (`face_gamma`,
// in the order of `wd`, the undivided grid's): cells above a JMin wall face
// take it, every other cell (wake, other sides) 1; on a decomposed level `d`
// maps each local piece to its columns of the undivided grid. Throws
// InputError for a wall that is not on a JMin side.
void set_face_intermittency(const Geometry& g, const WallFaceData& wd, const ViscousLevel& L,
                            const Decomposition* d, const std::vector<double>& face_gamma,
                            const char* what);

// Volume-weighted restriction of gamma_tr to a coarser level.
void restrict_intermittency(const Geometry& fine, const ViscousLevel& lf, const Geometry& coarse,
                            const ViscousLevel& lc);

// Viscous force on the walls and its moment about (xref, yref) (positive
// counter-clockwise), from the current state (boundary conditions applied);
// on a decomposed level summed over the ranks in the undivided grid's face
// order, so that it does not depend on the rank count.
WallForces wall_friction_forces(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                                const ViscousOptions& o, Real xref, Real yref);

}  // namespace osprey::driver
