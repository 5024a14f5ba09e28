// Free-stream preservation, hand-computed JST stencils and boundary states.
#include <gtest/gtest.h>

#include <cmath>

#include "kernels/flow_fields.hpp"
#include "kernels/reductions.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField3;
using osprey::testing::HostField4;

namespace {

struct FlowCase {
  Geometry g;
  FlowFields f;
  BoundaryParams bp;
  Gas gas;
  explicit FlowCase(const mesh::Grid& grid, double mach = 0.7, double alpha_deg = 3.0) {
    g = build_geometry(grid);
    f = make_flow_fields(g);
    bp.far.fs.mach = mach;
    bp.far.fs.alpha = alpha_deg * M_PI / 180.0;
    bp.gas = gas;
  }
  void set_uniform(const Prim& q) {
    const Cons c = gas.cons(q);
    const Field4 w = f.w;
    for_each_cell(
        "t_uniform", g.ext, Region::CellsGhosts,
        KOKKOS_LAMBDA(int b, int j, int i) { store(w, b, j, i, c); });
  }
  // Full residual R_c - R_d (dissipation at every face, beta = 1).
  void residual(bool bcs = true) {
    if (bcs) apply_boundary_conditions(g, f, bp);
    compute_cell_aux(g, f, gas);
    DissipationParams dp;
    dissipation_fluxes(g, f, dp, gas);
    convective_fluxes(g, f, gas);
    wall_fluxes(g, f, bp);
    assemble_residual(g, f, true, 1.0);
    stage_residual(g, f);
    Kokkos::fence();
  }
  double max_abs_residual() {
    HostField4 r(f.res);
    double m = 0;
    for (int b = 0; b < g.ext.nb; ++b)
      for (int v = 0; v < NVAR; ++v)
        for (int j = 0; j < g.ext.nj_h(b); ++j)
          for (int i = 0; i < g.ext.ni_h(b); ++i) m = std::max(m, std::fabs(r(b, v, j, i)));
    return m;
  }
};

}  // namespace

TEST(Residual, FreeStreamPreservedOnRandomlyDistortedGrid) {
  osprey::testing::BoxSpec s;
  s.ni = 32;
  s.nj = 32;
  s.distortion = 0.45;
  s.shear = 0.5;
  FlowCase t(osprey::testing::make_box(s), 0.8, 2.5);
  t.set_uniform(t.bp.far.fs.prim());
  t.residual();
  // Fluxes are O(|S|) ~ 0.05; an exactly closed cell leaves round-off only.
  EXPECT_LT(t.max_abs_residual(), 1e-12);
}

TEST(Residual, FreeStreamPreservedAcrossPeriodicConnection) {
  osprey::testing::BoxSpec s;
  s.ni = 16;
  s.nj = 16;
  s.distortion = 0.3;
  s.periodic_i = true;
  FlowCase t(osprey::testing::make_box(s), 0.5, 0.0);
  t.set_uniform(t.bp.far.fs.prim());
  t.residual();
  EXPECT_LT(t.max_abs_residual(), 1e-12);
}

