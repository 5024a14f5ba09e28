// Viscous kernels: Sutherland's law and the stress tensor by hand, the
// auxiliary-cell gradient (exact for linear fields on distorted grids), and
// compressible Couette flow (exact solution; second-order convergence of the
// converged solution on smoothly stretched, sheared grids).
#include <gtest/gtest.h>

#include <cmath>

#include "kernels/transfer.hpp"
#include "kernels/viscous.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField4;

TEST(Viscous, SutherlandAndStressMatchHandComputation) {
  Transport tr;
  tr.mu_inf = 2e-6;
  tr.sutherland_s = 110.4 / 288.15;
  // mu/mu_inf = T^1.5 (1 + S)/(T + S) at T = 1.2.
  const double s = 110.4 / 288.15, t = 1.2;
  EXPECT_NEAR(tr.mu(t), 2e-6 * std::pow(t, 1.5) * (1 + s) / (t + s), 1e-20);
  EXPECT_DOUBLE_EQ(tr.mu(1.0), 2e-6);
  // k = (mu/Pr + mu_t/Pr_t) / (gamma - 1).
  EXPECT_NEAR(tr.conductivity(1.0, 2.0), (1.0 / 0.72 + 2.0 / 0.9) / 0.4, 1e-14);
  // Flux through S = (0.6, 0.8) for a given gradient.
  const FaceGradient g{0.1, 0.2, -0.3, 0.4, 0.5, -0.6};
  const Real mu = 1.5, k = 2.0, u = 0.7, v = -0.2;
  const Cons F = viscous_flux(g, u, v, mu, k, 0.6, 0.8);
  const Real txx = 2.0 / 3.0 * mu * (2 * 0.1 - 0.4), tyy = 2.0 / 3.0 * mu * (2 * 0.4 - 0.1),
             txy = mu * (0.2 - 0.3);
  EXPECT_NEAR(F.r, 0.0, 0.0);
  EXPECT_NEAR(F.ru, txx * 0.6 + txy * 0.8, 1e-14);
  EXPECT_NEAR(F.rv, txy * 0.6 + tyy * 0.8, 1e-14);
  EXPECT_NEAR(F.rE, u * F.ru + v * F.rv + k * (0.5 * 0.6 - 0.6 * 0.8), 1e-14);
}

TEST(Viscous, DiamondGradientIsExactForLinearFields) {
  // Arbitrary diagonals: g . d1 = df1, g . d2 = df2 recovers g.
  const Real gx = 1.7, gy = -0.4;
  const Real d1x = 0.3, d1y = 0.05, d2x = -0.02, d2y = 0.11;
  const Grad2 r = diamond_gradient(d1x, d1y, gx * d1x + gy * d1y, d2x, d2y, gx * d2x + gy * d2y);
  EXPECT_NEAR(r.x, gx, 1e-13);
  EXPECT_NEAR(r.y, gy, 1e-13);
}

