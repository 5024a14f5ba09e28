// Laminar flat plate at zero pressure gradient (inputs/flatplate_laminar.toml:
// M 0.2, Re 1e5 per unit length, adiabatic wall) against the Blasius
// similarity solution (Schlichting & Gersten, Boundary-Layer Theory, 8th ed.,
// §7.2): C_f sqrt(Re_x) = 0.664, delta* sqrt(Re_x) / x = 1.7208,
// theta sqrt(Re_x) / x = 0.664.
//
// Tolerances. The requirement is 2 % on C_f over the plate; the
// departures from Blasius that are not discretisation error are well below
// it: on an adiabatic wall at M 0.2 the wall temperature is 1 + r (gamma -
// 1)/2 M^2 = 1.007 times the edge value, and the Chapman-Rubesin factor rho mu
// / (rho_e mu_e) by whose square root it changes C_f sqrt(Re_x) is within
// 0.2 % of 1; the displacement flow gives the outer stream a favourable
// gradient, |cp| < 0.003 (Falkner-Skan beta < 0.005, +0.5 % on C_f). delta*
// is held to the same 2 %. theta gets 3 %: surface.csv integrates the profile
// only up to the first cell with U >= 0.99 U_e, which for the Blasius profile
// leaves out about 0.6 % of theta (0.25 % of delta*), and at M 0.2 the density
// in the integrand, lower near the adiabatic wall, takes about 0.5 % more.
// Near the leading edge (x < 0.05: Re_x < 5000, a few cells of boundary layer
// along x) the similarity solution does not hold, and the plate runs on to
// x = 1.25 past the tested range because the outflow condition bends the
// profiles in the last cells (+1 % on C_f there).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/config.hpp"
#include "driver/case_options.hpp"
#include "driver/steady_run.hpp"
#include "driver/viscous_outputs.hpp"
#include "kernels/reductions.hpp"
#include "mesh/grid_options.hpp"
#include "support/case_runner.hpp"

using namespace osprey;

namespace {

struct PlateResult {
  driver::SteadyResult run;
  std::vector<double> x, cf, dstar, theta;
  double reynolds = 0;
};

PlateResult run_plate(const std::vector<std::string>& sets) {
  Schema schema;
  driver::declare_case_options(schema);
  const Config cfg =
      Config::load(schema, osprey::testing::input_path("flatplate_laminar.toml"), sets);
  driver::FlowSolver solver(mesh::build_grid(cfg), driver::solver_options(cfg));
  const driver::RunControl rc = driver::run_control(cfg);
  PlateResult r;
  r.run = driver::run_steady(solver, rc.max_iterations, rc.target_drop);
  r.reynolds = cfg.real("flow.reynolds");
  const driver::ViscousSurface vs = driver::viscous_surface(solver);
  const WallFaceData wd = wall_face_data(solver.geometry(), solver.fields(), solver.options().bc);
  for (std::size_t k = 0; k < wd.x.size(); ++k) {
    r.x.push_back(wd.x[k]);
    r.cf.push_back(vs.cf[k]);
    r.dstar.push_back(vs.dstar[k]);
    r.theta.push_back(vs.theta[k]);
  }
  return r;
}

}  // namespace

TEST(FlatPlate, LaminarSkinFrictionAndIntegralThicknessesMatchBlasius) {
  const PlateResult r = run_plate({});
  EXPECT_TRUE(r.run.converged) << "residual drop " << r.run.drop << " in " << r.run.iterations;
  const double x_lo = 0.05, x_hi = 1.0;
  int n = 0;
  for (std::size_t k = 0; k < r.x.size(); ++k) {
    const double x = r.x[k];
    if (x < x_lo || x > x_hi) continue;
    ++n;
    const double s = std::sqrt(r.reynolds * x);
    EXPECT_NEAR(r.cf[k] * s / 0.664, 1.0, 0.02) << "C_f at x = " << x;
    EXPECT_NEAR(r.dstar[k] * s / x / 1.7208, 1.0, 0.02) << "delta* at x = " << x;
    EXPECT_NEAR(r.theta[k] * s / x / 0.664, 1.0, 0.03) << "theta at x = " << x;
  }
  EXPECT_GT(n, 20);
  // No pressure drag on a flat plate: the wall pressure acts normal to the
  // drag direction.
  EXPECT_NEAR(r.run.co.cd_pressure, 0.0, 1e-12);
}