TEST(Residual, PressureSwitchMatchesHandComputation) {
  // p = 1, 2, 4: |4 - 4 + 1| / (0.5 (2 + 1) + 0.5 (4 + 4 + 1)) = 1 / 6.
  EXPECT_DOUBLE_EQ(pressure_switch(1.0, 2.0, 4.0), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(pressure_switch(3.0, 3.0, 3.0), 0.0);
  // A jump is bounded: the switch never exceeds 1 for positive pressures.
  EXPECT_LE(pressure_switch(1e-3, 1.0, 1e3), 1.0);
  JstCoefficients c;
  Real e2, e4;
  c.eps(0.001, 0.004, e2, e4);
  EXPECT_DOUBLE_EQ(e2, 0.004);
  EXPECT_DOUBLE_EQ(e4, 1.0 / 32.0 - 2.0 * 0.004);
  c.eps(0.9, 0.1, e2, e4);
  EXPECT_DOUBLE_EQ(e2, 0.5);  // capped by alpha_1
  EXPECT_DOUBLE_EQ(e4, 0.0);
  // D = eps2 (w1 - w0) - eps4 (w2 - 3 w1 + 3 w0 - wm) for w = 0, 1, 4, 9.
  EXPECT_DOUBLE_EQ(jst_difference(0.1, 0.01, 0.0, 1.0, 4.0, 9.0),
                   0.1 * 3.0 - 0.01 * (9 - 12 + 3 - 0));
}

TEST(Residual, ConvectiveFluxMatchesHandComputation) {
  Gas gas;
  const Prim q{1.2, 0.3, -0.1, 0.9};
  const Cons w = gas.cons(q);
  const Real sx = 0.6, sy = 0.8, vg = 0.05;
  const Cons F = convective_flux(gas, w, sx, sy, vg);
  const Real vr = 0.3 * 0.6 - 0.1 * 0.8 - vg;
  const Real E = 0.9 / 0.4 / 1.2 + 0.5 * (0.09 + 0.01);
  EXPECT_NEAR(F.r, 1.2 * vr, 1e-15);
  EXPECT_NEAR(F.ru, 1.2 * 0.3 * vr + 0.9 * sx, 1e-15);
  EXPECT_NEAR(F.rv, -1.2 * 0.1 * vr + 0.9 * sy, 1e-15);
  EXPECT_NEAR(F.rE, 1.2 * E * vr + 0.9 * (vr + vg), 1e-14);
}

TEST(Residual, DissipationFluxMatchesStencilAtOneFace) {
  osprey::testing::BoxSpec s;
  s.ni = 8;
  s.nj = 4;
  s.lx = 8;
  s.ly = 4;
  FlowCase t(osprey::testing::make_box(s));
  // Density varies along i (p follows): rho_i = 1 + 0.1 i^2, u = 0.2, v = 0, p = rho / gamma.
  osprey::testing::set_field4(t.f.w, NVAR, [&](int, int v, int, int i) {
    const Prim q{1.0 + 0.1 * i * i, 0.2, 0.0, (1.0 + 0.1 * i * i) / 1.4};
    const Cons c = t.gas.cons(q);
    return v == 0 ? c.r : v == 1 ? c.ru : v == 2 ? c.rv : c.rE;
  });
  compute_cell_aux(t.g, t.f, t.gas);
  DissipationParams dp;
  dp.enthalpy = false;
  dissipation_fluxes(t.g, t.f, dp, t.gas);
  Kokkos::fence();
  HostField4 di(t.f.di);
  HostField3 p(t.f.p), li(t.f.lam_i), lj(t.f.lam_j);
  const int j = 1, i = 4;  // face between cells 3 and 4
  auto rho = [](int k) { return 1.0 + 0.1 * k * k; };
  const double gg = std::max(pressure_switch(p(0, j, i - 2), p(0, j, i - 1), p(0, j, i)),
                             pressure_switch(p(0, j, i - 1), p(0, j, i), p(0, j, i + 1)));
  const double e2 = std::min(0.5, gg), e4 = std::max(0.0, 1.0 / 32 - 2 * e2);
  const double lam = 0.5 * (li(0, j, i - 1) + lj(0, j, i - 1) + li(0, j, i) + lj(0, j, i));
  // Unit cells: lambda_I = |u| + a, lambda_J = a with a = 1 (p = rho / gamma).
  EXPECT_NEAR(li(0, j, 3), 0.2 + 1.0, 1e-14);
  EXPECT_NEAR(lj(0, j, 3), 1.0, 1e-14);
  const double expect =
      lam * (e2 * (rho(4) - rho(3)) - e4 * (rho(5) - 3 * rho(4) + 3 * rho(3) - rho(2)));
  EXPECT_NEAR(di(0, 0, j, i), expect, 1e-14);
}

TEST(Boundary, SlipWallMirrorsNormalVelocityAndCarriesNoMass) {
  osprey::testing::BoxSpec s;
  s.ni = 8;
  s.nj = 8;
  s.jmin = mesh::BcType::Wall;
  s.shear = 0.4;  // wall along x, grid lines slanted
  FlowCase t(osprey::testing::make_box(s));
  t.set_uniform({1.0, 0.5, 0.2, 1.0 / 1.4});
  t.residual();
  HostField4 w(t.f.w), fj(t.f.fj);
  for (int i = 0; i < 8; ++i) {
    // Normal (y) momentum reversed, tangential kept, density and energy equal.
    EXPECT_DOUBLE_EQ(w(0, 0, -1, i), w(0, 0, 0, i));
    EXPECT_NEAR(w(0, 2, -1, i), -w(0, 2, 0, i), 1e-15);
    EXPECT_NEAR(w(0, 1, -1, i), w(0, 1, 0, i), 1e-15);
    EXPECT_NEAR(w(0, 3, -1, i), w(0, 3, 0, i), 1e-15);
    EXPECT_EQ(fj(0, 0, 0, i), 0.0);  // no mass through the wall face
  }
}

TEST(Boundary, FarFieldKeepsFreeStreamAndConnectionsCopyDonors) {
  osprey::testing::BoxSpec s;
  s.ni = 8;
  s.nj = 6;
  s.periodic_i = true;
  FlowCase t(osprey::testing::make_box(s), 0.6, 4.0);
  t.set_uniform(t.bp.far.fs.prim());
  // A distinct interior so the periodic copy is visible.
  osprey::testing::set_field4(t.f.w, NVAR, [&](int, int v, int j, int i) {
    return 1.0 + 0.01 * v + 0.001 * i + 0.0001 * j;
  });
  apply_boundary_conditions(t.g, t.f, t.bp);
  Kokkos::fence();
  HostField4 w(t.f.w);
  for (int j = 0; j < 6; ++j)
    for (int v = 0; v < NVAR; ++v) {
      EXPECT_DOUBLE_EQ(w(0, v, j, -1), w(0, v, j, 7));
      EXPECT_DOUBLE_EQ(w(0, v, j, -2), w(0, v, j, 6));
      EXPECT_DOUBLE_EQ(w(0, v, j, 8), w(0, v, j, 0));
    }
  // Far field with a free-stream interior returns the free stream (subsonic in- and outflow).
  t.set_uniform(t.bp.far.fs.prim());
  apply_boundary_conditions(t.g, t.f, t.bp);
  Kokkos::fence();
  HostField4 w2(t.f.w);
  const Cons c = t.gas.cons(t.bp.far.fs.prim());
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(w2(0, 0, -1, i), c.r, 1e-14);
    EXPECT_NEAR(w2(0, 1, 6, i), c.ru, 1e-14);
    EXPECT_NEAR(w2(0, 3, 7, i), c.rE, 1e-14);
  }
}

