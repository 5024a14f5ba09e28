// MPI end to end through `mpiexec ... osprey`: the ensemble mode (8 cases on 2
// ranks in 2 groups, a failing case reported without stopping the others,
// each case equal to its serial run), the domain decomposition (forces after
// a fixed number of cycles equal for 1, 2, 3 and 4 ranks, also with cuts along
// j; summary.json `ranks`), `osprey flutter-boundary` over two groups (the
// serial boundary) and the parallel HDF5 files (one flow.h5 equal to
// the serial one, restarts on another rank count).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>
#include <vector>

#include "io/flow_file.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kDir = std::string(OSPREY_SOURCE_DIR) + "/tests/parallel/";

fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("osprey_parallel_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

// Runs `osprey ARGS` on n ranks (one thread each); returns the exit code.
int mpirun(int n, const std::string& args, const fs::path& log, const std::string& env = "") {
  std::ostringstream cmd;
  cmd << "OMP_NUM_THREADS=1 OSPREY_PYTHON=/bin/false " << env << " " << OSPREY_MPIEXEC
      << " --allow-run-as-root --oversubscribe -n " << n << " " << OSPREY_BIN << " " << args << " >"
      << log.string() << " 2>&1";
  const int rc = std::system(cmd.str().c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// sweep.csv as rows of column -> value (no quoted commas in these tests).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> head;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(c);
    if (!l.empty() && l.back() == ',') v.push_back("");
    return v;
  };
  if (std::getline(in, line)) head = split(line);
  while (std::getline(in, line)) {
    const auto v = split(line);
    std::map<std::string, std::string> r;
    for (size_t k = 0; k < head.size() && k < v.size(); ++k) r[head[k]] = v[k];
    rows.push_back(r);
  }
  return rows;
}

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(slurp(dir / "summary.json"));
}

double rel(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(a), 1e-300);
}

}  // namespace

TEST(Sweep, EightCasesOnTwoRanksInTwoGroups) {
  const fs::path out = scratch("sweep_grid");
  ASSERT_EQ(
      mpirun(2, "sweep " + kDir + "sweep_grid.toml -o " + out.string(), out.string() + ".log"), 0)
      << slurp(out.string() + ".log");
  const auto rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 8u);
  std::map<std::string, int> per_group;
  for (const auto& r : rows) {
    EXPECT_EQ(r.at("status"), "ok") << r.at("error");
    EXPECT_EQ(r.at("ranks"), "1");
    EXPECT_EQ(r.at("cycles"), "20");
    EXPECT_TRUE(std::isfinite(std::stod(r.at("cl"))));
    ++per_group[r.at("group")];
  }
  // Both groups took cases from the shared queue.
  EXPECT_EQ(per_group.size(), 2u);
  // Grid order: the last key varies fastest.
  EXPECT_EQ(rows[0].at("flow.mach"), "0.5");
  EXPECT_EQ(rows[0].at("multigrid.levels"), "1");
  EXPECT_EQ(rows[1].at("multigrid.levels"), "2");
  EXPECT_EQ(rows[7].at("flow.mach"), "0.75");
  // A case of the sweep is exactly its serial run.
  const fs::path one = scratch("sweep_grid_case5");
  ASSERT_EQ(mpirun(1,
                   "run " + kDir + "small_case.toml -q -o " + one.string() +
                       " --set run.max_iterations=20 --set flow.mach=0.7 --set multigrid.levels=2",
                   one.string() + ".log"),
            0);
  const auto s1 = summary(one), s5 = summary(out / "case_005");
  EXPECT_EQ(s1["cl"].get<double>(), s5["cl"].get<double>());
  EXPECT_EQ(s1["cd"].get<double>(), s5["cd"].get<double>());
}

TEST(Sweep, FailedCaseIsReportedAndOthersRun) {
  const fs::path out = scratch("sweep_list");
  // Exit status 5: the sweep finished, some cases failed.
  EXPECT_EQ(
      mpirun(2, "sweep " + kDir + "sweep_list.toml -o " + out.string(), out.string() + ".log"), 5)
      << slurp(out.string() + ".log");
  const auto rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("status"), "ok");
  EXPECT_EQ(rows[1].at("status"), "failed");
  EXPECT_NE(rows[1].at("error").find("multigrid.levels = 6"), std::string::npos)
      << rows[1].at("error");
  EXPECT_EQ(rows[2].at("status"), "ok");
  EXPECT_EQ(rows[2].at("flow.alpha_deg"), "2.0");
  EXPECT_TRUE(fs::exists(out / "case_001" / "error.txt"));
}

TEST(Sweep, GroupsOfTwoRanksRunDecomposedCases) {
  const fs::path out = scratch("sweep_groups2");
  ASSERT_EQ(
      mpirun(4, "sweep " + kDir + "sweep_grid.toml -g 2 -o " + out.string(), out.string() + ".log"),
      0)
      << slurp(out.string() + ".log");
  const auto rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 8u);
  for (const auto& r : rows) {
    EXPECT_EQ(r.at("status"), "ok") << r.at("error");
    EXPECT_EQ(r.at("ranks"), "2");
  }
}

