// Input errors through the `osprey` executable, as a user meets them (issue 21):
// every option error exits 2 as README says (not CLI11's 105/106), on every
// rank under mpiexec; an integer past int is refused as given, not wrapped;
// case.name cannot lead the outputs out of out/; a check that combines keys
// names the --set arguments that may have caused it.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/case_schema.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kCase = std::string(OSPREY_SOURCE_DIR) + "/inputs/quickstart.toml";

fs::path scratch() {
  static const fs::path p =
      fs::temp_directory_path() / ("osprey_input_errors_" + std::to_string(::getpid()));
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Result {
  int code;
  std::string log;
};

// `osprey ARGS` in `dir` (the scratch folder by default), optionally through
// mpiexec -n 2, with the environment assignments `env` ("NAME=value ...").
Result run_osprey(const std::string& args, bool mpi = false, const fs::path& dir = scratch(),
                  const std::string& env = "") {
  const fs::path log = scratch() / "log.txt";
  std::string launcher;
#ifdef OSPREY_MPIEXEC
  if (mpi) launcher = std::string(OSPREY_MPIEXEC) + " --allow-run-as-root --oversubscribe -n 2 ";
#endif
  const std::string cmd = "cd '" + dir.string() +
                          "' && OMP_NUM_THREADS=1 OSPREY_PYTHON=/bin/false " + env + " " +
                          launcher + OSPREY_BIN + " " + args + " >'" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(log)};
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST(CliErrors, OptionErrorsExitTwoHelpAndVersionZero) {
  // Unknown option, no sub-command, unknown sub-command, missing and nonexistent files.
  for (const char* args : {"run --no-such-option x.toml", "", "frobnicate", "run",
                           "run no_such_case.toml", "analyze"}) {
    const Result r = run_osprey(args);
    EXPECT_EQ(r.code, 2) << "osprey " << args << "\n" << r.log;
  }
  EXPECT_EQ(run_osprey("--version").code, 0);
  EXPECT_EQ(run_osprey("run --help").code, 0);
  EXPECT_EQ(run_osprey("--help").code, 0);
}

#ifdef OSPREY_MPIEXEC
TEST(CliErrors, OptionErrorsExitTwoOnEveryRank) {
  const Result r = run_osprey("run --no-such-option x.toml", true);
  EXPECT_EQ(r.code, 2) << r.log;
  EXPECT_EQ(run_osprey("--version", true).code, 0);
}
#endif

TEST(CliErrors, IntegerPastIntIsRefusedAsGiven) {
  const Result r = run_osprey("run " + kCase + " -o out_int --set grid.cells_airfoil=2147483648");
  EXPECT_EQ(r.code, 2) << r.log;
  EXPECT_TRUE(has(r.log, "'grid.cells_airfoil'")) << r.log;
  EXPECT_TRUE(has(r.log, "value 2147483648 ")) << r.log;
  EXPECT_FALSE(has(r.log, "-2147483648,")) << r.log;  // the wrapped value of the old message
}

TEST(CliErrors, CaseNameCannotLeaveTheOutputFolder) {
  const fs::path work = scratch() / "work";
  fs::create_directories(work);
  std::string text = slurp(kCase);
  const std::string from = "name = \"quickstart\"";
  ASSERT_TRUE(has(text, from));
  text.replace(text.find(from), from.size(), "name = \"../../escaped\"");
  std::ofstream(work / "case.toml") << text;
  const Result r = run_osprey("run case.toml", false, work);
  EXPECT_EQ(r.code, 2) << r.log;
  EXPECT_TRUE(has(r.log, "case.toml: key 'case.name'")) << r.log;
  EXPECT_FALSE(fs::exists(scratch() / "escaped"));
  const Result s = run_osprey("run case.toml --set case.name=/tmp/escaped", false, work);
  EXPECT_EQ(s.code, 2) << s.log;
  EXPECT_TRUE(has(s.log, "--set 'case.name=/tmp/escaped': key 'case.name'")) << s.log;
}

// The rule itself, on the configuration (run_control reads the name).
TEST(CliErrors, CaseNameIsOnePlainFileNameComponent) {
  osprey::Schema schema;
  osprey::driver::declare_case_options(schema);
  auto run_control_of = [&](const std::string& name_toml) {
    const std::string toml = "[case]\nname = " + name_toml + "\n[flow]\nmach = 0.5\n";
    return osprey::driver::run_control(osprey::Config::parse(schema, toml, "case.toml"));
  };
  for (const char* bad :
       {"\"\"", "\".\"", "\"..\"", "\"../x\"", "\"a/b\"", "\"/abs\"", "'a\\b'", "\"a\\u0000b\""}) {
    try {
      run_control_of(bad);
      ADD_FAILURE() << "accepted case.name = " << bad;
    } catch (const osprey::InputError& e) {
      EXPECT_TRUE(has(e.what(), "case.toml: key 'case.name'")) << e.what();
    }
  }
  EXPECT_EQ(run_control_of("\"naca0012_m0.8-a1.25\"").name, "naca0012_m0.8-a1.25");
  EXPECT_EQ(run_control_of("\"...\"").name, "...");
  // Not given: the default (empty) stands for the case file's stem.
  EXPECT_EQ(osprey::driver::run_control(
                osprey::Config::parse(schema, "[flow]\nmach = 0.5\n", "case.toml"))
                .name,
            "");
}

TEST(CliErrors, AConflictOfOverridesNamesThem) {
  const Result r = run_osprey("run " + kCase +
                              " -o out_conflict --set case.type=forced --set unsteady.inner_min=10 "
                              "--set unsteady.inner_max=5");
  EXPECT_EQ(r.code, 2) << r.log;
  EXPECT_TRUE(has(r.log, "--set 'unsteady.inner_min=10'")) << r.log;
  EXPECT_TRUE(has(r.log, "--set 'unsteady.inner_max=5'")) << r.log;
  const Result s = run_osprey(
      "run " + kCase + " -o out_conflict --set run.max_iterations=5 --set run.max_iterations=x");
  EXPECT_EQ(s.code, 2) << s.log;
  EXPECT_TRUE(has(s.log, "--set 'run.max_iterations=x': key 'run.max_iterations'")) << s.log;
}

// The launch thresholds' override (kernels/kokkos_types.hpp) is input too.
TEST(CliErrors, ABadLaunchThresholdOverrideIsNamed) {
  for (const char* v : {"12,x,3", "1,2", "1,2,3,4", "-1,2,3"}) {
    const Result r = run_osprey("run " + kCase + " -o out_thresholds", false, scratch(),
                                std::string("OSPREY_SERIAL_WORK=") + v);
    EXPECT_EQ(r.code, 2) << v << "\n" << r.log;
    EXPECT_TRUE(has(r.log, std::string("OSPREY_SERIAL_WORK='") + v + "'")) << r.log;
  }
}
