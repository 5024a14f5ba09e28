// Point functions of the JST scheme (SPEC §5): the convective flux through a
// moving face, the Swanson-Turkel pressure switch, the blended 2nd/4th
// difference dissipation, and convective spectral radii. Kernels gather a
// stencil, call these, and scatter.
#pragma once
#include "kernels/gas.hpp"

namespace osprey {

// Convective flux F_c . S through a face with area vector S (|S| = face
// length) moving with normal grid speed vg = u_g . S (SPEC §4, seed (2.24)):
// (rho V_r, rho u V_r + p Sx, rho v V_r + p Sy, rho H V_r + p vg), V_r = u.S - vg.
KOKKOS_FORCEINLINE_FUNCTION Cons convective_flux(const Gas& gas, const Cons& w, Real sx, Real sy,
                                                 Real vg) {
  const Prim q = gas.prim(w);
  const Real vr = q.u * sx + q.v * sy - vg;
  return {w.r * vr, w.ru * vr + q.p * sx, w.rv * vr + q.p * sy, (w.rE + q.p) * vr + q.p * vg};
}

// Flux of the face average W_{I+1/2} = (W_I + W_{I+1}) / 2 (seed (2.48)).
KOKKOS_FORCEINLINE_FUNCTION Cons central_flux(const Gas& gas, const Cons& a, const Cons& b, Real sx,
                                              Real sy, Real vg) {
  const Cons m{0.5 * (a.r + b.r), 0.5 * (a.ru + b.ru), 0.5 * (a.rv + b.rv), 0.5 * (a.rE + b.rE)};
  return convective_flux(gas, m, sx, sy, vg);
}

// Swanson-Turkel pressure switch with omega = 1/2 (SPEC §5, seed (2.49)):
// |p+ - 2p + p-| / (0.5 (|p+ - p| + |p - p-|) + 0.5 (p+ + 2p + p-)).
KOKKOS_FORCEINLINE_FUNCTION Real pressure_switch(Real pm, Real p, Real pp) {
  const Real num = kmath::fabs(pp - 2.0 * p + pm);
  const Real den = 0.5 * (kmath::fabs(pp - p) + kmath::fabs(p - pm)) + 0.5 * (pp + 2.0 * p + pm);
  return num / den;
}

// Dissipation coefficients of a face (SPEC §5, seed (2.50)).
struct JstCoefficients {
  Real k2 = 1.0;            // scales the switch
  Real alpha1 = 0.5;        // cap of eps2
  Real beta1 = 1.0 / 32.0;  // 4th-difference coefficient
  Real beta2 = 2.0;         // reduction of eps4 where eps2 is large
  KOKKOS_FORCEINLINE_FUNCTION void eps(Real g0, Real g1, Real& e2, Real& e4) const {
    e2 = min_num(alpha1, k2 * max_num(g0, g1));
    e4 = max_num(0.0, beta1 - beta2 * e2);
  }
};

// Dissipative flux of one variable at face I+1/2 from W_{I-1}..W_{I+2}, without
// the spectral radius factor (seed (2.51)).
KOKKOS_FORCEINLINE_FUNCTION Real jst_difference(Real e2, Real e4, Real wm, Real w0, Real w1,
                                                Real w2) {
  return e2 * (w1 - w0) - e4 * (w2 - 3.0 * w1 + 3.0 * w0 - wm);
}

// Variables whose differences the scalar dissipation takes: W, with rho H
// (= rho E + p) in the energy equation when `enthalpy` (constant total
// enthalpy is then preserved exactly in steady inviscid flow).
KOKKOS_FORCEINLINE_FUNCTION Cons diss_state(const Cons& w, Real p, bool enthalpy) {
  return {w.r, w.ru, w.rv, enthalpy ? w.rE + p : w.rE};
}

// Scalar JST dissipative flux of a face from the dissipation variables of its
// four cells m2 | m1 || c0 | p1 and the face's spectral-radius factor lam.
KOKKOS_FORCEINLINE_FUNCTION Cons scalar_dissipation(Real lam, Real e2, Real e4, const Cons& wm,
                                                    const Cons& w0, const Cons& w1,
                                                    const Cons& w2) {
  return {lam * jst_difference(e2, e4, wm.r, w0.r, w1.r, w2.r),
          lam * jst_difference(e2, e4, wm.ru, w0.ru, w1.ru, w2.ru),
          lam * jst_difference(e2, e4, wm.rv, w0.rv, w1.rv, w2.rv),
          lam * jst_difference(e2, e4, wm.rE, w0.rE, w1.rE, w2.rE)};
}

// Anisotropy factor max(1, r^sigma), r = lambda_other / lambda, with
// `dissipation_scaling = "martinelli"` (else 1): Martinelli's r^sigma growth
// of the scalar scheme (residual.cpp) on the short faces of high-aspect-ratio
// cells, where the local time step is set by the other direction and the
// plain |A| damps the streamwise high frequencies too little per step (cf.
// the anisotropic matrix dissipation of Swanson, Radespiel & Turkel, J.
// Comput. Phys. 147, 1998). Square cells and the long faces of boundary-layer
// cells (r <= 1) keep Swanson & Turkel's |A|, so the wall-normal dissipation
// of the shear layer is not raised.
KOKKOS_FORCEINLINE_FUNCTION Real anisotropy_factor(bool martinelli, Real sigma, Real lam,
                                                   Real other) {
  return martinelli ? kmath::fmax(1.0, kmath::pow(other / lam, sigma)) : 1.0;
}

// |A_n| of the matrix dissipation (matrix_dissipation.cpp explains the
// terms) at the conserved state m: its eigenvalues limited below by vn
// (acoustic) and vl (convective) times |V_r| + c, scaled by sc = |S| times
// the mean of the anisotropy factors af0, af1. A rank-two update of l3 I:
//     sc |A_n| = sc (l3 I + e1 (a g1/c^2 p + bb/c r)^T + e2 (a r + bb g1/c p)^T),
// e1 = (1, u, v, H), e2 = (0, nx, ny, u_n), p = (|u|^2/2, -u, -v, 1),
// r = (-u_n, nx, ny, 0). `times` is the residual's product (the operations
// of the matrix dissipation, in their order); `matrix` the block, for the
// line-implicit smoother's j-couplings (lusgs.cpp).
struct AbsJacobian {
  Real g1, c, h, nx, ny, vn_abs, l3, a, bb, q2, u, v, sc;
  KOKKOS_FORCEINLINE_FUNCTION AbsJacobian(const Gas& gas, Real vn, Real vl, const Real m[4],
                                          Real sx, Real sy, Real vg, Real af0, Real af1) {
    const Prim q = gas.prim({m[0], m[1], m[2], m[3]});
    g1 = gas.gm1();
    c = gas.sound_speed(q);
    h = (m[3] + q.p) / m[0];
    const Real len = kmath::sqrt(sx * sx + sy * sy);
    nx = sx / len, ny = sy / len;
    vn_abs = q.u * nx + q.v * ny;
    const Real vr = vn_abs - vg / len;
    const Real rad = kmath::fabs(vr) + c;
    const Real l1 = max_num(kmath::fabs(vr + c), vn * rad);
    const Real l2 = max_num(kmath::fabs(vr - c), vn * rad);
    l3 = max_num(kmath::fabs(vr), vl * rad);
    a = 0.5 * (l1 + l2) - l3, bb = 0.5 * (l1 - l2);
    q2 = q.u * q.u + q.v * q.v;
    u = q.u, v = q.v;
    sc = len * 0.5 * (af0 + af1);
  }
  KOKKOS_FORCEINLINE_FUNCTION Cons times(const Real dd[4]) const {
    const Real dp = g1 * (0.5 * q2 * dd[0] - u * dd[1] - v * dd[2] + dd[3]);
    const Real rdv = nx * dd[1] + ny * dd[2] - vn_abs * dd[0];
    const Real d1 = a * dp / (c * c) + bb * rdv / c;
    const Real d2 = a * rdv + bb * dp / c;
    return {sc * (l3 * dd[0] + d1), sc * (l3 * dd[1] + d1 * u + d2 * nx),
            sc * (l3 * dd[2] + d1 * v + d2 * ny), sc * (l3 * dd[3] + d1 * h + d2 * vn_abs)};
  }
  // The block times `f`, row-major into m[4][4].
  KOKKOS_FORCEINLINE_FUNCTION void matrix(Real f, Real (&m)[4][4]) const {
    const Real p[4] = {0.5 * q2, -u, -v, 1.0}, r[4] = {-vn_abs, nx, ny, 0.0};
    const Real e1[4] = {1.0, u, v, h}, e2[4] = {0.0, nx, ny, vn_abs};
    const Real k1 = a * g1 / (c * c), k2 = bb / c, k3 = bb * g1 / c, fs = f * sc;
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k)
        m[i][k] = fs * ((i == k ? l3 : 0.0) + e1[i] * (k1 * p[k] + k2 * r[k]) +
                        e2[i] * (a * r[k] + k3 * p[k]));
  }
};