// `osprey flutter-boundary` with the CFD model on two ranks: the two groups
// share the batches (the sweeps of both Mach numbers, then the refinements),
// and every file equals the one-rank run's, since each coupled run is the same
// serial run wherever it runs. A run that fails ends the search on every rank
// with the error of that run.
TEST(FlutterBoundary, TwoGroupsGiveTheSerialBoundary) {
  const fs::path one = scratch("flutter1"), two = scratch("flutter2");
  const std::string args = "flutter-boundary " + kDir + "small_flutter.toml -o ";
  ASSERT_EQ(mpirun(1, args + one.string(), one.string() + ".log"), 0)
      << slurp(one.string() + ".log");
  ASSERT_EQ(mpirun(2, args + two.string(), two.string() + ".log"), 0)
      << slurp(two.string() + ".log");
  for (const char* f : {"sweep.csv", "boundary.csv"}) {
    EXPECT_EQ(slurp(one / f), slurp(two / f)) << f;
  }
  EXPECT_GE(read_csv(two / "sweep.csv").size(), 7u);  // 2 x 3 sweep points + refinement
  for (const auto& row : read_csv(two / "sweep.csv")) {
    const double u = std::stod(row.at("unconverged"));  // fraction of the run's real steps
    EXPECT_TRUE(u >= 0.0 && u <= 1.0) << u;
  }
  const auto s1 = summary(one), s2 = summary(two);
  EXPECT_EQ(s1["groups"].get<int>(), 1);
  EXPECT_EQ(s2["groups"].get<int>(), 2);
  const auto per = s2["runs_per_group"].get<std::vector<long>>();
  ASSERT_EQ(per.size(), 2u);
  EXPECT_GT(per[0], 0);
  EXPECT_GT(per[1], 0);
  EXPECT_EQ(per[0] + per[1], s2["evaluations"].get<long>());
  EXPECT_EQ(s1["flutter_speed_index"], s2["flutter_speed_index"]);
  // Each run wrote its response once, in its own folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(two / "runs"), fs::directory_iterator{}),
            s2["evaluations"].get<long>());
  // flutter.periods = 4 replaced the case's 5 periods: 4 x 16 steps and the steady state.
  // The case's 16 steps per period of omega_1 leave every response with fewer than
  // flutter.min_steps_per_period (32) per period of its own frequency: each is run
  // again at a finer step (folder m<M>_vf<V>_dtau<dtau>, over the same 4 periods).
  int reruns = 0;
  for (const auto& d : fs::directory_iterator(two / "runs")) {
    const size_t rows = read_csv(d.path() / "response.csv").size();
    if (d.path().filename().string().find("_dtau") == std::string::npos) {
      EXPECT_EQ(rows, 4u * 16u + 1u) << d.path();
    } else {
      ++reruns;
      EXPECT_GT(rows, 2u * 4u * 16u) << d.path();
    }
  }
  EXPECT_GE(reruns, 6);

  const fs::path bad = scratch("flutter_bad");
  EXPECT_EQ(
      mpirun(2, args + bad.string() + " --case-set multigrid.levels=6", bad.string() + ".log"), 2);
  const std::string log = slurp(bad.string() + ".log");
  EXPECT_NE(log.find("coupled run at M"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(bad / "summary.json"));
}

// Batched ensembles (driver/batch_run.hpp) under MPI: `--batch 3` on two
// ranks in two groups of one rank (each takes whole batches from the queue:
// the three V_F points of a Mach number) gives every run folder of the serial
// search without batches bit for bit (response.csv, steps.csv,
// evaluation.json) and so the same sweep and boundary. The finer-step reruns
// are batches of one (one per real step), run as single runs.
TEST(FlutterBoundary, BatchesOnTwoRanksEqualTheSerialRuns) {
  const fs::path one = scratch("flutter_b1"), two = scratch("flutter_b2");
  const std::string args = "flutter-boundary " + kDir + "small_flutter.toml -o ";
  ASSERT_EQ(mpirun(1, args + one.string(), one.string() + ".log"), 0)
      << slurp(one.string() + ".log");
  ASSERT_EQ(mpirun(2, args + two.string() + " --batch 3", two.string() + ".log"), 0)
      << slurp(two.string() + ".log");
  EXPECT_NE(slurp(two.string() + ".log").find("(batch of 3)"), std::string::npos);
  for (const char* f : {"sweep.csv", "boundary.csv"})
    EXPECT_EQ(slurp(one / f), slurp(two / f)) << f;
  int runs = 0;
  for (const auto& d : fs::directory_iterator(one / "runs")) {
    const fs::path b = two / "runs" / d.path().filename();
    for (const char* f : {"response.csv", "steps.csv", "evaluation.json"})
      EXPECT_EQ(slurp(d.path() / f), slurp(b / f)) << b / f;
    ++runs;
  }
  EXPECT_GE(runs, 12);
  EXPECT_EQ(std::distance(fs::directory_iterator(two / "runs"), fs::directory_iterator{}), runs);
  // Two threads per rank: each batch of 3 on two host partitions of one
  // thread (batch_run.hpp PartitionedBatch), and the batches of one (the
  // finer-step reruns) on one thread, still give the serial search's runs
  // (one thread) bit for bit. With flutter.write_responses (which made the
  // root evaluate the points alone while the other rank waited in the
  // ensemble: a hang until December 24, 2026; hence the time limit) every
  // response is written once.
  const fs::path part = scratch("flutter_b2p");
  ASSERT_EQ(mpirun(2, args + part.string() + " --batch 3 --set flutter.write_responses=true",
                   part.string() + ".log", "OMP_NUM_THREADS=2 timeout 600"),
            0)
      << slurp(part.string() + ".log");
  EXPECT_EQ(std::distance(fs::directory_iterator(part / "responses"), fs::directory_iterator{}),
            runs);
  EXPECT_NE(slurp(part.string() + ".log").find("(batch of 3 on 2 host partitions)"),
            std::string::npos)
      << slurp(part.string() + ".log");
  for (const char* f : {"sweep.csv", "boundary.csv"})
    EXPECT_EQ(slurp(one / f), slurp(part / f)) << f;
  for (const auto& d : fs::directory_iterator(one / "runs"))
    for (const char* f : {"response.csv", "steps.csv", "evaluation.json"})
      EXPECT_EQ(slurp(d.path() / f), slurp(part / "runs" / d.path().filename() / f))
          << part / "runs" / d.path().filename() / f;
  // A batch needs groups of one rank.
  const fs::path bad = scratch("flutter_b_bad");
  EXPECT_EQ(mpirun(2, args + bad.string() + " --batch 3 --group-size 2", bad.string() + ".log"), 2);
  EXPECT_NE(slurp(bad.string() + ".log").find("--group-size 1"), std::string::npos)
      << slurp(bad.string() + ".log");
}

