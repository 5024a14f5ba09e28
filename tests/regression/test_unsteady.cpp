// Unsteady runs on a small NACA 0012 C-grid (SPEC §7-9): the temporal order
// of BDF2 dual time stepping for a forced pitching airfoil, the release
// procedure as specified, and a bit-identical restart of a coupled
// aeroelastic run from its checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/cfd_aero_model.hpp"
#include "driver/unsteady_run.hpp"
#include "mesh/grid_options.hpp"
#include "structure/structure_options.hpp"

using namespace osprey;
namespace st = osprey::structure;

namespace {

std::string input(const std::string& name) {
  return std::string(OSPREY_SOURCE_DIR) + "/inputs/" + name;
}

// A coarse version of a case: 80 x 16 cells, 2 multigrid levels, subsonic.
std::vector<std::string> coarse(std::vector<std::string> extra) {
  std::vector<std::string> s = {
      "grid.cells_airfoil=64", "grid.cells_wake=8",      "grid.cells_normal=16",
      "grid.far_field=15",     "grid.levels=2",          "multigrid.levels=2",
      "flow.mach=0.5",         "run.max_iterations=400", "run.residual_drop=11"};
  s.insert(s.end(), extra.begin(), extra.end());
  return s;
}

struct Case {
  std::unique_ptr<Schema> schema;  // the Config refers to it
  std::unique_ptr<Config> cfg;
  std::unique_ptr<driver::FlowSolver> solver;
  std::unique_ptr<driver::UnsteadyRun> run;
};

std::unique_ptr<Case> make_case(const std::string& file, const std::vector<std::string>& sets) {
  auto c = std::make_unique<Case>();
  c->schema = std::make_unique<Schema>();
  driver::declare_case_options(*c->schema);
  c->cfg = std::make_unique<Config>(Config::load(*c->schema, input(file), sets));
  const mesh::Grid grid = mesh::build_grid(*c->cfg);
  c->solver = std::make_unique<driver::FlowSolver>(grid, driver::solver_options(*c->cfg));
  c->run = std::make_unique<driver::UnsteadyRun>(
      *c->solver, st::TypicalSection(st::section_from_config(*c->cfg)),
      st::motion_from_config(*c->cfg), st::start_from_config(*c->cfg),
      driver::unsteady_settings(*c->cfg));
  return c;
}

}  // namespace

// Forced heave h/b = 0.05 cos(omega tau) at kappa = 1 (the motion starts at
// rest, so the exact solution is continuous in time at t = 0 up to dW/dt; an
// impulsive start in rate would launch an acoustic transient) over a quarter
// period with 16, 32 and 64 steps (dt = 0.098, 0.049, 0.025 c/a_inf: the
// compressible start-up transient lasts about one c/a_inf and must be resolved
// for the asymptotic order to show), inner iterations converged 8 orders: the
// C_l at the end (h = 0, the largest heave rate) converges at order 2
// (backward-Euler first step, then BDF2).
TEST(Unsteady, ForcedMotionLiftConvergesAtSecondOrderInDt) {
  double cl[3];
  int steps[3] = {16, 32, 64};
  for (int k = 0; k < 3; ++k) {
    auto c = make_case(
        "naca0012_ct5_euler.toml",
        coarse({"motion.pitch_mean_deg=0", "motion.pitch_amplitude_deg=0",
                "motion.heave_amplitude=0.05", "motion.heave_phase_deg=90",
                "motion.reduced_frequency=1.0",
                "unsteady.steps_per_period=" + std::to_string(4 * steps[k]),
                "unsteady.periods=0.25", "unsteady.inner_drop=8", "unsteady.inner_max=300"}));
    c->run->start(400, 11);
    while (c->run->steps_done() < c->run->total_steps()) {
      const driver::StepReport r = c->run->step();
      ASSERT_TRUE(r.converged) << "step " << r.step << " drop " << r.drop;
    }
    cl[k] = c->run->response().cl.back();
    std::printf("steps per quarter period %d: C_l = %.12f\n", steps[k], cl[k]);
  }
  const double e1 = cl[0] - cl[1], e2 = cl[1] - cl[2];
  const double order = std::log2(e1 / e2);
  std::printf("C_l differences %.3e %.3e, observed order %.3f\n", e1, e2, order);
  EXPECT_GT(std::abs(e1), 1e-6);  // the time error is resolved above the iteration error
  EXPECT_NEAR(order, 2.0, 0.25);
}

