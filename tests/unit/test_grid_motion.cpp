// Rigid grid motion and dual time stepping (SPEC §4, §7): the moved metrics
// are those of the moved nodes, the face grid speeds close on every cell of
// every multigrid level (geometric conservation), and a uniform free stream
// stays uniform to round-off on a pitching and heaving grid through BDF2
// real steps with the full FAS multigrid cycle, with RANS-SA too (nu~ has its
// own BDF2 history); the far field is Galilean invariant on a translating grid.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "driver/flow_solver.hpp"
#include "driver/unsteady_run.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField3;
using osprey::testing::HostField4;

namespace {

osprey::testing::BoxSpec box_spec() {
  osprey::testing::BoxSpec s;
  s.ni = 32;
  s.nj = 16;
  s.distortion = 0.3;
  s.shear = 0.25;
  s.seed = 7;
  return s;  // far field on all four sides: a uniform flow is an exact solution
}

structure::RigidGridMotion motion_at(double t) {
  structure::RigidGridMotion m;
  m.pivot_x = 0.4;
  m.pivot_y = 0.3;
  const double w = 2.0;
  m.theta = 0.3 * std::sin(w * t);
  m.theta_dot = 0.3 * w * std::cos(w * t);
  m.dx = 0.05 * std::sin(w * t);
  m.vx = 0.05 * w * std::cos(w * t);
  m.dy = -0.2 * std::sin(w * t + 0.5);
  m.vy = -0.2 * w * std::cos(w * t + 0.5);
  return m;
}

driver::SolverOptions options(int levels) {
  driver::SolverOptions o;
  o.bc.far.fs.mach = 0.6;
  o.bc.far.fs.alpha = 0.1;
  o.bc.far.fs.rho = 1.0;
  o.bc.far.fs.p = 1.0 / 1.4;
  o.bc.gas = o.gas;
  o.mg.levels = levels;
  return o;
}

}  // namespace

TEST(GridMotion, MovedMetricsAreThoseOfTheMovedNodes) {
  const mesh::Grid grid = osprey::testing::make_box(box_spec());
  driver::FlowSolver s(grid, options(1));
  driver::DualTimeFlow flow(s, 0.4, 0.3);
  const structure::RigidGridMotion m = motion_at(0.7);
  flow.move(m);
  Kokkos::fence();
  // The same grid with its nodes moved, metrics computed from scratch.
  mesh::Grid moved = grid;
  auto& b = moved.blocks[0];
  for (int j = 0; j <= 16; ++j)
    for (int i = 0; i <= 32; ++i) {
      auto p = m.position(b.X(i, j), b.Y(i, j));
      b.X(i, j) = p[0];
      b.Y(i, j) = p[1];
    }
  const Geometry ref = build_geometry(moved);
  const Geometry& g = s.geometry();
  HostField4 a(g.si), c(ref.si), aj(g.sj), cj(ref.sj), ax(g.xc), cx(ref.xc), af(g.fcj), cf(ref.fcj);
  double e = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 32; ++i)
      for (int k = 0; k < 2; ++k)
        e = std::max(
            {e, std::abs(a(0, k, j, i) - c(0, k, j, i)), std::abs(aj(0, k, j, i) - cj(0, k, j, i)),
             std::abs(ax(0, k, j, i) - cx(0, k, j, i)), std::abs(af(0, k, j, i) - cf(0, k, j, i))});
  EXPECT_LT(e, 1e-14);
}

