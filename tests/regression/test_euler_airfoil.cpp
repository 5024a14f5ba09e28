// Euler regression on the NACA 0012 (SPEC §11; issue acceptance):
//  * M 0.8, alpha 1.25 on 256 x 64 with 4-level W-cycles: C_l and C_d in the
//    band of published Euler results (AGARD AR-211, Vassberg & Jameson 2010),
//    at least 10 orders of residual drop;
//  * M 0.5: the spurious drag of shock-free flow (exact value 0) is below 5e-4
//    and converges at an observed order of 1.5 or better on three nested grids;
//  * multigrid does not change the converged answer.
#include <gtest/gtest.h>

#include <cmath>

#include "support/case_runner.hpp"

using osprey::testing::run_case;

TEST(EulerNaca0012, TransonicInThePublishedBand) {
  const auto r = run_case("naca0012_euler_m080_a125.toml");
  EXPECT_EQ(r.cells, 256 * 64);
  EXPECT_EQ(r.levels, 4);
  EXPECT_GE(r.run.drop, 10.0) << "cycles " << r.run.iterations;
  EXPECT_GE(r.run.co.cl, 0.340);
  EXPECT_LE(r.run.co.cl, 0.365);
  EXPECT_GE(r.run.co.cd, 0.0215);
  EXPECT_LE(r.run.co.cd, 0.0240);
  RecordProperty("cl", std::to_string(r.run.co.cl));
  RecordProperty("cd", std::to_string(r.run.co.cd));
  RecordProperty("cycles", std::to_string(r.run.iterations));
}

TEST(EulerNaca0012, SubsonicSpuriousDragConvergesAtSecondOrder) {
  // Nested grids: every cell count halves, the far field and clustering stay.
  const char* grids[3][4] = {
      {"grid.cells_airfoil=48", "grid.cells_wake=8", "grid.cells_normal=16", "64x16"},
      {"grid.cells_airfoil=96", "grid.cells_wake=16", "grid.cells_normal=32", "128x32"},
      {"grid.cells_airfoil=192", "grid.cells_wake=32", "grid.cells_normal=64", "256x64"}};
  double cd[3];
  for (int k = 0; k < 3; ++k) {
    const auto r = run_case("naca0012_euler_m050_a125.toml",
                            {grids[k][0], grids[k][1], grids[k][2], "run.residual_drop=10"});
    ASSERT_GE(r.run.drop, 10.0) << grids[k][3];
    cd[k] = r.run.co.cd;
    std::printf("M 0.5 spurious drag on %s: %.4e (%ld cycles)\n", grids[k][3], cd[k],
                r.run.iterations);
  }
  EXPECT_LT(std::fabs(cd[2]), 5e-4);
  EXPECT_LT(std::fabs(cd[1]), std::fabs(cd[0]));
  EXPECT_LT(std::fabs(cd[2]), std::fabs(cd[1]));
  // Exact drag is zero, so the observed order is log2 of successive ratios.
  const double p1 = std::log2(std::fabs(cd[0] / cd[1])), p2 = std::log2(std::fabs(cd[1] / cd[2]));
  std::printf("observed orders: %.3f, %.3f\n", p1, p2);
  EXPECT_GE(p1, 1.5);
  EXPECT_GE(p2, 1.5);
}

TEST(EulerNaca0012, MultigridDoesNotChangeTheAnswer) {
  // A small subsonic case converged to round-off with 1, 2 and 4 levels: the
  // discrete solution is the same, so C_l and C_d agree to 1e-9.
  const std::vector<std::string> g = {"grid.cells_airfoil=48",    "grid.cells_wake=8",
                                      "grid.cells_normal=32",     "run.residual_drop=12.5",
                                      "run.max_iterations=20000", "numerics.farfield_vortex=false"};
  double cl[3], cd[3];
  const int levels[3] = {1, 2, 4};
  for (int k = 0; k < 3; ++k) {
    auto s = g;
    s.push_back("multigrid.levels=" + std::to_string(levels[k]));
    const auto r = run_case("naca0012_euler_m050_a125.toml", s);
    ASSERT_TRUE(r.run.converged) << levels[k] << " levels: drop " << r.run.drop;
    cl[k] = r.run.co.cl;
    cd[k] = r.run.co.cd;
    std::printf("%d level(s): %ld cycles, cl %.12f cd %.12e\n", levels[k], r.run.iterations, cl[k],
                cd[k]);
  }
  for (int k = 1; k < 3; ++k) {
    EXPECT_NEAR(cl[k], cl[0], 1e-9);
    EXPECT_NEAR(cd[k], cd[0], 1e-9);
  }
}

