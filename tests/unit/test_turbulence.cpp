// Spalart-Allmaras point functions and kernels against hand computations, and
// the exact wall distance on simple geometries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "kernels/grid_motion.hpp"
#include "kernels/transfer.hpp"
#include "kernels/turbulence.hpp"
#include "kernels/wall_distance.hpp"
#include "mesh/flat_plate.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField3;
using osprey::testing::HostField4;

// Reference values: the TMR "SA" formulas evaluated by hand (a short Python
// transcription of turbmodels.larc.nasa.gov/spalart.html with note 1(c),
// independent of this code), rho (P - D) for (rho, nu~, nu, Omega, d).
TEST(SpalartAllmaras, SourceMatchesHandComputation) {
  const SaConstants c;
  EXPECT_NEAR(c.cw1(), 3.2390678167757287, 1e-14);
  struct Case {
    double rho, nut, nu, om, d, s;
  };
  const Case cases[] = {
      {1.1, 3e-5, 1e-5, 50.0, 0.01, 0.00020821214441509942},     // chi 3, ft2 active
      {0.9, 2e-4, 1.5e-5, 1200.0, 0.002, 0.023686840294855658},  // chi 13, near-wall log layer
      {1.0, 1e-5, 1e-5, 0.5, 0.003, -6.545562748482819e-05},     // r clipped at 10
      {1.1, 3e-5, 1e-5, 1.0, 0.01, -6.366938731707697e-05},      // S~ limiter branch
  };
  for (const Case& k : cases) {
    const SaSource s = sa_source(c, k.rho, k.nut, k.nu, k.om, k.d);
    EXPECT_NEAR(s.s, k.s, 1e-12 * std::fabs(k.s) + 1e-20) << "nu~ " << k.nut << " Omega " << k.om;
    EXPECT_GE(s.jac, 0.0);
  }
  // SA-neg branch: rho (cb1 (1 - ct3) Omega nu~ + cw1 (nu~/d)^2) > 0 for nu~ < 0.
  const SaSource n = sa_source(c, 1.0, -2e-6, 1e-5, 30.0, 0.01);
  EXPECT_NEAR(n.s, 1.7555627126710286e-06, 1e-18);
  EXPECT_GT(n.jac, 0.0);
  // Eddy viscosity rho nu~ fv1 (chi = 7.1: fv1 = 1/2) and zero for nu~ < 0.
  EXPECT_NEAR(sa_eddy_viscosity(c, 7.1e-5, 1e-5), 3.55e-5, 1e-18);
  EXPECT_EQ(sa_eddy_viscosity(c, -1e-5, 1e-5), 0.0);
  // SA-neg diffusion coefficient mu + rho nu~ fn, fn = (cn1 + chi^3)/(cn1 - chi^3).
  const double chi = -2.0, fn = (16.0 + chi * chi * chi) / (16.0 - chi * chi * chi);
  EXPECT_NEAR(sa_diffusivity(c, 1e-5, chi * 1e-5), 1e-5 + chi * 1e-5 * fn, 1e-18);
}

// The implicit operator's source part is -d(P - D)/d nu~ of the destruction
// (production grows with nu~ here and is left out): D = cw1 fw(r) nu~^2 / d^2
// with r = nu~ / (S~ kappa^2 d^2), so jac = 2 D / nu~ + cw1 nu~^2 / d^2
// dfw/dr r / nu~ at fixed S~. The state: chi = 1000 (ft2 = 0, fv2 ~ 1e-3, so
// S~ = Omega (1 + 5e-4) barely moves with nu~) and r = 0.5, where fw ~ r and
// D ~ nu~^3: the derivative is 1.5 times 2 D / nu~ (the operator without
// dfw/dr, which let the update overshoot, docs/viscous.md). Expected: the
// central difference of -(P - D) plus the production's own derivative
// (cb1 d(S~ nu~)/d nu~, from the TMR formulas); the one term jac leaves out,
// r's dependence on S~, is of relative size (S~ - Omega) / Omega = 5e-4.
TEST(SpalartAllmaras, DestructionJacobianIsItsDerivative) {
  const SaConstants c;
  const double rho = 1.0, nu = 1e-8, nut = 1e-5, om = 100.0;
  const double d = std::sqrt(2.0 * nut / om) / c.kappa;  // r = 0.5 at S~ = Omega
  auto st = [&](double n) {
    const double chi = n / nu;
    const double fv2 = 1.0 - chi / (1.0 + chi * sa_fv1(c, chi));
    return om + n * fv2 / (c.kappa * c.kappa * d * d);
  };
  auto minus_source = [&](double n) { return -sa_source(c, rho, n, nu, om, d).s / rho; };
  const double h = 1e-4 * nut;
  const double fd = (minus_source(nut + h) - minus_source(nut - h)) / (2.0 * h);
  const double prod = c.cb1 * (st(nut + h) * (nut + h) - st(nut - h) * (nut - h)) / (2.0 * h);
  const double expected = fd + prod;
  const SaSource s = sa_source(c, rho, nut, nu, om, d);
  EXPECT_NEAR(s.jac, expected, 1e-3 * expected);
  // 2 D / nu~ alone is a third short of it.
  const double dest = (minus_source(nut) + c.cb1 * st(nut) * nut) / nut;  // D / nu~
  EXPECT_GT(s.jac, 1.4 * 2.0 * dest);
}

