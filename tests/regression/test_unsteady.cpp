// Unsteady runs on a small NACA 0012 C-grid (SPEC §7-9): the temporal order
// of BDF2 dual time stepping for a forced pitching airfoil, the release
// procedure as specified, a bit-identical restart of a coupled aeroelastic
// run from its checkpoint (also from the older format 1), and of a forced
// RANS-SA run with forced transition.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/cfd_aero_model.hpp"
#include "driver/unsteady_run.hpp"
#include "mesh/grid_options.hpp"
#include "structure/structure_options.hpp"
#include "support/device_access.hpp"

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

// The checkpoint `in` (format 3) rewritten in format 1, the layout before the
// SA state was part of checkpoints: header "...-1", the records "solver",
// "sa_*" and "crc32" left out (a format-1 file never had them), and the flow
// fields as the raw bytes of one process's whole views (ghosts included; the
// ghosts here are 0: a restart refills them before using them). Records:
// 64-bit name length, name, 64-bit data length, data.
void write_format1(const std::string& in, const std::string& out, const driver::FlowSolver& s) {
  std::ifstream f(in, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string all = ss.str();
  size_t p = all.find('\n') + 1;
  std::string o = "OSPREY-UNSTEADY-CHECKPOINT-1\n";
  auto length = [&]() {
    uint64_t n;
    std::memcpy(&n, all.data() + p, sizeof n);
    p += sizeof n;
    return static_cast<size_t>(n);
  };
  const auto& w = s.fields(0).w;
  const auto& e = s.geometry().ext;
  const size_t nv = w.extent(1), nj = w.extent(2), ni = w.extent(3);
  auto raw = [&](const std::string& interior) {
    std::vector<double> v(interior.size() / sizeof(double)), r(w.span(), 0.0);
    std::memcpy(v.data(), interior.data(), interior.size());
    size_t k = 0;
    for (int b = 0; b < e.nb; ++b)
      for (size_t q = 0; q < nv; ++q)
        for (int j = 0; j < e.nj_h(b); ++j)
          for (int i = 0; i < e.ni_h(b); ++i)
            r[((b * nv + q) * nj + j + osprey::NG) * ni + i + osprey::NG] = v[k++];
    return std::string(reinterpret_cast<const char*>(r.data()), r.size() * sizeof(double));
  };
  auto put = [&](const std::string& name, const std::string& data) {
    const uint64_t n = name.size(), d = data.size();
    o.append(reinterpret_cast<const char*>(&n), sizeof n);
    o += name;
    o.append(reinterpret_cast<const char*>(&d), sizeof d);
    o += data;
  };
  while (p < all.size()) {
    const size_t nn = length();
    const std::string name = all.substr(p, nn);
    p += nn;
    const size_t nd = length();
    const std::string data = all.substr(p, nd);
    p += nd;
    if (name == "solver" || name == "crc32" || name.rfind("sa_", 0) == 0) continue;
    put(name, name == "w" || name == "w_n" || name == "w_nm1" ? raw(data) : data);
  }
  std::ofstream(out, std::ios::binary) << o;
}

std::string load_error(driver::UnsteadyRun& run, const std::string& path) {
  try {
    run.read_checkpoint(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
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

  // The same checkpoint in format 1 (before the SA state was added) holds the
  // whole state of an Euler run: it continues bit-identically too.
  const std::string ck1 = std::filesystem::temp_directory_path() / "osprey_unsteady_restart_f1.bin";
  write_format1(ck, ck1, *a->solver);
  auto c = make_case("isogai_euler_m0825_vf060.toml", sets);
  c->run->read_checkpoint(ck1);
  while (c->run->steps_done() < c->run->total_steps()) c->run->step();
  const st::ResponseSeries& rc = c->run->response();
  ASSERT_EQ(rc.size(), ra.size());
  for (size_t k = 0; k < ra.size(); ++k) {
    EXPECT_EQ(ra.h_over_b[k], rc.h_over_b[k]) << "sample " << k;
    EXPECT_EQ(ra.cl[k], rc.cl[k]) << "sample " << k;
  }
  EXPECT_EQ(a->run->steps_csv(), c->run->steps_csv());
  std::filesystem::remove(ck);
  std::filesystem::remove(ck1);
}

namespace {

// Interior cells whose rho nu~ differs between two runs of the same case.
template <class Case>
long nut_differences(const Case& a, const Case& b) {
  osprey::testing::HostField4 na(a.solver->viscous_level().t.nt),
      nb(b.solver->viscous_level().t.nt);
  const Geometry& g = a.solver->geometry();
  long differ = 0;
  for (int blk = 0; blk < g.ext.nb; ++blk)
    for (int j = 0; j < g.ext.nj_h(blk); ++j)
      for (int i = 0; i < g.ext.ni_h(blk); ++i) differ += na(blk, 0, j, i) != nb(blk, 0, j, i);
  return differ;
}

}  // namespace

// Forced pitch of the RANS-SA CT5 case on the coarse grid (Re 1e6), with
// forced transition on the upper surface whose intermittency is recomputed
// from the wall pressure every 3 cycles: a checkpoint at step 4 of 8
// continues the loads, the step log and rho nu~ bit-identically (nu~ with its
// two BDF2 histories, gamma_tr and the cycle count are in the checkpoint).
// The checkpoint rewritten in format 1 (no SA state) is refused with the file
// and the reason, and so is the RANS-SA checkpoint for an Euler case.
TEST(Unsteady, RansSaForcedPitchRestartsBitIdentically) {
  const std::vector<std::string> sets = coarse(
      {"flow.reynolds=1e6", "grid.reynolds=1e6", "unsteady.steps_per_period=16",
       "unsteady.periods=0.5", "unsteady.inner_max=6", "unsteady.inner_drop=2",
       "transition.xtr_upper=0.1", "transition.update_interval=3", "multigrid.pre_smooth=1"});
  auto a = make_case("naca0012_ct5_sa.toml", sets);
  ASSERT_TRUE(a->solver->turbulent());
  a->run->start(60, 10);
  const std::string ck = std::filesystem::temp_directory_path() / "osprey_unsteady_sa_restart.bin";
  while (a->run->steps_done() < a->run->total_steps()) {
    a->run->step();
    if (a->run->steps_done() == 4) a->run->write_checkpoint(ck);
  }
  auto b = make_case("naca0012_ct5_sa.toml", sets);
  b->run->read_checkpoint(ck);
  EXPECT_EQ(b->run->steps_done(), 4);
  while (b->run->steps_done() < b->run->total_steps()) b->run->step();
  const st::ResponseSeries &ra = a->run->response(), &rb = b->run->response();
  ASSERT_EQ(ra.size(), 9u);
  ASSERT_EQ(rb.size(), ra.size());
  for (size_t k = 0; k < ra.size(); ++k) {
    EXPECT_EQ(ra.alpha_deg[k], rb.alpha_deg[k]) << "sample " << k;
    EXPECT_EQ(ra.cl[k], rb.cl[k]) << "sample " << k;
    EXPECT_EQ(ra.cm[k], rb.cm[k]) << "sample " << k;
    EXPECT_EQ(ra.cd[k], rb.cd[k]) << "sample " << k;
  }
  EXPECT_EQ(a->run->steps_csv(), b->run->steps_csv());
  EXPECT_NE(ra.cl[8], ra.cl[4]);  // the loads do change over the continued steps
  EXPECT_EQ(nut_differences(*a, *b), 0);

  const std::string ck1 =
      std::filesystem::temp_directory_path() / "osprey_unsteady_sa_restart_f1.bin";
  write_format1(ck, ck1, *a->solver);
  auto c = make_case("naca0012_ct5_sa.toml", sets);
  const std::string e1 = load_error(*c->run, ck1);
  EXPECT_NE(e1.find(ck1), std::string::npos) << e1;
  EXPECT_NE(e1.find("format 1"), std::string::npos) << e1;
  auto d = make_case("naca0012_ct5_euler.toml", coarse({}));
  const std::string e2 = load_error(*d->run, ck);
  EXPECT_NE(e2.find(ck), std::string::npos) << e2;
  EXPECT_NE(e2.find("rans-sa"), std::string::npos) << e2;
  std::printf("format 1 for RANS-SA: %s\nEuler case, RANS-SA checkpoint: %s\n", e1.c_str(),
              e2.c_str());
  std::filesystem::remove(ck);
  std::filesystem::remove(ck1);
}

// The line-implicit smoother in dual time (docs/lusgs.md, "Line-implicit"):
// the mean-flow line factors and the SA Gauss-Seidel sweeps are built afresh
// from the state in every step, so a checkpoint at step 2 of 4 continues the
// loads, the step log and rho nu~ bit-identically; and its inner iterations
// converge: each step reaches the density and SA drops within the cap (with
// the case file's four fine-level smoothing steps per cycle).
TEST(Unsteady, LineImplicitRansPitchRestartsBitIdentically) {
  const std::vector<std::string> sets =
      coarse({"flow.reynolds=1e6", "grid.reynolds=1e6", "unsteady.steps_per_period=16",
              "unsteady.periods=0.25", "unsteady.inner_max=12", "unsteady.inner_drop=2",
              "numerics.smoother=lusgs-lines"});
  auto a = make_case("naca0012_ct5_sa.toml", sets);
  a->run->start(60, 10);
  const std::string ck = std::filesystem::temp_directory_path() / "osprey_unsteady_lines.bin";
  while (a->run->steps_done() < a->run->total_steps()) {
    a->run->step();
    if (a->run->steps_done() == 2) a->run->write_checkpoint(ck);
  }
  auto b = make_case("naca0012_ct5_sa.toml", sets);
  b->run->read_checkpoint(ck);
  while (b->run->steps_done() < b->run->total_steps()) b->run->step();
  const st::ResponseSeries &ra = a->run->response(), &rb = b->run->response();
  ASSERT_EQ(ra.size(), 5u);
  ASSERT_EQ(rb.size(), ra.size());
  for (size_t k = 0; k < ra.size(); ++k) {
    EXPECT_EQ(ra.cl[k], rb.cl[k]) << "sample " << k;
    EXPECT_EQ(ra.cd[k], rb.cd[k]) << "sample " << k;
  }
  EXPECT_EQ(a->run->steps_csv(), b->run->steps_csv());
  EXPECT_EQ(nut_differences(*a, *b), 0);
  std::istringstream csv(a->run->steps_csv());
  std::string line;
  std::getline(csv, line);  // header: step,tau,t_flow,cycles,drop,drop_sa,...
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> c;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) c.push_back(x);
    ASSERT_GE(c.size(), 6u) << line;
    EXPECT_GE(std::stod(c[4]), 2.0) << "step " << c[0] << ": density drop " << c[4];
    EXPECT_GE(std::stod(c[5]), 2.0) << "step " << c[0] << ": SA drop " << c[5];
    std::printf("step %s: %s cycles, density drop %s, SA drop %s\n", c[0].c_str(), c[3].c_str(),
                c[4].c_str(), c[5].c_str());
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  std::filesystem::remove(ck);
}

// With RANS-SA a real step ends only when the SA residual has dropped by
// inner_drop as well as the density residual (both reported in steps.csv).
// With the explicit smoother (the case file's line-implicit one converges
// both) the SA residual on this grid falls far more slowly than the density one
// (0.07-0.33 against 1.9-2.2 orders in the 40 cycles of each step), so a stop on the
// density alone would end the steps with nu~ (and mu_T) lagging the motion:
// here every step must run to the cap although its density drop is reached.
TEST(Unsteady, RansInnerStopWaitsForTheSaResidual) {
  const double target = 1.5;
  const int cap = 40;
  auto a =
      make_case("naca0012_ct5_sa.toml",
                coarse({"flow.reynolds=1e6", "grid.reynolds=1e6", "unsteady.steps_per_period=16",
                        "unsteady.periods=0.25", "unsteady.inner_max=40", "unsteady.inner_drop=1.5",
                        "numerics.smoother=rk", "multigrid.pre_smooth=1"}));
  a->run->start(60, 10);
  while (a->run->steps_done() < a->run->total_steps()) a->run->step();
  std::istringstream csv(a->run->steps_csv());
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line.rfind("step,tau,t_flow,cycles,drop,drop_sa,res_rho,converged,", 0), 0u) << line;
  int rows = 0, held = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::istringstream row(line);
    for (std::string x; std::getline(row, x, ',');) v.push_back(std::stod(x));
    ASSERT_EQ(v.size(), 13u) << line;
    const double cycles = v[3], drop = v[4], drop_sa = v[5];
    const bool converged = v[7] == 1.0;
    EXPECT_TRUE(std::isfinite(drop_sa)) << line;
    if (converged) {
      EXPECT_GE(drop, target) << line;
      EXPECT_GE(drop_sa, target) << line;
    } else {
      EXPECT_EQ(cycles, cap) << line;
    }
    held += !converged && drop >= target && drop_sa < target;
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_GT(held, 0);  // the SA criterion did hold steps back
  std::printf("%s", a->run->steps_csv().c_str());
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
  // "key '...'": the key the check blames, not the --set text the message also quotes.
  EXPECT_NE(message({"motion.kind=\"release\""}).find("key 'motion.kind'"), std::string::npos);
  EXPECT_NE(message({"case.type=\"aeroelastic\""}).find("key 'motion.kind'"), std::string::npos);
  EXPECT_NE(message({"unsteady.inner_min=60"}).find("key 'unsteady.inner_min'"), std::string::npos);
  EXPECT_EQ(message({}), "");
}

// The CFD plug-in of the flutter search: one (Mach, V_F) evaluation is a coupled
// run with that Mach number and speed index, returning the whole response and
// the end of the release, which the search's assessment turns into a growth rate.
TEST(Unsteady, CfdAeroModelEvaluatesOneSpeedIndex) {
  st::SectionParams p = st::isogai_case_a();
  driver::CfdAeroModel m(
      input("isogai_euler_m0825_vf060.toml"), p, "", true,
      driver::every_run(coarse({"unsteady.steps_per_period=16", "unsteady.periods=5",
                                "unsteady.inner_max=8", "unsteady.inner_drop=2"})));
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
