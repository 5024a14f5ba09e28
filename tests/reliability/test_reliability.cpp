// Fault injection through the `osprey` executable (docs/reliability.md):
//  * SIGTERM and SIGKILL at random points (seeded, the delay printed) of a
//    steady, an aeroelastic and a flutter-boundary run, then the restart (or
//    --resume) and a comparison with the uninterrupted run, bit for bit;
//  * a full disk for every output kind (a preload library, fail_write.c, makes
//    the writes of one file fail with ENOSPC): exit 4 naming the file and the
//    reason, no temporary file left, an earlier version of the file intact;
//  * truncated and bit-flipped checkpoints (HDF5 and checkpoint.bin) refused;
//  * a multigrid run that diverges names the first broken cell and dumps the
//    last good state with that cell marked;
//  * `-o` pointing at the folder of the case file refused before anything is written.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include "../support/run_files.hpp"
#include "io/flow_file.hpp"

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

namespace {

const std::string kInputs = std::string(OSPREY_SOURCE_DIR) + "/inputs/";
const std::string kParallel = std::string(OSPREY_SOURCE_DIR) + "/tests/parallel/";

fs::path scratch(const std::string& name) {
  fs::path p =
      fs::temp_directory_path() / ("osprey_reliability_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

using osprey::test::history_without_wall;
using osprey::test::slurp;

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(slurp(dir / "summary.json"));
}

// The exit code, or 128 + the signal that ended the process.
int decode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string command(const std::string& args, const fs::path& log, const std::string& env) {
  return "OMP_NUM_THREADS=1 OMP_PROC_BIND=false OSPREY_PYTHON=/bin/false " + env + " exec " +
         OSPREY_BIN + " " + args + " >" + log.string() + " 2>&1";
}

int run(const std::string& args, const fs::path& log, const std::string& env = "") {
  return decode(std::system(command(args, log, env).c_str()));
}

// Starts osprey in the background (the shell execs it: the pid is osprey's).
pid_t spawn(const std::string& args, const fs::path& log) {
  const std::string cmd = command(args, log, "");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return decode(status);
}

// Seeded delays, printed, so that a failure can be replayed (OSPREY_FAULT_SEED).
std::mt19937& rng() {
  static std::mt19937 g([] {
    const char* s = std::getenv("OSPREY_FAULT_SEED");
    return s ? static_cast<unsigned>(std::strtoul(s, nullptr, 10)) : 20261223u;
  }());
  return g;
}
double uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng());
}

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

// Runs `args` (writing into `out`) and sends `sig` after a random delay
// within [lo, hi] of the reference run's duration `t_ref`; returns the exit
// code. A run that finishes before the signal (the machine was less loaded
// than during the reference run) injected nothing: it is timed, its outputs
// removed, and the run repeated with the delay drawn from its own duration
// (up to three times, then its exit code 0 is returned and fails the test).
int interrupt(const std::string& args, const fs::path& out, const fs::path& log, int sig,
              double t_ref, double lo, double hi) {
  int rc = 0;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const double delay = uniform(lo, hi) * t_ref;
    std::cout << "  signal " << sig << " after " << delay << " s (reference run " << t_ref << " s)"
              << std::endl;
    const auto t0 = clock_type::now();
    const pid_t pid = spawn(args, log);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(pid, sig);
    rc = wait_for(pid);
    if (rc != 0) return rc;
    t_ref = seconds_since(t0);
    std::cout << "  finished before the signal; again" << std::endl;
    fs::remove_all(out);
  }
  return rc;
}

bool has_temporaries(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

// The small cases: ~100-200 cycles or steps of a few seconds each on one core.
const std::string kSteady = "run " + kInputs +
                            "quickstart.toml --set run.max_iterations=100 --set "
                            "run.residual_drop=20 --set output.plots=false";
const std::string kAeroSets =
    " --set grid.cells_airfoil=64 --set grid.cells_wake=16 --set grid.cells_normal=16 --set "
    "output.plots=false";
const std::string kAero = "run " + kInputs + "isogai_euler_demo.toml" + kAeroSets;
const std::string kFlutter = "flutter-boundary " + kParallel +
                             "small_flutter.toml --set \"flutter.mach=[0.6]\" --set "
                             "flutter.min_steps_per_period=0";

}  // namespace

