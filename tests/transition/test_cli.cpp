// End to end through the `osprey` executable (issue 21): `osprey ibl` on
// XFOIL 6.99's NACA 0012 DUMP (alpha 2, N_crit 9) gives the library's answer;
// the same rows out of order are refused (exit 2, naming the file, the line and
// the reason) instead of giving another answer; a C_p above the stagnation
// value is clipped and reported within the tolerance and refused beyond it.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "transition/surface_csv.hpp"
#include "xfoil_data.hpp"

namespace fs = std::filesystem;
namespace tr = osprey::transition;
namespace tt = osprey::transition::testing;

namespace {

fs::path scratch(const std::string& name) {
  fs::path p =
      fs::temp_directory_path() / ("osprey_transition_cli_" + std::to_string(::getpid())) / name;
  fs::create_directories(p.parent_path());
  return p;
}

int run(const std::string& args, const fs::path& log) {
  std::string cmd = std::string("OSPREY_PYTHON=/bin/false ") + OSPREY_BIN + " " + args + " >" +
                    log.string() + " 2>&1";
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The DUMP's surface rows as x,y,<column> text, value(i) for row i.
template <class F>
std::string csv(const tr::WallSurface& w, const std::string& column, F value) {
  std::string s = "x,y," + column + "\n";
  char b[160];
  for (std::size_t i = 0; i < w.x.size(); ++i) {
    std::snprintf(b, sizeof b, "%.5f,%.5f,%.17g\n", w.x[i], w.y[i], value(i));
    s += b;
  }
  return s;
}

tr::WallSurface dump() {
  return tt::read_dump(tt::case_path(tt::xfoil_data_dir(), 9, 2.0, "bl"), 0.16, 2.88e6);
}

const char* kArgs = " --mach 0.16 --reynolds 2.88e6 --ncrit 9 --no-plots";

// Isentropic C_p of the edge speed u = U_e/U_inf at M 0.16, gamma 1.4.
double cp_of(double u) {
  const double m2 = 0.16 * 0.16;
  return (std::pow(1.0 + 0.2 * m2 * (1.0 - u * u), 3.5) - 1.0) / (0.7 * m2);
}

}  // namespace

TEST(OspreyIbl, ShuffledRowsAreRefusedNotAnsweredDifferently) {
  const tr::WallSurface w = dump();
  const fs::path good = scratch("a2.csv"), out = scratch("a2_out");
  std::ofstream(good) << csv(w, "ue", [&](std::size_t i) { return w.ue[i]; });
  ASSERT_EQ(run("ibl " + good.string() + kArgs + " -o " + out.string(), scratch("a2.log")), 0)
      << slurp(scratch("a2.log"));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  // The library's answer on the same rows, exactly.
  tr::FreeStream f;
  f.mach = 0.16;
  f.reynolds = 2.88e6;
  f.p_inf = 1.0 / f.gamma;
  tr::TransitionOptions o;
  o.model.recovery = std::sqrt(0.72);  // as the command sets it
  const tr::TransitionResult r = tr::predict_transition(
      tr::wall_surface_from_table(tr::read_surface_csv(good.string()), f), o);
  EXPECT_EQ(j["xtr_upper"].get<double>(), r.upper.x_tr);
  EXPECT_EQ(j["xtr_lower"].get<double>(), r.lower.x_tr);
  EXPECT_NEAR(r.upper.x_tr, 0.3219, 1e-3);  // XFOIL: 0.3219 / 0.7056
  EXPECT_NEAR(r.lower.x_tr, 0.7056, 1e-3);

  // Rows shuffled (a fixed permutation): refused, nothing written.
  std::vector<std::size_t> order(w.x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = (i * 97 + 13) % order.size();
  tr::WallSurface s = w;
  for (std::size_t i = 0; i < order.size(); ++i) {
    s.x[i] = w.x[order[i]];
    s.y[i] = w.y[order[i]];
    s.ue[i] = w.ue[order[i]];
  }
  const fs::path bad = scratch("a2_shuffled.csv"), bout = scratch("a2_shuffled_out");
  std::ofstream(bad) << csv(s, "ue", [&](std::size_t i) { return s.ue[i]; });
  const fs::path log = scratch("a2_shuffled.log");
  EXPECT_EQ(run("ibl " + bad.string() + kArgs + " -o " + bout.string(), log), 2) << slurp(log);
  const std::string m = slurp(log);
  EXPECT_NE(m.find("osprey: input error: " + bad.string() + ":"), std::string::npos) << m;
  EXPECT_NE(m.find("leading edge (smallest x, line "), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(bout / "summary.json"));

  // Two neighbouring rows of the lower surface swapped (rows 200 and 201, lines
  // 202 and 203): the smallest change of order is refused too.
  s = w;
  std::swap(s.x[200], s.x[201]);
  std::swap(s.y[200], s.y[201]);
  std::swap(s.ue[200], s.ue[201]);
  std::ofstream(bad) << csv(s, "ue", [&](std::size_t i) { return s.ue[i]; });
  EXPECT_EQ(run("ibl " + bad.string() + kArgs + " -o " + bout.string(), log), 2) << slurp(log);
  EXPECT_NE(slurp(log).find(bad.string() + ":203: x = "), std::string::npos) << slurp(log);
}

TEST(OspreyIbl, CpAboveTheStagnationValueIsReportedOrRefused) {
  const tr::WallSurface w = dump();
  // The row nearest the stagnation point (smallest |U_e|).
  std::size_t k = 0;
  for (std::size_t i = 0; i < w.ue.size(); ++i)
    if (std::abs(w.ue[i]) < std::abs(w.ue[k])) k = i;
  const double cp0 = cp_of(0.0);
  const fs::path in = scratch("cp.csv"), out = scratch("cp_out"), log = scratch("cp.log");
  // Within the tolerance: clipped to C_p0, and said so.
  std::ofstream(in) << csv(w, "cp",
                           [&](std::size_t i) { return i == k ? cp0 + 5e-4 : cp_of(w.ue[i]); });
  ASSERT_EQ(run("ibl " + in.string() + kArgs + " -o " + out.string(), log), 0) << slurp(log);
  const std::string line = ":" + std::to_string(k + 2);
  EXPECT_NE(slurp(log).find("warning: " + in.string() + ": 1 cp value above the stagnation"),
            std::string::npos)
      << slurp(log);
  EXPECT_NE(slurp(log).find("(line " + std::to_string(k + 2) + ")"), std::string::npos)
      << slurp(log);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  const nlohmann::json& c = j["cp_above_stagnation"];
  EXPECT_EQ(c["clipped"].get<int>(), 1);
  EXPECT_NEAR(c["max_excess"].get<double>(), 5e-4, 1e-12);
  EXPECT_EQ(c["max_excess_line"].get<int>(), static_cast<int>(k + 2));
  EXPECT_NEAR(c["cp0"].get<double>(), cp0, 1e-14);
  EXPECT_EQ(c["tolerance"].get<double>(), 1e-3);

  // Beyond it: refused, naming the line.
  std::ofstream(in) << csv(w, "cp",
                           [&](std::size_t i) { return i == k ? cp0 + 2e-3 : cp_of(w.ue[i]); });
  EXPECT_EQ(run("ibl " + in.string() + kArgs + " -o " + scratch("cp_bad_out").string(), log), 2)
      << slurp(log);
  EXPECT_NE(slurp(log).find(in.string() + line + ": cp "), std::string::npos) << slurp(log);
  EXPECT_NE(slurp(log).find("stagnation value"), std::string::npos) << slurp(log);

  // Without an excess the summary says so (and ue input has no such entry).
  std::ofstream(in) << csv(w, "cp", [&](std::size_t i) { return cp_of(w.ue[i]); });
  ASSERT_EQ(run("ibl " + in.string() + kArgs + " -o " + out.string(), log), 0) << slurp(log);
  EXPECT_EQ(slurp(log).find("warning"), std::string::npos) << slurp(log);
  const nlohmann::json z = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(z["cp_above_stagnation"]["clipped"].get<int>(), 0);
  EXPECT_TRUE(z["cp_above_stagnation"]["max_excess_line"].is_null());
}
