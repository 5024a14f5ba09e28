#include "driver/steady_batch.hpp"

#include <cmath>
#include <iostream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/commands.hpp"
#include "driver/interrupt.hpp"
#include "driver/steady_case.hpp"
#include "kernels/parallel.hpp"
#include "mesh/grid_options.hpp"

namespace osprey::driver {

std::string steady_batch_key(const SweepCaseRun& c) {
  try {
    std::vector<std::string> sets = c.sets;
    sets.push_back("flow.mach=0.5");
    sets.push_back("flow.alpha_deg=0.0");
    const Config cfg = Config::load(run_schema(), c.case_file, sets);
    if (cfg.string("case.type") != "steady" || cfg.string("flow.model") != "euler" ||
        cfg.string("numerics.smoother") != "rk" || cfg.has("run.restart"))
      return "";
    return cfg.dump();
  } catch (const std::exception&) {
    return "";
  }
}

namespace {

// The batch itself: throws DivergenceError when a state breaks, Interrupted on a signal.
void batch_iterations(std::vector<SteadyCase>& cs) {
  const int n = static_cast<int>(cs.size());
  const mesh::Grid grid = mesh::build_grid(cs[0].cfg);
  FlowSolver solver(grid, solver_options(cs[0].cfg), n);
  std::vector<FarFieldParams> far(n);
  for (int c = 0; c < n; ++c) far[c] = solver_options(cs[c].cfg).bc.far;
  solver.set_case_freestreams(far);
  for (SteadyCase& s : cs) {
    par::root_only([&] { write_file_atomic(s.out + "/case.toml", s.cfg.dump()); });
    s.hist = history_header(false);
  }
  solver.full_multigrid_start();
  // The options other than the free stream are equal (steady_batch_key).
  const RunControl& rc = cs[0].rc;
  const SolverOptions& opt = solver.options();
  std::vector<double> r0(n, 0.0), work(n, 0.0);
  std::vector<char> on(n, 1);
  std::vector<Real> cl(n, 0.0);
  long it = 0;
  while (std::find(on.begin(), on.end(), 1) != on.end()) {
    solver.iterate();
    ++it;
    const StateFault bad = solver.check_state();
    if (bad.found) throw DivergenceError("iteration " + std::to_string(it) + ": " + bad.describe());
    const std::vector<ResidualNorms>& norms = solver.case_norms();
    // SteadyIterator::next and the loop of `osprey run`, per running case:
    // the drop, the stop test, and whether the coefficients are needed (the
    // vortex every cycle, else the history rows), then those in one pass.
    std::vector<char> done(n, 0), row(n, 0), need(n, 0);
    for (int c = 0; c < n; ++c) {
      if (!on[c]) continue;
      SteadyCase& s = cs[c];
      if (!std::isfinite(norms[c].rms[0]))
        throw DivergenceError("iteration " + std::to_string(it) + ": the residual is not finite");
      s.it = it;
      if (r0[c] <= 0) r0[c] = norms[c].rms[0];
      s.drop = std::log10(r0[c] / norms[c].rms[0]);
      done[c] = s.drop >= rc.target_drop || it == rc.max_iterations;
      row[c] = it % rc.history_interval == 0 || done[c];
      need[c] = opt.bc.far.vortex || row[c];
    }
    if (std::find(need.begin(), need.end(), 1) != need.end()) {
      const std::vector<Coefficients> co = solver.case_coefficients(need, opt.xref, opt.yref);
      for (int c = 0; c < n; ++c)
        if (need[c]) cs[c].co = co[c];
    }
    for (int c = 0; c < n; ++c) {
      if (!on[c]) continue;
      cl[c] = cs[c].co.cl;
      if (row[c])
        append_history_row(
            cs[c], solver,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - cs[c].t0).count(),
            norms[c]);
      if (done[c]) work[c] = solver.work_units();
    }
    // The circulation follows the lift after every cycle of a running case
    // (also its last, as in its own run).
    if (opt.bc.far.vortex) solver.set_case_circulations_from_lift(cl, on);
    for (int c = 0; c < n; ++c)
      if (done[c]) on[c] = 0;
    solver.set_active_cases(on);
    if (const int sig = stop_signal(false))
      throw Interrupted(sig, signal_name(sig) + " in a batch of " + std::to_string(n) +
                                 " steady cases, iteration " + std::to_string(it) +
                                 " (a batch writes no checkpoints)");
  }
  // Each case's final state into a solver of its own: its outputs as its run writes them.
  const int nbc = solver.blocks_per_case();
  for (int c = 0; c < n; ++c) {
    FlowSolver one(grid, solver_options(cs[c].cfg));
    Kokkos::deep_copy(
        one.fields(0).w.view(),
        Kokkos::subview(solver.fields(0).w.view(), std::make_pair(c * nbc, (c + 1) * nbc),
                        Kokkos::ALL, Kokkos::ALL, Kokkos::ALL));
    one.set_iterations(cs[c].it);
    one.set_work_units(work[c]);
    one.set_circulation(solver.case_far(c).circulation);
    finish_steady_case(cs[c], one, r0[c]);
  }
}

}  // namespace

std::vector<std::string> run_steady_batch(const std::vector<SweepCaseRun>& in, bool quiet) {
  std::vector<std::string> err(in.size());
  std::vector<SteadyCase> cs;
  std::vector<size_t> which;
  for (size_t k = 0; k < in.size(); ++k) {
    try {
      cs.push_back(open_case(in[k].case_file, in[k].out, in[k].sets, quiet));
      which.push_back(k);
    } catch (const std::exception& e) {
      err[k] = e.what();
    }
  }
  bool alone = cs.size() < 2;
  if (!alone) {
    try {
      batch_iterations(cs);
    } catch (const DivergenceError& e) {
      if (!quiet)
        std::cout << "batch of " << cs.size() << " cases: " << e.what()
                  << "; running its cases one by one" << std::endl;
      alone = true;
    }
  }
  if (alone)
    for (size_t k : which) {
      try {
        run_case_file(in[k].case_file, in[k].out, in[k].sets, quiet);
      } catch (const Interrupted&) {
        throw;
      } catch (const std::exception& e) {
        err[k] = e.what();
      }
    }
  return err;
}

}  // namespace osprey::driver