// SIGTERM: the run stops after its current cycle with the checkpoint, the
// history and a summary marked interrupted (exit 143; SIGINT 130), and the
// restart finishes exactly as the uninterrupted run.
TEST(FaultInjection, SteadySignalsThenRestartEqualsTheUninterruptedRun) {
  const fs::path ref = scratch("steady_ref");
  const auto t0 = clock_type::now();
  ASSERT_EQ(run(kSteady + " -o " + ref.string(), ref.string() + ".log"), 0)
      << slurp(ref.string() + ".log");
  const double t_ref = seconds_since(t0);
  const auto want = summary(ref);
  ASSERT_EQ(want["iterations"].get<long>(), 100);
  for (const auto& [sig, code] : {std::pair{SIGTERM, 143}, std::pair{SIGINT, 130}}) {
    const fs::path cut = scratch("steady_sig" + std::to_string(sig));
    const fs::path log = cut.string() + ".log";
    ASSERT_EQ(interrupt(kSteady + " -o " + cut.string(), cut, log, sig, t_ref, 0.3, 0.7), code)
        << slurp(log);
    const auto s = summary(cut);
    EXPECT_EQ(s["status"], "interrupted");
    const long at = s["iterations"].get<long>();
    ASSERT_GT(at, 0);
    ASSERT_LT(at, 100);
    EXPECT_NE(slurp(log).find("continue with --set run.restart="), std::string::npos);
    // history.csv holds every cycle up to the stop.
    const std::string h = slurp(cut / "history.csv");
    EXPECT_EQ(std::count(h.begin(), h.end(), '\n'), at + 1);
    // run.max_iterations counts the cycles of one process: the rest of the 100.
    const fs::path rest = scratch("steady_rest" + std::to_string(sig));
    ASSERT_EQ(run(kSteady + " -o " + rest.string() +
                      " --set run.restart=" + (cut / "checkpoint.h5").string() +
                      " --set run.max_iterations=" + std::to_string(100 - at),
                  rest.string() + ".log"),
              0)
        << slurp(rest.string() + ".log");
    const auto r = summary(rest);
    for (const char* k : {"cl", "cd", "cm", "residual_drop", "iterations", "work_units"})
      EXPECT_EQ(r[k], want[k]) << k << " after the restart at iteration " << at;
    EXPECT_EQ(r["first_iteration"].get<long>(), at);
    // The history continues the checkpoint's: the same rows as the reference.
    EXPECT_EQ(history_without_wall(rest / "history.csv"),
              history_without_wall(ref / "history.csv"));
    EXPECT_EQ(slurp(rest / "surface.csv"), slurp(ref / "surface.csv"));
  }
}

// SIGKILL: nothing can be written at the kill, so the run continues from its
// last periodic checkpoint (atomic: the old one or the new one, never half).
TEST(FaultInjection, SteadyKilledRestartsFromItsLastCheckpoint) {
  const std::string args = kSteady + " --set run.checkpoint_interval=10";
  const fs::path ref = scratch("steady_kill_ref");
  const auto t0 = clock_type::now();
  ASSERT_EQ(run(args + " -o " + ref.string(), ref.string() + ".log"), 0);
  const double t_ref = seconds_since(t0);
  for (int trial = 0; trial < 2; ++trial) {
    const fs::path cut = scratch("steady_kill" + std::to_string(trial));
    ASSERT_EQ(interrupt(args + " -o " + cut.string(), cut, cut.string() + ".log", SIGKILL, t_ref,
                        0.4, 0.9),
              128 + SIGKILL);
    ASSERT_TRUE(fs::exists(cut / "checkpoint.h5")) << "killed before the first checkpoint";
    const long at = static_cast<long>(
        osprey::io::read_file((cut / "checkpoint.h5").string()).attributes.at("iteration"));
    ASSERT_EQ(at % 10, 0);
    const fs::path rest = scratch("steady_kill_rest" + std::to_string(trial));
    ASSERT_EQ(run(args + " -o " + rest.string() +
                      " --set run.restart=" + (cut / "checkpoint.h5").string() +
                      " --set run.max_iterations=" + std::to_string(100 - at),
                  rest.string() + ".log"),
              0)
        << slurp(rest.string() + ".log");
    const auto r = summary(rest), want = summary(ref);
    std::cout << "  restarted at iteration " << r["first_iteration"] << std::endl;
    for (const char* k : {"cl", "cd", "cm", "residual_drop", "iterations"})
      EXPECT_EQ(r[k], want[k]) << k;
    EXPECT_EQ(history_without_wall(rest / "history.csv"),
              history_without_wall(ref / "history.csv"));
  }
}

