// Batched ensembles (driver/batch_run.hpp): three coarse Isogai runs at three
// speed indices as one batch equal their own runs bit for bit: the response
// series (every sample of h, alpha, the modal coordinates and the loads), the step log (cycles of
// every real step, the residual drops) and the fitted summary. The cases stop their inner
// iterations at different cycles, so the masking is exercised (asserted), and the coupled phase
// starts at the third step.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/batch_run.hpp"
#include "driver/case_options.hpp"
#include "driver/case_schema.hpp"
#include "driver/commands.hpp"
#include "driver/steady_batch.hpp"
#include "kernels/host_partitions.hpp"
#include "kernels/kokkos_types.hpp"
#include "mesh/grid_options.hpp"
#include "structure/structure_options.hpp"
#include "support/case_runner.hpp"
#include "support/run_files.hpp"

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

// Coarse Isogai cases at the speed indices `vfs`, released for 1/32 period,
// `periods` periods long, 40 steady-start cycles; cfgs[0] gives the grid. (The
// configurations refer to the schema: built in place, not copied.)
struct IsogaiCases {
  Schema schema;
  std::vector<Config> cfgs;
  std::vector<driver::BatchCase> cases;
  IsogaiCases(const std::vector<double>& vfs, const std::string& periods) {
    driver::declare_case_options(schema);
    for (double vf : vfs) {
      cfgs.push_back(
          Config::load(schema, osprey::testing::input_path("isogai_euler_coarse.toml"),
                       {"structure.vf=" + std::to_string(vf), "motion.release_periods=0.03125",
                        "run.max_iterations=40", "unsteady.periods=" + periods}));
      const Config& c = cfgs.back();
      cases.push_back({st::TypicalSection(st::section_from_config(c)), st::motion_from_config(c),
                       st::start_from_config(c), driver::unsteady_settings(c)});
    }
  }
  IsogaiCases(const IsogaiCases&) = delete;
  IsogaiCases& operator=(const IsogaiCases&) = delete;
};