TEST(Viscous, FaceGradientsOfLinearFieldOnDistortedGrid) {
  // With the node values set to the exact linear field (not the 4-cell
  // average), every face gradient is exact on a randomly distorted grid.
  osprey::testing::BoxSpec s;
  s.ni = 12;
  s.nj = 10;
  s.distortion = 0.35;
  s.shear = 0.4;
  mesh::Grid grid = osprey::testing::make_box(s);
  const Geometry g = build_geometry(grid);
  ViscousFields v = make_viscous_fields(g, false);
  auto phi = [](double x, double y) { return 0.3 + 2.0 * x - 1.5 * y; };
  HostField4 xc(g.xc), xn(g.xn);
  osprey::testing::set_field4(v.q, 1, [&](int b, int, int j, int i) {
    if (j < -1 || i < -1 || j > s.nj || i > s.ni) return 0.0;
    return phi(xc(b, 0, j, i), xc(b, 1, j, i));
  });
  osprey::testing::set_field4(v.qn, 1, [&](int b, int, int j, int i) {
    if (j < 0 || i < 0 || j > s.nj || i > s.ni) return 0.0;
    return phi(xn(b, 0, j, i), xn(b, 1, j, i));
  });
  // Interior faces only: ghost centroids are mirror images, where a linear
  // field is not linear.
  HostField4 q(v.q), qn(v.qn), xv(v.xv), si(g.si), sj(g.sj);
  double worst = 0;
  for (int j = 0; j < s.nj; ++j)
    for (int i = 1; i < s.ni; ++i) {
      const double d1x = xv(0, 0, j, i) - xv(0, 0, j, i - 1),
                   d1y = xv(0, 1, j, i) - xv(0, 1, j, i - 1);
      const double d2x = -si(0, 1, j, i), d2y = si(0, 0, j, i);
      const Grad2 r = diamond_gradient(d1x, d1y, q(0, 0, j, i) - q(0, 0, j, i - 1), d2x, d2y,
                                       qn(0, 0, j + 1, i) - qn(0, 0, j, i));
      worst = std::max({worst, std::fabs(r.x - 2.0), std::fabs(r.y + 1.5)});
    }
  for (int j = 1; j < s.nj; ++j)
    for (int i = 0; i < s.ni; ++i) {
      const double d1x = xv(0, 0, j, i) - xv(0, 0, j - 1, i),
                   d1y = xv(0, 1, j, i) - xv(0, 1, j - 1, i);
      const double d2x = sj(0, 1, j, i), d2y = -sj(0, 0, j, i);
      const Grad2 r = diamond_gradient(d1x, d1y, q(0, 0, j, i) - q(0, 0, j - 1, i), d2x, d2y,
                                       qn(0, 0, j, i + 1) - qn(0, 0, j, i));
      worst = std::max({worst, std::fabs(r.x - 2.0), std::fabs(r.y + 1.5)});
    }
  EXPECT_LT(worst, 1e-11);
}

namespace {

// Periodic channel 0 <= y <= 1 of 4 x n cells, smoothly stretched in y and
// sheared in x (parallelogram cells, non-orthogonal faces); JMin a no-slip
// adiabatic wall, JMax far field (overwritten by the test with an isothermal
// wall moving at U).
mesh::Grid couette_grid(int n) {
  mesh::Grid g;
  mesh::Block b;
  b.name = "couette";
  const int ni = 4;
  b.resize(ni, n);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= ni; ++i) {
      const double eta = static_cast<double>(j) / n;
      const double y = eta + 0.08 * std::sin(2 * M_PI * eta);
      b.X(i, j) = 0.25 * i + 0.3 * y;
      b.Y(i, j) = y;
    }
  auto seg = [](mesh::Side side, int nn, mesh::BcType t) {
    mesh::BoundarySegment x;
    x.side = side;
    x.end = nn;
    x.type = t;
    x.name = "s";
    return x;
  };
  auto a = seg(mesh::Side::IMin, n, mesh::BcType::Connection);
  a.donor_block = 0;
  a.donor_side = mesh::Side::IMax;
  auto c = seg(mesh::Side::IMax, n, mesh::BcType::Connection);
  c.donor_block = 0;
  c.donor_side = mesh::Side::IMin;
  a.end = c.end = n;
  b.segments = {a, c, seg(mesh::Side::JMin, ni, mesh::BcType::Wall),
                seg(mesh::Side::JMax, ni, mesh::BcType::FarField)};
  g.blocks.push_back(b);
  return g;
}

