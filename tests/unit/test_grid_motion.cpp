// Rigid grid motion and dual time stepping (SPEC §4, §7): the moved metrics
// are those of the moved nodes, the face grid speeds close on every cell of
// every multigrid level (geometric conservation), and a uniform free stream
// stays uniform to round-off on a pitching and heaving grid through BDF2
// real steps with the full FAS multigrid cycle.
#include <gtest/gtest.h>

#include <cmath>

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