TEST(SpalartAllmaras, DiffusionFluxOfLinearFieldOnDistortedGrid) {
  // rho = 1 at rest, nu~ = a + b x + c y, node values exact: every interior
  // face flux is -(1/sigma) (mu + rho nu~_face) grad(nu~) . S exactly.
  osprey::testing::BoxSpec s;
  s.ni = 10;
  s.nj = 8;
  s.distortion = 0.3;
  s.shear = 0.3;
  const Geometry g = build_geometry(osprey::testing::make_box(s));
  FlowFields f = make_flow_fields(g);
  ViscousFields v = make_viscous_fields(g, true);
  TurbulenceFields t = make_turbulence_fields(g);
  const Gas gas;
  set_uniform(g, f.w, gas.cons({1.0, 0.0, 0.0, 1.0 / 1.4}));
  const double a = 2e-4, bx = 1e-4, cy = -5e-5, mu = 1e-5;
  auto nut = [&](double x, double y) { return a + bx * x + cy * y; };
  HostField4 xc(g.xc), xn(g.xn);
  osprey::testing::set_field4(v.q, 4, [&](int b, int k, int j, int i) {
    return k == 3 ? nut(xc(b, 0, j, i), xc(b, 1, j, i)) : 0.0;
  });
  osprey::testing::set_field4(
      t.nt, 1, [&](int b, int, int j, int i) { return nut(xc(b, 0, j, i), xc(b, 1, j, i)); });
  osprey::testing::set_field4(v.qn, 4, [&](int b, int k, int j, int i) {
    if (k != 3 || j < 0 || i < 0 || j > s.nj || i > s.ni) return 0.0;
    return nut(xn(b, 0, j, i), xn(b, 1, j, i));
  });
  Kokkos::deep_copy(v.mu_l.view(), mu);
  Kokkos::deep_copy(t.dist.view(), 1.0);
  SaParams sp;
  sa_residual(g, f, v, t, sp);
  Kokkos::fence();
  HostField4 fi(t.fi), fj(t.fj), si(g.si), sj(g.sj), q(v.q);
  double worst = 0, scale = 0;
  for (int j = 0; j < s.nj; ++j)
    for (int i = 1; i < s.ni; ++i) {
      const double nf = 0.5 * (q(0, 3, j, i) + q(0, 3, j, i - 1));
      const double e = -(mu + nf) / sp.c.sigma * (bx * si(0, 0, j, i) + cy * si(0, 1, j, i));
      worst = std::max(worst, std::fabs(fi(0, 0, j, i) - e));
      scale = std::max(scale, std::fabs(e));
    }
  for (int j = 1; j < s.nj; ++j)
    for (int i = 0; i < s.ni; ++i) {
      const double nf = 0.5 * (q(0, 3, j, i) + q(0, 3, j - 1, i));
      const double e = -(mu + nf) / sp.c.sigma * (bx * sj(0, 0, j, i) + cy * sj(0, 1, j, i));
      worst = std::max(worst, std::fabs(fj(0, 0, j, i) - e));
      scale = std::max(scale, std::fabs(e));
    }
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-10 * scale);
}