// Converges Couette flow (wall speed U, constant viscosity, Re_h = 10) and
// returns the largest errors of u / U and (T - T_exact) / (T_top - T_0) at the cells.
void couette_errors(int n, double& eu, double& et) {
  const Real U = 0.3, mu = 0.03, t_top = 1.0;
  const Geometry g = build_geometry(couette_grid(n));
  FlowFields f = make_flow_fields(g);
  ViscousFields v = make_viscous_fields(g, false);
  Transport tr;
  tr.sutherland = false;
  tr.mu_inf = mu;
  const Gas gas;
  BoundaryParams bp;
  bp.no_slip_walls = true;
  bp.far.fs.mach = 0.0;
  const Real dT = (tr.gamma - 1.0) * tr.prandtl * U * U / 2.0;  // T(0) - T(h)
  set_uniform(g, f.w, gas.cons({1.0, 0.0, 0.0, 1.0 / 1.4}));
  DissipationParams dp;  // no artificial dissipation: k2 = 0, eps4 = 0
  dp.jst.k2 = 0.0;
  dp.jst.beta1 = 0.0;
  const Real alpha[5] = {0.0695, 0.1602, 0.2898, 0.5060, 1.0};
  const Field4 w = f.w;
  const IntView1 nib = g.ext.ni, njb = g.ext.nj;
  for (int it = 0; it < 12 * n * n; ++it) {
    Kokkos::deep_copy(f.w0.view(), f.w.view());
    for (int m = 0; m < 5; ++m) {
      apply_boundary_conditions(g, f, bp);
      // Upper wall: moving at U, isothermal at t_top, same pressure.
      Kokkos::parallel_for(
          "t_couette_top", index_policy(4), KOKKOS_LAMBDA(int i) {
            for (int l = 0; l < NG; ++l) {
              const int jg = njb(0) + l, jc = njb(0) - 1 - l;
              const Prim q = gas.prim(load(w, 0, jc, i));
              const Real tg = 2.0 * t_top - 1.4 * q.p / q.rho;
              const Prim qg{1.4 * q.p / tg, 2.0 * U - q.u, -q.v, q.p};
              store(w, 0, jg, i, gas.cons(qg));
            }
          });
      fill_corner_ghosts(g, f.w, NVAR);
      compute_cell_aux(g, f, gas);
      viscous_cell_state(g, f, v, tr, Field4());
      if (m == 0) viscous_local_time_step(g, f, v, tr, 1.5, 4.0);
      dissipation_fluxes(g, f, dp, gas);
      convective_fluxes(g, f, gas);
      wall_fluxes(g, f, bp);
      viscous_node_values(g, v);
      add_viscous_fluxes(g, f, v, tr);
      viscous_wall_fluxes(g, f, v, tr);
      assemble_residual(g, f, true, 1.0);
      stage_residual(g, f);
      rk_update(g, f, alpha[m]);
    }
  }
  (void)nib;
  Kokkos::fence();
  HostField4 wh(f.w), xc(g.xc);
  eu = et = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < 4; ++i) {
      const Prim q = gas.prim({wh(0, 0, j, i), wh(0, 1, j, i), wh(0, 2, j, i), wh(0, 3, j, i)});
      const double y = xc(0, 1, j, i);
      eu = std::max(eu, std::fabs(q.u / U - y));
      const double te = t_top + dT * (1.0 - y * y);
      et = std::max(et, std::fabs(1.4 * q.p / q.rho - te) / dT);
    }
}

}  // namespace

TEST(Viscous, CouetteFlowConvergesAtSecondOrder) {
  double eu[3], et[3];
  const int ns[3] = {8, 16, 32};
  for (int k = 0; k < 3; ++k) couette_errors(ns[k], eu[k], et[k]);
  for (int k = 0; k < 3; ++k)
    std::printf("Couette n = %d: max |u/U - y| = %.3e, max |T - T_exact|/dT = %.3e\n", ns[k], eu[k],
                et[k]);
  const double pu = std::log2(eu[1] / eu[2]), pt = std::log2(et[1] / et[2]);
  std::printf("observed order: u %.2f, T %.2f\n", pu, pt);
  // Second order: the ratio of errors of two grids halving the spacing is 4;
  // 1.8 allows for the pre-asymptotic range of the 16/32 pair.
  EXPECT_GT(pu, 1.8);
  EXPECT_GT(pt, 1.8);
  EXPECT_LT(eu[2], 2e-3);
  EXPECT_LT(et[2], 2e-2);
}