TEST(EulerNaca0012, LusgsConvergesToTheRungeKuttaSolution) {
  // LU-SGS only changes the path to R = 0 (docs/lusgs.md): the same small
  // subsonic case converged to round-off by single-grid LU-SGS and by 2-level
  // Runge-Kutta gives the same C_l and C_d to 1e-9. First-cell wall pressure,
  // with which LU-SGS is stable at its default CFL 1000 on this coarse grid.
  const std::vector<std::string> g = {
      "grid.cells_airfoil=48",          "grid.cells_wake=8",
      "grid.cells_normal=32",           "run.residual_drop=12.5",
      "run.max_iterations=20000",       "numerics.farfield_vortex=false",
      "numerics.wall_pressure=constant"};
  auto rk = g, lu = g;
  rk.push_back("multigrid.levels=2");
  lu.push_back("multigrid.levels=1");
  lu.push_back("numerics.smoother=lusgs");
  const auto a = run_case("naca0012_euler_m050_a125.toml", rk);
  const auto b = run_case("naca0012_euler_m050_a125.toml", lu);
  ASSERT_TRUE(a.run.converged) << "RK drop " << a.run.drop;
  ASSERT_TRUE(b.run.converged) << "LU-SGS drop " << b.run.drop;
  std::printf("RK 2 levels: %ld cycles; LU-SGS 1 level: %ld steps; cl %.12f / %.12f\n",
              a.run.iterations, b.run.iterations, a.run.co.cl, b.run.co.cl);
  EXPECT_NEAR(b.run.co.cl, a.run.co.cl, 1e-9);
  EXPECT_NEAR(b.run.co.cd, a.run.co.cd, 1e-9);
}

TEST(EulerNaca0012, LineImplicitLusgsConvergesToTheSameSolution) {
  // The line-implicit variant (docs/lusgs.md, "Line-implicit") changes only
  // the operator: the same case as above, single grid, on the C-grid whose
  // wake-cut columns it solves as joined lines and whose wall rows carry the
  // linearised wall flux. Scalar dissipation: the RK solution to 1e-9 in C_l
  // and C_d; matrix dissipation (the |A| blocks of the j couplings): that of
  // the plain LU-SGS smoother (RK needs some 4600 cycles there).
  const std::vector<std::string> g = {"grid.cells_airfoil=48",
                                      "grid.cells_wake=8",
                                      "grid.cells_normal=32",
                                      "run.residual_drop=12.5",
                                      "run.max_iterations=20000",
                                      "numerics.farfield_vortex=false",
                                      "numerics.wall_pressure=constant",
                                      "multigrid.levels=1"};
  for (const char* diss : {"scalar", "matrix"}) {
    const bool matrix = std::string(diss) == "matrix";
    auto ref = g, li = g;
    ref.push_back(std::string("numerics.dissipation_type=") + diss);
    li.push_back(std::string("numerics.dissipation_type=") + diss);
    if (matrix)
      ref.push_back("numerics.smoother=lusgs");
    else
      ref.back() = "multigrid.levels=2", ref.push_back("numerics.dissipation_type=scalar");
    li.push_back("numerics.smoother=lusgs-lines");
    const auto a = run_case("naca0012_euler_m050_a125.toml", ref);
    const auto b = run_case("naca0012_euler_m050_a125.toml", li);
    ASSERT_TRUE(a.run.converged) << diss << ": reference drop " << a.run.drop;
    ASSERT_TRUE(b.run.converged) << diss << ": line-implicit drop " << b.run.drop;
    std::printf("%s: %s %ld cycles; line-implicit 1 level: %ld steps; cl %.12f / %.12f\n", diss,
                matrix ? "LU-SGS 1 level" : "RK 2 levels", a.run.iterations, b.run.iterations,
                a.run.co.cl, b.run.co.cl);
    EXPECT_NEAR(b.run.co.cl, a.run.co.cl, 1e-9) << diss;
    EXPECT_NEAR(b.run.co.cd, a.run.co.cd, 1e-9) << diss;
  }
}