TEST(SpalartAllmaras, ImplicitUpdateKeepsNuTildeNonNegative) {
  // A wall-bounded box at rest with nu~ far above equilibrium: destruction
  // dominates; the update with a large pseudo time step must not overshoot
  // below zero (SA-neg, so nothing is clipped) and must reduce nu~ near the wall.
  osprey::testing::BoxSpec s;
  s.ni = 6;
  s.nj = 12;
  s.jmin = mesh::BcType::Wall;
  const Geometry g = build_geometry(osprey::testing::make_box(s));
  FlowFields f = make_flow_fields(g);
  ViscousFields v = make_viscous_fields(g, true);
  TurbulenceFields t = make_turbulence_fields(g);
  const Gas gas;
  set_uniform(g, f.w, gas.cons({1.0, 0.0, 0.0, 1.0 / 1.4}));
  Kokkos::deep_copy(t.nt.view(), 1e-2);
  wall_distance(g, t.dist);
  Kokkos::deep_copy(f.dt.view(), 1e3);
  Transport tr;
  tr.mu_inf = 1e-5;
  SaParams sp;
  sp.nut_inf = 3e-5;
  sp.negative = true;  // no clip: non-negativity must come from the scheme
  BoundaryParams bp;
  bp.no_slip_walls = true;
  apply_boundary_conditions(g, f, bp);
  sa_boundary_conditions(g, f, t, sp);
  viscous_cell_state(g, f, v, tr, t.nt);
  viscous_node_values(g, v);
  sa_residual(g, f, v, t, sp);
  sa_implicit_update(g, f, t, sp);
  Kokkos::fence();
  HostField4 nt(t.nt);
  for (int j = 0; j < s.nj; ++j)
    for (int i = 0; i < s.ni; ++i) EXPECT_GE(nt(0, 0, j, i), 0.0);
  EXPECT_LT(nt(0, 0, 0, 3), 1e-2);
}

// The implicit SA update is exact linear algebra on the operator of
// sa_residual: on a block whose JMin side is, as in a C-grid, a wall in the
// middle and a cut connecting its two ends (reversed), the j-line update must
// solve (D + J_j) x = -R with the neighbour across the cut implicit (the two
// columns one line), and the ADI update (D + J_j) D^-1 (D + J_i) x = -R, with
// D = vol / (cfl_ratio dt) + diagonal. Random diagonally dominant coefficients;
// SA-neg so that no clip interferes. Checked to 1e-12 of the residual scale.
TEST(SpalartAllmaras, ImplicitUpdateSolvesLinesThroughTheWakeCut) {
  const int ni = 16, nj = 6, cut = 4;
  mesh::Grid grid = osprey::testing::make_box({ni, nj});
  auto& segs = grid.blocks[0].segments;
  segs.erase(
      std::remove_if(segs.begin(), segs.end(),
                     [](const mesh::BoundarySegment& x) { return x.side == mesh::Side::JMin; }),
      segs.end());
  auto side = [](int b, int e, mesh::BcType t) {
    mesh::BoundarySegment x;
    x.side = mesh::Side::JMin;
    x.begin = b;
    x.end = e;
    x.type = t;
    x.name = t == mesh::BcType::Wall ? "wall" : "cut";
    return x;
  };
  mesh::BoundarySegment lo = side(0, cut, mesh::BcType::Connection),
                        hi = side(ni - cut, ni, mesh::BcType::Connection);
  lo.donor_block = hi.donor_block = 0;
  lo.donor_side = hi.donor_side = mesh::Side::JMin;
  lo.donor_begin = ni - cut;
  hi.donor_begin = 0;
  lo.reversed = hi.reversed = true;
  segs.push_back(lo);
  segs.push_back(side(cut, ni - cut, mesh::BcType::Wall));
  segs.push_back(hi);
  const Geometry g = build_geometry(grid);
  FlowFields f = make_flow_fields(g);
  TurbulenceFields t = make_turbulence_fields(g);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  std::vector<double> rnd(static_cast<size_t>(8) * (nj + 2 * NG + 1) * (ni + 2 * NG + 1));
  for (double& x : rnd) x = u(rng);
  auto at = [&](int v, int j, int i) {
    return rnd[(static_cast<size_t>(v) * (nj + 2 * NG + 1) + j + NG) * (ni + 2 * NG + 1) + i + NG];
  };
  // lhs: a_j, diagonal, c_j, a_i, c_i (off-diagonals negative, as upwind/diffusion give).
  osprey::testing::set_field4(t.lhs, 5, [&](int, int v, int j, int i) {
    return v == 1 ? 4.0 + at(1, j, i) : -at(v, j, i);
  });
  osprey::testing::set_field4(t.res, 1, [&](int, int, int j, int i) { return at(5, j, i) - 0.5; });
  osprey::testing::set_field4(t.nt, 1, [&](int, int, int j, int i) { return 1.0 + at(6, j, i); });
  Kokkos::deep_copy(f.dt.view(), 0.3);
  SaParams sp;
  sp.negative = true;
  sp.cfl_ratio = 2.0;
  const HostField4 lhs(t.lhs), res(t.res);
  // A copy (on host backends a HostField4 is the device view itself).
  std::vector<double> nt0v(static_cast<size_t>(nj) * ni);
  {
    const HostField4 h(t.nt);
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) nt0v[static_cast<size_t>(j) * ni + i] = h(0, 0, j, i);
  }
  auto nt0 = [&](int j, int i) { return nt0v[static_cast<size_t>(j) * ni + i]; };
  const HostField3 vol(g.vol);
  auto dia = [&](int j, int i) { return vol(0, j, i) / (sp.cfl_ratio * 0.3) + lhs(0, 1, j, i); };
  auto partner = [&](int i) { return i < cut ? ni - 1 - i : (i >= ni - cut ? ni - 1 - i : -1); };
  for (bool adi : {false, true}) {
    osprey::testing::set_field4(t.nt, 1, [&](int, int, int j, int i) {
      return j >= 0 && j < nj && i >= 0 && i < ni ? nt0(j, i) : 1.0;
    });
    sp.adi = adi;
    sa_implicit_update(g, f, t, sp);
    Kokkos::fence();
    const HostField4 nt(t.nt);
    auto x = [&](int j, int i) { return nt(0, 0, j, i) - nt0(j, i); };
    // z = x for the j-line update; z = D^-1 (D + J_i) x for ADI.
    auto z = [&](int j, int i) {
      if (!adi) return x(j, i);
      double r = dia(j, i) * x(j, i);
      if (i > 0) r += lhs(0, 3, j, i) * x(j, i - 1);
      if (i < ni - 1) r += lhs(0, 4, j, i) * x(j, i + 1);
      return r / dia(j, i);
    };
    double worst = 0, scale = 0, across = 0;
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        double r = dia(j, i) * z(j, i) + res(0, 0, j, i);
        if (j > 0) r += lhs(0, 0, j, i) * z(j - 1, i);
        if (j == 0 && partner(i) >= 0) {
          r += lhs(0, 0, j, i) * z(0, partner(i));
          across = std::max(across, std::fabs(lhs(0, 0, j, i) * z(0, partner(i))));
        }
        if (j < nj - 1) r += lhs(0, 2, j, i) * z(j + 1, i);
        worst = std::max(worst, std::fabs(r));
        scale = std::max(scale, std::fabs(res(0, 0, j, i)));
      }
    std::printf("%s: largest equation residual %.2e, residual scale %.2e, cut coupling %.2e\n",
                adi ? "adi" : "j-lines", worst, scale, across);
    EXPECT_LT(worst, 1e-12 * scale) << (adi ? "adi" : "j-lines");
    EXPECT_GT(across, 1e-3 * scale);  // the coupling through the cut is not negligible
  }
}