// Viscous flow: the auxiliary-cell centroids of the viscous and SA face
// gradients (ViscousFields::xv, ghosts included: mirrored at far-field faces,
// shifted periodic images across the connection) move with the grid on every
// level; left in the reference position, the diamond gradients of stretched
// cells would mix the wall-normal and tangential directions once the grid turns.
TEST(GridMotion, ViscousCentroidsMoveWithTheGrid) {
  osprey::testing::BoxSpec spec = box_spec();
  spec.periodic_i = true;
  const mesh::Grid grid = osprey::testing::make_box(spec);
  driver::SolverOptions o = options(2);
  o.viscous.model = driver::FlowModel::Laminar;
  o.viscous.reynolds = 1e4;
  o.viscous.transport.mu_inf = o.bc.far.fs.mach / o.viscous.reynolds;
  driver::FlowSolver s(grid, o);
  driver::DualTimeFlow flow(s, 0.4, 0.3);
  const structure::RigidGridMotion m = motion_at(0.7);
  flow.move(m);
  Kokkos::fence();
  mesh::Grid moved = grid;
  auto& b = moved.blocks[0];
  for (int j = 0; j <= spec.nj; ++j)
    for (int i = 0; i <= spec.ni; ++i) {
      auto p = m.position(b.X(i, j), b.Y(i, j));
      b.X(i, j) = p[0];
      b.Y(i, j) = p[1];
    }
  Geometry g = build_geometry(moved);
  for (int l = 0; l < s.levels(); ++l) {
    if (l > 0) g = coarsen_geometry(g);
    const ViscousFields ref = make_viscous_fields(g, false);
    HostField4 a(s.viscous_level(l).v.xv), c(ref.xv);
    const int ni = g.ext.ni_h(0), nj = g.ext.nj_h(0);
    double e = 0;
    for (int j = -NG; j < nj + NG; ++j)
      for (int i = -NG; i < ni + NG; ++i)
        for (int k = 0; k < 2; ++k) e = std::max(e, std::abs(a(0, k, j, i) - c(0, k, j, i)));
    EXPECT_LT(e, 1e-14) << "level " << l;
  }
}

TEST(GridMotion, FaceGridSpeedsCloseOnEveryLevel) {
  const mesh::Grid grid = osprey::testing::make_box(box_spec());
  driver::FlowSolver s(grid, options(3));
  driver::DualTimeFlow flow(s, 0.4, 0.3);
  flow.move(motion_at(0.3));
  Kokkos::fence();
  for (int l = 0; l < s.levels(); ++l) {
    const Geometry& g = s.geometry(l);
    HostField3 vi(s.fields(l).vgi), vj(s.fields(l).vgj);
    const int ni = g.ext.ni_h(0), nj = g.ext.nj_h(0);
    double worst = 0, scale = 0;
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const double d = vi(0, j, i + 1) - vi(0, j, i) + vj(0, j + 1, i) - vj(0, j, i);
        worst = std::max(worst, std::abs(d));
        scale = std::max(scale, std::abs(vi(0, j, i)));
      }
    EXPECT_GT(scale, 1e-3) << "level " << l;  // the motion is not trivial
    EXPECT_LT(worst, 1e-15 * (1.0 + scale) * 8) << "level " << l;
  }
}

TEST(GridMotion, FreeStreamStaysUniformOnPitchingHeavingGrid) {
  const mesh::Grid grid = osprey::testing::make_box(box_spec());
  driver::SolverOptions o = options(3);
  driver::FlowSolver s(grid, o);
  driver::DualTimeFlow flow(s, 0.4, 0.3);
  const Cons winf = o.gas.cons(o.bc.far.fs.prim());
  flow.move(motion_at(0.0));
  flow.reset_history();
  const double dt = 0.25;
  double worst = 0;
  for (int n = 1; n <= 6; ++n) {
    flow.begin_step(dt, n > 1);
    flow.move(motion_at(n * dt));
    for (int k = 0; k < 10; ++k) s.iterate();
    flow.end_step();
    Kokkos::fence();
    HostField4 w(s.fields().w);
    const double ref[4] = {winf.r, winf.ru, winf.rv, winf.rE};
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 32; ++i)
        for (int v = 0; v < 4; ++v)
          worst = std::max(worst, std::abs(w(0, v, j, i) - ref[v]) / std::abs(winf.rE));
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("free stream on the moving grid: max |W - W_inf| / rho E_inf = %.3g\n", worst);
}