// Release: 1 degree nose-down first for half a period of mode 1, h = 0 while
// forced, then free; a checkpoint written at step 10 (free phase) continues the
// coupled response bit-identically.
TEST(Unsteady, ReleaseAndBitIdenticalRestart) {
  const std::vector<std::string> sets =
      coarse({"unsteady.steps_per_period=16", "unsteady.periods=0.875", "unsteady.inner_max=12",
              "unsteady.inner_drop=2", "motion.release_periods=0.5", "motion.release_sign=-1",
              "structure.vf=0.6"});
  auto a = make_case("isogai_euler_m0825_vf060.toml", sets);
  a->run->start(300, 10);
  const std::string ck = std::filesystem::temp_directory_path() / "osprey_unsteady_restart.bin";
  const double w = st::TypicalSection(st::section_from_config(*a->cfg)).omega()(0);
  while (a->run->steps_done() < a->run->total_steps()) {
    a->run->step();
    if (a->run->steps_done() == 10) a->run->write_checkpoint(ck);
  }
  const st::ResponseSeries& ra = a->run->response();
  ASSERT_EQ(static_cast<long>(ra.size()), a->run->total_steps() + 1);
  // Forced phase (steps 0..8): alpha = -1 deg sin(omega_1 tau), h = 0.
  for (int k = 0; k <= 8; ++k) {
    EXPECT_NEAR(ra.alpha_deg[k], -std::sin(w * ra.tau[k]), 1e-12) << "step " << k;
    EXPECT_EQ(ra.h_over_b[k], 0.0) << "step " << k;
  }
  // Free afterwards: the heave responds to the loads.
  EXPECT_GT(std::abs(ra.h_over_b.back()), 1e-6);

  auto b = make_case("isogai_euler_m0825_vf060.toml", sets);
  b->run->read_checkpoint(ck);
  while (b->run->steps_done() < b->run->total_steps()) b->run->step();
  const st::ResponseSeries& rb = b->run->response();
  ASSERT_EQ(rb.size(), ra.size());
  for (size_t k = 0; k < ra.size(); ++k) {
    EXPECT_EQ(ra.h_over_b[k], rb.h_over_b[k]) << "sample " << k;
    EXPECT_EQ(ra.alpha_deg[k], rb.alpha_deg[k]) << "sample " << k;
    EXPECT_EQ(ra.cl[k], rb.cl[k]) << "sample " << k;
    EXPECT_EQ(ra.cm[k], rb.cm[k]) << "sample " << k;
  }
  EXPECT_EQ(a->run->steps_csv(), b->run->steps_csv());
  std::filesystem::remove(ck);
}

// Inconsistent unsteady input is refused with the key named.
TEST(Unsteady, InconsistentMotionIsRejectedWithTheKey) {
  Schema schema;
  driver::declare_case_options(schema);
  auto message = [&](const std::vector<std::string>& sets) -> std::string {
    const Config c = Config::load(schema, input("naca0012_ct5_euler.toml"), sets);
    try {
      driver::unsteady_settings(c);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({"motion.kind=\"release\""}).find("motion.kind"), std::string::npos);
  EXPECT_NE(message({"case.type=\"aeroelastic\""}).find("motion.kind"), std::string::npos);
  EXPECT_NE(message({"unsteady.inner_min=60"}).find("unsteady.inner_min"), std::string::npos);
  EXPECT_EQ(message({}), "");
}

// The CFD plug-in of the flutter search: one (Mach, V_F) evaluation is a coupled
// run with that Mach number and speed index, returning the whole response and
// the end of the release, which the search's assessment turns into a growth rate.
TEST(Unsteady, CfdAeroModelEvaluatesOneSpeedIndex) {
  st::SectionParams p = st::isogai_case_a();
  driver::CfdAeroModel m(input("isogai_euler_m0825_vf060.toml"), p, "", true,
                         coarse({"unsteady.steps_per_period=16", "unsteady.periods=5",
                                 "unsteady.inner_max=8", "unsteady.inner_drop=2"}));
  const st::StabilityEvaluation e = m.evaluate(0.6, 0.55);
  ASSERT_TRUE(e.has_response);
  EXPECT_EQ(e.mach, 0.6);
  EXPECT_EQ(e.vf, 0.55);
  EXPECT_EQ(static_cast<long>(e.response.size()), 5 * 16 + 1);
  EXPECT_NEAR(e.free_from, 3.0 * 2.0 * M_PI / st::TypicalSection(p).omega()(0), 1e-12);
  const st::StabilitySample s = st::assess_stability(e, p.mu);
  EXPECT_TRUE(std::isfinite(s.frequency_ratio));
  std::printf("coarse M 0.6, V_F 0.55: growth rate %.5f, omega/omega_alpha %.4f\n", s.growth_rate,
              s.frequency_ratio);
}