// The aeroelastic run: SIGTERM after a random real step writes checkpoint.bin,
// response.csv and steps.csv; SIGKILL leaves the last periodic checkpoint. Both
// continue to the uninterrupted response bit for bit.
TEST(FaultInjection, AeroelasticSignalsThenRestartEqualsTheUninterruptedRun) {
  const std::string args = kAero + " --set unsteady.periods=1 --set unsteady.checkpoint_interval=4";
  const fs::path ref = scratch("aero_ref");
  const auto t0 = clock_type::now();
  ASSERT_EQ(run(args + " -o " + ref.string(), ref.string() + ".log"), 0)
      << slurp(ref.string() + ".log");
  const double t_ref = seconds_since(t0);
  for (const int sig : {SIGTERM, SIGKILL}) {
    const fs::path cut = scratch("aero_sig" + std::to_string(sig));
    const int rc =
        interrupt(args + " -o " + cut.string(), cut, cut.string() + ".log", sig, t_ref, 0.5, 0.85);
    ASSERT_EQ(rc, 128 + sig) << slurp(cut.string() + ".log");
    ASSERT_TRUE(fs::exists(cut / "checkpoint.bin")) << "stopped before the first checkpoint";
    if (sig == SIGTERM) {
      EXPECT_EQ(summary(cut)["status"], "interrupted");
      EXPECT_TRUE(fs::exists(cut / "response.csv"));
    }
    const fs::path rest = scratch("aero_rest" + std::to_string(sig));
    ASSERT_EQ(run(args + " -o " + rest.string() +
                      " --set unsteady.restart=" + (cut / "checkpoint.bin").string(),
                  rest.string() + ".log"),
              0)
        << slurp(rest.string() + ".log");
    for (const char* f : {"response.csv", "steps.csv", "surface.csv", "checkpoint.bin"})
      EXPECT_EQ(slurp(rest / f), slurp(ref / f)) << f;
    EXPECT_EQ(summary(rest)["growth_rate"], summary(ref)["growth_rate"]);
  }
}

