// Implicit residual smoothing: the smoothed field satisfies the tridiagonal
// equations along i and then j exactly (SPEC §6).
#include <gtest/gtest.h>

#include <cmath>

#include "kernels/flow_fields.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField4;

TEST(Smoothing, ConstantCoefficientSolvesTheLineSystems) {
  osprey::testing::BoxSpec s;
  s.ni = 12;
  s.nj = 6;
  Geometry g = build_geometry(osprey::testing::make_box(s));
  FlowFields f = make_flow_fields(g);
  auto r0 = [](int v, int j, int i) { return std::sin(1.3 * i + 0.7 * j + v) + 0.1 * v; };
  osprey::testing::set_field4(f.res, NVAR, [&](int, int v, int j, int i) { return r0(v, j, i); });
  SmoothingParams sp;
  sp.mode = Smoothing::Constant;
  sp.eps = 0.7;
  sp.time_step_scaled = false;  // the tridiagonal algebra alone
  smooth_residual(g, f, sp);
  Kokkos::fence();
  HostField4 r(f.res);
  const double e = sp.eps;
  // Undo the j solve, then the i solve: L_i (L_j x) = r0 with Neumann ends.
  auto Lj = [&](int v, int j, int i) {
    const double lo = j > 0 ? e : 0.0, up = j < 5 ? e : 0.0;
    return (1 + lo + up) * r(0, v, j, i) - (j > 0 ? e * r(0, v, j - 1, i) : 0.0) -
           (j < 5 ? e * r(0, v, j + 1, i) : 0.0);
  };
  double worst = 0;
  for (int v = 0; v < NVAR; ++v)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 12; ++i) {
        const double lo = i > 0 ? e : 0.0, up = i < 11 ? e : 0.0;
        const double li = (1 + lo + up) * Lj(v, j, i) - (i > 0 ? e * Lj(v, j, i - 1) : 0.0) -
                          (i < 11 ? e * Lj(v, j, i + 1) : 0.0);
        worst = std::max(worst, std::fabs(li - r0(v, j, i)));
      }
  EXPECT_LT(worst, 1e-13);
}
