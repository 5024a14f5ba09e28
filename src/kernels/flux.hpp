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
KOKKOS_INLINE_FUNCTION Cons convective_flux(const Gas& gas, const Cons& w, Real sx, Real sy,
                                            Real vg) {
  const Prim q = gas.prim(w);
  const Real vr = q.u * sx + q.v * sy - vg;
  return {w.r * vr, w.ru * vr + q.p * sx, w.rv * vr + q.p * sy, (w.rE + q.p) * vr + q.p * vg};
}

// Flux of the face average W_{I+1/2} = (W_I + W_{I+1}) / 2 (seed (2.48)).
KOKKOS_INLINE_FUNCTION Cons central_flux(const Gas& gas, const Cons& a, const Cons& b, Real sx,
                                         Real sy, Real vg) {
  const Cons m{0.5 * (a.r + b.r), 0.5 * (a.ru + b.ru), 0.5 * (a.rv + b.rv), 0.5 * (a.rE + b.rE)};
  return convective_flux(gas, m, sx, sy, vg);
}

// Swanson-Turkel pressure switch with omega = 1/2 (SPEC §5, seed (2.49)):
// |p+ - 2p + p-| / (0.5 (|p+ - p| + |p - p-|) + 0.5 (p+ + 2p + p-)).
KOKKOS_INLINE_FUNCTION Real pressure_switch(Real pm, Real p, Real pp) {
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
  KOKKOS_INLINE_FUNCTION void eps(Real g0, Real g1, Real& e2, Real& e4) const {
    e2 = kmath::fmin(alpha1, k2 * kmath::fmax(g0, g1));
    e4 = kmath::fmax(0.0, beta1 - beta2 * e2);
  }
};

// Dissipative flux of one variable at face I+1/2 from W_{I-1}..W_{I+2}, without
// the spectral radius factor (seed (2.51)).
KOKKOS_INLINE_FUNCTION Real jst_difference(Real e2, Real e4, Real wm, Real w0, Real w1, Real w2) {
  return e2 * (w1 - w0) - e4 * (w2 - 3.0 * w1 + 3.0 * w0 - wm);
}

// Convective spectral radius |V_r . S| + a |S| of a cell in one direction,
// with S the mean of its two faces and vg the matching grid speed.
KOKKOS_INLINE_FUNCTION Real spectral_radius(const Prim& q, Real a, Real sx, Real sy, Real vg) {
  return kmath::fabs(q.u * sx + q.v * sy - vg) + a * kmath::sqrt(sx * sx + sy * sy);
}

}  // namespace osprey