// The flutter-boundary search: a stopped search continued with --resume (its
// finished runs taken from runs/, the stopped run from its checkpoint) gives
// the uninterrupted sweep and boundary.
TEST(FaultInjection, FlutterBoundaryResumesToTheUninterruptedBoundary) {
  const fs::path ref = scratch("flutter_ref");
  const auto t0 = clock_type::now();
  ASSERT_EQ(run(kFlutter + " -o " + ref.string(), ref.string() + ".log"), 0)
      << slurp(ref.string() + ".log");
  const double t_ref = seconds_since(t0);
  for (const int sig : {SIGTERM, SIGKILL}) {
    const fs::path cut = scratch("flutter_sig" + std::to_string(sig));
    const int rc = interrupt(kFlutter + " -o " + cut.string() +
                                 " --case-set "
                                 "unsteady.checkpoint_interval=8",
                             cut, cut.string() + ".log", sig, t_ref, 0.3, 0.8);
    ASSERT_EQ(rc, 128 + sig) << slurp(cut.string() + ".log");
    if (sig == SIGTERM) {
      EXPECT_EQ(summary(cut)["status"], "interrupted");
    }
    const fs::path log = cut.string() + ".resume.log";
    ASSERT_EQ(run(kFlutter + " -o " + cut.string() +
                      " --resume --case-set "
                      "unsteady.checkpoint_interval=8",
                  log),
              0)
        << slurp(log);
    const std::string text = slurp(log);
    EXPECT_TRUE(text.find("resumed from") != std::string::npos ||
                text.find("continued from") != std::string::npos)
        << text;
    const std::string points = slurp(ref / "boundary.csv");
    EXPECT_GE(std::count(points.begin(), points.end(), '\n'), 2)
        << "the reference search has a flutter point";
    for (const char* f : {"sweep.csv", "boundary.csv"})
      EXPECT_EQ(slurp(cut / f), slurp(ref / f)) << f;
  }
  // Runs of an earlier build (one option fewer in their resolved case, so another
  // case_crc32) are taken when that option stands at its default here.
  {
    const fs::path old = scratch("flutter_old_build");
    fs::remove_all(old);
    fs::copy(ref, old, fs::copy_options::recursive);
    int edited = 0;
    for (const auto& d : fs::directory_iterator(old / "runs")) {
      const fs::path f = d.path() / "evaluation.json";
      if (!fs::exists(f)) continue;
      nlohmann::json j = nlohmann::json::parse(slurp(f));
      std::string text = j.at("case").get<std::string>();
      const std::string line = "no_laminar_solution = \"interval_start\"\n";
      const size_t at = text.find(line);
      ASSERT_NE(at, std::string::npos) << text;
      j["case"] = text.erase(at, line.size());
      j["case_crc32"] = "00000000";
      std::ofstream(f) << j.dump(1) << "\n";
      ++edited;
    }
    ASSERT_GE(edited, 2);
    const fs::path olog = old.string() + ".log";
    ASSERT_EQ(run(kFlutter + " -o " + old.string() + " --resume", olog), 0) << slurp(olog);
    const std::string text = slurp(olog);
    EXPECT_NE(text.find("(written by a build without transition.no_laminar_solution, at their "
                        "defaults here)"),
              std::string::npos)
        << text;
    EXPECT_EQ(text.find("running it again"), std::string::npos) << text;
    for (const char* f : {"sweep.csv", "boundary.csv"})
      EXPECT_EQ(slurp(old / f), slurp(ref / f)) << f;
  }
  // A folder of another set-up is never taken for this one's: a resume with a
  // changed case runs everything again.
  const fs::path log = ref.string() + ".other.log";
  ASSERT_EQ(
      run(kFlutter + " -o " + ref.string() + " --resume --case-set unsteady.inner_max=7", log), 0);
  EXPECT_EQ(slurp(log).find("resumed from"), std::string::npos) << slurp(log);
  // ... and says so, per run.
  EXPECT_NE(slurp(log).find("is of another resolved case"), std::string::npos) << slurp(log);
  // ... naming what differs.
  EXPECT_NE(slurp(log).find("changed: unsteady.inner_max ("), std::string::npos) << slurp(log);
}