TEST(Batch, ThreeIsogaiCasesEqualTheirOwnRunsBitForBit) {
  const IsogaiCases ic({0.5, 0.8, 1.1}, "0.125");
  const std::vector<Config>& cfgs = ic.cfgs;
  const std::vector<driver::BatchCase>& cases = ic.cases;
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

// The batch on host partitions (driver/batch_run.hpp PartitionedBatch, what
// `osprey flutter-boundary --batch` runs): five cases split over two
// partitions of the threads, as batches of one (the default there: each its
// own run) and as one batch per partition (3 and 2 cases: masked cases),
// equal their own runs bit for bit, those run on a partition of the same
// threads (the OpenMP reductions' partial sums depend on the thread count: a
// partition of one thread sums as a run on one thread).
TEST(Batch, CasesOnHostPartitionsEqualTheirOwnRunsBitForBit) {
  const IsogaiCases ic({0.5, 0.65, 0.8, 0.95, 1.1}, "0.1");
  const std::vector<Config>& cfgs = ic.cfgs;
  const std::vector<driver::BatchCase>& cases = ic.cases;
  const mesh::Grid grid = mesh::build_grid(cfgs[0]);
  const driver::SolverOptions so = driver::solver_options(cfgs[0]);
  const driver::RunControl rc = driver::run_control(cfgs[0]);
  const int n = static_cast<int>(cases.size());
  // Each case's own run, on partition c % 2 of two (one thread each on 2 threads).
  std::vector<std::string> logs(n);
  std::vector<st::ResponseSeries> series(n);
  std::vector<long> cycles(n);
  run_host_partitions(2, [&](int p) {
    for (int c = p; c < n; c += 2) {
      driver::FlowSolver s(grid, so);
      driver::UnsteadyRun run(s, cases[c].section, cases[c].motion, cases[c].start, cases[c].u);
      s.full_multigrid_start();
      run.start(rc.max_iterations, rc.target_drop);
      while (!run.done()) run.step();
      logs[c] = run.steps_csv();
      series[c] = run.response();
      cycles[c] = run.total_cycles();
    }
  });
  for (int per_solver : {0, 3}) {
    driver::PartitionedBatch batch(grid, so, cases, 2, per_solver);
    EXPECT_EQ(batch.partitions(), 2);
    EXPECT_EQ(batch.run(rc.max_iterations, rc.target_drop), 0);
    long case_steps = 0;
    for (int c = 0; c < n; ++c) {
      const std::string what =
          "case " + std::to_string(c) + ", cases per solver " + std::to_string(per_solver);
      ASSERT_FALSE(batch.failed(c)) << what;
      EXPECT_EQ(batch.total_cycles(c), cycles[c]) << what;
      EXPECT_EQ(batch.steps_csv(c), logs[c]) << what;
      expect_same_series(batch.response(c).alpha_deg, series[c].alpha_deg, what + " alpha");
      expect_same_series(batch.response(c).h_over_b, series[c].h_over_b, what + " h/b");
      expect_same_series(batch.response(c).cl, series[c].cl, what + " C_l");
      expect_same_series(batch.response(c).cm, series[c].cm, what + " C_m");
      case_steps += batch.steps_done(c);
    }
    EXPECT_EQ(batch.case_steps(), case_steps);
  }
  EXPECT_NE(logs[0], logs[4]);  // different cases, different step logs
  // How many a batch is split over: at most one partition per thread and case.
  EXPECT_GE(batch_partitions(n), 1);
  EXPECT_LE(batch_partitions(n), std::min(n, compat::concurrency<ExecSpace>()));
  EXPECT_EQ(batch_partitions(1), 1);
}

// A case whose flow breaks (V_F 20: a non-physical state in the third real
// step of its own run) leaves its batch marked failed, for the caller to run
// on its own (cfd_aero_model.cpp), and the other cases still equal their own
// runs bit for bit: as its own run on a partition (cases per solver 0) and as
// one of a batch of two on it (2: the case's blocks are masked from then on).
TEST(Batch, ABrokenCaseLeavesTheBatchAndTheOthersEqualTheirOwnRuns) {
  const IsogaiCases ic({0.5, 20.0, 0.8}, "0.1");
  const std::vector<driver::BatchCase>& cases = ic.cases;
  const mesh::Grid grid = mesh::build_grid(ic.cfgs[0]);
  const driver::SolverOptions so = driver::solver_options(ic.cfgs[0]);
  const driver::RunControl rc = driver::run_control(ic.cfgs[0]);
  std::vector<std::string> logs(3);
  std::vector<st::ResponseSeries> series(3);
  bool broke = false;
  run_host_partitions(2, [&](int p) {
    for (int c = p; c < 3; c += 2) {
      driver::FlowSolver s(grid, so);
      driver::UnsteadyRun run(s, cases[c].section, cases[c].motion, cases[c].start, cases[c].u);
      s.full_multigrid_start();
      run.start(rc.max_iterations, rc.target_drop);
      try {
        while (!run.done()) run.step();
      } catch (const DivergenceError&) {
        if (c == 1) broke = true;
        continue;
      }
      logs[c] = run.steps_csv();
      series[c] = run.response();
    }
  });
  ASSERT_TRUE(broke) << "the V_F 20 case's own run did not break";
  for (int per_solver : {0, 2}) {
    // Back and forth over two partitions: cases 1 and 2 on the second.
    driver::PartitionedBatch batch(grid, so, cases, 2, per_solver);
    EXPECT_EQ(batch.run(rc.max_iterations, rc.target_drop), 0);
    const std::string what = "cases per solver " + std::to_string(per_solver);
    EXPECT_TRUE(batch.failed(1)) << what;
    for (int c : {0, 2}) {
      ASSERT_FALSE(batch.failed(c)) << what << ", case " << c;
      EXPECT_EQ(batch.steps_csv(c), logs[c]) << what << ", case " << c;
      expect_same_series(batch.response(c).alpha_deg, series[c].alpha_deg, what + " alpha");
      expect_same_series(batch.response(c).cl, series[c].cl, what + " C_l");
    }
  }
}

}  // namespace