// Dual time stepping of the SA equation (SPEC §7: BDF2 on vol rho nu~). For a
// rho nu~ linear in time, nt^n = nt - d and nt^(n-1) = nt - 2 d, the BDF2
// term (3 nt - 4 nt^n + nt^(n-1)) vol / (2 dt) and the backward-Euler term
// (nt - nt^n) vol / dt are both vol d / dt exactly, so the residual R* of the
// dual-time update differs from the steady R by vol d / dt up to the round-off
// of the cancelling terms (about 1.5 vol nt / dt each), and the implicit
// diagonal by time_coef vol. Fails if the time term or its source is missing.
TEST(SpalartAllmaras, DualTimeTermOfFieldLinearInTime) {
  osprey::testing::BoxSpec s;
  s.ni = 10;
  s.nj = 8;
  s.distortion = 0.3;
  s.shear = 0.3;
  const Geometry g = build_geometry(osprey::testing::make_box(s));
  FlowFields f = make_flow_fields(g);
  ViscousFields v = make_viscous_fields(g, true);
  TurbulenceFields t = make_turbulence_fields(g);
  const Gas gas;
  set_uniform(g, f.w, gas.cons({1.0, 0.2, -0.1, 1.0 / 1.4}));
  HostField4 xc(g.xc);
  auto nut = [&](int b, int j, int i) {
    return 2e-4 * (1.0 + 0.5 * std::sin(3.0 * xc(b, 0, j, i)) * std::cos(2.0 * xc(b, 1, j, i)));
  };
  auto dnut = [&](int b, int j, int i) { return 3e-5 * (1.0 + xc(b, 0, j, i) * xc(b, 1, j, i)); };
  osprey::testing::set_field4(v.q, 4, [&](int b, int k, int j, int i) {
    return k == 3 ? nut(b, j, i) : (k == 0 ? 0.2 : (k == 1 ? -0.1 : 1.0));
  });
  osprey::testing::set_field4(t.nt, 1, [&](int b, int, int j, int i) { return nut(b, j, i); });
  Kokkos::deep_copy(v.mu_l.view(), 1e-5);
  Kokkos::deep_copy(t.dist.view(), 0.5);
  viscous_node_values(g, v);
  const SaParams sp;
  sa_residual(g, f, v, t, sp);
  const Field4 res0 = make_field4("res0", g.ext, 1), lhs0 = make_field4("lhs0", g.ext, 5);
  Kokkos::deep_copy(res0.view(), t.res.view());
  Kokkos::deep_copy(lhs0.view(), t.lhs.view());
  const Field4 ntn = make_field4("ntn", g.ext, 1), ntnm1 = make_field4("ntnm1", g.ext, 1);
  osprey::testing::set_field4(
      ntn, 1, [&](int b, int, int j, int i) { return nut(b, j, i) - dnut(b, j, i); });
  osprey::testing::set_field4(
      ntnm1, 1, [&](int b, int, int j, int i) { return nut(b, j, i) - 2.0 * dnut(b, j, i); });
  const double dt = 0.37;
  for (bool bdf2 : {true, false}) {
    f.time_coef = bdf2 ? 1.5 / dt : 1.0 / dt;
    bdf_source(g, t.tsrc, ntn, ntnm1, dt, bdf2, 1);
    sa_residual(g, f, v, t, sp);
    Kokkos::fence();
    HostField4 r(t.res), r0(res0), l(t.lhs), l0(lhs0);
    HostField3 vol(g.vol);
    double worst = 0, worst_diag = 0, scale = 0;
    for (int j = 0; j < s.nj; ++j)
      for (int i = 0; i < s.ni; ++i) {
        const double vo = vol(0, j, i);
        worst =
            std::max(worst, std::fabs(r(0, 0, j, i) - r0(0, 0, j, i) - vo * dnut(0, j, i) / dt));
        worst_diag =
            std::max(worst_diag, std::fabs(l(0, 1, j, i) - l0(0, 1, j, i) - f.time_coef * vo) /
                                     std::fabs(l(0, 1, j, i)));
        EXPECT_EQ(l(0, 0, j, i), l0(0, 0, j, i));
        EXPECT_EQ(l(0, 2, j, i), l0(0, 2, j, i));
        scale = std::max(scale, 2.0 * vo * nut(0, j, i) / dt + std::fabs(r0(0, 0, j, i)));
      }
    EXPECT_LT(worst, 16 * std::numeric_limits<double>::epsilon() * scale) << "bdf2 " << bdf2;
    EXPECT_LT(worst_diag, 16 * std::numeric_limits<double>::epsilon()) << "bdf2 " << bdf2;
    std::printf("%s: max |R* - R - vol d/dt| = %.3g (scale %.3g)\n",
                bdf2 ? "BDF2" : "backward Euler", worst, scale);
  }
}