// A full disk while writing each output: exit 4 with the file and the
// system's reason, no temporary file left, nothing else broken.
TEST(FaultInjection, FullDiskForEveryOutputKind) {
  const std::string shim =
      std::string("LD_PRELOAD=") + OSPREY_FAIL_WRITE_LIB + " ASAN_OPTIONS=verify_asan_link_order=0";
  struct Probe {
    std::string what, args, file;
  };
  const fs::path tiny = scratch("fullish");
  // The inputs of ibl and analyze: outputs of small runs.
  const fs::path base = scratch("full_inputs");
  ASSERT_EQ(run(kAero + " --set unsteady.periods=0.5 -o " + base.string(), base.string() + ".log"),
            0);
  const std::string steady = kSteady + " --set run.max_iterations=5";
  const std::string aero = kAero + " --set unsteady.periods=0.5";
  const fs::path sbase = scratch("full_inputs_steady");
  ASSERT_EQ(
      run(kSteady + " --set run.max_iterations=30 -o " + sbase.string(), sbase.string() + ".log"),
      0);
  const std::string ibl =
      "ibl " + (sbase / "surface.csv").string() + " --mach 0.8 --reynolds 6e6 --ncrit 9 --no-plots";
  const std::string analyze = "analyze " + (base / "response.csv").string() + " --no-plots";
  const std::vector<Probe> probes = {
      {"steady", steady, "case.toml"},       {"steady", steady, "checkpoint.h5"},
      {"steady", steady, "history.csv"},     {"steady", steady, "summary.json"},
      {"steady", steady, "surface.csv"},     {"steady", steady, "flow.h5"},
      {"steady", steady, "flow.xdmf"},       {"aeroelastic", aero, "checkpoint.bin"},
      {"aeroelastic", aero, "response.csv"}, {"aeroelastic", aero, "steps.csv"},
      {"aeroelastic", aero, "peaks.csv"},    {"aeroelastic", aero, "summary.json"},
      {"aeroelastic", aero, "surface.csv"},  {"flutter", kFlutter, "evaluation.json"},
      {"flutter", kFlutter, "sweep.csv"},    {"flutter", kFlutter, "boundary.csv"},
      {"flutter", kFlutter, "summary.json"}, {"ibl", ibl, "bl.csv"},
      {"ibl", ibl, "summary.json"},          {"analyze", analyze, "summary.json"},
      {"analyze", analyze, "peaks.csv"}};
  int k = 0;
  for (const Probe& p : probes) {
    const fs::path out = scratch("full" + std::to_string(k++));
    const fs::path log = out.string() + ".log";
    const int rc =
        run(p.args + " -o " + out.string(), log, shim + " OSPREY_FAIL_WRITE=" + p.file + ".tmp.");
    const std::string text = slurp(log);
    EXPECT_EQ(rc, 4) << p.what << " " << p.file << ":\n" << text;
    EXPECT_NE(text.find(p.file), std::string::npos) << p.what << " " << p.file << ":\n" << text;
    EXPECT_NE(text.find("No space left on device"), std::string::npos)
        << p.what << " " << p.file << ":\n"
        << text;
    EXPECT_FALSE(fs::exists(out / p.file)) << p.what << " " << p.file;
    if (fs::exists(out)) {
      EXPECT_FALSE(has_temporaries(out)) << p.what << " " << p.file;
    }
  }
  // An earlier checkpoint stays valid when the next one cannot be written:
  // the restart in the same folder fails at its checkpoint, the old file
  // restarts as before.
  const fs::path keep = scratch("full_keep");
  ASSERT_EQ(run(steady + " -o " + keep.string(), keep.string() + ".log"), 0);
  const std::string before = slurp(keep / "checkpoint.h5");
  const fs::path copy = keep.parent_path() / "full_keep_checkpoint.h5";
  fs::copy_file(keep / "checkpoint.h5", copy, fs::copy_options::overwrite_existing);
  EXPECT_EQ(run(steady + " -o " + keep.string() + " --set run.restart=" + copy.string(),
                keep.string() + ".2.log", shim + " OSPREY_FAIL_WRITE=checkpoint.h5.tmp."),
            4);
  EXPECT_EQ(slurp(keep / "checkpoint.h5"), before);
  EXPECT_FALSE(has_temporaries(keep));
  EXPECT_EQ(run(steady + " -o " + tiny.string() +
                    " --set run.restart=" + (keep / "checkpoint.h5").string(),
                tiny.string() + ".log"),
            0);
}