// Matrix dissipative flux of a face: the blended differences of the
// conserved variables of the four cells m2 | m1 || c0 | p1 times |A_n| at the
// mean of m1 and c0, times |S| and the face's anisotropy factor (the mean of
// the two cells' factors af0, af1).
KOKKOS_FORCEINLINE_FUNCTION Cons matrix_dissipation(const Gas& gas, Real e2, Real e4, Real vn,
                                                    Real vl, const Cons& wm, const Cons& w0,
                                                    const Cons& w1, const Cons& w2, Real sx,
                                                    Real sy, Real vg, Real af0, Real af1) {
  const Real dd[4] = {jst_difference(e2, e4, wm.r, w0.r, w1.r, w2.r),
                      jst_difference(e2, e4, wm.ru, w0.ru, w1.ru, w2.ru),
                      jst_difference(e2, e4, wm.rv, w0.rv, w1.rv, w2.rv),
                      jst_difference(e2, e4, wm.rE, w0.rE, w1.rE, w2.rE)};
  const Real m[4] = {0.5 * (w0.r + w1.r), 0.5 * (w0.ru + w1.ru), 0.5 * (w0.rv + w1.rv),
                     0.5 * (w0.rE + w1.rE)};
  return AbsJacobian(gas, vn, vl, m, sx, sy, vg, af0, af1).times(dd);
}

// Pressure of a slip wall from the first two cells off it: linear
// extrapolation (else the first cell's), the first cell's where the
// extrapolation is not positive.
KOKKOS_FORCEINLINE_FUNCTION Real slip_wall_pressure(bool linear, Real p0, Real p1) {
  Real pw = linear ? 1.5 * p0 - 0.5 * p1 : p0;
  if (!(pw > 0.0)) pw = p0;
  return pw;
}

// Flux through a slip wall or symmetry plane: no mass, the wall pressure's
// momentum p_w S and its work on the moving face p_w u_g . S (no dissipation).
KOKKOS_FORCEINLINE_FUNCTION Cons slip_wall_flux(Real pw, Real sx, Real sy, Real vg) {
  return {0.0, pw * sx, pw * sy, pw * vg};
}

// Convective spectral radius |V_r . S| + a |S| of a cell in one direction,
// with S the mean of its two faces and vg the matching grid speed.
KOKKOS_FORCEINLINE_FUNCTION Real spectral_radius(const Prim& q, Real a, Real sx, Real sy, Real vg) {
  return kmath::fabs(q.u * sx + q.v * sy - vg) + a * kmath::sqrt(sx * sx + sy * sy);
}

}  // namespace osprey