namespace {

// A steady run of the laminar plate to `drop` orders, with the C_d of the
// state when the residual first passed drop - 1 (the convergence estimate).
struct ConvergedDrag {
  driver::SteadyResult run;
  double cd_one_order_before = 0;
};

ConvergedDrag converge_plate(const std::vector<std::string>& sets, double drop) {
  Schema schema;
  driver::declare_case_options(schema);
  const Config cfg =
      Config::load(schema, osprey::testing::input_path("flatplate_laminar.toml"), sets);
  driver::FlowSolver solver(mesh::build_grid(cfg), driver::solver_options(cfg));
  driver::SteadyIterator it(solver);
  ConvergedDrag r;
  bool seen = false;
  r.run = driver::converge(it, 20000, drop,
                           [&](const driver::SteadyIterator::Step& st, driver::SteadyIterator& s) {
                             if (!seen && st.drop >= drop - 1.0) {
                               seen = true;
                               r.cd_one_order_before = s.coefficients().cd;
                             }
                             return driver::SteadyAction::Continue;
                           });
  return r;
}

// The plate of the smoother tests below converged to `drop` orders by RK
// (once, shared) and by `smoother`; both must reach the same discrete
// solution. The tolerance comes from the runs' own convergence: with linear
// convergence the C_d error left at `drop` orders is about a tenth of its
// change over the last order, so 10 times the sum of the two changes bounds
// the difference of two correct runs; a wrong fixed point (a viscous term in
// R that the operator altered, a smoother that stalls) is far outside it.
void expect_rk_solution(const std::string& smoother) {
  const std::vector<std::string> g = {"grid.plate_cells=48", "grid.plate_cells_upstream=16",
                                      "grid.cells_normal=32", "grid.levels=2",
                                      "multigrid.levels=2"};
  const double drop = 7.0;
  static const ConvergedDrag a = converge_plate(g, drop);
  auto other = g;
  other.push_back("numerics.smoother=" + smoother);
  const ConvergedDrag b = converge_plate(other, drop);
  ASSERT_TRUE(a.run.converged) << "RK drop " << a.run.drop;
  ASSERT_TRUE(b.run.converged) << smoother << " drop " << b.run.drop;
  const double tol = 10.0 * (std::fabs(a.run.co.cd - a.cd_one_order_before) +
                             std::fabs(b.run.co.cd - b.cd_one_order_before));
  std::printf("RK %ld cycles, %s %ld cycles: cd %.12e / %.12e, tolerance %.3e\n", a.run.iterations,
              smoother.c_str(), b.run.iterations, a.run.co.cd, b.run.co.cd, tol);
  EXPECT_GT(a.run.co.cd, 0.0);
  EXPECT_NEAR(b.run.co.cd, a.run.co.cd, tol);
  // The tolerance is a convergence error, far below the answer itself (about
  // 1e-4 of C_d: RK's C_d still moves 5e-8 over its last order; measured
  // difference 8e-10 for LU-SGS, 1.7e-9 for the line-implicit variant).
  EXPECT_LT(tol, 1e-3 * a.run.co.cd);
}

}  // namespace

TEST(FlatPlate, ViscousLusgsConvergesToTheRungeKuttaSolution) {
  // LU-SGS with the viscous spectral radii (docs/lusgs.md) changes only the
  // path to R = 0: R itself is the RK stages' residual.
  expect_rk_solution("lusgs");
}

TEST(FlatPlate, LineImplicitLusgsConvergesToTheRungeKuttaSolution) {
  // The line-implicit variant with the thin-layer viscous blocks and the
  // no-slip wall row (docs/lusgs.md); matrix dissipation (the default of
  // viscous flow) gives the |A| form of the j couplings.
  expect_rk_solution("lusgs-lines");
}