// Damaged checkpoints are refused before any of their content is used.
TEST(FaultInjection, TruncatedAndBitFlippedCheckpointsAreRefused) {
  const fs::path st = scratch("ck_steady"), ae = scratch("ck_aero");
  ASSERT_EQ(run(kSteady + " --set run.max_iterations=5 -o " + st.string(), st.string() + ".log"),
            0);
  ASSERT_EQ(run(kAero + " --set unsteady.periods=0.25 -o " + ae.string(), ae.string() + ".log"), 0);
  struct File {
    fs::path path;
    std::string restart;  // the command and key that read it
  };
  const std::vector<File> files = {{st / "checkpoint.h5", kSteady + " --set run.restart="},
                                   {ae / "checkpoint.bin", kAero + " --set unsteady.restart="}};
  int k = 0;
  for (const File& f : files) {
    const std::string good = slurp(f.path);
    ASSERT_GT(good.size(), 1000u);
    std::vector<std::string> bad;
    for (int t = 0; t < 6; ++t) {  // one flipped bit anywhere, the header included
      std::string b = good;
      const size_t at = t == 0 ? 3 : static_cast<size_t>(uniform(0, 1) * (b.size() - 1));
      b[at] = static_cast<char>(b[at] ^ (1 << (t % 8)));
      bad.push_back(b);
    }
    for (double frac : {0.0, 0.3, 0.999}) bad.push_back(good.substr(0, good.size() * frac));
    bad.push_back(good + "x");  // extended
    for (const std::string& b : bad) {
      const fs::path p = f.path.parent_path() / ("damaged" + std::to_string(k++));
      std::ofstream(p, std::ios::binary) << b;
      const fs::path out = scratch("ck_out" + std::to_string(k));
      const int rc = run(f.restart + p.string() + " -o " + out.string(), out.string() + ".log");
      const std::string text = slurp(out.string() + ".log");
      EXPECT_TRUE(rc == 2 || rc == 4) << f.path << " variant " << k << " rc " << rc << "\n" << text;
      EXPECT_NE(text.find(p.string()), std::string::npos) << text;
      EXPECT_FALSE(fs::exists(out / "summary.json")) << text;
    }
  }
}

// A multigrid run that breaks: the cycle is rerun with a check after every
// update, so the message names the first broken cell (here on a coarse level,
// before the corrections spread it), and diverged.h5 holds the state the cycle
// started from (finite everywhere) with that cell marked. Before the rerun
// the check found the NaN only once it had spread over the whole grid and
// named cell (0, 0) of an all-NaN field.
TEST(FaultInjection, MultigridDivergenceNamesTheFirstBrokenCell) {
  const fs::path start = scratch("div_start"), out = scratch("div");
  ASSERT_EQ(
      run(kSteady + " --set run.max_iterations=20 -o " + start.string(), start.string() + ".log"),
      0);
  const int rc = run(kSteady + " --set numerics.cfl=10 --set run.restart=" +
                         (start / "checkpoint.h5").string() + " -o " + out.string(),
                     out.string() + ".log");
  const std::string text = slurp(out.string() + ".log");
  ASSERT_EQ(rc, 3) << text;
  EXPECT_NE(text.find("non-physical state after the"), std::string::npos) << text;
  EXPECT_NE(text.find("last good checkpoint"), std::string::npos) << text;
  EXPECT_EQ(summary(out)["status"], "diverged");
  const osprey::io::FileData d = osprey::io::read_file((out / "diverged.h5").string());
  ASSERT_EQ(d.blocks.size(), 1u);
  long marked = 0, finite = 0, cells = 0;
  for (const auto& [name, v] : d.blocks[0].cell_fields) {
    if (name == "diverged")
      for (double x : v) marked += x == 1.0;
    if (name == "density")
      for (double x : v) finite += std::isfinite(x) && x > 0, ++cells;
  }
  EXPECT_EQ(finite, cells) << "the dumped state is the last good one";
  EXPECT_GE(marked, 1);
  EXPECT_LE(marked, 16) << "one cell of a level at most 2 coarsenings down";
  // The message names the marked cells.
  const size_t at = text.find("in block 0 cell");
  EXPECT_NE(at, std::string::npos) << text;
}

