// End to end through the `osprey` executable: `analyze` reproduces the growth
// rate of a synthetic response to 1e-6 relative and names bad input;
// `flutter-boundary` on the documented Isogai example finds the flutter speed
// index of the eigenvalue analysis within 0.5%.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "structure/response.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  fs::path p =
      fs::temp_directory_path() / ("osprey_structure_cli_" + std::to_string(::getpid())) / name;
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

nlohmann::json read_json(const fs::path& p) {
  return nlohmann::json::parse(slurp(p));
}

}  // namespace

TEST(OspreyAnalyze, ReproducesTheGrowthRateOfASyntheticResponse) {
  // The seed's figure-2.10 growth rate on a response that starts after a transient.
  const double a = 0.007936, w = 0.7134, dt = 2 * M_PI / w / 256;
  osprey::structure::ResponseSeries r;
  for (long long k = 0; k * dt < 300; ++k) {
    double t = k * dt;
    r.tau.push_back(t);
    r.h_over_b.push_back(0.00335 * std::exp(a * t) * std::sin(w * t + 1.1));
    r.alpha_deg.push_back(0.2 * std::exp(a * t) * std::sin(w * t + 0.9));
  }
  fs::path csv = scratch("synthetic_response.csv"), out = scratch("analyze_out");
  osprey::structure::write_response_csv(csv.string(), r);
  ASSERT_EQ(run("analyze " + csv.string() + " --vf 0.6 -o " + out.string(), scratch("analyze.log")),
            0)
      << slurp(scratch("analyze.log"));
  nlohmann::json j = read_json(out / "summary.json");
  double g = j["growth_rate"].get<double>();
  std::printf(
      "osprey analyze: growth_rate %.12f (exact %.6f, rel. error %.2e), frequency_ratio %.8f\n", g,
      a, std::abs(g / a - 1), j["frequency_ratio"].get<double>());
  EXPECT_NEAR(g / a, 1.0, 1e-6);
  EXPECT_NEAR(j["frequency_ratio"].get<double>(), w, 1e-6);
  EXPECT_NEAR(j["kappa"].get<double>(), w / (0.6 * std::sqrt(60.0)), 1e-6);
  EXPECT_EQ(j["classification"], "unstable_about_original");
  for (const char* key :
       {"mean_h_over_b", "mean_alpha_deg", "lco_h_over_b", "lco_alpha_deg", "time_to_lco"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(fs::exists(out / "peaks.csv"));
  osprey::structure::ResponseSeries back =
      osprey::structure::read_response_csv((out / "response.csv").string());
  EXPECT_EQ(back.size(), r.size());
  EXPECT_FALSE(back.has_eta);  // the input had no eta columns: written as nan, read as absent

  // A given tau0 moves the fit start.
  ASSERT_EQ(run("analyze " + csv.string() + " --tau0 50 --no-plots -o " + out.string(),
                scratch("a2.log")),
            0);
  nlohmann::json j2 = read_json(out / "summary.json");
  EXPECT_GE(j2["tau0"].get<double>(), 50.0);
  EXPECT_NEAR(j2["growth_rate"].get<double>() / a, 1.0, 1e-6);
}

TEST(OspreyAnalyze, BadInputNamesTheColumn) {
  fs::path csv = scratch("bad.csv");
  std::ofstream(csv) << "tau,h_over_b\n0,0\n1,1\n2,0\n";
  fs::path log = scratch("bad.log");
  EXPECT_NE(run("analyze " + csv.string() + " -o " + scratch("bad_out").string(), log), 0);
  EXPECT_NE(slurp(log).find("alpha_deg"), std::string::npos) << slurp(log);
}

TEST(OspreyFlutterBoundary, IsogaiExampleMatchesTheEigenvalueReference) {
  fs::path out = scratch("flutter_out"), log = scratch("flutter.log");
  std::string input = std::string(OSPREY_SOURCE_DIR) + "/inputs/isogai_analytic_flutter.toml";
  ASSERT_EQ(
      run("flutter-boundary " + input + " -o " + out.string() + " --set flutter.plots=false", log),
      0)
      << slurp(log);
  nlohmann::json j = read_json(out / "summary.json");
  ASSERT_FALSE(j["flutter_speed_index"].is_null()) << slurp(log);
  double vf = j["flutter_speed_index"].get<double>();
  double ref = j["eigenvalue_reference"][0]["vf"].get<double>();
  std::printf("osprey flutter-boundary: V_F* = %.6f, eigenvalue reference %.6f (%.4f %%)\n", vf,
              ref, 100 * (vf - ref) / ref);
  EXPECT_LT(std::abs(vf - ref) / ref, 0.005);
  EXPECT_TRUE(fs::exists(out / "sweep.csv"));
  EXPECT_TRUE(fs::exists(out / "flutter_points.csv"));
  EXPECT_TRUE(fs::exists(out / "case.toml"));

  // An unknown key is refused with its name.
  fs::path bad = scratch("bad_case.toml");
  std::ofstream(bad) << "[structure]\nmass_ratio = 60\n";
  fs::path blog = scratch("bad_case.log");
  EXPECT_NE(
      run("flutter-boundary " + bad.string() + " -o " + scratch("bad_case_out").string(), blog), 0);
  EXPECT_NE(slurp(blog).find("structure.mass_ratio"), std::string::npos) << slurp(blog);
  // flutter.periods is the CFD runs' length: with the analytic model it is refused.
  fs::path plog = scratch("periods.log");
  EXPECT_EQ(run("flutter-boundary " + input + " -o " + scratch("periods_out").string() +
                    " --set flutter.periods=10",
                plog),
            2);
  EXPECT_NE(slurp(plog).find("flutter.periods"), std::string::npos) << slurp(plog);
  // So are the overrides of a case file.
  fs::path clog = scratch("case_set.log");
  EXPECT_EQ(run("flutter-boundary " + input + " -o " + scratch("case_set_out").string() +
                    " --set 'flutter.mach_case_set=[\"0: numerics.cfl=2\"]'",
                clog),
            2);
  EXPECT_NE(slurp(clog).find("'flutter.mach_case_set': only the CFD model"), std::string::npos)
      << slurp(clog);
}

// Issue 27: the class of the motion per sample on the analytic boundary (a
// linear system, one equilibrium): stable about the original equilibrium below
// V_F*, unstable above (samples within vf_tolerance of V_F*, whose growth rate
// is round-off, left out); boundary.csv keeps flutter_points.csv's columns and
// row first and adds the classes on either side; summary.json lists every
// sample with its class, means and recorded response. The plots are asked for
// with an interpreter that fails (OSPREY_PYTHON=/bin/false): the run succeeds.
TEST(OspreyFlutterBoundary, AnalyticSamplesCarryTheirClass) {
  const std::string input = std::string(OSPREY_SOURCE_DIR) + "/inputs/isogai_analytic_flutter.toml";
  const fs::path out = scratch("classes_out"), log = scratch("classes.log");
  ASSERT_EQ(run("flutter-boundary " + input + " -o " + out.string() +
                    " --set flutter.plots=true --set flutter.write_responses=true",
                log),
            0)
      << slurp(log);
  const nlohmann::json j = read_json(out / "summary.json");
  ASSERT_FALSE(j["flutter_speed_index"].is_null()) << slurp(log);
  const double vf_star = j["flutter_speed_index"].get<double>();
  auto split = [](const std::string& line) {
    std::vector<std::string> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    return v;
  };
  std::istringstream sweep(slurp(out / "sweep.csv"));
  std::string line;
  std::getline(sweep, line);
  const std::vector<std::string> head = split(line);
  auto col = [&](const std::string& name) {
    const size_t k = std::find(head.begin(), head.end(), name) - head.begin();
    EXPECT_LT(k, head.size()) << name;
    return k;
  };
  const size_t cvf = col("vf"), ccls = col("class"), cmh = col("mean_h_over_b"),
               cma = col("mean_alpha_deg"), clh = col("lco_h_over_b");
  col("mean_cl"), col("mean_cm"), col("lco_alpha_deg");
  EXPECT_EQ(head[15], "growth_rate_dt0");  // the existing columns first, unchanged
  int below = 0, above = 0, rows = 0;
  while (std::getline(sweep, line)) {
    const std::vector<std::string> r = split(line);
    ASSERT_EQ(r.size(), head.size()) << line;
    ++rows;
    const double vf = std::stod(r[cvf]);
    EXPECT_TRUE(std::isfinite(std::stod(r[cmh])) && std::isfinite(std::stod(r[cma]))) << line;
    EXPECT_EQ(r[clh], "nan") << line;  // no limit cycle in a linear system
    if (std::abs(vf - vf_star) <= 1e-5) continue;
    EXPECT_EQ(r[ccls], vf < vf_star ? "stable_about_original" : "unstable_about_original") << line;
    ++(vf < vf_star ? below : above);
  }
  EXPECT_GE(below, 8);
  EXPECT_GE(above, 3);

  const std::string pts = slurp(out / "flutter_points.csv");
  const std::string bnd = slurp(out / "boundary.csv");
  std::istringstream ps(pts), bs(bnd);
  std::string ph, bh, prow, brow;
  std::getline(ps, ph), std::getline(bs, bh), std::getline(ps, prow), std::getline(bs, brow);
  EXPECT_EQ(bh, ph + ",class_below,class_above");
  EXPECT_EQ(brow, prow + ",stable_about_original,unstable_about_original");
  EXPECT_FALSE(std::getline(bs, brow)) << bnd;  // one equilibrium: no class-change row

  ASSERT_EQ(j["samples"].size(), static_cast<size_t>(rows));
  for (const auto& s : j["samples"]) {
    ASSERT_TRUE(s["response"].is_string()) << s.dump();
    EXPECT_TRUE(fs::exists(out / s["response"].get<std::string>())) << s.dump();
    EXPECT_FALSE(s["new_equilibrium"].get<bool>());
  }
  ASSERT_EQ(j["class_ranges"].size(), 2u) << j["class_ranges"].dump();
  EXPECT_EQ(j["class_ranges"][0]["class"], "stable_about_original");
  EXPECT_EQ(j["class_ranges"][1]["class"], "unstable_about_original");
  EXPECT_LE(j["class_ranges"][0]["vf_to"].get<double>(), vf_star);
  EXPECT_GT(j["class_ranges"][1]["vf_from"].get<double>(), vf_star);
  EXPECT_TRUE(j["class_changes"].empty());
}

// Issue 26: flutter.aero = "rom" with the analytic Wagner aerodynamics standing
// in for the CFD (exactly linear): the boundary from the identified model's
// eigenvalues equals the analytic time-domain boundary of the same file to
// 0.5 % (the acceptance) and the eigenvalue reference to 1e-6
// (identification of a linear system of order 12 from noise-free data is exact
// to round-off; test_rom.cpp). boundary.csv marks the point as the ROM's, and
// the time-domain confirmation brackets it.
TEST(OspreyFlutterBoundary, RomBoundaryEqualsTheAnalyticOne) {
  const std::string input = std::string(OSPREY_SOURCE_DIR) + "/inputs/isogai_analytic_flutter.toml";
  const fs::path td = scratch("rom_td_out"), rom = scratch("rom_out");
  ASSERT_EQ(run("flutter-boundary " + input + " -o " + td.string() + " --set flutter.plots=false",
                scratch("rom_td.log")),
            0);
  const fs::path log = scratch("rom.log");
  ASSERT_EQ(run("flutter-boundary " + input + " -o " + rom.string() +
                    " --set flutter.aero=rom --set rom.confirm=true --set flutter.plots=false",
                log),
            0)
      << slurp(log);
  const nlohmann::json a = read_json(td / "summary.json"), b = read_json(rom / "summary.json");
  ASSERT_FALSE(b["flutter_speed_index"].is_null()) << slurp(log);
  const double vtd = a["flutter_speed_index"].get<double>();
  const double vrom = b["flutter_speed_index"].get<double>();
  const double vref = b["eigenvalue_reference"][0]["vf"].get<double>();
  std::printf("ROM V_F* %.7f, analytic time domain %.7f (%.4f %%), eigenvalues %.7f\n", vrom, vtd,
              100 * (vrom - vtd) / vtd, vref);
  EXPECT_LT(std::abs(vrom - vtd) / vtd, 0.005);
  EXPECT_LT(std::abs(vrom - vref) / vref, 1e-6);
  EXPECT_EQ(b["rom_source"], "analytic");
  ASSERT_EQ(b["confirmation"].size(), 1u);
  EXPECT_TRUE(b["confirmation"][0]["confirmed"].get<bool>());
  const std::string csv = slurp(rom / "boundary.csv");
  EXPECT_NE(csv.find(",rom,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",time_domain,"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(rom / "modes.csv"));
  // Every traced branch's sign changes: mode 1 only, in the sweep interval of V_F*.
  ASSERT_EQ(b["mode_crossings"].size(), 1u) << b["mode_crossings"].dump();
  EXPECT_EQ(b["mode_crossings"][0]["label"], "mode 1");
  EXPECT_LE(b["mode_crossings"][0]["vf_lo"].get<double>(), vref);
  EXPECT_GE(b["mode_crossings"][0]["vf_hi"].get<double>(), vref);
  EXPECT_TRUE(fs::exists(rom / "rom/analytic/rom.json"));
  // The written model, read back through rom.models, gives the same boundary
  // (nlohmann::json writes doubles that read back exactly).
  const fs::path again = scratch("rom_again_out");
  ASSERT_EQ(run("flutter-boundary " + input + " -o " + again.string() +
                    " --set flutter.aero=rom --set flutter.plots=false --set 'rom.models=[\"" +
                    (rom / "rom/analytic/rom.json").string() + "\"]'",
                scratch("rom_again.log")),
            0)
      << slurp(scratch("rom_again.log"));
  EXPECT_EQ(read_json(again / "summary.json")["flutter_speed_index"].get<double>(), vrom);
  // rom.max_validation_error: the model validates to ~2e-11 (above), so it is
  // valid by default (20 %) and not valid at a limit of half its own error:
  // then the point stays in boundary.csv flagged valid = 0 and gives no V_F*.
  EXPECT_TRUE(b["models"][0]["valid"].get<bool>());
  EXPECT_TRUE(b["points"][0]["valid"].get<bool>());
  EXPECT_NE(csv.find(",rom,nan,nan,yes,1,1\n"), std::string::npos) << csv;
  const nlohmann::json rj = read_json(rom / "rom/analytic/rom.json");
  const double verr =
      std::min(rj["validation_error"][0].get<double>(), rj["validation_error"][1].get<double>());
  ASSERT_GT(verr, 0.0);
  EXPECT_TRUE(rj["valid"].get<bool>());
  const fs::path strict = scratch("rom_strict_out");
  char limit[64];
  std::snprintf(limit, sizeof limit, "%.17g", 0.5 * verr);
  ASSERT_EQ(run("flutter-boundary " + input + " -o " + strict.string() +
                    " --set flutter.aero=rom --set flutter.plots=false --set 'rom.models=[\"" +
                    (rom / "rom/analytic/rom.json").string() +
                    "\"]' --set rom.max_validation_error=" + limit,
                scratch("rom_strict.log")),
            0)
      << slurp(scratch("rom_strict.log"));
  const nlohmann::json c = read_json(strict / "summary.json");
  EXPECT_TRUE(c["flutter_speed_index"].is_null()) << c.dump();
  ASSERT_EQ(c["points"].size(), 1u);
  EXPECT_FALSE(c["points"][0]["valid"].get<bool>());
  EXPECT_EQ(c["points"][0]["vf"].get<double>(), vrom);  // reported, not dropped
  EXPECT_FALSE(c["models"][0]["valid"].get<bool>());
  const std::string scsv = slurp(strict / "boundary.csv");
  EXPECT_NE(scsv.find(",rom,nan,nan,,1,0\n"), std::string::npos) << scsv;
  EXPECT_NE(slurp(scratch("rom_strict.log")).find("not valid"), std::string::npos);
  // A model file that is not one is refused with the file and the key named.
  const fs::path bad = scratch("not_a_rom.json");
  std::ofstream(bad) << "{\"format\": \"osprey-rom\", \"order\": 2}\n";
  const fs::path blog = scratch("rom_bad.log");
  EXPECT_EQ(run("flutter-boundary " + input + " -o " + scratch("rom_bad_out").string() +
                    " --set flutter.aero=rom --set rom.source=cfd",
                blog),
            2);
  EXPECT_NE(slurp(blog).find("flutter.case"), std::string::npos) << slurp(blog);
  EXPECT_EQ(run("flutter-boundary " + input + " -o " + scratch("rom_bad_out2").string() +
                    " --set flutter.aero=rom --set 'rom.models=[\"" + bad.string() + "\"]'",
                blog),
            2);
  EXPECT_NE(slurp(blog).find("rom.models"), std::string::npos) << slurp(blog);
  EXPECT_NE(slurp(blog).find("'A'"), std::string::npos) << slurp(blog);
}

// `flutter-boundary` on the small CFD case (tests/parallel/small_flutter.toml)
// with `set` exits 2 before any run (no runs/ folder), its log naming each
// of `names`.
static void expect_small_cfd_boundary_refused(const std::string& tag, const std::string& set,
                                              const std::vector<std::string>& names) {
  const std::string input = std::string(OSPREY_SOURCE_DIR) + "/tests/parallel/small_flutter.toml";
  const fs::path log = scratch(tag + ".log"), out = scratch(tag + "_out");
  EXPECT_EQ(run("flutter-boundary " + input + " -o " + out.string() + " --set " + set, log), 2);
  const std::string text = slurp(log);
  for (const std::string& n : names)
    EXPECT_NE(text.find(n), std::string::npos) << n << "\n" << text;
  EXPECT_FALSE(fs::exists(out / "runs")) << text;
}

// aero = cfd: the runs take [motion] from flutter.case, so a [motion] key of
// the boundary file that differs from the case's is refused before any run,
// naming the key, both values and the way to give it to the runs; the
// boundary file's own [motion] (equal to the case's) passes.
TEST(OspreyFlutterBoundary, CfdBoundaryRefusesAMotionKeyItsRunsWouldNotUse) {
  expect_small_cfd_boundary_refused("motion_unused", "motion.release_sign=-1",
                                    {"motion.release_sign", "flutter.case_set"});
}

// A record no longer than the release (flutter.periods 1, the release 1
// period of the same mode) has no free response: refused before any run,
// naming both keys, where it used to fail in the analysis after the runs.
TEST(OspreyFlutterBoundary, CfdBoundaryRefusesARecordThatEndsBeforeTheRelease) {
  expect_small_cfd_boundary_refused("record_short", "flutter.periods=1.0",
                                    {"flutter.periods", "motion.release_periods 1"});
}

// aero = cfd with free transition: each run's response.csv carries the x_tr
// of every sample (as `osprey run` writes it), the same as its steps.csv
// (sample k + 1 is step k's prediction, the first the steady start's). A
// coarse RANS-SA free-transition Isogai case, two V_F of 32 short steps.
TEST(OspreyFlutterBoundary, FreeTransitionRunsWriteTheirXtrInResponseCsv) {
  const fs::path input = scratch("free_boundary.toml");
  std::ofstream(input)
      << "[structure]\na = -2.0\nx_alpha = 1.8\nr_alpha2 = 3.48\nomega_ratio = 1.0\nmu = 60.0\n"
         "damping = [0.0, 0.0]\n[flutter]\naero = \"cfd\"\ncase = \""
      << OSPREY_SOURCE_DIR
      << "/inputs/isogai_sa_free_m080.toml\"\nmach = [0.8]\nvf_sweep = [0.5, 0.6]\n"
         "refine = \"interpolate\"\nperiods = 4.0\nmin_steps_per_period = 0\nskip_cycles = 0\n"
         "case_set = [\"unsteady.steps_per_period=8\", \"grid.cells_airfoil=96\", "
         "\"grid.cells_wake=16\", \"grid.cells_normal=32\", \"grid.levels=2\", "
         "\"multigrid.levels=2\", \"run.max_iterations=120\", \"unsteady.inner_max=4\", "
         "\"motion.release_periods=0.5\"]\n";
  const fs::path out = scratch("free_boundary_out"), log = scratch("free_boundary.log");
  ASSERT_EQ(run("flutter-boundary " + input.string() + " -o " + out.string() +
                    " --set flutter.plots=false",
                log),
            0)
      << slurp(log);
  // Rows of a CSV file as numbers by column name.
  auto table = [](const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      std::vector<std::string> cells;
      std::istringstream l(line);
      for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
      rows.push_back(cells);
    }
    return rows;
  };
  auto column = [](const std::vector<std::vector<std::string>>& t, const std::string& name) {
    const auto at = std::find(t[0].begin(), t[0].end(), name);
    EXPECT_NE(at, t[0].end()) << name;
    std::vector<double> v;
    for (std::size_t r = 1; r < t.size() && at != t[0].end(); ++r)
      v.push_back(std::stod(t[r][static_cast<std::size_t>(at - t[0].begin())]));
    return v;
  };
  int runs = 0;
  for (const auto& d : fs::directory_iterator(out / "runs")) {
    const auto resp = table(slurp(d.path() / "response.csv"));
    const auto steps = table(slurp(d.path() / "steps.csv"));
    for (const char* side : {"xtr_upper", "xtr_lower"}) {
      const std::vector<double> r = column(resp, side), s = column(steps, side);
      ASSERT_EQ(r.size(), s.size() + 1) << d.path() << " " << side;
      bool moved = false;
      for (std::size_t k = 0; k < s.size(); ++k) {
        // steps.csv prints 10 significant digits, response.csv 12.
        EXPECT_NEAR(r[k + 1], s[k], 1e-9 * std::fabs(s[k]) + 1e-12) << d.path() << " step " << k;
        EXPECT_GE(s[k], 0.0);
        EXPECT_LE(s[k], 1.0);
        moved = moved || s[k] != r[0];
      }
      EXPECT_TRUE(moved) << d.path() << " " << side << ": no prediction after the start";
    }
    ++runs;
  }
  EXPECT_EQ(runs, 2);
}

// `osprey identify` refuses a design that cannot work before any CFD: a record
// too short for a multisine up to rom.kmax, and a fixed unsteady.dtau (the step
// is the design's), each naming the key; exit 2.
TEST(OspreyIdentify, BadDesignNamesTheKey) {
  const std::string input = std::string(OSPREY_SOURCE_DIR) + "/inputs/isogai_euler_demo.toml";
  const fs::path log = scratch("identify_bad.log");
  EXPECT_EQ(
      run("identify " + input + " -o " + scratch("identify_bad").string() + " --set rom.length=10",
          log),
      2);
  EXPECT_NE(slurp(log).find("rom.length"), std::string::npos) << slurp(log);
  EXPECT_EQ(run("identify " + input + " -o " + scratch("identify_bad").string() +
                    " --set unsteady.dtau=0.1",
                log),
            2);
  EXPECT_NE(slurp(log).find("unsteady.dtau"), std::string::npos) << slurp(log);
}

// A stopped ROM search started again reads back the excitation runs it had
// finished (their case.toml equal to the run's) and gives the model it would
// have given, bit for bit; a run whose case.toml differs is run again.
TEST(OspreyIdentify, ReusesFinishedRunsBitForBit) {
  const std::string input = std::string(OSPREY_SOURCE_DIR) + "/inputs/isogai_euler_demo.toml";
  const fs::path dir = scratch("identify_reuse");
  const std::string cmd = "identify " + input + " -o " + dir.string() +
                          " --set rom.length=60 --set rom.validation_length=101"
                          " --set rom.steps_per_period=8 --set unsteady.inner_max=8"
                          " --set run.max_iterations=100";
  auto count = [](const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
  };
  const fs::path log = scratch("identify_reuse.log");
  ASSERT_EQ(run(cmd, log), 0) << slurp(log);
  EXPECT_EQ(count(slurp(log), "reusing the finished run"), 0u) << slurp(log);
  const std::string first = slurp(dir / "rom.json");
  ASSERT_FALSE(first.empty());

  ASSERT_EQ(run(cmd, log), 0) << slurp(log);
  EXPECT_EQ(count(slurp(log), "reusing the finished run"), 2u) << slurp(log);
  EXPECT_EQ(slurp(dir / "rom.json"), first);

  // Another set-up in the identification folder: that run again, the other read back.
  { std::ofstream(dir / "identification" / "case.toml", std::ios::app) << "# edited\n"; }
  ASSERT_EQ(run(cmd, log), 0) << slurp(log);
  EXPECT_EQ(count(slurp(log), "reusing the finished run"), 1u) << slurp(log);
  EXPECT_NE(slurp(log).find("reusing the finished run in " + (dir / "validation").string()),
            std::string::npos)
      << slurp(log);
  EXPECT_EQ(slurp(dir / "rom.json"), first);
}

// Issue 21: a response without 3 peaks (all zero, constant, two peaks) is
// "undetermined": summary.json is written with "stable", the growth rate and
// the frequency null and a note, and the command exits 2 naming the file and
// the reason (it used to exit 0 with "stable": true).
TEST(OspreyAnalyze, UndeterminedResponsesExitTwoWithNullStability) {
  const double w = 0.7134, dt = 2 * M_PI / w / 256;
  struct Probe {
    const char* name;
    double (*h)(double);
    double t_end;
  };
  const Probe probes[] = {
      {"zero", [](double) { return 0.0; }, 100.0},
      {"constant", [](double) { return 0.02; }, 100.0},
      {"two_peaks", [](double t) { return 0.01 * std::sin(0.7134 * t + 0.4); },
       1.8 * 2 * M_PI / 0.7134},
  };
  for (const Probe& p : probes) {
    osprey::structure::ResponseSeries r;
    for (long long k = 0; k * dt <= p.t_end; ++k) {
      r.tau.push_back(k * dt);
      r.h_over_b.push_back(p.h(k * dt));
      r.alpha_deg.push_back(-10.0 * p.h(k * dt));
    }
    const fs::path csv = scratch(std::string(p.name) + ".csv");
    const fs::path out = scratch(std::string(p.name) + "_out");
    const fs::path log = scratch(std::string(p.name) + ".log");
    osprey::structure::write_response_csv(csv.string(), r);
    EXPECT_EQ(run("analyze " + csv.string() + " --vf 0.6 --no-plots -o " + out.string(), log), 2)
        << p.name << ": " << slurp(log);
    EXPECT_NE(slurp(log).find("osprey: input error: " + csv.string() + ": stability undetermined"),
              std::string::npos)
        << p.name << ": " << slurp(log);
    ASSERT_TRUE(fs::exists(out / "summary.json")) << p.name;
    const nlohmann::json j = read_json(out / "summary.json");
    EXPECT_EQ(j["classification"], "undetermined") << p.name;
    EXPECT_TRUE(j["stable"].is_null()) << p.name;
    EXPECT_TRUE(j["growth_rate"].is_null()) << p.name;
    EXPECT_TRUE(j["frequency_ratio"].is_null()) << p.name;
    EXPECT_TRUE(j["frequency_ratio_spectrum"].is_null()) << p.name;
    EXPECT_TRUE(j["kappa"].is_null()) << p.name;
    EXPECT_FALSE(j["notes"].empty()) << p.name;
  }
}
