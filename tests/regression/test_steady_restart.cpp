// A steady RANS-SA run restarted from its checkpoint continues the
// uninterrupted run bit for bit: the conserved variables, rho nu~, the
// forced-transition intermittency (updated from the wall pressure every 3
// cycles, so the checkpoint at cycle 10 holds the one of cycle 9) and the
// point-vortex circulation of the far field (set from the lift after every
// cycle) all come back. Small RAE 2822 C-grid (64 + 2 x 16 by 16 cells, two
// multigrid levels with the full-multigrid start), transition at x/c 0.03.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "driver/case_options.hpp"
#include "driver/run_outputs.hpp"
#include "driver/steady_run.hpp"
#include "mesh/grid_options.hpp"
#include "support/case_runner.hpp"
#include "support/device_access.hpp"

using namespace osprey;

namespace {

const std::vector<std::string> kSets = {
    "grid.cells_airfoil=64", "grid.cells_wake=16",           "grid.cells_normal=16",
    "grid.levels=2",         "multigrid.levels=2",           "flow.reynolds=1e6",
    "grid.reynolds=1e6",     "transition.update_interval=3", "numerics.cfl=2"};

struct Solver {
  Schema schema;
  std::unique_ptr<Config> cfg;
  std::unique_ptr<driver::FlowSolver> solver;
  Solver() {
    driver::declare_case_options(schema);
    cfg = std::make_unique<Config>(
        Config::load(schema, osprey::testing::input_path("rae2822_case9_sa.toml"), kSets));
    solver =
        std::make_unique<driver::FlowSolver>(mesh::build_grid(*cfg), driver::solver_options(*cfg));
  }
};

// Differing interior values of component v of f between two solvers' fields.
long differing(const Geometry& g, const Field4& a, const Field4& b, int nv) {
  osprey::testing::HostField4 ha(a), hb(b);
  long n = 0;
  for (int k = 0; k < g.ext.nb; ++k)
    for (int v = 0; v < nv; ++v)
      for (int j = 0; j < g.ext.nj_h(k); ++j)
        for (int i = 0; i < g.ext.ni_h(k); ++i) n += ha(k, v, j, i) != hb(k, v, j, i);
  return n;
}

}  // namespace

TEST(SteadyRestart, RansWithTransitionAndVortexContinuesBitIdentically) {
  const int n = 10;
  Solver a;
  ASSERT_TRUE(a.solver->turbulent());
  ASSERT_TRUE(a.solver->options().bc.far.vortex);
  ASSERT_TRUE(a.solver->options().viscous.transition.active());
  a.solver->full_multigrid_start();
  driver::SteadyIterator ia(*a.solver);
  double r0 = 0;
  const std::string ck =
      (std::filesystem::temp_directory_path() / "osprey_steady_restart.h5").string();
  driver::SteadyIterator::Step last;
  for (int k = 0; k < 2 * n; ++k) {
    last = ia.next();
    if (k < 10) r0 = std::max(r0, last.norms.rms[0]);  // SteadyIterator's viscous reference
    if (k == n - 1) driver::write_steady_checkpoint(*a.solver, ck, n, r0);
  }

  Solver b;
  const driver::SteadyRestart rs = driver::restart_steady(*b.solver, ck);
  EXPECT_EQ(rs.iteration, n);
  EXPECT_EQ(rs.residual_reference, r0);
  driver::SteadyIterator ib(*b.solver, rs.iteration, rs.residual_reference);
  driver::SteadyIterator::Step lb;
  for (int k = 0; k < n; ++k) lb = ib.next();
  EXPECT_EQ(lb.iteration, 2 * n);
  for (int v = 0; v < NVAR; ++v) EXPECT_EQ(last.norms.rms[v], lb.norms.rms[v]) << "variable " << v;
  EXPECT_EQ(last.drop, lb.drop);
  const Geometry& g = a.solver->geometry();
  EXPECT_EQ(differing(g, a.solver->fields().w, b.solver->fields().w, NVAR), 0);
  EXPECT_EQ(differing(g, a.solver->viscous_level().t.nt, b.solver->viscous_level().t.nt, 1), 0);
  EXPECT_EQ(differing(g, a.solver->viscous_level().t.gamma, b.solver->viscous_level().t.gamma, 1),
            0);
  EXPECT_EQ(a.solver->options().bc.far.circulation, b.solver->options().bc.far.circulation);
  // The state does move over the continued cycles (the comparison is not of
  // a converged, frozen state).
  EXPECT_GT(last.norms.rms[0], 1e-6);
  std::filesystem::remove(ck);
}