// RANS-SA on the moving grid: the free stream with uniform rho nu~ = rho nu~_inf
// stays uniform in both (GCL for the SA equation with its own BDF2 history:
// a time term without its source, or without the history, would decay nu~),
// and the SA history is shifted at every real step (nu~^n = nu~ at the end of
// the step, nu~^(n-1) = the previous nu~^n). No walls: d = 1e30, so the SA
// sources vanish with the vorticity.
TEST(GridMotion, RansFreeStreamStaysUniformOnPitchingHeavingGrid) {
  const mesh::Grid grid = osprey::testing::make_box(box_spec());
  driver::SolverOptions o = options(3);
  o.viscous.model = driver::FlowModel::RansSa;
  o.viscous.reynolds = 1e6;
  o.viscous.transport.mu_inf = o.bc.far.fs.mach / o.viscous.reynolds;
  o.viscous.sa.nut_inf = 3.0 * o.viscous.transport.mu_inf;
  driver::FlowSolver s(grid, o);
  driver::DualTimeFlow flow(s, 0.4, 0.3);
  const Cons winf = o.gas.cons(o.bc.far.fs.prim());
  const double ntinf = o.viscous.sa.nut_inf;  // rho_inf = 1
  flow.move(motion_at(0.0));
  flow.reset_history();
  const double dt = 0.25;
  double worst = 0, worst_nt = 0;
  std::vector<double> previous_n;
  for (int n = 1; n <= 6; ++n) {
    flow.begin_step(dt, n > 1);
    flow.move(motion_at(n * dt));
    for (int k = 0; k < 10; ++k) s.iterate();
    flow.end_step();
    Kokkos::fence();
    HostField4 w(s.fields().w), nt(s.viscous_level().t.nt), ntn(flow.sa_n()), ntm(flow.sa_nm1());
    const double ref[4] = {winf.r, winf.ru, winf.rv, winf.rE};
    std::vector<double> now_n;
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 32; ++i) {
        for (int v = 0; v < 4; ++v)
          worst = std::max(worst, std::abs(w(0, v, j, i) - ref[v]) / std::abs(winf.rE));
        worst_nt = std::max(worst_nt, std::abs(nt(0, 0, j, i) - ntinf) / ntinf);
        ASSERT_EQ(ntn(0, 0, j, i), nt(0, 0, j, i));
        if (!previous_n.empty()) {
          ASSERT_EQ(ntm(0, 0, j, i), previous_n[now_n.size()]);
        }
        now_n.push_back(ntn(0, 0, j, i));
      }
    previous_n = now_n;
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_nt, 1e-12);
  std::printf(
      "RANS free stream on the moving grid: max |W - W_inf| / rho E_inf = %.3g, "
      "max |nu~ - nu~_inf| / nu~_inf = %.3g\n",
      worst, worst_nt);
}

