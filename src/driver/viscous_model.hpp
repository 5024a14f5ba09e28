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

namespace osprey {
struct Decomposition;  // kernels/halo.hpp
}

namespace osprey::driver {

enum class FlowModel { Euler, Laminar, RansSa };

// Forced transition (SPEC §10): Cebeci's intermittency from a given x/c on
// each surface of every wall segment on a JMin side (C-grid airfoil, flat
// plate); none on a surface: fully turbulent there.
struct TransitionForcing {
  std::optional<double> xtr_upper, xtr_lower;
  int interval = 25;  // cycles between updates of gamma_tr from the current wall pressure
  bool active() const { return xtr_upper.has_value() || xtr_lower.has_value(); }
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
// wall_fluxes); computes the cell and node states itself.
void add_physical_dissipation(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                              const ViscousOptions& o);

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
// On a decomposed level `d` is the decomposition: the wall data of all ranks
// is gathered (in the undivided grid's order), the intermittency computed for
// the undivided blocks on every rank and each rank keeps its pieces' cells.
std::string update_intermittency(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                                 const ViscousOptions& o, const BoundaryParams& bp, bool geometric,
                                 const Decomposition* d = nullptr);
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