// flutter.aero = "rom" with models identified from the CFD: on two ranks the
// two Mach numbers go to two groups of one rank, each identifying its model;
// the models (rom.json), the traced roots and the boundary equal the serial
// search's, and every rank has every model.
TEST(FlutterBoundary, RomIdentificationOnTwoGroupsEqualsTheSerialOne) {
  const fs::path one = scratch("flutter_rom1"), two = scratch("flutter_rom2");
  const std::string args = "flutter-boundary " + kDir +
                           "small_flutter.toml --set flutter.aero=rom --set rom.source=cfd "
                           "--set rom.length=60 --set rom.validation_length=101 --set "
                           "rom.steps_per_period=8 --set rom.n_sweep=41 -o ";
  ASSERT_EQ(mpirun(1, args + one.string(), one.string() + ".log"), 0)
      << slurp(one.string() + ".log");
  ASSERT_EQ(mpirun(2, args + two.string(), two.string() + ".log"), 0)
      << slurp(two.string() + ".log");
  for (const char* f :
       {"boundary.csv", "modes.csv", "rom/m0.6000/rom.json", "rom/m0.7000/rom.json",
        "rom/m0.6000/identification/response.csv", "rom/m0.7000/validation/response.csv"})
    EXPECT_EQ(slurp(one / f), slurp(two / f)) << f;
  EXPECT_FALSE(slurp(two / "boundary.csv").empty());
}

// The boundary file's case overrides: flutter.mach_case_set applies at its
// Mach number only, after flutter.periods and before the command line's
// --case-set; a wrong entry stops the search before any run, naming the key.
TEST(FlutterBoundary, MachCaseSetsApplyAtTheirMachNumberOnly) {
  const std::string args = "flutter-boundary " + kDir +
                           "small_flutter.toml --set \"flutter.vf_sweep=[0.5,1.5]\" --set "
                           "flutter.min_steps_per_period=0 --set "
                           "'flutter.mach_case_set=[\"0.6: unsteady.periods=3\"]' -o ";
  // Rows of each run's response.csv: the initial state and 16 steps per period.
  auto rows_by_mach = [](const fs::path& out) {
    std::map<std::string, std::vector<size_t>> r;
    for (const auto& d : fs::directory_iterator(out / "runs"))
      r[d.path().filename().string().substr(0, 7)].push_back(
          read_csv(d.path() / "response.csv").size());
    return r;
  };
  const fs::path out = scratch("mach_sets");
  ASSERT_EQ(mpirun(2, args + out.string(), out.string() + ".log"), 0)
      << slurp(out.string() + ".log");
  const auto rows = rows_by_mach(out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows.at("m0.6000"), (std::vector<size_t>{3 * 16 + 1, 3 * 16 + 1}));
  EXPECT_EQ(rows.at("m0.7000"), (std::vector<size_t>{4 * 16 + 1, 4 * 16 + 1}));  // flutter.periods
  EXPECT_NE(slurp(out / "case.toml").find("mach_case_set = [\"0.6: unsteady.periods=3\"]"),
            std::string::npos);

  // One Mach number of the file's two: the entry of the other is not applied
  // (a note says so); --case-set wins over the entry of this one.
  const fs::path cli = scratch("mach_sets_cli");
  ASSERT_EQ(mpirun(1,
                   args + cli.string() +
                       " --set \"flutter.mach=[0.6]\" --set 'flutter.mach_case_set=[\"0.6: "
                       "unsteady.periods=3\", \"0.65: unsteady.period=1\"]' --case-set "
                       "unsteady.periods=2",
                   cli.string() + ".log"),
            0)
      << slurp(cli.string() + ".log");
  EXPECT_EQ(rows_by_mach(cli).at("m0.6000"), (std::vector<size_t>{2 * 16 + 1, 2 * 16 + 1}));
  EXPECT_NE(slurp(cli.string() + ".log")
                .find("entry '0.65: unsteady.period=1' applies to none of flutter.mach"),
            std::string::npos)
      << slurp(cli.string() + ".log");

  auto refused = [&](const std::string& entry, const std::string& expect) {
    const fs::path bad = scratch("mach_sets_bad");
    EXPECT_EQ(mpirun(1,
                     "flutter-boundary " + kDir + "small_flutter.toml -o " + bad.string() +
                         " --set 'flutter.mach_case_set=[\"" + entry + "\"]'",
                     bad.string() + ".log"),
              2)
        << entry;
    const std::string log = slurp(bad.string() + ".log");
    EXPECT_NE(log.find(expect), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(bad / "runs")) << entry;  // nothing ran
  };
  refused("x: unsteady.periods=3",
          "'flutter.mach_case_set': entry 'x: unsteady.periods=3': 'x' before the colon is not a "
          "Mach number");
  refused("0.6 unsteady.periods=3", "expected MACH: KEY=VALUE");
  refused("0.7: unsteady.period=3",
          "overrides at M 0.7: --set 'unsteady.period=3': key 'unsteady.period'");
}

