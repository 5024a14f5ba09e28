// Viscous fluxes of the laminar and Reynolds-averaged Navier-Stokes equations
// (SPEC §4-§6; seed §2.2.1, (2.26)-(2.30), (2.41)-(2.43), §2.2.3.2):
// Sutherland viscosity, the Newtonian stress tensor with Stokes' hypothesis,
// Fourier heat conduction with laminar and turbulent Prandtl numbers, the
// gradient on the auxiliary cell of a face (seed figure 2.6, (2.53)-(2.54)),
// the face fluxes, the adiabatic no-slip wall flux and the viscous spectral
// radius of the local time step (SPEC §6).
//
// Units are those of the solver (SPEC §2): rho_inf = 1, a_inf = 1, chord 1.
// The temperature variable is T = gamma p / rho, i.e. T / T_inf (so T_inf = 1
// and c_p T_phys = T / (gamma - 1)); viscosities are in rho_inf a_inf c, so
// mu_inf = M_inf / Re.
//
// Auxiliary cell (the "diamond" of face f): its corners are the centroids of
// the two cells L, R that share the face and the two end nodes A, B of the
// face. Green's theorem with the trapezoidal rule on its four edges gives a
// gradient that depends only on the two diagonals,
//     grad(phi) . (x_R - x_L) = phi_R - phi_L,   grad(phi) . (x_B - x_A) = phi_B - phi_A,
// a 2 x 2 system (exact for linear fields). Cell values are the cell-centre
// values (ghost cells across boundaries, which carry the boundary condition);
// node values are the mean of the four cells around the node, ghosts and the
// extrapolated corner ghosts included (seed §2.2.3.2: "averaged otherwise").
// At a no-slip wall node the two ghosts mirror the two interior cells, so the
// node velocity is the wall velocity exactly and the node temperature is the
// mean of the two interior cells (zero normal gradient: adiabatic).
//
// Viscous face fluxes are physical dissipation: they are added to the
// dissipative face fluxes di/dj, so the hybrid Runge-Kutta scheme evaluates
// them at the stages with beta > 0 and blends them with R_d (SPEC §6).
#pragma once
#include <vector>

#include "kernels/flow_fields.hpp"

