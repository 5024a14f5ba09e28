// 4 x 4 blocks of the line-implicit smoother (kernels/lusgs.cpp): the
// convective flux Jacobian and the small dense algebra of a block-tridiagonal
// (Thomas) solve. Point functions, host and device.
#pragma once
#include "kernels/flux.hpp"

namespace osprey {

// A 4 x 4 block of the line systems, row-major.
struct Block4 {
  Real a[4][4];
};

KOKKOS_INLINE_FUNCTION Block4 scaled_identity(Real d) {
  Block4 m{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.a[r][c] = r == c ? d : 0.0;
  return m;
}

// d(F(W) . S)/dW of convective_flux, V_r = u.S - vg the relative normal
// velocity, U = V_r + vg, H the total enthalpy, phi = (gamma - 1) |u|^2 / 2:
//     (-vg,                sx,                  sy,                  0         )
//     (phi sx - u U,       V_r + u sx - g1 u sx, u sy - g1 v sx,     g1 sx     )
//     (phi sy - v U,       v sx - g1 u sy,      V_r + v sy - g1 v sy, g1 sy    )
//     (U (phi - H),        H sx - g1 u U,       H sy - g1 v U,       V_r + g1 U)
// (vg = 0: the standard 2-D Euler flux Jacobian.)
KOKKOS_INLINE_FUNCTION Block4 flux_jacobian(const Gas& gas, const Cons& w, Real sx, Real sy,
                                            Real vg) {
  const Prim q = gas.prim(w);
  const Real g1 = gas.gm1();
  const Real un = q.u * sx + q.v * sy, vr = un - vg;
  const Real phi = 0.5 * g1 * (q.u * q.u + q.v * q.v);
  const Real h = (w.rE + q.p) / w.r;
  Block4 m;
  m.a[0][0] = -vg;
  m.a[0][1] = sx;
  m.a[0][2] = sy;
  m.a[0][3] = 0.0;
  m.a[1][0] = phi * sx - q.u * un;
  m.a[1][1] = vr + q.u * sx - g1 * q.u * sx;
  m.a[1][2] = q.u * sy - g1 * q.v * sx;
  m.a[1][3] = g1 * sx;
  m.a[2][0] = phi * sy - q.v * un;
  m.a[2][1] = q.v * sx - g1 * q.u * sy;
  m.a[2][2] = vr + q.v * sy - g1 * q.v * sy;
  m.a[2][3] = g1 * sy;
  m.a[3][0] = un * (phi - h);
  m.a[3][1] = h * sx - g1 * q.u * un;
  m.a[3][2] = h * sy - g1 * q.v * un;
  m.a[3][3] = vr + g1 * un;
  return m;
}

KOKKOS_INLINE_FUNCTION Block4 multiply(const Block4& x, const Block4& y) {
  Block4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      m.a[r][c] = x.a[r][0] * y.a[0][c] + x.a[r][1] * y.a[1][c] + x.a[r][2] * y.a[2][c] +
                  x.a[r][3] * y.a[3][c];
  return m;
}

KOKKOS_INLINE_FUNCTION Cons apply(const Block4& m, const Cons& x) {
  return {m.a[0][0] * x.r + m.a[0][1] * x.ru + m.a[0][2] * x.rv + m.a[0][3] * x.rE,
          m.a[1][0] * x.r + m.a[1][1] * x.ru + m.a[1][2] * x.rv + m.a[1][3] * x.rE,
          m.a[2][0] * x.r + m.a[2][1] * x.ru + m.a[2][2] * x.rv + m.a[2][3] * x.rE,
          m.a[3][0] * x.r + m.a[3][1] * x.ru + m.a[3][2] * x.rv + m.a[3][3] * x.rE};
}

// The inverse by Laplace expansion in complementary 2 x 2 minors: the six
// minors s of rows 0-1 and t of rows 2-3 give the determinant
// s01 t23 - s02 t13 + s03 t12 + s12 t03 - s13 t02 + s23 t01 and every
// cofactor as three products, without branches (with the row-pivoting
// elimination it replaced, the line factorisation took 16 % of a TMR run
// with this smoother, now 12.5 %, perf record). The
// pivot blocks of the line factorisation are diagonally dominant
// (D >= the couplings), far from singular.
KOKKOS_INLINE_FUNCTION Block4 inverse(const Block4& m) {
  const Real(&a)[4] = m.a[0], (&b)[4] = m.a[1], (&c)[4] = m.a[2], (&d)[4] = m.a[3];
  const Real s01 = a[0] * b[1] - a[1] * b[0], s02 = a[0] * b[2] - a[2] * b[0];
  const Real s03 = a[0] * b[3] - a[3] * b[0], s12 = a[1] * b[2] - a[2] * b[1];
  const Real s13 = a[1] * b[3] - a[3] * b[1], s23 = a[2] * b[3] - a[3] * b[2];
  const Real t01 = c[0] * d[1] - c[1] * d[0], t02 = c[0] * d[2] - c[2] * d[0];
  const Real t03 = c[0] * d[3] - c[3] * d[0], t12 = c[1] * d[2] - c[2] * d[1];
  const Real t13 = c[1] * d[3] - c[3] * d[1], t23 = c[2] * d[3] - c[3] * d[2];
  const Real det = s01 * t23 - s02 * t13 + s03 * t12 + s12 * t03 - s13 * t02 + s23 * t01;
  const Real f = 1.0 / det;
  Block4 r;
  r.a[0][0] = f * (b[1] * t23 - b[2] * t13 + b[3] * t12);
  r.a[0][1] = f * (-a[1] * t23 + a[2] * t13 - a[3] * t12);
  r.a[0][2] = f * (d[1] * s23 - d[2] * s13 + d[3] * s12);
  r.a[0][3] = f * (-c[1] * s23 + c[2] * s13 - c[3] * s12);
  r.a[1][0] = f * (-b[0] * t23 + b[2] * t03 - b[3] * t02);
  r.a[1][1] = f * (a[0] * t23 - a[2] * t03 + a[3] * t02);
  r.a[1][2] = f * (-d[0] * s23 + d[2] * s03 - d[3] * s02);
  r.a[1][3] = f * (c[0] * s23 - c[2] * s03 + c[3] * s02);
  r.a[2][0] = f * (b[0] * t13 - b[1] * t03 + b[3] * t01);
  r.a[2][1] = f * (-a[0] * t13 + a[1] * t03 - a[3] * t01);
  r.a[2][2] = f * (d[0] * s13 - d[1] * s03 + d[3] * s01);
  r.a[2][3] = f * (-c[0] * s13 + c[1] * s03 - c[3] * s01);
  r.a[3][0] = f * (-b[0] * t12 + b[1] * t02 - b[2] * t01);
  r.a[3][1] = f * (a[0] * t12 - a[1] * t02 + a[2] * t01);
  r.a[3][2] = f * (-d[0] * s12 + d[1] * s02 - d[2] * s01);
  r.a[3][3] = f * (c[0] * s12 - c[1] * s02 + c[2] * s01);
  return r;
}

// Thin-layer viscous Jacobian of a j-face at the state w: with the
// gradient n dq/dn across the face, n its unit normal, the face's viscous
// flux is F_v = k mu_e (du + n (n . du) / 3) for the momentum and
// u . F_v(mom) + k gamma mu_h de for the energy (e the internal energy per
// unit mass, mu_h = mu/Pr + mu_t/Pr_t; the heat flux of viscous_flux, c_p T
// = gamma e), k ~ |S|^2 / V the face's coefficient. d/dW of these at w
// (the velocity in the work term held fixed); the residual takes -F_v,
// so a cell's row gets +V(W_c) on its diagonal and -V(W_nb) as coupling.
// kmu = k mu_e, kh = k gamma mu_h.
KOKKOS_INLINE_FUNCTION Block4 thin_layer_viscous_jacobian(const Cons& wc, Real nx, Real ny,
                                                          Real kmu, Real kh) {
  const Real ri = 1.0 / wc.r, u = wc.ru * ri, v = wc.rv * ri, e = wc.rE * ri;
  const Real a11 = kmu * (1.0 + nx * nx / 3.0), a12 = kmu * nx * ny / 3.0;
  const Real a22 = kmu * (1.0 + ny * ny / 3.0);
  Block4 m;
  m.a[0][0] = m.a[0][1] = m.a[0][2] = m.a[0][3] = 0.0;
  m.a[1][0] = -(a11 * u + a12 * v) * ri;
  m.a[1][1] = a11 * ri;
  m.a[1][2] = a12 * ri;
  m.a[1][3] = 0.0;
  m.a[2][0] = -(a12 * u + a22 * v) * ri;
  m.a[2][1] = a12 * ri;
  m.a[2][2] = a22 * ri;
  m.a[2][3] = 0.0;
  for (int c = 0; c < 4; ++c) m.a[3][c] = u * m.a[1][c] + v * m.a[2][c];
  m.a[3][0] += kh * (u * u + v * v - e) * ri;
  m.a[3][1] -= kh * u * ri;
  m.a[3][2] -= kh * v * ri;
  m.a[3][3] += kh * ri;
  return m;
}

}  // namespace osprey