// Forces of a decomposed run against the serial run: 1e-12 relative is the
// requirement; with the wall forces summed in the serial face order the runs
// are in fact bitwise equal (one thread per rank), which is asserted too.
void expect_rank_independent(const std::vector<int>& ranks, const std::string& env,
                             const std::string& sets) {
  const std::string tag = std::to_string(std::hash<std::string>{}(env + sets));
  const fs::path ref = scratch("ranks1_" + tag);
  ASSERT_EQ(mpirun(1, "run " + kDir + "small_case.toml -q -o " + ref.string() + sets,
                   ref.string() + ".log"),
            0)
      << slurp(ref.string() + ".log");
  const auto a = summary(ref);
  for (int n : ranks) {
    const fs::path o = scratch("ranks" + std::to_string(n) + "_" + tag);
    ASSERT_EQ(mpirun(n, "run " + kDir + "small_case.toml -q -o " + o.string() + sets,
                     o.string() + ".log", env),
              0)
        << slurp(o.string() + ".log");
    const auto b = summary(o);
    EXPECT_EQ(b["ranks"].get<int>(), n);
    EXPECT_EQ(b["cells"], a["cells"]);
    EXPECT_EQ(b["cycles"], a["cycles"]);
    for (const char* k : {"cl", "cd", "cm"}) {
      EXPECT_LE(rel(a[k].get<double>(), b[k].get<double>()), 1e-12) << n << " ranks, " << k;
      EXPECT_EQ(a[k].get<double>(), b[k].get<double>())
          << n << " ranks, " << k << " not bitwise equal";
    }
  }
}

TEST(Decomposition, ForcesEqualOn1To4Ranks) {
  expect_rank_independent({2, 3, 4}, "", "");
}

TEST(Decomposition, CutsAlongJAndFourPieceCorners) {
  // Two pieces along j per block: 2 ranks cut j only, 4 ranks cut i and j.
  expect_rank_independent({2, 4}, "OSPREY_PIECES_J=2", "");
}

TEST(Decomposition, SingleGridWithoutMultigrid) {
  expect_rank_independent({3}, "", " --set multigrid.levels=1");
}

// flow.h5 written collectively on 3 ranks holds the same blocks and values as
// the serial file; checkpoints restart on another rank count and continue
// exactly like the serial restart.
TEST(ParallelIo, OneFlowFileAndRestartOnAnotherRankCount) {
  const std::string sets = " --set output.flow_file=true --set run.max_iterations=20";
  const fs::path s1 = scratch("io1"), s3 = scratch("io3");
  ASSERT_EQ(mpirun(1, "run " + kDir + "small_case.toml -q -o " + s1.string() + sets,
                   s1.string() + ".log"),
            0)
      << slurp(s1.string() + ".log");
  ASSERT_EQ(mpirun(3, "run " + kDir + "small_case.toml -q -o " + s3.string() + sets,
                   s3.string() + ".log"),
            0)
      << slurp(s3.string() + ".log");
  const osprey::io::FileData f1 = osprey::io::read_file((s1 / "flow.h5").string());
  const osprey::io::FileData f3 = osprey::io::read_file((s3 / "flow.h5").string());
  ASSERT_EQ(f1.blocks.size(), f3.blocks.size());
  for (size_t b = 0; b < f1.blocks.size(); ++b) {
    EXPECT_EQ(f1.blocks[b].ni, f3.blocks[b].ni);
    EXPECT_EQ(f1.blocks[b].nj, f3.blocks[b].nj);
    EXPECT_EQ(f1.blocks[b].x, f3.blocks[b].x);
    EXPECT_EQ(f1.blocks[b].y, f3.blocks[b].y);
    ASSERT_EQ(f1.blocks[b].cell_fields.size(), f3.blocks[b].cell_fields.size());
    for (size_t k = 0; k < f1.blocks[b].cell_fields.size(); ++k) {
      EXPECT_EQ(f1.blocks[b].cell_fields[k].first, f3.blocks[b].cell_fields[k].first);
      EXPECT_EQ(f1.blocks[b].cell_fields[k].second, f3.blocks[b].cell_fields[k].second)
          << f1.blocks[b].cell_fields[k].first;
    }
  }
  EXPECT_TRUE(fs::exists(s3 / "flow.xdmf"));
  // surface.csv gathers every rank's wall faces in the serial order.
  EXPECT_EQ(slurp(s1 / "surface.csv"), slurp(s3 / "surface.csv"));
  // Restarts: the serial continuation from the serial checkpoint is the reference.
  auto restart = [&](int n, const fs::path& from, const std::string& name) {
    const fs::path o = scratch(name);
    EXPECT_EQ(mpirun(n,
                     "run " + kDir + "small_case.toml -q -o " + o.string() + sets +
                         " --set run.restart=" + (from / "checkpoint.h5").string(),
                     o.string() + ".log"),
              0)
        << slurp(o.string() + ".log");
    return summary(o);
  };
  const auto ref = restart(1, s1, "re11");
  EXPECT_EQ(ref["iterations"].get<int>(), 40);
  for (const auto& [n, from, name] :
       {std::tuple<int, fs::path, std::string>{2, s1, "re12"}, {1, s3, "re31"}, {4, s3, "re34"}}) {
    const auto r = restart(n, from, name);
    for (const char* k : {"cl", "cd", "cm"})
      EXPECT_LE(rel(ref[k].get<double>(), r[k].get<double>()), 1e-12) << name << " " << k;
    EXPECT_EQ(ref["cl"].get<double>(), r["cl"].get<double>()) << name;
  }
}

