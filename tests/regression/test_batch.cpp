// Batched ensembles (driver/batch_run.hpp): three coarse Isogai runs at three
// speed indices as one batch equal their own runs bit for bit: the response
// series (every sample of h, alpha, the modal coordinates and the loads), the step log (cycles of
// every real step, the residual drops) and the fitted summary. The cases stop their inner
// iterations at different cycles, so the masking is exercised (asserted), and the coupled phase
// starts at the third step.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "driver/batch_run.hpp"
#include "driver/case_options.hpp"
#include "driver/case_schema.hpp"
#include "mesh/grid_options.hpp"
#include "structure/structure_options.hpp"
#include "support/case_runner.hpp"

namespace {
using namespace osprey;
namespace st = osprey::structure;

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same_series(const std::vector<double>& a, const std::vector<double>& b,
                        const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k)
    ASSERT_TRUE(same_bits(a[k], b[k])) << what << " sample " << k << ": " << a[k] << " vs " << b[k];
}

TEST(Batch, ThreeIsogaiCasesEqualTheirOwnRunsBitForBit) {
  Schema schema;
  driver::declare_case_options(schema);
  const std::vector<double> vfs = {0.5, 0.8, 1.1};
  std::vector<Config> cfgs;
  std::vector<driver::BatchCase> cases;
  for (double vf : vfs) {
    cfgs.push_back(
        Config::load(schema, osprey::testing::input_path("isogai_euler_coarse.toml"),
                     {"structure.vf=" + std::to_string(vf), "motion.release_periods=0.03125",
                      "run.max_iterations=40", "unsteady.periods=0.125"}));
    const Config& c = cfgs.back();
    cases.push_back({st::TypicalSection(st::section_from_config(c)), st::motion_from_config(c),
                     st::start_from_config(c), driver::unsteady_settings(c)});
  }
  const mesh::Grid grid = mesh::build_grid(cfgs[0]);
  const driver::SolverOptions so = driver::solver_options(cfgs[0]);
  const driver::RunControl rc = driver::run_control(cfgs[0]);

  driver::FlowSolver batch_solver(grid, so, static_cast<int>(cases.size()));
  driver::BatchRun batch(batch_solver, cases);
  batch.start([&] { return std::make_unique<driver::FlowSolver>(grid, so); }, rc.max_iterations,
              rc.target_drop);
  while (!batch.done()) batch.step();

  bool cycles_differ = false;
  std::string first_log;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    driver::FlowSolver s(grid, so);
    driver::UnsteadyRun run(s, cases[c].section, cases[c].motion, cases[c].start, cases[c].u);
    s.full_multigrid_start();
    run.start(rc.max_iterations, rc.target_drop);
    while (!run.done()) run.step();
    const int k = static_cast<int>(c);
    ASSERT_FALSE(batch.failed(k));
    EXPECT_EQ(batch.steps_done(k), run.steps_done());
    EXPECT_EQ(batch.total_cycles(k), run.total_cycles());
    EXPECT_EQ(batch.unconverged_steps(k), run.unconverged_steps());
    // The step log prints the drops and residuals to 10 digits, the series bits.
    EXPECT_EQ(batch.steps_csv(k), run.steps_csv()) << "case " << c;
    const st::ResponseSeries& a = batch.response(k);
    const st::ResponseSeries& b = run.response();
    expect_same_series(a.tau, b.tau, "tau");
    expect_same_series(a.h_over_b, b.h_over_b, "h/b");
    expect_same_series(a.alpha_deg, b.alpha_deg, "alpha");
    expect_same_series(a.eta1, b.eta1, "eta_1");
    expect_same_series(a.eta2, b.eta2, "eta_2");
    expect_same_series(a.cl, b.cl, "C_l");
    expect_same_series(a.cm, b.cm, "C_m");
    expect_same_series(a.cd, b.cd, "C_d");
    const st::ResponseSummary sa = batch.analyze(k), sb = run.analyze();
    EXPECT_TRUE(same_bits(sa.growth_rate, sb.growth_rate));
    EXPECT_TRUE(same_bits(sa.frequency_ratio, sb.frequency_ratio));
    if (c == 0)
      first_log = run.steps_csv();
    else
      cycles_differ = cycles_differ || run.steps_csv() != first_log;
  }
  EXPECT_GT(batch.case_steps(), 0);
  // Different speed indices: different responses and inner-cycle counts (the
  // masked cases of every step).
  EXPECT_TRUE(cycles_differ);
}

}  // namespace