namespace osprey {

// Transport properties in the solver's units.
struct Transport {
  Real gamma = 1.4;
  Real mu_inf = 0.0;                   // free-stream viscosity M_inf / Re
  Real sutherland_s = 110.4 / 288.15;  // Sutherland's constant over T_inf (SPEC §2)
  bool sutherland = true;              // false: constant viscosity mu_inf (analytic tests)
  Real prandtl = 0.72, prandtl_t = 0.9;
  // Sutherland's law mu/mu_inf = T^1.5 (1 + S) / (T + S) with T and S over T_inf.
  KOKKOS_INLINE_FUNCTION Real mu(Real t) const { return sutherland ? mu_sutherland(t) : mu_inf; }
  KOKKOS_INLINE_FUNCTION Real mu_sutherland(Real t) const {
    return mu_inf * t * kmath::sqrt(t) * (1.0 + sutherland_s) / (t + sutherland_s);
  }
  KOKKOS_INLINE_FUNCTION Real temperature(const Prim& q) const { return gamma * q.p / q.rho; }
  // k of the heat flux q = -k grad(T): c_p (mu/Pr + mu_t/Pr_t) with c_p = 1/(gamma - 1) here.
  KOKKOS_INLINE_FUNCTION Real conductivity(Real mu_l, Real mu_t) const {
    return (mu_l / prandtl + mu_t / prandtl_t) / (gamma - 1.0);
  }
};

struct Grad2 {
  Real x, y;
};

// Gradient from the two diagonals of an auxiliary cell: g . d1 = df1 and
// g . d2 = df2 (Green's theorem on the quadrilateral L-A-R-B, see above).
KOKKOS_INLINE_FUNCTION Grad2 diamond_gradient(Real d1x, Real d1y, Real df1, Real d2x, Real d2y,
                                              Real df2) {
  const Real det = d1x * d2y - d1y * d2x;
  return {(df1 * d2y - df2 * d1y) / det, (df2 * d1x - df1 * d2x) / det};
}

// The auxiliary cell of i-face (j, i) (idir) or j-face (j, i): the cells L, R
// on both sides, the end nodes A, B of the face, and its diagonals d1 = x_R -
// x_L, d2 = x_B - x_A. The face vector S is the edge A -> B turned clockwise
// (geometry.cpp), so d2 follows from S without node coordinates, which only
// the finest level has.
struct AuxCell {
  int jl, il, jr, ir;  // cells L, R
  int ja, ia, jb, ib;  // nodes A, B
  Real d1x, d1y, d2x, d2y;
};
KOKKOS_INLINE_FUNCTION AuxCell aux_cell(const Field4& xv, const Field4& s, bool idir, int b, int j,
                                        int i) {
  AuxCell a;
  a.jr = j, a.ir = i, a.ja = j, a.ia = i;
  const Real sx = s(b, 0, j, i), sy = s(b, 1, j, i);
  if (idir) {
    a.jl = j, a.il = i - 1, a.jb = j + 1, a.ib = i;
    a.d2x = -sy, a.d2y = sx;
  } else {
    a.jl = j - 1, a.il = i, a.jb = j, a.ib = i + 1;
    a.d2x = sy, a.d2y = -sx;
  }
  a.d1x = xv(b, 0, a.jr, a.ir) - xv(b, 0, a.jl, a.il);
  a.d1y = xv(b, 1, a.jr, a.ir) - xv(b, 1, a.jl, a.il);
  return a;
}
// Gradient of variable k of the cell field q / node field qn on an auxiliary cell.
KOKKOS_INLINE_FUNCTION Grad2 aux_gradient(const AuxCell& a, const Field4& q, const Field4& qn,
                                          int b, int k) {
  return diamond_gradient(a.d1x, a.d1y, q(b, k, a.jr, a.ir) - q(b, k, a.jl, a.il), a.d2x, a.d2y,
                          qn(b, k, a.jb, a.ib) - qn(b, k, a.ja, a.ia));
}

// Velocity and temperature gradients at a face.
struct FaceGradient {
  Real ux, uy, vx, vy, tx, ty;
};

// Viscous flux F_v . S through a face with area vector S (seed (2.26)-(2.29),
// Stokes' hypothesis): tau_xx = 2/3 mu (2 u_x - v_y), tau_yy = 2/3 mu (2 v_y -
// u_x), tau_xy = mu (u_y + v_x), energy u . tau + k grad(T); mu = mu_l + mu_t
// and k the conductivity (0 at an adiabatic wall).
KOKKOS_INLINE_FUNCTION Cons viscous_flux(const FaceGradient& g, Real u, Real v, Real mu, Real k,
                                         Real sx, Real sy) {
  const Real txx = 2.0 / 3.0 * mu * (2.0 * g.ux - g.vy);
  const Real tyy = 2.0 / 3.0 * mu * (2.0 * g.vy - g.ux);
  const Real txy = mu * (g.uy + g.vx);
  const Real fx = txx * sx + txy * sy, fy = txy * sx + tyy * sy;
  return {0.0, fx, fy, u * fx + v * fy + k * (g.tx * sx + g.ty * sy)};
}

// Largest diffusivity of the mean-flow equations, max(4/3 (mu + mu_t),
// gamma (mu/Pr + mu_t/Pr_t)) / rho: momentum or heat (Blazek, Computational
// Fluid Dynamics: Principles and Applications, eq. (6.22)).
KOKKOS_INLINE_FUNCTION Real viscous_diffusivity(const Transport& tr, Real rho, Real mu_l,
                                                Real mu_t) {
  const Real m = 4.0 / 3.0 * (mu_l + mu_t);
  const Real h = tr.gamma * (mu_l / tr.prandtl + mu_t / tr.prandtl_t);
  return (m > h ? m : h) / rho;
}

// Viscous fields of one grid level.
struct ViscousFields {
  int nq = 3;   // gradient variables: u, v, T (+ nu~ with a turbulence model)
  Field4 q;     // (b, 4, j, i) u, v, T, nu~ in cells and ghosts
  Field4 qn;    // (b, 4, j, i) the same at the nodes; node (j, i) is grid node (i, j)
  Field4 xv;    // (b, 2, j, i) centroids for the auxiliary cells (see make_viscous_fields)
  Field3 mu_l;  // laminar viscosity, cells and ghosts
  Field4 mu_t;  // (b, 1, j, i) eddy viscosity with intermittency, cells and ghosts (0: laminar)
};

// Allocates the fields and fills xv: Geometry::xc, except that the ghosts of a
// connection are moved by (face centre - donor face centre), so that the
// ghost lies next to the face (the same point on a C-grid wake cut, the
// periodic image on a periodic connection).
ViscousFields make_viscous_fields(const Geometry& g, bool turbulence);

// u, v, T, nu~ (nu~ = rho nu~ / rho from `rho_nut`, var 0, when nq = 4) and the
// laminar viscosity in every cell and ghost; the boundary conditions must be
// applied first.
void viscous_cell_state(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                        const Transport& tr, const Field4& rho_nut);

// Node values: the mean of the four cells around each node.
void viscous_node_values(const Geometry& g, const ViscousFields& v);

// Adds F_v . S to the dissipative fluxes di, dj of every face, with the
// face viscosities the means of the two cells'.
void add_viscous_fluxes(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                        const Transport& tr);

// Adiabatic no-slip walls: replaces di, dj of every wall face by the wall
// viscous flux: mu_t = 0 and no heat flux (after wall_fluxes and add_viscous_fluxes).
void viscous_wall_fluxes(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                         const Transport& tr);

// Local time step with the viscous spectral radius (SPEC §6, Blazek eq. (6.22)):
// dt = CFL vol / (lam_i + lam_j + c_visc (lv_i + lv_j)), lv = diffusivity |S|^2 / vol.
void viscous_local_time_step(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                             const Transport& tr, Real cfl, Real c_visc);

// Ghosts of a cell scalar (var 0 of s): the interior cell at the same depth
// across physical boundaries, the donor across connections, the nearest side
// ghost in corners.
void fill_scalar_ghosts(const Geometry& g, const Field4& s);
// The corner rule of fill_scalar_ghosts alone: the nearest side ghost.
void fill_scalar_corners(const Geometry& g, const Field4& s);

// Per wall face (face-list order): the viscous traction on the body, the wall
// density and viscosity, and the first-cell height (the distance from the
// wall face to the opposite face of its cell). Needs viscous_cell_state and
// viscous_node_values of the current state.
struct WallShear {
  std::vector<Real> x, y;        // face centre
  std::vector<Real> fx, fy;      // force of the face on the body (per unit span)
  std::vector<Real> rho, mu, h;  // first-cell density and viscosity, first-cell height
};
WallShear wall_shear(const Geometry& g, const ViscousFields& v, const FlowFields& f,
                     const Transport& tr);

}  // namespace osprey
