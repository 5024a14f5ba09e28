// Flow fields of one grid level and the parameters of the named flow kernels
// (residual, dissipation, boundary conditions, time step, Runge-Kutta stage,
// residual smoothing). All views are sized for the level's pack (Geometry::ext).
#pragma once
#include "kernels/flux.hpp"
#include "kernels/geometry.hpp"

namespace osprey {

constexpr int LINE_VALUES = 52;  // FlowFields::lines: three 4 x 4 blocks and a 4-vector

struct FlowFields {
  Field4 w;             // conserved state W, ghosts included
  Field4 w0;            // W at the start of the pseudo-time step
  Field4 rc;            // convective residual R_c = sum of F_c . S over the cell's faces
  Field4 rd;            // blended dissipative residual R_d^(m, beta)
  Field4 res;           // stage residual R_c - R_d + forcing (+ time source), smoothed in place
  Field4 fi, fj;        // convective fluxes through i- and j-faces
  Field4 di, dj;        // dissipative fluxes through i- and j-faces
  Field4 forcing;       // FAS forcing function P (zero on the finest level)
  Field4 tmp;           // scratch (residual smoothing, multigrid corrections)
  Field3 p;             // pressure
  Field3 lam_i, lam_j;  // convective spectral radii of the cells in i and j
  Field3 dt;            // local pseudo-time step
  Field3 scratch;       // scratch (tridiagonal coefficients)
  Field4 lu;            // LU-SGS: 1 / D, split_i, split_j and a row's products (lusgs.cpp)
  // Line-implicit LU-SGS (lusgs.cpp): per interior cell (b, j, i) its j-line
  // blocks, cell-contiguous (LINE_VALUES values: the line solves walk j with
  // a cell's 48 block entries read together); empty unless that smoother runs.
  Kokkos::View<Real****, Layout, MemSpace> lines;
  Field4 ug;        // grid velocity at the cell centroid (b, 2, j, i); zero on static grids
  Field3 vgi, vgj;  // grid speed through the faces, u_g . S; zero on static grids
  // Dual time stepping (SPEC §7): R* = R + time_coef vol W + tsrc, with
  // time_coef = 3 / (2 dt) and tsrc = (-4 (W vol)^n + (W vol)^(n-1)) / (2 dt) on
  // the finest level; coarse levels carry only the time_coef term (tsrc enters
  // through the FAS forcing). time_coef = 0 in steady runs.
  Field4 tsrc;
  Real time_coef = 0.0;
  // Batched ensembles (driver/batch_run.hpp): several cases packed along the
  // block index, each with its own real time step. When allocated (one entry
  // per block), time_coef_b replaces time_coef in the kernels and time_coef
  // is their maximum (it only selects the unsteady kernels then); `active`
  // masks the state updates of the finest level: 0 for the blocks of a case
  // whose inner iterations have stopped, so that it runs exactly the cycles
  // of its own run while the others go on. Both empty outside a batch.
  RealView1 time_coef_b;
  IntView1 active;
  // The grid moves (ug, vgi, vgj may be non-zero): set with the grid motion;
  // the fused residual skips reading the grid speeds of static grids.
  bool moving = false;
  // Slip-wall and symmetry faces by (block, side, t) (sides IMin, IMax, JMin,
  // JMax; t along the side): non-zero where the face carries the wall flux
  // (2 at walls, 1 at symmetry planes).
  Kokkos::View<unsigned char***, Layout, MemSpace> slip_face;
  // Pivots (row 0) and ratios (row 1) of the constant-coefficient smoothing,
  // for every line length of the level (time_step.cpp).
  Kokkos::View<Real**, Layout, MemSpace> smooth_coef;
};

FlowFields make_flow_fields(const Geometry& g);

// Normal grid speed u_g . n at the boundary face (side, t) of block b, n the
// outward unit normal of face_frame: the face's vg = u_g . S over its area
// (exactly zero on static grids, where vg = 0).
KOKKOS_INLINE_FUNCTION Real boundary_grid_speed(const FaceGeometry& g, const Field3& vgi,
                                                const Field3& vgj, int b, int side, int t, int ni,
                                                int nj) {
  int fj, fi;
  boundary_face(side, t, ni, nj, fj, fi);
  const bool is = is_i_side(side);
  const Real sx = is ? g.si(b, 0, fj, fi) : g.sj(b, 0, fj, fi);
  const Real sy = is ? g.si(b, 1, fj, fi) : g.sj(b, 1, fj, fi);
  const Real vg = is ? vgi(b, fj, fi) : vgj(b, fj, fi);
  return outward_sign(side) * vg / kmath::sqrt(sx * sx + sy * sy);
}

// Dissipation options (SPEC §5).
struct DissipationParams {
  JstCoefficients jst;
  // Spectral-radius scaling of the dissipation: the sum lambda_I + lambda_J in
  // both directions (SPEC §5), or Martinelli's anisotropic lambda_I (1 + r^sigma),
  // r = lambda_J / lambda_I, which removes the excess dissipation along the long
  // side of high-aspect-ratio cells (Martinelli 1987; Swanson & Turkel 1992).
  bool martinelli = false;
  Real sigma = 2.0 / 3.0;
  bool enthalpy = true;     // 2nd/4th differences of rho H instead of rho E in the energy equation
  bool coarse = false;      // coarse multigrid level: constant eps2, no 4th differences
  Real coarse_eps2 = -1.0;  // < 0: auto_coarse_eps2 of the flow model (driver/flow_solver.hpp)
  // Matrix dissipation (SPEC §5 option; Swanson & Turkel, J. Comput. Phys. 101,
  // 1992): the blended differences of the conserved variables multiplied by the
  // face's |A| instead of a spectral radius, its eigenvalues limited below by
  // vn (acoustic) and vl (convective) times |V_n| + c; on the finest level
  // only (matrix_dissipation.cpp). Keeps the shear waves of boundary layers
  // from the acoustic-speed dissipation of the scalar scheme.
  bool matrix = false;
  Real vn = 0.25, vl = 0.025;
  // Matrix dissipation on the coarse multigrid levels too (first order there,
  // constant coarse_eps2); else the coarse levels use the scalar form.
  bool matrix_coarse = false;
};

// Spectral-radius factor of a cell for the scalar dissipation in the direction
// whose radius is `lam` (the other direction's is `other`): the sum, or
// Martinelli's lam (1 + (other / lam)^sigma).
KOKKOS_FORCEINLINE_FUNCTION Real diss_scale(bool martinelli, Real sigma, Real lam, Real other) {
  if (!martinelli) return lam + other;
  return lam * (1.0 + kmath::pow(other / lam, sigma));
}

// Far-field options: free stream plus an optional point vortex (SPEC §5 option).
struct FarFieldParams {
  FreeStream fs;
  bool vortex = false;
  Real circulation = 0.0;  // Gamma = 0.5 |u_inf| c C_l
  Real xv = 0.25, yv = 0.0;
};

struct BoundaryParams {
  Gas gas;
  FarFieldParams far;
  // A batch whose cases differ in their free stream or far-field vortex
  // (driver/steady_batch.hpp): the far-field parameters of every block, read
  // by the far-field and outflow kernels instead of `far`. Empty otherwise.
  Kokkos::View<FarFieldParams*, MemSpace> far_block;
  bool linear_wall_pressure =
      true;  // wall pressure by linear extrapolation (else the first cell's)
  // Viscous flow: walls are no-slip and adiabatic (ghost velocity 2 u_wall - u,
  // same density and pressure) instead of slip walls (viscous.hpp).
  bool no_slip_walls = false;
};

enum class Smoothing { Off, Constant, Variable };
struct SmoothingParams {
  Smoothing mode = Smoothing::Constant;
  Real eps = 0.6;        // constant coefficient
  Real cfl_ratio = 2.5;  // CFL / CFL_unsmoothed for the variable coefficients
  // Smooth the update dt/V R rather than R itself (the residual is scaled
  // before the solves and unscaled after). On stretched grids R grows with the
  // cell size while dt/V shrinks with it, so smoothing R leaks the large
  // residuals of big cells into small ones and amplifies them there; the
  // update is the quantity whose smoothing the stability analysis assumes.
  bool time_step_scaled = true;
};

// Smoothing coefficient of a cell in one direction: constant, or Jameson's
// variable coefficient eps = max(0, ((R / (1 + psi r))^2 - 1) / 4), with R the
// ratio of the CFL number to the unsmoothed one and r the ratio of the other
// direction's spectral radius to this one's (Blazek, 2015, §9.4).
KOKKOS_INLINE_FUNCTION Real smooth_eps(const SmoothingParams& sp, Real lam_this, Real lam_other) {
  if (sp.mode == Smoothing::Constant) return sp.eps;
  const Real psi = 0.25;
  const Real x = sp.cfl_ratio / (1.0 + psi * lam_other / lam_this);
  return kmath::fmax(0.0, 0.25 * (x * x - 1.0));
}

// --- boundary conditions (boundary.cpp): one kernel per boundary type ---
void apply_boundary_conditions(const Geometry& g, const FlowFields& f, const BoundaryParams& bp);
void apply_connections(const Geometry& g, const Field4& w, int nvar);
void fill_corner_ghosts(const Geometry& g, const Field4& w, int nvar);
// Boundary treatment of a multigrid correction: zero at physical boundaries
// (mirrored at walls), donor values across connections. No-slip walls reverse
// the whole momentum correction.
void apply_correction_boundaries(const Geometry& g, const Field4& dw, bool no_slip = false);

// --- residual (residual.cpp) ---
// Pressure and convective spectral radii of every cell, ghosts included;
// with cfl > 0 also the local time step dt = cfl vol / (lam_i + lam_j)
// (local_time_step, in the same pass; ghost cells get one too, unread).
void compute_cell_aux(const Geometry& g, const FlowFields& f, const Gas& gas, Real cfl = 0.0);
void convective_fluxes(const Geometry& g, const FlowFields& f, const Gas& gas);
void dissipation_fluxes(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                        const Gas& gas);
// The matrix variant (dissipation_fluxes calls it when dp.matrix, on coarse
// levels only with dp.matrix_coarse).
void matrix_dissipation_fluxes(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                               const Gas& gas);
void wall_fluxes(const Geometry& g, const FlowFields& f, const BoundaryParams& bp);
// R_c = sum of convective fluxes; when `with_dissipation`, R_d = beta sum(D) + (1 - beta) R_d.
void assemble_residual(const Geometry& g, const FlowFields& f, bool with_dissipation, Real beta);

// --- fused residual (fused_residual.cpp) ---
// Which Runge-Kutta stage a fused residual evaluation is for.
struct ResidualStage {
  bool dissipation = true;  // evaluate the dissipative fluxes (rk beta > 0)
  Real beta = 1.0;          // R_d = beta D + (1 - beta) R_d
  bool scale = false;       // write res dt / vol (the time-step scaled smoothing follows)
};
// Inviscid residual of one stage in one pass over the interior cells:
// convective and dissipative fluxes of the four faces (slip walls included),
// R_d blended with beta, res = R_c - R_d + P (+ the dual-time terms) and the
// smoothing's scaling; the same results as dissipation_fluxes,
// convective_fluxes, wall_fluxes, assemble_residual, stage_residual and the
// smoothing's forward scaling. Reads f.p, f.lam_i, f.lam_j (compute_cell_aux)
// when `dissipation`, and f.dt. The FAS forcing is added on coarse levels
// (dp.coarse) only: the finest level has none.
void fused_residual(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                    const BoundaryParams& bp, const Gas& gas, const ResidualStage& st);

// --- time stepping (time_step.cpp) ---
void local_time_step(const Geometry& g, const FlowFields& f, Real cfl);
// res = R_c - R_d + forcing (+ time_coef * vol * W + time_source when time_coef > 0)
void stage_residual(const Geometry& g, const FlowFields& f);
// Implicit residual smoothing of f.res: scaled by dt / vol first and back
// after when sp.time_step_scaled (smooth_residual_lines: the line solves
// alone, for a residual that the fused residual has scaled already).
void smooth_residual(const Geometry& g, const FlowFields& f, const SmoothingParams& sp);
void smooth_residual_lines(const Geometry& g, const FlowFields& f, const SmoothingParams& sp);
// res *= dt / vol (forward) or vol / dt.
void scale_residual(const Geometry& g, const FlowFields& f, bool forward);
// W = W0 - alpha dt / vol res (the point-implicit dual-time factor included).
// `first`: the first stage, W0 = W copied in the same pass; `unscale`: res
// holds the time-step scaled residual (multiplied by vol / dt here).
void rk_update(const Geometry& g, const FlowFields& f, Real alpha, bool first = false,
               bool unscale = false);

}  // namespace osprey