// --- unsteady runs and faults on several ranks (issue 21) --------------------

namespace {

const std::string kInputs = std::string(OSPREY_SOURCE_DIR) + "/inputs/";
// Small versions of the aeroelastic and the forced-motion case of inputs/.
const std::string kAeroCase = kInputs +
                              "isogai_euler_demo.toml --set grid.cells_airfoil=64 --set "
                              "grid.cells_wake=16 --set grid.cells_normal=16 --set "
                              "output.plots=false";
const std::string kForcedCase = kInputs +
                                "naca0012_ct5_euler.toml --set grid.cells_airfoil=64 --set "
                                "grid.cells_wake=16 --set grid.cells_normal=16 --set "
                                "grid.levels=2 --set multigrid.levels=2 --set "
                                "unsteady.steps_per_period=24 --set unsteady.surface_interval=6 "
                                "--set unsteady.checkpoint_interval=6 --set output.plots=false";

// mpiexec with a time limit: a hang fails the test (exit 124) instead of stopping the suite.
int mpirun_limited(int n, const std::string& args, const fs::path& log, const std::string& env = "",
                   int seconds = 300) {
  return mpirun(n, args, log, env + " timeout " + std::to_string(seconds));
}

}  // namespace

// The hang of issue 21 (rank 0 alone in the collective surface and checkpoint
// writers) and the checkpoint of rank 0's part: a 2-rank aeroelastic or forced
// run finishes, writes the files of the 1-rank run byte for byte, and its
// checkpoint restarts on 1 and 3 ranks to the 1-rank response.
TEST(Unsteady, TwoRanksEqualOneRankAndRestartAcrossRankCounts) {
  for (const auto& [name, base, half, full] :
       {std::tuple<std::string, std::string, std::string, std::string>{
            "aero", kAeroCase, " --set unsteady.periods=0.25", " --set unsteady.periods=0.5"},
        {"forced", kForcedCase, " --set unsteady.periods=0.5", " --set unsteady.periods=1"}}) {
    const fs::path one = scratch(name + "_1"), two = scratch(name + "_2");
    ASSERT_EQ(
        mpirun_limited(1, "run " + base + full + " -q -o " + one.string(), one.string() + ".log"),
        0)
        << slurp(one.string() + ".log");
    ASSERT_EQ(
        mpirun_limited(2, "run " + base + full + " -q -o " + two.string(), two.string() + ".log"),
        0)
        << slurp(two.string() + ".log");
    for (const char* f : {"response.csv", "steps.csv", "surface.csv", "checkpoint.bin"})
      EXPECT_EQ(slurp(one / f), slurp(two / f)) << name << " " << f;
    if (name == "forced") {
      EXPECT_EQ(slurp(one / "surface_000006.csv"), slurp(two / "surface_000006.csv"));
    }
    const fs::path h = scratch(name + "_half2");
    ASSERT_EQ(mpirun_limited(2, "run " + base + half + " -q -o " + h.string(), h.string() + ".log"),
              0)
        << slurp(h.string() + ".log");
    for (int n : {1, 3}) {
      const fs::path r = scratch(name + "_rest" + std::to_string(n));
      ASSERT_EQ(mpirun_limited(n,
                               "run " + base + full + " -q -o " + r.string() +
                                   " --set unsteady.restart=" + (h / "checkpoint.bin").string(),
                               r.string() + ".log"),
                0)
          << slurp(r.string() + ".log");
      for (const char* f : {"response.csv", "steps.csv", "checkpoint.bin"})
        EXPECT_EQ(slurp(one / f), slurp(r / f)) << name << " restarted on " << n << ": " << f;
    }
  }
}

