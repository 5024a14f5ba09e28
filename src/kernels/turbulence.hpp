// Spalart-Allmaras turbulence model (SPEC §4, seed (2.44)): the standard model
// "SA" without the trip term and, as an option, "SA-neg", as given on the NASA
// Turbulence Modeling Resource (TMR) page "The Spalart-Allmaras Turbulence
// Model" (turbmodels.larc.nasa.gov/spalart.html), from
//   Spalart, P. R. and Allmaras, S. R., "A One-Equation Turbulence Model for
//   Aerodynamic Flows", Recherche Aerospatiale No. 1, 1994, pp. 5-21, and
//   Allmaras, S. R., Johnson, F. T. and Spalart, P. R., "Modifications and
//   Clarifications for the Implementation of the Spalart-Allmaras Turbulence
//   Model", ICCFD7-1902, 2012 (SA-neg, the conservative form, the S~ limiter).
//
// Conservative form for rho nu~ with the velocity relative to the grid
// (the TMR form of ICCFD7-1902):
//   d(rho nu~)/dt + div(rho u_r nu~) = rho cb1 (1 - ft2) S~ nu~
//       - rho (cw1 fw - cb1 ft2 / kappa^2) (nu~ / d)^2
//       + (1/sigma) [div(rho (nu + nu~) grad nu~) + rho cb2 |grad nu~|^2]
//       - (1/sigma) (nu + nu~) grad rho . grad nu~,
//   mu_T = rho nu~ fv1 (then times the intermittency gamma_tr, SPEC §10),
//   fv1 = chi^3 / (chi^3 + cv1^3), chi = nu~ / nu, fv2 = 1 - chi / (1 + chi fv1),
//   S~ = Omega + S_bar, S_bar = nu~ fv2 / (kappa^2 d^2), limited as in TMR note
//   1(c): S~ = Omega + Omega (c2^2 Omega + c3 S_bar) / ((c3 - 2 c2) Omega - S_bar)
//   when S_bar < -c2 Omega (c2 = 0.7, c3 = 0.9); r = min(nu~ / (S~ kappa^2 d^2), 10)
//   (r = 10 where S~ = 0), g = r + cw2 (r^6 - r), fw = g ((1 + cw3^6)/(g^6 + cw3^6))^(1/6),
//   ft2 = ct3 exp(-ct4 chi^2), Omega the vorticity magnitude.
// Constants: cb1 0.1355, sigma 2/3, cb2 0.622, kappa 0.41, cw2 0.3, cw3 2,
// cv1 7.1, ct3 1.2, ct4 0.5, cw1 = cb1/kappa^2 + (1 + cb2)/sigma; SA-neg cn1 16.
// SA-neg (nu~ < 0): production cb1 (1 - ct3) Omega nu~, destruction
// -cw1 (nu~/d)^2, diffusion coefficient nu + nu~ fn, fn = (cn1 + chi^3)/(cn1 -
// chi^3), and mu_T = 0.
// Boundary conditions (TMR): nu~ = 0 at walls, nu~ = 3 nu_inf at the far field.
//
// Discretisation (SPEC §5): convection first-order upwind with the mass flux
// of the continuity equation at each face (central flux minus its artificial
// dissipation, so that a uniform nu~ is convected exactly with the discrete
// continuity equation); diffusion by the auxiliary-cell gradient of the
// viscous fluxes (viscous.hpp) with face coefficients the mean of the two
// cells; sources at the cell centroid from Green-Gauss cell gradients of u, v,
// nu~ and rho. Time stepping: one backward-Euler step per Runge-Kutta step of
// the mean flow, linearised with the first-order Jacobian (upwind convection,
// the normal part of the diffusion, the destruction and the negative part of
// the production), exact (tridiagonal) along j lines, the wall-normal lines of
// C-grids and flat-plate grids, and Jacobi in i. The pseudo time step is a
// multiple of the mean-flow local time step; with first-order upwinding the
// matrix is an M-matrix, so the update keeps nu~ >= 0 up to the explicit
// production and cross-diffusion terms; the standard model then clips at zero,
// SA-neg needs no clip.
#pragma once
#include "kernels/viscous.hpp"

