#include "driver/batch_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "kernels/host_partitions.hpp"

namespace osprey::driver {
namespace st = osprey::structure;

namespace {
// A case's section geometry and flow units (as UnsteadyRun makes them).
st::SectionGeometry geometry_of(const FlowSolver& s, const BatchCase& c) {
  return {s.options().chord, c.u.x_le, c.u.y_le, c.section.params().a};
}
st::FlowUnits units_of(const FlowSolver& s, const BatchCase& c) {
  return {s.options().bc.far.fs.mach, c.section.params().vf, c.section.params().mu};
}
}  // namespace

// One case of the batch: what UnsteadyRun holds for its run, less the flow.
struct BatchRun::Case {
  BatchCase in;
  st::SectionGeometry geo;
  st::FlowUnits units;
  RunTiming timing;
  double dt_flow = 0;
  std::unique_ptr<st::StructuralModel> model;
  st::RigidGridMotion motion;  // of its blocks now
  st::AeroLoads loads;
  st::ResponseSeries response;
  std::string steps_csv;
  long step = 0, total_cycles = 0, unconverged = 0;
  bool lco_reached = false, failed = false;
  bool done() const { return failed || step >= timing.total_steps || lco_reached; }
  st::RigidGridMotion rigid(const st::SectionMotion& m) const {
    return st::rigid_grid_motion(m, geo, units);
  }
  st::ResponseAnalysisOptions analysis_options() const {  // UnsteadyRun::analysis_options
    st::ResponseAnalysisOptions a;
    a.tau0 = in.u.fit_tau0;
    a.h0 = in.u.fit_h0;
    const double ff = st::free_response_start(in.section, in.motion);
    a.free_from = std::isfinite(ff) ? ff : 0.0;
    a.skip_cycles = in.u.skip_cycles;
    a.vf = in.section.params().vf;
    a.mu = in.section.params().mu;
    return a;
  }
};

BatchRun::BatchRun(FlowSolver& s, const std::vector<BatchCase>& cases) : s_(s) {
  if (static_cast<int>(cases.size()) != s.cases())
    throw std::logic_error("BatchRun: the solver holds another number of cases");
  // The steady batch of a sweep updates each case's vortex (steady_batch.cpp);
  // the coupled steps here would need the same per case.
  if (s.options().bc.far.vortex)
    throw InputError("--batch: no far-field vortex (its circulation follows each case's lift)");
  if (cases.size() == 1) {
    // Its own run: the same result (bit for bit), without the masks and
    // per-case coefficients (3-7 % of a 4608-cell case, perf/README.md).
    single_in_ = std::make_unique<BatchCase>(cases[0]);
    const BatchCase& c = *single_in_;
    single_ = std::make_unique<UnsteadyRun>(s, c.section, c.motion, c.start, c.u);
    return;
  }
  for (const BatchCase& bc : cases) {
    auto c = std::make_unique<Case>(
        Case{bc, {}, {}, {}, 0, nullptr, {}, {}, {}, {}, 0, 0, 0, false, false});
    c->geo = geometry_of(s, bc);
    c->units = units_of(s, bc);
    c->timing = unsteady_timing(bc.section, bc.motion, bc.u);
    c->dt_flow = c->units.tflow_from_tau(c->timing.dtau);
    c->model = st::make_structural_model(bc.section, bc.section.params().vf, bc.motion,
                                         c->timing.dtau, bc.start);
    c->steps_csv = "step,tau,t_flow,cycles,drop,res_rho,converged,h_over_b,alpha_deg,cl,cm_ea,cd\n";
    cases_.push_back(std::move(c));
  }
  // One reference geometry for all: the cases rotate about one elastic axis
  // and step in lockstep.
  const Case& c0 = *cases_[0];
  for (const auto& c : cases_) {
    if (c->geo.x_ea() != c0.geo.x_ea() || c->geo.y_ea() != c0.geo.y_ea())
      throw InputError("--batch: the cases of a batch need the same elastic axis (structure.a)");
    if (c->in.u.first_step_bdf2 != c0.in.u.first_step_bdf2)
      throw InputError("--batch: the cases of a batch need the same unsteady.first_step_bdf2");
  }
  flow_ = std::make_unique<DualTimeFlow>(s, c0.geo.x_ea(), c0.geo.y_ea());
}

BatchRun::~BatchRun() = default;

std::vector<st::AeroLoads> BatchRun::loads_of(const std::vector<char>& which) {
  // Moments about each case's current (translated) elastic axis.
  const int n = cases();
  std::vector<Real> x(n), y(n);
  for (int k = 0; k < n; ++k) {
    const st::RigidGridMotion& g = cases_[k]->motion;
    x[k] = g.pivot_x + g.dx;
    y[k] = g.pivot_y + g.dy;
  }
  const std::vector<Coefficients> c = s_.case_coefficients(which, x, y);
  std::vector<st::AeroLoads> out(n);
  for (int k = 0; k < n; ++k) out[k] = {c[k].cl, c[k].cm, c[k].cd};
  return out;
}

void BatchRun::start(const std::function<std::unique_ptr<FlowSolver>()>& make_single,
                     long max_iterations, double target_drop, StartCache* cache) {
  if (single_) {
    const BatchCase& in = *single_in_;
    const st::RigidGridMotion g =
        st::rigid_grid_motion(single_->structure().motion(), geometry_of(s_, in), units_of(s_, in));
    StartCache::Entry* e = nullptr;
    if (cache)
      for (StartCache::Entry& x : cache->entries)
        if (x.theta == g.theta && x.dx == g.dx && x.dy == g.dy) e = &x;
    if (e) {
      // The state of the earlier case's steady run, as a batch copies it
      // into its cases (below); start() with no cycles does the rest.
      Kokkos::deep_copy(s_.fields(0).w.view(), e->w);
      Kokkos::fence();
      s_.set_iterations(e->iterations);
      single_->start(0, target_drop);
      return;
    }
    s_.full_multigrid_start();  // as a batch's start converges each case (below)
    single_->start(max_iterations, target_drop);
    if (cache) {
      StartCache::Entry x{g.theta, g.dx, g.dy, {}, s_.iterations()};
      x.w = decltype(x.w)("batch_start_w", s_.fields(0).w.view().layout());
      Kokkos::deep_copy(x.w, s_.fields(0).w.view());
      Kokkos::fence();
      cache->entries.push_back(std::move(x));
    }
    return;
  }
  const int nbc = s_.blocks_per_case();
  std::vector<st::RigidGridMotion> g0(cases());
  for (int k = 0; k < cases(); ++k) {
    g0[k] = cases_[k]->rigid(cases_[k]->model->motion());
    g0[k].theta_dot = g0[k].vx = g0[k].vy = 0.0;  // the steady state is at rest
    cases_[k]->motion = g0[k];
  }
  // Each distinct start position once, on a solver of one case, exactly as
  // the case's own run converges it (UnsteadyRun::start after the
  // full-multigrid start); the state goes into every case that starts there.
  std::vector<char> started(cases(), 0);
  for (int k = 0; k < cases(); ++k) {
    if (started[k]) continue;
    std::unique_ptr<FlowSolver> one = make_single();
    const BatchCase& in = cases_[k]->in;
    UnsteadyRun run(*one, in.section, in.motion, in.start, in.u);
    one->full_multigrid_start();
    run.start(max_iterations, target_drop);
    for (int q = k; q < cases(); ++q) {
      if (started[q] || g0[q].theta != g0[k].theta || g0[q].dx != g0[k].dx || g0[q].dy != g0[k].dy)
        continue;
      started[q] = 1;
      const auto dst =
          Kokkos::subview(s_.fields(0).w.view(), std::make_pair(q * nbc, (q + 1) * nbc),
                          Kokkos::ALL, Kokkos::ALL, Kokkos::ALL);
      Kokkos::deep_copy(dst, one->fields(0).w.view());
    }
    s_.set_iterations(one->iterations());
  }
  Kokkos::fence();
  flow_->move_cases(g0);
  flow_->stop();
  flow_->reset_history();
  const std::vector<st::AeroLoads> loads = loads_of(std::vector<char>(cases(), 1));
  for (int k = 0; k < cases(); ++k) {
    Case& c = *cases_[k];
    c.loads = loads[k];
    c.response.clear();
    c.response.append(c.model->motion(), c.loads);
    c.step = 0;
  }
}

void BatchRun::fail(int k) {
  // Out of the batch; its blocks get the last accepted state (finite, so that
  // the state checks of the others' cycles do not find it again).
  Case& c = *cases_[k];
  c.failed = true;
  const int nbc = s_.blocks_per_case();
  const auto blocks = std::make_pair(k * nbc, (k + 1) * nbc);
  Kokkos::deep_copy(
      Kokkos::subview(s_.fields(0).w.view(), blocks, Kokkos::ALL, Kokkos::ALL, Kokkos::ALL),
      Kokkos::subview(flow_->wn().view(), blocks, Kokkos::ALL, Kokkos::ALL, Kokkos::ALL));
  Kokkos::fence();
}

void BatchRun::step() {
  if (single_) {
    if (single_failed_ || single_->done()) return;
    try {
      single_->step();
      ++case_steps_;
    } catch (const DivergenceError&) {
      single_failed_ = true;  // as a batch's broken case: run again on its own by the caller
    }
    return;
  }
  const int n = cases();
  std::vector<char> running(n, 0);
  std::vector<StepReport> r(n);
  std::vector<st::SectionMotion> m(n);
  std::vector<double> r0(n, 0.0), dt(n);
  bool bdf2 = false;
  for (int k = 0; k < n; ++k) {
    Case& c = *cases_[k];
    dt[k] = c.dt_flow;
    if (c.done()) continue;
    running[k] = 1;
    r[k].step = c.step + 1;
    m[k] = c.model->begin_step();
    bdf2 = c.step > 0 || c.in.u.first_step_bdf2;  // the same for all: lockstep
    c.motion = c.rigid(m[k]);
  }
  std::vector<st::RigidGridMotion> motions(n);
  for (int k = 0; k < n; ++k) motions[k] = cases_[k]->motion;
  flow_->begin_step_cases(dt, bdf2);
  flow_->move_cases(motions);
  const int inner_max = [&] {
    int v = 0;
    for (int k = 0; k < n; ++k)
      if (running[k]) v = std::max(v, cases_[k]->in.u.inner_max);
    return v;
  }();
  std::vector<char> stepping = running;  // still cycling in this step
  for (int it = 1; it <= inner_max; ++it) {
    for (int k = 0; k < n; ++k)
      if (stepping[k] && it > cases_[k]->in.u.inner_max) stepping[k] = 0;
    bool any = false;
    for (char v : stepping) any = any || v;
    if (!any) break;
    s_.set_active_cases(stepping);
    s_.iterate();
    // A broken case leaves the batch (it is run on its own by the caller).
    for (;;) {
      const StateFault bad = s_.check_state();
      if (!bad.found) break;
      const int k = bad.block / s_.blocks_per_case();
      if (k < 0 || k >= n || cases_[k]->failed)
        throw std::logic_error("batch: a non-physical state outside the running cases");
      fail(k);
      stepping[k] = running[k] = 0;
    }
    // The cases whose structure takes this cycle's loads, computed in one
    // pass (a case's loads read only its own blocks).
    std::vector<char> update(n, 0);
    bool any_update = false;
    for (int k = 0; k < n; ++k) {
      if (!stepping[k]) continue;
      if (!std::isfinite(s_.case_norms()[k].rms[0])) {
        fail(k);
        stepping[k] = running[k] = 0;
        continue;
      }
      update[k] =
          cases_[k]->model->responds_to_loads() && it % cases_[k]->in.u.structure_interval == 0;
      any_update = any_update || update[k];
    }
    const std::vector<st::AeroLoads> loads =
        any_update ? loads_of(update) : std::vector<st::AeroLoads>();
    bool moved = false;
    for (int k = 0; k < n; ++k) {
      if (!stepping[k]) continue;
      Case& c = *cases_[k];
      const ResidualNorms& nk = s_.case_norms()[k];
      r[k].cycles = it;
      if (it == 1) r0[k] = nk.rms[0];
      r[k].residual = nk.rms[0];
      r[k].drop = r0[k] > 0 && nk.rms[0] > 0 ? std::log10(r0[k] / nk.rms[0]) : 0.0;
      if (update[k]) {
        m[k] = c.model->update(loads[k]);
        c.motion = c.rigid(m[k]);
        motions[k] = c.motion;
        moved = true;
      }
      if (it >= c.in.u.inner_min && r[k].drop >= c.in.u.inner_drop) {
        r[k].converged = true;
        stepping[k] = 0;  // masked from the next cycle on
      }
    }
    if (moved) flow_->move_cases(motions);
  }
  const std::vector<st::AeroLoads> loads = loads_of(running);
  for (int k = 0; k < n; ++k) {
    if (!running[k]) continue;
    Case& c = *cases_[k];
    c.loads = loads[k];
    c.model->update(c.loads);
    c.model->accept();
  }
  flow_->end_step();
  for (int k = 0; k < n; ++k) {
    if (!running[k]) continue;
    Case& c = *cases_[k];
    ++c.step;
    ++case_steps_;
    c.total_cycles += r[k].cycles;
    if (!r[k].converged) ++c.unconverged;
    r[k].tau = c.model->tau();
    c.response.append(c.model->motion(), c.loads);
    c.steps_csv += steps_csv_line(r[k], c.units, c.model->motion(), c.loads, nullptr) + "\n";
    if (c.in.u.stop_at_lco && c.model->responds_to_loads() && c.step % c.timing.lco_interval == 0)
      c.lco_reached = st::limit_cycle_reached(c.response, c.analysis_options());
  }
  s_.set_active_cases(std::vector<char>(n, 1));
}

bool BatchRun::done() const {
  if (single_) return single_failed_ || single_->done();
  for (const auto& c : cases_)
    if (!c->done()) return false;
  return true;
}

bool BatchRun::failed(int c) const {
  return single_ ? single_failed_ : cases_[c]->failed;
}
const st::ResponseSeries& BatchRun::response(int c) const {
  return single_ ? single_->response() : cases_[c]->response;
}
const std::string& BatchRun::steps_csv(int c) const {
  return single_ ? single_->steps_csv() : cases_[c]->steps_csv;
}
long BatchRun::steps_done(int c) const {
  return single_ ? single_->steps_done() : cases_[c]->step;
}
long BatchRun::unconverged_steps(int c) const {
  return single_ ? single_->unconverged_steps() : cases_[c]->unconverged;
}
long BatchRun::total_cycles(int c) const {
  return single_ ? single_->total_cycles() : cases_[c]->total_cycles;
}
double BatchRun::dtau(int c) const {
  return single_ ? single_->dtau() : cases_[c]->timing.dtau;
}
double BatchRun::free_from(int c) const {
  return single_ ? single_->free_from()
                 : st::free_response_start(cases_[c]->in.section, cases_[c]->in.motion);
}
st::ResponseSummary BatchRun::analyze(int c) const {
  return single_ ? single_->analyze()
                 : st::analyze_response(cases_[c]->response, cases_[c]->analysis_options());
}

struct PartitionedBatch::Part {
  std::vector<std::vector<BatchCase>> chunks;  // one solver each, run one after another
  std::vector<std::unique_ptr<FlowSolver>> solvers;
  std::vector<std::unique_ptr<BatchRun>> runs;
  BatchRun::StartCache starts;  // the batches of one share their starts
  long steps = 0;
  double start_s = 0, step_s = 0;
};

PartitionedBatch::PartitionedBatch(const mesh::Grid& grid, const SolverOptions& so,
                                   const std::vector<BatchCase>& cases, int partitions,
                                   int cases_per_solver)
    : grid_(grid), so_(so) {
  const int k = static_cast<int>(cases.size());
  if (k > 1) check_batch_options(so);
  const int p = std::min(partitions > 0 ? partitions : batch_partitions(k), std::max(k, 1));
  for (int q = 0; q < p; ++q) parts_.push_back(std::make_unique<Part>());
  // Back and forth (0 1 1 0 0 1 ...): a sweep's cases come in order of V_F,
  // and their cost (inner cycles, steps to a limit cycle) tends to follow it;
  // plain round robin gave the 2-core batch of 8 a 7 % longer second partition.
  std::vector<std::vector<int>> mine(p);
  for (int c = 0; c < k; ++c) {
    const int r = c % p;
    mine[(c / p) % 2 == 0 ? r : p - 1 - r].push_back(c);
  }
  where_.resize(k);
  for (int q = 0; q < p; ++q) {
    const int n = static_cast<int>(mine[q].size());
    // Default: on several partitions (host cores) each case as its own run,
    // 1.86-1.92x against 1.70-1.80x for a batch per partition (the masked
    // cases of a batch, its per-case machinery; perf/README.md); on one (a
    // device) the one batch of all.
    const int per = cases_per_solver > 0 ? cases_per_solver : p > 1 ? 1 : std::max(n, 1);
    for (int i = 0; i < n; ++i) {
      if (i % per == 0) parts_[q]->chunks.emplace_back();
      where_[mine[q][i]] = {q, static_cast<int>(parts_[q]->chunks.size()) - 1, i % per};
      parts_[q]->chunks.back().push_back(cases[mine[q][i]]);
    }
  }
}

PartitionedBatch::~PartitionedBatch() = default;

const BatchRun& PartitionedBatch::at(int c) const {
  const Part& p = *parts_[where_[c].part];
  if (where_[c].chunk >= static_cast<int>(p.runs.size()))
    throw std::logic_error("PartitionedBatch: run() has not run this case");
  return *p.runs[where_[c].chunk];
}

int PartitionedBatch::run(long max_iterations, double target_drop, const std::function<int()>& stop,
                          long max_steps) {
  using clock = std::chrono::steady_clock;
  std::atomic<int> stopped{0};
  // Everything of a partition (its solvers' memory first of all) is made on
  // that partition's thread.
  run_host_partitions(partitions(), [&](int q) {
    Part& p = *parts_[q];
    p.steps = 0;
    p.start_s = p.step_s = 0;
    p.solvers.clear();
    p.runs.clear();
    p.starts.entries.clear();
    for (const std::vector<BatchCase>& chunk : p.chunks) {
      if (stopped.load() != 0) break;
      const auto t0 = clock::now();
      p.solvers.push_back(std::make_unique<FlowSolver>(grid_, so_, static_cast<int>(chunk.size())));
      p.runs.push_back(std::make_unique<BatchRun>(*p.solvers.back(), chunk));
      BatchRun& run = *p.runs.back();
      run.start([&] { return std::make_unique<FlowSolver>(grid_, so_); }, max_iterations,
                target_drop, &p.starts);
      Kokkos::fence();
      const auto t1 = clock::now();
      long steps = 0;
      while (!run.done() && stopped.load() == 0 && (max_steps < 0 || steps < max_steps)) {
        run.step();
        ++steps;
        if (stop && !run.done())
          if (const int sig = stop()) stopped.store(sig);
      }
      Kokkos::fence();
      p.start_s += std::chrono::duration<double>(t1 - t0).count();
      p.step_s += std::chrono::duration<double>(clock::now() - t1).count();
      p.steps = std::max(p.steps, steps);
    }
  });
  return stopped.load();
}

namespace {
// The largest of a member over the partitions.
template <class Parts, class Get>
auto most(const Parts& parts, Get get) {
  decltype(get(*parts.front())) m{};
  for (const auto& p : parts) m = std::max(m, get(*p));
  return m;
}
}  // namespace

double PartitionedBatch::start_seconds() const {
  return most(parts_, [](const Part& p) { return p.start_s; });
}

double PartitionedBatch::step_seconds() const {
  return most(parts_, [](const Part& p) { return p.step_s; });
}

double PartitionedBatch::step_seconds(int partition) const {
  return parts_[partition]->step_s;
}

long PartitionedBatch::steps() const {
  return most(parts_, [](const Part& p) { return p.steps; });
}

long PartitionedBatch::case_steps() const {
  long n = 0;
  for (const auto& p : parts_)
    for (const auto& r : p->runs) n += r->case_steps();
  return n;
}

}  // namespace osprey::driver