// SIGTERM to mpiexec (Open MPI forwards it to the ranks): every rank stops
// after the same cycle, the checkpoint and summary are written, and the
// checkpoint continues on one rank to the uninterrupted answer.
TEST(Faults, SigtermOnTwoRanksStopsAllAtOneCycle) {
  // Long enough that the signal after 2 s comes mid-run on a fast machine (800
  // cycles of this case took 2.0 s on one rank, 2.6 s on two, start included).
  const long cycles = 4000;
  const std::string args = "run " + kDir +
                           "small_case.toml --set run.max_iterations=" + std::to_string(cycles) +
                           " --set run.residual_drop=20 -q -o ";
  const fs::path ref = scratch("term_ref"), cut = scratch("term_cut");
  ASSERT_EQ(mpirun_limited(1, args + ref.string(), ref.string() + ".log"), 0);
  std::ostringstream cmd;
  cmd << "OMP_NUM_THREADS=1 OSPREY_PYTHON=/bin/false " << OSPREY_MPIEXEC
      << " --allow-run-as-root --oversubscribe -n 2 " << OSPREY_BIN << " " << args << cut.string()
      << " >" << cut.string() << ".log 2>&1 & pid=$!; sleep 2; kill -TERM $pid; wait $pid";
  std::system(cmd.str().c_str());
  const std::string log = slurp(cut.string() + ".log");
  ASSERT_TRUE(fs::exists(cut / "summary.json")) << log;
  const auto s = summary(cut);
  EXPECT_EQ(s["status"], "interrupted") << log;
  const long at = s["iterations"].get<long>();
  ASSERT_GT(at, 0);
  ASSERT_LT(at, cycles);
  const fs::path rest = scratch("term_rest");
  ASSERT_EQ(mpirun_limited(1,
                           "run " + kDir + "small_case.toml --set run.residual_drop=20 -q -o " +
                               rest.string() +
                               " --set run.max_iterations=" + std::to_string(cycles - at) +
                               " --set run.restart=" + (cut / "checkpoint.h5").string(),
                           rest.string() + ".log"),
            0)
      << slurp(rest.string() + ".log");
  const auto r = summary(rest), want = summary(ref);
  for (const char* k : {"cl", "cd", "cm", "iterations"}) EXPECT_EQ(r[k], want[k]) << k;
}

// A full disk on 2 ranks: every output is written by rank 0 from gathered
// data and its failure reaches every rank, so the run ends with exit 4 and no
// hang or crash (before: a segfault in HDF5 at MPI_Finalize, or a hang).
TEST(Faults, FullDiskOnTwoRanksEndsCleanly) {
  const std::string shim =
      std::string("LD_PRELOAD=") + OSPREY_FAIL_WRITE_LIB + " ASAN_OPTIONS=verify_asan_link_order=0";
  for (const std::string file : {"checkpoint.h5", "surface.csv", "history.csv", "summary.json"}) {
    const fs::path o = scratch("full2_" + file);
    const int rc = mpirun_limited(
        2, "run " + kDir + "small_case.toml --set run.max_iterations=5 -q -o " + o.string(),
        o.string() + ".log", shim + " OSPREY_FAIL_WRITE=" + file + ".tmp.", 120);
    const std::string log = slurp(o.string() + ".log");
    EXPECT_EQ(rc, 4) << file << "\n" << log;
    EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
    EXPECT_EQ(log.find("Segmentation"), std::string::npos) << log;
  }
  const fs::path a = scratch("full2_aero");
  const int rc =
      mpirun_limited(2, "run " + kAeroCase + " --set unsteady.periods=0.25 -q -o " + a.string(),
                     a.string() + ".log", shim + " OSPREY_FAIL_WRITE=checkpoint.bin.tmp.", 120);
  EXPECT_EQ(rc, 4) << slurp(a.string() + ".log");
}

// A diverging run on 2 ranks names the cell of the 1-rank run (undivided-grid
// indices) and dumps one diverged.h5 of the whole grid.
TEST(Faults, DivergenceOnTwoRanksNamesTheSerialCell) {
  const fs::path start = scratch("div_start");
  const std::string base = "run " + kInputs + "quickstart.toml --set output.plots=false -q";
  ASSERT_EQ(mpirun_limited(1, base + " --set run.max_iterations=20 -o " + start.string(),
                           start.string() + ".log"),
            0);
  std::string where[2];
  for (int n : {1, 2}) {
    const fs::path o = scratch("div" + std::to_string(n));
    EXPECT_EQ(mpirun_limited(n,
                             base + " --set numerics.cfl=10 --set run.restart=" +
                                 (start / "checkpoint.h5").string() + " -o " + o.string(),
                             o.string() + ".log"),
              3);
    const std::string log = slurp(o.string() + ".log");
    const size_t a = log.find("non-physical state"), b = log.find("; last good");
    ASSERT_NE(a, std::string::npos) << log;
    where[n - 1] = log.substr(a, b - a);
    EXPECT_TRUE(fs::exists(o / "diverged.h5"));
  }
  EXPECT_EQ(where[0], where[1]);
}

// --- viscous and RANS-SA on several ranks (issue 25) -------------------------

namespace {

// surface.csv, history.csv (without its wall-clock column) and summary.json's
// forces of an `osprey run` on n ranks.
struct RunFiles {
  std::string surface, history;
  nlohmann::json summary;
};
RunFiles run_on(int n, const std::string& args, const fs::path& out, const std::string& env = "") {
  EXPECT_EQ(mpirun_limited(n, "run " + args + " -q -o " + out.string(), out.string() + ".log", env),
            0)
      << slurp(out.string() + ".log");
  RunFiles r;
  r.surface = slurp(out / "surface.csv");
  std::istringstream in(slurp(out / "history.csv"));
  for (std::string line; std::getline(in, line);) {
    const size_t a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    r.history += line.substr(0, b) + line.substr(c) + "\n";
  }
  r.summary = summary(out);
  return r;
}

const std::string kRansCase = kInputs +
                              "rae2822_case9_sa.toml --set grid.cells_airfoil=64 --set "
                              "grid.cells_wake=16 --set grid.cells_normal=32 --set grid.levels=2 "
                              "--set multigrid.levels=2 --set run.max_iterations=12 --set "
                              "run.residual_drop=20 --set output.plots=false";

}  // namespace

