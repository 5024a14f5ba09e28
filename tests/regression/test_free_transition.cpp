// Free transition coupled to RANS-SA (transition.mode = "free", issue 22) on
// a coarse NACA 0012 C-grid (64 + 2 x 16 by 16 cells, two multigrid levels):
// the updates follow their schedule and fill transition.csv; a steady run
// and a forced-pitch unsteady run restarted from their checkpoints continue
// the uninterrupted runs bit for bit (x_tr state, gamma_tr, nu~, W, the
// records); response.csv carries x_tr and still reads as a response.
// The grid is far too coarse for a meaningful x_tr: these tests are of the
// coupling's mechanics and state, the physics is in docs/transition.md §11.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/free_transition.hpp"
#include "driver/run_outputs.hpp"
#include "driver/steady_run.hpp"
#include "driver/unsteady_run.hpp"
#include "mesh/grid_options.hpp"
#include "structure/response.hpp"
#include "structure/structure_options.hpp"
#include "support/case_runner.hpp"
#include "support/device_access.hpp"

using namespace osprey;
namespace st = osprey::structure;

namespace {

// The grid and numerics of every case here; `free_keys` adds the schedule.
std::vector<std::string> coarse(std::vector<std::string> extra, bool free_keys = true) {
  std::vector<std::string> s = {
      "grid.cells_airfoil=64", "grid.cells_wake=16", "grid.cells_normal=16", "grid.far_field=15",
      "grid.levels=2",         "multigrid.levels=2", "numerics.cfl=2"};
  if (free_keys)
    for (const char* k : {"transition.first_update=4", "transition.update_interval=3",
                          "transition.xtr_initial=0.2"})
      s.push_back(k);
  s.insert(s.end(), extra.begin(), extra.end());
  return s;
}

struct Case {
  std::unique_ptr<Schema> schema;  // the Config refers to it
  std::unique_ptr<Config> cfg;
  std::unique_ptr<driver::FlowSolver> solver;
  std::unique_ptr<driver::UnsteadyRun> run;
};

std::unique_ptr<Case> make_case(const std::string& file, const std::vector<std::string>& sets,
                                bool unsteady) {
  auto c = std::make_unique<Case>();
  c->schema = std::make_unique<Schema>();
  driver::declare_case_options(*c->schema);
  c->cfg =
      std::make_unique<Config>(Config::load(*c->schema, osprey::testing::input_path(file), sets));
  c->solver = std::make_unique<driver::FlowSolver>(mesh::build_grid(*c->cfg),
                                                   driver::solver_options(*c->cfg));
  if (unsteady)
    c->run = std::make_unique<driver::UnsteadyRun>(
        *c->solver, st::TypicalSection(st::section_from_config(*c->cfg)),
        st::motion_from_config(*c->cfg), st::start_from_config(*c->cfg),
        driver::unsteady_settings(*c->cfg));
  return c;
}

long differing(const Geometry& g, const Field4& a, const Field4& b, int nv) {
  osprey::testing::HostField4 ha(a), hb(b);
  long n = 0;
  for (int k = 0; k < g.ext.nb; ++k)
    for (int v = 0; v < nv; ++v)
      for (int j = 0; j < g.ext.nj_h(k); ++j)
        for (int i = 0; i < g.ext.ni_h(k); ++i) n += ha(k, v, j, i) != hb(k, v, j, i);
  return n;
}

void expect_same_flow(driver::FlowSolver& a, driver::FlowSolver& b) {
  const Geometry& g = a.geometry();
  EXPECT_EQ(differing(g, a.fields().w, b.fields().w, NVAR), 0);
  EXPECT_EQ(differing(g, a.viscous_level().t.nt, b.viscous_level().t.nt, 1), 0);
  EXPECT_EQ(differing(g, a.viscous_level().t.gamma, b.viscous_level().t.gamma, 1), 0);
  ASSERT_TRUE(a.free_transition() && b.free_transition());
  EXPECT_EQ(a.free_transition()->state_text(), b.free_transition()->state_text());
  EXPECT_EQ(a.free_transition()->csv(), b.free_transition()->csv());
}

int rows(const std::string& csv) {
  int n = -1;  // the header
  std::istringstream in(csv);
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

}  // namespace

TEST(FreeTransition, SteadyUpdatesAndBitIdenticalRestart) {
  const int n = 12;
  const auto sets = coarse({});
  auto a = make_case("naca0012_free_m016.toml", sets, false);
  ASSERT_TRUE(a->solver->free_transition());
  driver::SteadyIterator ia(*a->solver);
  const std::string ck =
      (std::filesystem::temp_directory_path() / "osprey_free_transition_restart.h5").string();
  double r0 = 0;
  for (int k = 0; k < 2 * n; ++k) {
    const auto st = ia.next();
    if (k < 10) r0 = std::max(r0, st.norms.rms[0]);
    if (k == n - 1) driver::write_steady_checkpoint(*a->solver, ck, n, r0);
  }
  // Updates before cycles 4, 7, ..., 22 (the count of cycles run before each).
  const driver::FreeTransition& ft = *a->solver->free_transition();
  EXPECT_EQ(ft.state().updates + ft.state().failures, 7);
  EXPECT_EQ(rows(ft.csv()), 7);
  EXPECT_EQ(ft.csv().find("\n4,0,nan,") != std::string::npos, true) << ft.csv();
  EXPECT_GE(ft.state().updates, 1);
  // x_tr moved from the initial 0.2 by omega times the predictions' pull.
  EXPECT_NE(ft.xtr_upper(), 0.2);
  std::printf("%s", ft.csv().c_str());

  auto b = make_case("naca0012_free_m016.toml", sets, false);
  const driver::SteadyRestart rs = driver::restart_steady(*b->solver, ck);
  EXPECT_TRUE(rs.note.empty()) << rs.note;
  driver::SteadyIterator ib(*b->solver, rs.iteration, rs.residual_reference);
  for (int k = 0; k < n; ++k) ib.next();
  expect_same_flow(*a->solver, *b->solver);

  // A checkpoint of a fully turbulent run starts the free transition afresh
  // from its flow, and says so.
  auto t =
      make_case("naca0012_free_m016.toml", coarse({"transition.mode=\"turbulent\""}, false), false);
  driver::SteadyIterator it(*t->solver);
  for (int k = 0; k < 3; ++k) it.next();
  driver::write_steady_checkpoint(*t->solver, ck, 3, 1.0);
  auto f = make_case("naca0012_free_m016.toml", sets, false);
  const driver::SteadyRestart rf = driver::restart_steady(*f->solver, ck);
  EXPECT_NE(rf.note.find("no free-transition state"), std::string::npos) << rf.note;
  EXPECT_EQ(f->solver->free_transition()->xtr_upper(), 0.2);
  EXPECT_EQ(f->solver->free_transition()->state().updates, 0);
  std::filesystem::remove(ck);
}

TEST(FreeTransition, OptionErrorsNameTheKey) {
  Schema schema;
  driver::declare_case_options(schema);
  auto error = [&](const std::vector<std::string>& sets) {
    try {
      const Config c =
          Config::load(schema, osprey::testing::input_path("naca0012_free_m016.toml"), sets);
      (void)driver::solver_options(c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error({"transition.mode=\"forced\""}).find("transition.mode"), std::string::npos);
  EXPECT_NE(
      error({"transition.mode=\"turbulent\"", "transition.xtr_upper=0.1"}).find("transition.mode"),
      std::string::npos);
  // A free-transition key without a mode: "free" was meant and forgotten.
  try {
    const Config c = Config::parse(schema,
                                   "[flow]\nmodel = \"rans-sa\"\nmach = 0.16\nreynolds = 2.88e6\n"
                                   "[transition]\nncrit = 7.0\n",
                                   "no_mode.toml");
    (void)driver::solver_options(c);
    ADD_FAILURE() << "transition.ncrit without transition.mode was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("transition.ncrit"), std::string::npos) << e.what();
  }
  // With the mode chosen, a free case runs fully turbulent for comparison.
  EXPECT_EQ(error({"transition.mode=\"turbulent\""}), "");
  EXPECT_NE(error({"transition.relaxation=0"}).find("transition.relaxation"), std::string::npos);
  EXPECT_NE(error({"flow.model=\"laminar\""}).find("rans-sa"), std::string::npos);
  EXPECT_EQ(error({"transition.xtr_upper=0.3"}), "");  // a trip in free mode
}

TEST(FreeTransition, UnsteadyPitchUpdatesEveryStepAndRestartsBitIdentically) {
  const auto sets =
      coarse({"flow.reynolds=1e6", "grid.reynolds=1e6", "flow.mach=0.5", "transition.mode=\"free\"",
              "unsteady.steps_per_period=16", "unsteady.periods=0.5", "unsteady.inner_max=6",
              "unsteady.inner_drop=2", "multigrid.pre_smooth=1"});
  auto a = make_case("naca0012_ct5_sa.toml", sets, true);
  ASSERT_TRUE(a->solver->free_transition());
  a->run->start(30, 10);
  const long steady_updates = a->solver->free_transition()->state().updates +
                              a->solver->free_transition()->state().failures;
  EXPECT_EQ(steady_updates, 9);  // cycles 4, 7, ..., 28 of the steady start
  const std::string ck =
      std::filesystem::temp_directory_path() / "osprey_free_transition_unsteady.bin";
  while (a->run->steps_done() < a->run->total_steps()) {
    a->run->step();
    if (a->run->steps_done() == 4) a->run->write_checkpoint(ck);
  }
  const driver::FreeTransition& fa = *a->solver->free_transition();
  // One update per real step, none inside the steps' cycles.
  EXPECT_EQ(fa.state().updates + fa.state().failures, steady_updates + 8);
  auto b = make_case("naca0012_ct5_sa.toml", sets, true);
  b->run->read_checkpoint(ck);
  while (b->run->steps_done() < b->run->total_steps()) b->run->step();
  expect_same_flow(*a->solver, *b->solver);
  EXPECT_EQ(a->run->steps_csv(), b->run->steps_csv());
  EXPECT_EQ(a->run->response_csv(), b->run->response_csv());
  // steps.csv and response.csv carry x_tr per surface; `osprey analyze`'s
  // reader takes response.csv as it is.
  EXPECT_NE(a->run->steps_csv().find(",xtr_upper,xtr_lower\n"), std::string::npos);
  const std::string resp = a->run->response_csv();
  EXPECT_EQ(resp.rfind("tau,h_over_b,alpha_deg,eta1,eta2,cl,cm,cd,xtr_upper,xtr_lower\n", 0), 0u);
  const st::ResponseSeries r = st::parse_response_csv(resp, "response.csv");
  EXPECT_EQ(r.size(), 9u);
  std::printf("%s", resp.c_str());
  // A checkpoint of this run does not restart a case without free transition.
  auto c = make_case("naca0012_ct5_sa.toml",
                     coarse({"flow.reynolds=1e6", "grid.reynolds=1e6", "flow.mach=0.5",
                             "transition.mode=\"forced\"", "transition.xtr_upper=0.1",
                             "unsteady.steps_per_period=16"},
                            false),
                     true);
  try {
    c->run->read_checkpoint(ck);
    ADD_FAILURE() << "a free-transition checkpoint restarted a forced-transition case";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("free"), std::string::npos) << e.what();
  }
  std::filesystem::remove(ck);
}