// An unsteady run whose inner iterations break redoes the step from its start
// at a quarter of the CFL number, up to unsteady.cfl_retries times. Restarted
// at CFL 48 (the case runs at 6; 24 and 12 already break in the first step's
// first cycle), every step breaks at 48 and 12 and is redone at 3: the run is
// then the run at CFL 3, bit for bit, because a broken try leaves nothing
// behind (the structure, W^n, rho nu~^n and the cycle count are restored).
// With one retry it stops as before, naming the try and its CFL.
TEST(FaultInjection, BrokenRealStepsAreRedoneAtASmallerCfl) {
  const fs::path start = scratch("backoff_start"), low = scratch("backoff_cfl3"),
                 high = scratch("backoff_cfl48"), short_ = scratch("backoff_one_retry");
  ASSERT_EQ(
      run(kAero + " --set unsteady.periods=0.25 -q -o " + start.string(), start.string() + ".log"),
      0);
  const std::string cont = kAero + " --set unsteady.periods=0.5 --set unsteady.restart=" +
                           (start / "checkpoint.bin").string() + " -o ";
  ASSERT_EQ(run(cont + low.string() + " --set numerics.cfl=3", low.string() + ".log"), 0);
  ASSERT_EQ(run(cont + high.string() + " --set numerics.cfl=48", high.string() + ".log"), 0)
      << slurp(high.string() + ".log");
  EXPECT_EQ(slurp(low / "response.csv"), slurp(high / "response.csv"));
  EXPECT_EQ(slurp(low / "steps.csv"), slurp(high / "steps.csv"));
  const auto s = summary(high);
  EXPECT_EQ(s["retried_steps"].get<long>(), 8) << "every step of the run (9 to 16)";
  EXPECT_EQ(summary(low)["retried_steps"].get<long>(), 0);
  const std::string text = slurp(high.string() + ".log");
  EXPECT_NE(text.find("real step 9 redone at 0.0625 of the CFL number (2 tries broke; the "
                      "last: real step 9, cycle"),
            std::string::npos)
      << text;
  const int rc = run(cont + short_.string() + " --set numerics.cfl=48 --set unsteady.cfl_retries=1",
                     short_.string() + ".log");
  const std::string failed = slurp(short_.string() + ".log");
  EXPECT_EQ(rc, 3) << failed;
  EXPECT_NE(failed.find("real step 9, cycle"), std::string::npos) << failed;
  EXPECT_NE(failed.find("(the step's try 2, at 0.25 of the CFL number)"), std::string::npos)
      << failed;
  EXPECT_EQ(summary(short_)["status"], "diverged");
}

// `-o` at the folder of the case file, named case.toml: refused, nothing written.
TEST(FaultInjection, OutputFolderHoldingTheCaseFileIsRefused) {
  const fs::path dir = scratch("own_case");
  fs::create_directories(dir);
  fs::copy_file(kInputs + "quickstart.toml", dir / "case.toml");
  const std::string before = slurp(dir / "case.toml");
  const fs::path log = dir.string() + ".log";
  EXPECT_EQ(run("run " + (dir / "case.toml").string() + " -o " + dir.string(), log), 2);
  EXPECT_NE(slurp(log).find("never overwrites its inputs"), std::string::npos) << slurp(log);
  EXPECT_EQ(slurp(dir / "case.toml"), before);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

// A restart's console line and summary.json count the same iterations.
TEST(FaultInjection, RestartReportsTheSameCountsOnConsoleAndSummary) {
  const fs::path a = scratch("count_a"), b = scratch("count_b");
  ASSERT_EQ(run(kSteady + " --set run.max_iterations=5 -o " + a.string(), a.string() + ".log"), 0);
  ASSERT_EQ(run(kSteady + " --set run.max_iterations=20 --set run.restart=" +
                    (a / "checkpoint.h5").string() + " -o " + b.string(),
                b.string() + ".log"),
            0);
  const auto s = summary(b);
  EXPECT_EQ(s["iterations"].get<long>(), 25);
  EXPECT_EQ(s["cycles"].get<long>(), 20);
  EXPECT_NE(slurp(b.string() + ".log").find("done: 25 iterations (20 in this run, restarted at 5)"),
            std::string::npos)
      << slurp(b.string() + ".log");
}
