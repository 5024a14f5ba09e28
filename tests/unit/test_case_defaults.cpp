// Each default of the solver's options lives in one place, the structs of
// driver/flow_solver.hpp: a case that gives none of the numerics and
// multigrid keys gets exactly a default-constructed SolverOptions (the
// schema's defaults are taken from the structs; this guards the map both ways).
#include <gtest/gtest.h>

#include "core/config.hpp"
#include "driver/case_options.hpp"
#include "driver/flow_solver.hpp"

using namespace osprey;

TEST(CaseOptions, DefaultsAreTheStructDefaults) {
  Schema schema;
  driver::declare_case_options(schema);
  const Config c = Config::parse(schema, "[flow]\nmach = 0.5\n", "defaults.toml");
  const driver::SolverOptions o = driver::solver_options(c);
  const driver::SolverOptions d{};
  EXPECT_EQ(o.gas.gamma, d.gas.gamma);
  EXPECT_EQ(o.cfl, d.cfl);
  EXPECT_EQ(o.rk.alpha, d.rk.alpha);
  EXPECT_EQ(o.rk.beta, d.rk.beta);
  EXPECT_EQ(o.lusgs.enabled, d.lusgs.enabled);
  EXPECT_EQ(o.lusgs.cfl, d.lusgs.cfl);
  EXPECT_EQ(o.lusgs.cfl_start, d.lusgs.cfl_start);
  EXPECT_EQ(o.lusgs.ramp, d.lusgs.ramp);
  EXPECT_EQ(o.lusgs.params.omega, d.lusgs.params.omega);
  EXPECT_EQ(o.lusgs.params.max_change, d.lusgs.params.max_change);
  EXPECT_EQ(o.lusgs.sa_cfl, d.lusgs.sa_cfl);
  EXPECT_EQ(o.lusgs.sa_cfl_unsteady, d.lusgs.sa_cfl_unsteady);
  EXPECT_EQ(o.lusgs.params.lines, d.lusgs.params.lines);
  EXPECT_EQ(o.lusgs.sa_max_decrease, d.lusgs.sa_max_decrease);
  EXPECT_EQ(o.diss.jst.k2, d.diss.jst.k2);
  EXPECT_EQ(o.diss.jst.alpha1, d.diss.jst.alpha1);
  EXPECT_EQ(o.diss.jst.beta1, d.diss.jst.beta1);
  EXPECT_EQ(o.diss.jst.beta2, d.diss.jst.beta2);
  EXPECT_EQ(o.diss.martinelli, d.diss.martinelli);
  EXPECT_EQ(o.diss.sigma, d.diss.sigma);
  EXPECT_EQ(o.diss.enthalpy, d.diss.enthalpy);
  EXPECT_EQ(o.diss.coarse_eps2, d.diss.coarse_eps2);
  EXPECT_EQ(o.diss.matrix, d.diss.matrix);
  EXPECT_EQ(o.smoothing.mode, d.smoothing.mode);
  EXPECT_EQ(o.smoothing.eps, d.smoothing.eps);
  EXPECT_EQ(o.smoothing.cfl_ratio, d.smoothing.cfl_ratio);
  EXPECT_EQ(o.bc.linear_wall_pressure, d.bc.linear_wall_pressure);
  EXPECT_EQ(o.bc.far.vortex, d.bc.far.vortex);
  EXPECT_EQ(o.mg.levels, d.mg.levels);
  EXPECT_EQ(o.mg.gamma, d.mg.gamma);
  EXPECT_EQ(o.mg.pre_smooth, d.mg.pre_smooth);
  EXPECT_EQ(o.mg.post_smooth, d.mg.post_smooth);
  EXPECT_EQ(o.mg.coarsest_smooth, d.mg.coarsest_smooth);
  EXPECT_EQ(o.mg.coarse_cfl, d.mg.coarse_cfl);
  EXPECT_EQ(o.mg.smooth_corrections, d.mg.smooth_corrections);
  EXPECT_EQ(o.mg.correction_eps, d.mg.correction_eps);
  EXPECT_EQ(o.mg.fmg_cycles, d.mg.fmg_cycles);
  EXPECT_EQ(o.xref, d.xref);
  EXPECT_EQ(o.yref, d.yref);
  // The multigrid defaults the issue found disagreeing: W(1,1) cycles with 4
  // coarsest-level steps and the flow model's coarse eps2.
  EXPECT_EQ(d.mg.post_smooth, 1);
  EXPECT_EQ(d.mg.coarsest_smooth, 4);
  EXPECT_LT(d.diss.coarse_eps2, 0.0);
  EXPECT_EQ(driver::auto_coarse_eps2(false), 0.03);
  EXPECT_EQ(driver::auto_coarse_eps2(true), 0.0625);
}