// The fault locator names the first non-physical cell in (block, j, i) order
// and counts all of them: one cell of thousands says the level broke as a
// whole, not that the fault began there.
TEST(Reductions, BadCellIsTheFirstInOrderAndAllAreCounted) {
  osprey::testing::BoxSpec s;
  s.ni = 12;
  s.nj = 8;
  FlowCase t(osprey::testing::make_box(s));
  const Cons c = t.gas.cons(t.bp.far.fs.prim());
  const double nan = std::nan("");
  // Negative density at (i 9, j 5), NaN momentum at (2, 6), negative pressure
  // at (7, 1) (the first in order), a NaN in a ghost (-1, 0) (not counted).
  osprey::testing::set_field4(t.f.w, NVAR, [&](int, int v, int j, int i) {
    const Real w[4] = {c.r, c.ru, c.rv, c.rE};
    if (i == 9 && j == 5 && v == 0) return -w[0];
    if (i == 2 && j == 6 && v == 1) return nan;
    if (i == 7 && j == 1 && v == 3) return 0.1 * w[3];
    if (i == -1 && j == 0) return nan;
    return w[v];
  });
  const BadCell b = find_bad_cell(t.g, t.f, t.gas);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.block, 0);
  EXPECT_EQ(b.j, 1);
  EXPECT_EQ(b.i, 7);
  EXPECT_LT(b.p, 0.0);
  EXPECT_EQ(b.count, 3);
  EXPECT_EQ(b.cells, 12 * 8);
}