// `osprey sweep --batch` (driver/steady_batch.hpp): steady quickstart cases at
// three Mach numbers and two angles of attack, with the far-field point vortex
// of each case following its own lift, as one batch equal their own runs bit
// for bit: summary.json (forces, residual drop, iterations, work units), every
// history row but its wall-clock column, and surface.csv. The cases converge
// after different numbers of cycles (asserted), so the masking is exercised.
TEST(Batch, SteadyCasesOfDifferentFreeStreamsEqualTheirOwnRunsBitForBit) {
  namespace fs = std::filesystem;
  const std::string base = std::string(OSPREY_SOURCE_DIR) + "/inputs/quickstart.toml";
  const fs::path dir =
      fs::temp_directory_path() / ("osprey_steady_batch_" + std::to_string(::getpid()));
  const std::vector<std::pair<double, double>> flows = {
      {0.5, 1.25}, {0.7, 1.25}, {0.8, 1.25}, {0.8, 0.0}};
  std::vector<driver::SweepCaseRun> batch, alone;
  for (size_t k = 0; k < flows.size(); ++k) {
    std::vector<std::string> sets = {"run.max_iterations=200",
                                     "run.residual_drop=7.0",
                                     "output.plots=false",
                                     "output.flow_file=false",
                                     "flow.mach=" + std::to_string(flows[k].first),
                                     "flow.alpha_deg=" + std::to_string(flows[k].second)};
    batch.push_back({base, (dir / ("batch_" + std::to_string(k))).string(), sets});
    alone.push_back({base, (dir / ("alone_" + std::to_string(k))).string(), sets});
  }
  ASSERT_FALSE(driver::steady_batch_key(batch[0]).empty());
  for (const auto& c : batch)
    ASSERT_EQ(driver::steady_batch_key(c), driver::steady_batch_key(batch[0]));
  const std::vector<std::string> err = driver::run_steady_batch(batch, true);
  for (const auto& e : err) ASSERT_TRUE(e.empty()) << e;
  for (const auto& c : alone) ASSERT_EQ(driver::run_case_file(c.case_file, c.out, c.sets, true), 0);

  using osprey::test::history_without_wall;
  using osprey::test::slurp;
  std::vector<long> iterations;
  for (size_t k = 0; k < flows.size(); ++k) {
    const fs::path a = alone[k].out, b = batch[k].out;
    const auto ja = nlohmann::json::parse(slurp(a / "summary.json"));
    const auto jb = nlohmann::json::parse(slurp(b / "summary.json"));
    for (const char* key : {"cl", "cd", "cm", "residual_drop", "work_units", "rate_per_cycle"})
      EXPECT_TRUE(same_bits(ja[key].get<double>(), jb[key].get<double>()))
          << "case " << k << " " << key << ": " << ja[key] << " vs " << jb[key];
    EXPECT_EQ(ja["iterations"], jb["iterations"]) << "case " << k;
    EXPECT_EQ(jb["status"], "completed");
    iterations.push_back(ja["iterations"].get<long>());
    EXPECT_EQ(history_without_wall(a / "history.csv"), history_without_wall(b / "history.csv"))
        << "case " << k;
    EXPECT_EQ(slurp(a / "surface.csv"), slurp(b / "surface.csv")) << "case " << k;
    EXPECT_EQ(slurp(a / "case.toml"), slurp(b / "case.toml")) << "case " << k;
  }
  std::sort(iterations.begin(), iterations.end());
  EXPECT_NE(iterations.front(), iterations.back()) << "the cases should stop at different cycles";
  EXPECT_LT(iterations.back(), 200) << "every case should converge before the limit";
  fs::remove_all(dir);
}