// RANS-SA with forced transition (RAE 2822 case 9, coarse): on 2, 3 and 4
// ranks, with cuts along i and along j (the SA lines and the wall-normal
// viscous stencil cross them), the surface (C_p, C_f, y+, delta*, theta),
// every residual of history.csv and the forces equal the 1-rank run bit for
// bit (1e-12 is the requirement); a checkpoint restarts on another rank count
// to the same continuation. A laminar flat plate and a forced-pitch RANS run
// (dual time, SA with its BDF2 history) likewise.
TEST(Viscous, RansRankIndependentAndRestartsAcrossRankCounts) {
  const fs::path one = scratch("rans1");
  const RunFiles ref = run_on(1, kRansCase, one);
  for (const auto& [n, env] : {std::pair<int, std::string>{2, ""},
                               {3, ""},
                               {2, "OSPREY_PIECES_J=2"},
                               {4, "OSPREY_PIECES_J=2"}}) {
    const fs::path o = scratch("rans" + std::to_string(n) + (env.empty() ? "" : "j"));
    const RunFiles r = run_on(n, kRansCase, o, env);
    EXPECT_EQ(r.surface, ref.surface) << n << " ranks " << env;
    EXPECT_EQ(r.history, ref.history) << n << " ranks " << env;
    for (const char* k : {"cl", "cd", "cm", "cd_friction"}) {
      EXPECT_LE(rel(ref.summary[k].get<double>(), r.summary[k].get<double>()), 1e-12) << k;
      EXPECT_EQ(ref.summary[k], r.summary[k]) << n << " ranks " << env << ": " << k;
    }
  }
  // Restarts: 12 more cycles from the 1-rank checkpoint, on 1 and on 3 ranks.
  const std::string more = kRansCase + " --set run.restart=" + (one / "checkpoint.h5").string();
  const RunFiles a = run_on(1, more, scratch("rans_rest1"));
  const RunFiles b = run_on(3, more, scratch("rans_rest3"));
  EXPECT_EQ(a.surface, b.surface);
  EXPECT_EQ(a.summary["cl"], b.summary["cl"]);
  EXPECT_EQ(a.summary["iterations"].get<long>(), 24);

  const std::string plate = kInputs +
                            "flatplate_laminar.toml --set run.max_iterations=15 --set "
                            "run.residual_drop=20 --set output.plots=false";
  EXPECT_EQ(run_on(1, plate, scratch("plate1")).surface,
            run_on(2, plate, scratch("plate2")).surface);

  const std::string ct5 = "run " + kInputs +
                          "naca0012_ct5_sa.toml --set grid.cells_airfoil=64 --set "
                          "grid.cells_wake=16 --set grid.cells_normal=32 --set grid.levels=2 "
                          "--set multigrid.levels=2 --set run.max_iterations=30 --set "
                          "unsteady.steps_per_period=16 --set unsteady.periods=0.25 --set "
                          "unsteady.inner_max=6 --set output.plots=false "
                          // the explicit smoother: rank-independent to the bit (the case
                          // file's line-implicit one is block-Jacobi across the cuts)
                          "--set numerics.smoother=rk --set multigrid.pre_smooth=1 -q -o ";
  const fs::path u1 = scratch("ct5sa1"), u2 = scratch("ct5sa2");
  ASSERT_EQ(mpirun_limited(1, ct5 + u1.string(), u1.string() + ".log"), 0)
      << slurp(u1.string() + ".log");
  ASSERT_EQ(mpirun_limited(2, ct5 + u2.string(), u2.string() + ".log"), 0)
      << slurp(u2.string() + ".log");
  for (const char* f : {"response.csv", "steps.csv", "checkpoint.bin"})
    EXPECT_EQ(slurp(u1 / f), slurp(u2 / f)) << f;
}

// --- free transition on several ranks (issue 22) -----------------------------

namespace {

// The free-transition NACA 0012 case on the coarse grid of
// tests/regression/test_free_transition.cpp, updates from cycle 4 every 3
// cycles from x_tr 0.2: four updates in 16 cycles, so x_tr, the
// intermittency and the flow behind it move between the files compared.
const std::string kFreeCase =
    kInputs +
    "naca0012_free_m016.toml --set grid.cells_airfoil=64 --set grid.cells_wake=16 --set "
    "grid.cells_normal=16 --set grid.far_field=15 --set grid.levels=2 --set multigrid.levels=2 "
    "--set numerics.cfl=2 --set transition.first_update=4 --set transition.update_interval=3 "
    "--set transition.xtr_initial=0.2 --set run.residual_drop=20 --set output.plots=false "
    "--set output.flow_file=true";

// The files of a free-transition run that must not depend on the rank count:
// the cell fields of flow.h5 (W, nu~, gamma_tr, ...), the x_tr state of the
// checkpoint (hex floats), transition.csv, surface.csv (with the IBL columns)
// and history.csv through run_on.
struct FreeFiles {
  RunFiles run;
  std::string transition_csv, state;
  std::vector<std::pair<std::string, std::vector<double>>> fields;
};
FreeFiles free_run_on(int n, const std::string& args, const fs::path& out,
                      const std::string& env = "") {
  FreeFiles f;
  f.run = run_on(n, args, out, env);
  f.transition_csv = slurp(out / "transition.csv");
  const osprey::io::FileData c = osprey::io::read_file((out / "checkpoint.h5").string());
  if (c.texts.count("transition_state")) f.state = c.texts.at("transition_state");
  const osprey::io::FileData d = osprey::io::read_file((out / "flow.h5").string());
  for (const auto& b : d.blocks)
    for (const auto& cf : b.cell_fields) f.fields.push_back(cf);
  return f;
}

void expect_same_free_run(const FreeFiles& a, const FreeFiles& b, const std::string& what) {
  EXPECT_EQ(a.run.surface, b.run.surface) << what;
  EXPECT_EQ(a.run.history, b.run.history) << what;
  EXPECT_EQ(a.transition_csv, b.transition_csv) << what;
  EXPECT_EQ(a.state, b.state) << what;
  ASSERT_EQ(a.fields.size(), b.fields.size()) << what;
  for (size_t k = 0; k < a.fields.size(); ++k) {
    EXPECT_EQ(a.fields[k].first, b.fields[k].first) << what;
    EXPECT_EQ(a.fields[k].second, b.fields[k].second) << what << ": " << a.fields[k].first;
  }
  for (const char* k : {"xtr_upper", "xtr_lower", "transition_updates", "cl", "cd", "cd_friction"})
    EXPECT_EQ(a.run.summary[k], b.run.summary[k]) << what << ": " << k;
  for (const char* s : {"upper", "lower"})
    for (const char* k : {"xtr", "predicted", "source", "n_tr"})
      EXPECT_EQ(a.run.summary["transition"][s][k], b.run.summary["transition"][s][k])
          << what << ": transition." << s << "." << k;
}

}  // namespace

