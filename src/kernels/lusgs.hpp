// LU-SGS pseudo-time smoother (Yoon & Jameson, AIAA J. 26(9), 1988), an
// alternative to the explicit Runge-Kutta step of SPEC §6 for grids whose
// cells are too thin for an explicit scheme (RANS grids run as Euler, aspect
// ratios up to 1e7: the explicit local step is set by the wall-normal
// spacing, so signals cross a wall cell along the wall in ~AR steps).
//
// One step solves (V/dt + tc V + J) dW = -R approximately, with R the full JST
// residual (forcing and BDF source included, as in the RK stages), tc the
// dual-time coefficient, and J the first-order Rusanov linearisation
//     dR_c/dW_nb = 0.5 (A_nb . S_c->nb - omega c_nb I),
//     dR_c/dW_c  = omega (c_i + c_j) I          (sum of S over a cell = 0),
// c the dissipation's spectral-radius scaling of the face's direction (>= the
// direction's radius, so the split is upwind),
// split into lower (i-1, j-1), diagonal D and upper (i+1, j+1) parts and
// factored as (D + L) D^-1 (D + U): a forward and a backward sweep over the
// tiles of a wavefront (for_each_wavefront_tile: hyperplanes i + j = const on
// GPUs, larger tiles on host back-ends, the same result for any tiling),
// every block of the pack at once. The off-diagonal products A dW are
// taken matrix-free as F(W + dW) - F(W), so D is scalar and no matrix is
// stored. Ghost cells (physical boundaries, connections, halo pieces) keep
// dW = 0: the boundary conditions and the neighbours across connections enter
// explicitly through R (block-Jacobi across cuts).
//
// With omega >= 1 the factored operator is diagonally dominant for any dt, so
// the step is stable at CFL numbers of 1e3-1e6; R = 0 gives dW = 0, so the
// converged state is that of the explicit scheme (the same R). Viscous flow
// adds the thin-layer viscous radii (LusgsViscous below, docs/lusgs.md).
#pragma once
#include "kernels/flow_fields.hpp"
#include "kernels/viscous.hpp"

namespace osprey {

struct LusgsParams {
  Real omega = 1.0;       // over-estimate of the Jacobian spectral radii (>= 1)
  Real max_change = 0.2;  // cap of |d rho| / rho and |d p| / p per cell and step
  // Line-implicit variant (numerics.smoother = "lusgs-lines"): the j-direction
  // part of the operator solved exactly along every j-line (block
  // tridiagonal, the flux Jacobians A instead of the matrix-free products),
  // the i-direction part factored as in LU-SGS over the lines:
  //     (T + L_i) T^-1 (T + U_i) dW = -R,   T = D + L_j + U_j,
  // a forward and a backward sweep over i, each a line solve per i. The
  // factorisation error L_i T^-1 U_i no longer contains the j-couplings that
  // dominate thin wall cells (docs/lusgs.md, "Line-implicit"). Needs
  // FlowFields::lines (LINE_VALUES per cell: T's factors).
  bool lines = false;
  // The residual's slip-wall pressure (BoundaryParams::linear_wall_pressure),
  // linearised in the line variant's wall terms.
  bool linear_wall_pressure = true;
};

// Viscous flow (laminar or RANS): the thin-layer scalar approximation of the
// viscous flux Jacobian (Blazek, Computational Fluid Dynamics, 3rd ed., 2015,
// eqs. 4.54 and 6.61-6.63; the viscous LU-SGS of Yoon & Kwak / Chen & Wang):
// across a face with area vector S the viscous flux of every variable behaves
// like -nu |S|^2 / V (W_nb - W_c), nu = max(4/3, gamma/Pr) (mu + mu_T) / rho
// (viscous_diffusivity, the energy equation's coefficient bounds the others).
// With the cell's direction vectors S_i, S_j (Geometry::sic, sjc) that gives
// the direction radii lv_i = nu |S_i|^2 / V, lv_j = nu |S_j|^2 / V:
//     dR_c/dW_nb += -lv_nb I,   dR_c/dW_c += 2 (lv_i + lv_j) I,
// and the time-step part of D is that of viscous_local_time_step:
//     V/dt = (lam_i + lam_j + c_visc (lv_i + lv_j)) / cfl.
// mu_T is the SA eddy viscosity of the level (frozen on coarse levels).
struct LusgsViscous {
  bool on = false;
  Transport tr;
  Real c_visc = 4.0;
  Field3 mu_l;  // laminar viscosity, cells (viscous_cell_state)
  Field4 mu_t;  // (b, 1, j, i) eddy viscosity
};

// dt = cfl V / (lam_i + lam_j); f.res must hold the stage residual R(W) and
// f.lam_i, f.lam_j the state's spectral radii. Writes dW into f.tmp and adds
// it to f.w (cells only; ghosts are left to the next boundary fill). Returns
// nothing: the caller's residual norms come from f.res.
void lusgs_step(const Geometry& g, const FlowFields& f, const Gas& gas, const LusgsParams& lp,
                const DissipationParams& dp, Real cfl, const LusgsViscous& visc = {});

}  // namespace osprey
