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

// Gauss-Jordan with partial pivoting. The pivots of the line factorisation
// are diagonally dominant blocks (D >= the Rusanov couplings), so a zero
// pivot cannot occur; the pivoting guards the accuracy.
KOKKOS_INLINE_FUNCTION Block4 inverse(Block4 m) {
  Block4 r = scaled_identity(1.0);
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int k = c + 1; k < 4; ++k)
      if (kmath::fabs(m.a[k][c]) > kmath::fabs(m.a[p][c])) p = k;
    if (p != c)
      for (int k = 0; k < 4; ++k) {
        const Real t = m.a[c][k], u = r.a[c][k];
        m.a[c][k] = m.a[p][k];
        r.a[c][k] = r.a[p][k];
        m.a[p][k] = t;
        r.a[p][k] = u;
      }
    const Real inv = 1.0 / m.a[c][c];
    for (int k = 0; k < 4; ++k) {
      m.a[c][k] *= inv;
      r.a[c][k] *= inv;
    }
    for (int row = 0; row < 4; ++row) {
      if (row == c) continue;
      const Real f = m.a[row][c];
      for (int k = 0; k < 4; ++k) {
        m.a[row][k] -= f * m.a[c][k];
        r.a[row][k] -= f * r.a[c][k];
      }
    }
  }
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
