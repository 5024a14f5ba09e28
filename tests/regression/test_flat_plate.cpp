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