TEST(WallDistance, ExactOnFlatPlateGrid) {
  // Symmetry plane for x < 0, plate from 0 to 2: d = y over the plate and the
  // distance to the leading edge ahead of it.
  mesh::FlatPlateSpec fs;
  fs.cells_upstream = 8;
  fs.cells_plate = 16;
  fs.cells_normal = 12;
  fs.le_spacing = 0.02;
  fs.wall_spacing = 1e-3;
  const Geometry g = build_geometry(mesh::make_flat_plate(fs));
  const Field4 d = make_field4("d", g.ext, 1);
  wall_distance(g, d);
  Kokkos::fence();
  HostField4 dh(d), xc(g.xc);
  for (int j = 0; j < g.ext.nj_h(0); ++j)
    for (int i = 0; i < g.ext.ni_h(0); ++i) {
      const double x = xc(0, 0, j, i), y = xc(0, 1, j, i);
      const double e = x >= 0 ? y : std::hypot(x, y);
      EXPECT_NEAR(dh(0, 0, j, i), e, 1e-14) << i << " " << j;
    }
}

TEST(WallDistance, ExactInCornerOfTwoWalls) {
  // Walls on x = 0 and y = 0 of a distorted box: d = min(x, y).
  osprey::testing::BoxSpec s;
  s.ni = 14;
  s.nj = 9;
  s.distortion = 0.4;
  s.imin = mesh::BcType::Wall;
  s.jmin = mesh::BcType::Wall;
  const Geometry g = build_geometry(osprey::testing::make_box(s));
  const Field4 d = make_field4("d", g.ext, 1);
  wall_distance(g, d);
  Kokkos::fence();
  HostField4 dh(d), xc(g.xc);
  for (int j = 0; j < s.nj; ++j)
    for (int i = 0; i < s.ni; ++i)
      EXPECT_NEAR(dh(0, 0, j, i), std::min(xc(0, 0, j, i), xc(0, 1, j, i)), 1e-14);
}