namespace osprey {

struct SaConstants {
  Real cb1 = 0.1355, sigma = 2.0 / 3.0, cb2 = 0.622, kappa = 0.41;
  Real cw2 = 0.3, cw3 = 2.0, cv1 = 7.1, ct3 = 1.2, ct4 = 0.5;
  Real cn1 = 16.0;          // SA-neg
  Real c2 = 0.7, c3 = 0.9;  // S~ limiter (TMR note 1(c))
  KOKKOS_INLINE_FUNCTION Real cw1() const { return cb1 / (kappa * kappa) + (1.0 + cb2) / sigma; }
};

struct SaParams {
  SaConstants c;
  bool negative = false;  // SA-neg; else the standard model with nu~ clipped at 0
  Real nut_inf = 0.0;     // far-field nu~ (3 nu_inf, TMR)
  Real cfl_ratio = 6.0;   // pseudo time step of the SA update / mean-flow local time step
  bool adi = false;       // implicit update: j lines only, or j lines then i lines (ADI)
  // Implicit update: the j lines as a symmetric Gauss-Seidel in i (one rank;
  // turbulence.cpp, SaLineSgs). Decomposed levels and wake cuts between
  // blocks keep the j lines.
  bool sgs = false;
  // Fraction of the Gauss-Seidel increment applied (sgs only): at the large
  // pseudo steps of the line-implicit smoother the wake's nu~ overshoots
  // after the start of a real step and then decays by some 5 % per cycle
  // (CT5, docs/lusgs.md); 0.7 measured best of 0.5, 0.7 and 1 there.
  Real sgs_relaxation = 0.7;
  // Largest fraction of rho nu~ that one update may remove (standard model);
  // 1 = no limit, the update is only clipped at zero. The LU-SGS smoother
  // sets it below 1 (docs/lusgs.md): with its large SA steps a clipped cell
  // can settle at nu~ = 0 with R != 0, a spurious fixed point of update+clip.
  Real max_decrease = 1.0;
  // Adds the positive production rate P / nu~ to the diagonal of the implicit
  // operator (LU-SGS; docs/lusgs.md): with the large pseudo steps of LU-SGS
  // the explicit production overshoots where nu~ is small and S~ large (the
  // laminar leading-edge region) and the update falls into a two-cycle. R = 0
  // still gives a zero update, so the converged state is unchanged.
  bool production_in_diagonal = false;
};

// rho nu~ after the implicit update x: SA-neg takes it as it is; the standard
// model removes at most max_decrease of rho nu~ and clips at zero. R = 0
// gives x = 0 and leaves rho nu~ unchanged either way.
KOKKOS_INLINE_FUNCTION Real sa_apply_update(Real nt, Real x, bool negative, Real max_decrease) {
  if (negative) return nt + x;
  if (max_decrease < 1.0 && x < -max_decrease * nt) return nt - max_decrease * nt;
  const Real v = nt + x;
  return v > 0.0 ? v : 0.0;
}

KOKKOS_INLINE_FUNCTION Real sa_fv1(const SaConstants& c, Real chi) {
  const Real x3 = chi * chi * chi;
  return x3 / (x3 + c.cv1 * c.cv1 * c.cv1);
}

// Eddy viscosity rho nu~ fv1 of rho nu~ = `rnt` (0 where nu~ <= 0, SA-neg).
KOKKOS_INLINE_FUNCTION Real sa_eddy_viscosity(const SaConstants& c, Real rnt, Real mu_l) {
  return rnt > 0.0 ? rnt * sa_fv1(c, rnt / mu_l) : 0.0;
}

// Effective diffusion coefficient rho (nu + nu~ fn) of the SA diffusion at a
// face with mu = rho nu and rnt = rho nu~ (fn = 1 for nu~ >= 0).
KOKKOS_INLINE_FUNCTION Real sa_diffusivity(const SaConstants& c, Real mu, Real rnt) {
  if (rnt >= 0.0) return mu + rnt;
  const Real x3 = (rnt / mu) * (rnt / mu) * (rnt / mu);
  return mu + rnt * (c.cn1 + x3) / (c.cn1 - x3);
}

// Production minus destruction per unit volume, rho (P - D), and jac >= 0, the
// part of -d(rho (P - D))/d(rho nu~) = -d(P - D)/d nu~ that is kept in the
// implicit operator (destruction, and production where it decreases with nu~).
// prod >= 0 is the production rate P / nu~ where it is positive: not part of
// the Jacobian (it would make the operator lose diagonal dominance), but a
// damping that SaParams::production_in_diagonal adds to the diagonal.
struct SaSource {
  Real s, jac, prod;
};
KOKKOS_INLINE_FUNCTION SaSource sa_source(const SaConstants& c, Real rho, Real nut, Real nu,
                                          Real omega, Real d) {
  const Real k2d2 = c.kappa * c.kappa * d * d;
  if (nut < 0.0) {
    // SA-neg: both terms drive nu~ back to zero.
    const Real p = c.cb1 * (1.0 - c.ct3) * omega * nut;
    const Real dn = -c.cw1() * (nut / d) * (nut / d);
    return {rho * (p - dn), -c.cb1 * (1.0 - c.ct3) * omega - 2.0 * c.cw1() * nut / (d * d), 0.0};
  }
  const Real chi = nut / nu;
  const Real fv1 = sa_fv1(c, chi);
  const Real fv2 = 1.0 - chi / (1.0 + chi * fv1);
  const Real sbar = nut * fv2 / k2d2;
  const Real st = sbar >= -c.c2 * omega ? omega + sbar
                                        : omega + omega * (c.c2 * c.c2 * omega + c.c3 * sbar) /
                                                      ((c.c3 - 2.0 * c.c2) * omega - sbar);
  Real r = 10.0;
  bool r_free = false;  // r below its cap: r grows with nu~
  if (st > 0.0) {
    r = nut / (st * k2d2);
    r_free = r < 10.0;
    r = kmath::fmin(r, 10.0);
  }
  const Real r5 = r * r * r * r * r;
  const Real g = r + c.cw2 * (r5 * r - r);
  const Real g6 = g * g * g * g * g * g, cw36 = c.cw3 * c.cw3 * c.cw3 * c.cw3 * c.cw3 * c.cw3;
  const Real fw = g * kmath::pow((1.0 + cw36) / (g6 + cw36), 1.0 / 6.0);
  const Real ft2 = c.ct3 * kmath::exp(-c.ct4 * chi * chi);
  const Real pc = c.cb1 * (1.0 - ft2) * st;                                      // P / nu~
  const Real dc = (c.cw1() * fw - c.cb1 * ft2 / (c.kappa * c.kappa)) / (d * d);  // D / nu~^2
  // d fw / d r (g >= 0): fw / g cw3^6 / (g^6 + cw3^6) d g / d r, and
  // d r / d nu~ = r / nu~ at fixed S~: with r < 1, fw ~ r ~ nu~ and the
  // destruction grows like nu~^3, 1.5 times the 2 D / nu~ of fixed fw
  // (docs/viscous.md: without it the implicit update overshoots near the wall).
  const Real dfw =
      r_free && g > 0.0 ? fw / g * cw36 / (g6 + cw36) * (1.0 + c.cw2 * (6.0 * r5 - 1.0)) : 0.0;
  const Real jac =
      kmath::fmax(0.0, 2.0 * dc * nut + c.cw1() * dfw * r * nut / (d * d)) + kmath::fmax(0.0, -pc);
  return {rho * (pc * nut - dc * nut * nut), jac, kmath::fmax(0.0, pc)};
}

// Fields of the SA equation on one grid level.
struct TurbulenceFields {
  Field4 nt;      // (b, 1, j, i) rho nu~, ghosts included
  Field4 dist;    // (b, 1, j, i) wall distance of the cell centroids
  Field4 gamma;   // (b, 1, j, i) intermittency (1 = fully turbulent), ghosts included
  Field4 grad;    // (b, 8, j, i) cell gradients of u, v, nu~, rho (x, y each)
  Field4 fi, fj;  // (b, 3, j, i) face flux of rho nu~ and its derivatives by rho nu~ left / right
  Field4 lhs;     // (b, 3, j, i) implicit operator: j-1 coefficient, diagonal, j+1 coefficient
  Field4 res;     // (b, 1, j, i) residual (right-hand side, then the update)
  Field4 tmp;     // (b, 2, j, i) tridiagonal scratch
  // Dual time stepping (SPEC §7), the same BDF2 form as the mean flow
  // (FlowFields::tsrc): the residual gains time_coef vol rho nu~ + tsrc with
  // tsrc = vol (-4 (rho nu~)^n + (rho nu~)^(n-1)) / (2 dt) and the implicit
  // operator's diagonal time_coef vol (the FlowFields' time_coef of the level).
  // Set on the level that solves SA (the finest); zero in steady runs.
  Field4 tsrc;  // (b, 1, j, i)
};

// Allocates the fields, sets gamma = 1 and dist = 0.
TurbulenceFields make_turbulence_fields(const Geometry& g);

// Ghost values of rho nu~ (after the mean-flow boundary conditions): -rho nu~
// of the mirror cell at walls (nu~ = 0 on the wall), rho_ghost nu~_inf at
// far-field inflow faces (where the ghost's velocity relative to the moving
// face points inward), the interior nu~ at far-field outflow and outflow
// faces, the mirror value at symmetry planes, the donor across connections.
void sa_boundary_conditions(const Geometry& g, const FlowFields& f, const TurbulenceFields& t,
                            const SaParams& sp);

// mu_T = gamma_tr rho nu~ fv1 in every cell and ghost (into v.mu_t); needs
// viscous_cell_state for the laminar viscosity.
void sa_eddy_viscosity(const Geometry& g, const ViscousFields& v, const TurbulenceFields& t,
                       const SaParams& sp);

// SA residual R = sum(F . S) - vol (sources) into t.res and the implicit operator
// into t.lhs; with f.time_coef > 0 (dual time stepping) the residual is
// R* = R + time_coef vol rho nu~ + t.tsrc and the diagonal gains time_coef vol.
// Needs the mean-flow face fluxes fi, fj, di, dj of the current state (mass
// flux), viscous_cell_state and viscous_node_values with nq = 4.
void sa_residual(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                 const TurbulenceFields& t, const SaParams& sp);

// Backward-Euler update (vol / (cfl_ratio dt) + lhs) d(rho nu~) = -R, solved
// along j lines (i neighbours lagged) or, with sp.adi, approximately factored
// into j lines then i lines; clips rho nu~ at 0 for the standard model.
void sa_implicit_update(const Geometry& g, const FlowFields& f, const TurbulenceFields& t,
                        const SaParams& sp);

// Root mean square of R / vol over the interior cells (after sa_residual).
Real sa_residual_norm(const Geometry& g, const TurbulenceFields& t);

}  // namespace osprey