// Far field on a moving grid (SPEC §4, boundary.cpp): Galilean invariance.
// Problem A: free stream u_inf, grid at rest, an interior state W_A. Problem B:
// the same flow seen from the body's frame turned around: fluid at rest at
// infinity, grid translating at -u_inf, interior W_A with u_inf subtracted.
// The relative velocities (u - u_g) of the two problems are the same, so the
// characteristic ghost states must be those of A with u_inf subtracted
// (density and pressure equal) and the SA ghosts equal: to round-off, for a
// subsonic and a supersonic free stream. With the absolute normal velocity in
// the decisions and invariants, B's ghosts differ at O(1).
TEST(GridMotion, FarFieldIsGalileanInvariant) {
  osprey::testing::BoxSpec spec = box_spec();
  const mesh::Grid grid = osprey::testing::make_box(spec);
  for (double mach : {0.5, 1.6}) {
    const Geometry ga = build_geometry(grid), gb = build_geometry(grid);
    FlowFields fa = make_flow_fields(ga), fb = make_flow_fields(gb);
    TurbulenceFields ta = make_turbulence_fields(ga), tb = make_turbulence_fields(gb);
    BoundaryParams pa, pb;
    pa.far.fs.mach = mach;
    pa.far.fs.alpha = 0.1;
    pb.far.fs.mach = 0.0;
    const double ux = pa.far.fs.u(), uy = pa.far.fs.v();
    // B's grid translates at -u_inf (pivot at the origin: the nodes stay put exactly).
    const ReferenceGeometry ref = capture_reference(gb, 0.0, 0.0);
    RigidMotion m;
    m.vx = -ux;
    m.vy = -uy;
    apply_rigid_motion(gb, fb, ref, m);
    // Interior: the free stream with a smooth perturbation of every variable,
    // large enough (0.3 M in velocity) to reverse the normal velocity at some
    // far-field faces.
    const Gas gas;
    HostField4 xc(ga.xc);
    auto prim = [&](int b, int j, int i) {
      const double x = xc(b, 0, j, i), y = xc(b, 1, j, i);
      return Prim{1.0 + 0.1 * std::sin(2.0 * x + y), ux + 0.3 * mach * std::cos(3.0 * y - x),
                  uy + 0.3 * mach * std::sin(x * y + 1.0),
                  (1.0 + 0.2 * std::cos(x - 2.0 * y)) / 1.4};
    };
    auto cons = [&](const Prim& q, int v) {
      const Cons c = gas.cons(q);
      return v == 0 ? c.r : (v == 1 ? c.ru : (v == 2 ? c.rv : c.rE));
    };
    osprey::testing::set_field4(fa.w, 4,
                                [&](int b, int v, int j, int i) { return cons(prim(b, j, i), v); });
    osprey::testing::set_field4(fb.w, 4, [&](int b, int v, int j, int i) {
      Prim q = prim(b, j, i);
      q.u -= ux;
      q.v -= uy;
      return cons(q, v);
    });
    auto nut = [&](int b, int, int j, int i) { return 1e-4 * (2.0 + std::sin(xc(b, 0, j, i))); };
    osprey::testing::set_field4(ta.nt, 1, nut);
    osprey::testing::set_field4(tb.nt, 1, nut);
    SaParams sp;
    sp.nut_inf = 3e-5;
    apply_boundary_conditions(ga, fa, pa);
    apply_boundary_conditions(gb, fb, pb);
    sa_boundary_conditions(ga, fa, ta, sp);
    sa_boundary_conditions(gb, fb, tb, sp);
    Kokkos::fence();
    HostField4 wa(fa.w), wb(fb.w), na(ta.nt), nb(tb.nt);
    double worst = 0, worst_nt = 0;
    int sa_inflow = 0, sa_outflow = 0;
    auto compare = [&](int j, int i) {
      const Prim qa = gas.prim(load(wa, 0, j, i)), qb = gas.prim(load(wb, 0, j, i));
      worst = std::max({worst, std::abs(qa.rho - qb.rho), std::abs(qa.u - (qb.u + ux)),
                        std::abs(qa.v - (qb.v + uy)), std::abs(qa.p - qb.p)});
      worst_nt = std::max(worst_nt, std::abs(na(0, 0, j, i) - nb(0, 0, j, i)) / 1e-4);
      (std::abs(na(0, 0, j, i) / qa.rho - sp.nut_inf) < 1e-15 ? sa_inflow : sa_outflow)++;
    };
    for (int l = 0; l < NG; ++l) {
      for (int j = 0; j < spec.nj; ++j) compare(j, -1 - l), compare(j, spec.ni + l);
      for (int i = 0; i < spec.ni; ++i) compare(-1 - l, i), compare(spec.nj + l, i);
    }
    EXPECT_GT(sa_inflow, 0);
    EXPECT_GT(sa_outflow, 0);
    // O(1) values (M, rho, p of order 1): a few ulps per operation of the
    // Riemann-invariant algebra; the absolute form misses by O(M).
    EXPECT_LT(worst, 1e-14) << "M " << mach;
    EXPECT_LT(worst_nt, 1e-14) << "M " << mach;
    std::printf(
        "M %.1f: far-field ghosts, moving frame against fixed: max difference %.3g, "
        "nu~ %.3g (%d SA inflow, %d outflow ghosts)\n",
        mach, worst, worst_nt, sa_inflow, sa_outflow);
  }
}