// Free transition (transition.mode = "free") on 2 ranks, cut along i and
// along j: every rank gathers the whole wall, makes the same e^N update and
// keeps its pieces' gamma_tr, so the fields, the x_tr state, transition.csv
// and the surface (with the IBL's N, H, theta) equal the 1-rank run bit for
// bit; a checkpoint of either rank count restarts on the other to the 1-rank
// continuation. A forced-pitch run with free transition (one update per real
// step, x_tr in steps.csv and response.csv) likewise on 1 and 2 ranks.
TEST(Transition, FreeTransitionRankIndependentAndRestartsAcrossRankCounts) {
  const std::string first = kFreeCase + " --set run.max_iterations=16";
  const fs::path one = scratch("free1");
  const FreeFiles ref = free_run_on(1, first, one);
  // The comparison means something only if the coupling acted: four updates
  // (before cycles 4, 7, 10 and 13 of the 16) moved x_tr off its start.
  EXPECT_EQ(ref.run.summary["transition_updates"].get<long>(), 4);
  EXPECT_NE(ref.run.summary["xtr_upper"].get<double>(), 0.2);
  EXPECT_NE(ref.run.summary["xtr_lower"].get<double>(), 0.2);
  EXPECT_NE(ref.run.surface.find("ibl_n"), std::string::npos);
  EXPECT_FALSE(ref.state.empty());
  const fs::path two = scratch("free2");
  const FreeFiles r2 = free_run_on(2, first, two);
  expect_same_free_run(ref, r2, "2 ranks");
  expect_same_free_run(ref, free_run_on(2, first, scratch("free2j"), "OSPREY_PIECES_J=2"),
                       "2 ranks cut along j");

  // Restarts: 9 more cycles (updates before cycles 16, 19 and 22) from the
  // 1-rank checkpoint on 1 rank (the reference) and on 2 ranks, and from the
  // 2-rank one on 1 rank.
  const std::string more = kFreeCase + " --set run.max_iterations=9 --set run.restart=";
  const FreeFiles a = free_run_on(1, more + (one / "checkpoint.h5").string(), scratch("free_r11"));
  EXPECT_EQ(a.run.summary["iterations"].get<long>(), 25);
  EXPECT_EQ(a.run.summary["transition_updates"].get<long>(), 7);
  expect_same_free_run(a,
                       free_run_on(2, more + (one / "checkpoint.h5").string(), scratch("free_r12")),
                       "restart 1 -> 2 ranks");
  expect_same_free_run(a,
                       free_run_on(1, more + (two / "checkpoint.h5").string(), scratch("free_r21")),
                       "restart 2 -> 1 rank");

  const std::string pitch = "run " + kInputs +
                            "naca0012_free_pitch.toml --set grid.cells_airfoil=64 --set "
                            "grid.cells_wake=16 --set grid.cells_normal=16 --set "
                            "grid.far_field=15 --set grid.levels=2 --set multigrid.levels=2 "
                            "--set numerics.cfl=2 --set transition.first_update=4 --set "
                            "transition.update_interval=3 --set transition.xtr_initial=0.2 "
                            "--set run.max_iterations=16 --set run.residual_drop=20 --set "
                            "unsteady.steps_per_period=16 --set unsteady.periods=0.25 --set "
                            "unsteady.inner_max=6 --set unsteady.checkpoint_interval=2 --set "
                            "output.plots=false -q -o ";
  const fs::path u1 = scratch("free_pitch1"), u2 = scratch("free_pitch2");
  ASSERT_EQ(mpirun_limited(1, pitch + u1.string(), u1.string() + ".log"), 0)
      << slurp(u1.string() + ".log");
  ASSERT_EQ(mpirun_limited(2, pitch + u2.string(), u2.string() + ".log"), 0)
      << slurp(u2.string() + ".log");
  EXPECT_NE(slurp(u1 / "response.csv").find("xtr_upper"), std::string::npos);
  for (const char* f : {"response.csv", "steps.csv", "transition.csv", "checkpoint.bin"})
    EXPECT_EQ(slurp(u1 / f), slurp(u2 / f)) << f;
}
