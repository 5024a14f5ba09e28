// Batched ensembles (docs/batch.md): K independent coupled runs of one grid
// and one flow (the V_F points of one Mach number of a flutter boundary) in
// ONE FlowSolver whose blocks are the K copies of the grid (FlowSolver with
// `cases` = K), so that every kernel launch covers all K cases.
//
// Per case: the structural model, its state and coupling (host side), the
// rigid motion of its blocks, the real time step (FlowFields::time_coef_b and
// the BDF source), force and moment coefficients about its own elastic axis,
// the finest-level residual norms, the inner-iteration control and the
// outputs. A case whose inner iterations of a real step have stopped is
// masked (FlowFields::active: its state is not updated) while the others go
// on, so each case runs exactly the cycles of its own run. Every per-case
// reduction runs over the case's blocks with the policy of a single run over
// its grid, which sums in the same order; every other kernel works cell by
// cell. So each case equals its own run bit for bit (tests/regression/
// test_batch.cpp), on any back-end whose single runs are deterministic.
//
// Shared by all cases of a batch, and therefore required to be equal: the
// grid, the flow options (Mach number, angle of attack, numerics), the
// elastic axis (structure.a), the run length and the real step count.
// Not batched (InputError from FlowSolver): viscous flow, LU-SGS, the
// far-field vortex, decomposed cases (a batch runs on one rank; groups of one
// rank share the queue of batches under MPI).
// The steady start is each case's own (identical for cases that start at the
// same position): it is converged on a solver of one case and copied into the
// case's blocks. A case whose flow breaks in the batch is taken out of it and
// run again on its own by the caller (so its fault and its evaluation are
// those of its own run).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "driver/unsteady_run.hpp"

namespace osprey::driver {

struct BatchCase {
  structure::TypicalSection section;
  structure::MotionSpec motion;
  structure::StartMethod start = structure::StartMethod::SteadyState;
  UnsteadySettings u;
};

class BatchRun {
 public:
  // Converged steady starts by start position (the grid's rigid motion at
  // rest), kept for the next batches of one of a partition: a case that
  // starts where an earlier one did takes its state (W and the cycle count,
  // what a batch copies into its cases' blocks), not a steady run of its own.
  struct StartCache {
    struct Entry {
      double theta = 0, dx = 0, dy = 0;
      std::decay_t<decltype(std::declval<const Field4&>().view())> w;
      long iterations = 0;
    };
    std::vector<Entry> entries;
  };

  // `s`: a FlowSolver built with cases = cases.size(). One case is run as its
  // own run (an UnsteadyRun on `s`): nothing to mask, no per-case machinery.
  BatchRun(FlowSolver& s, const std::vector<BatchCase>& cases);
  ~BatchRun();

  // The steady start of every case: `make_single` builds a solver of one case
  // (the grid and options of the batch), on which each distinct start
  // position is converged as UnsteadyRun::start converges it.
  // A batch of one converges its own solver (or takes the state of `cache`).
  void start(const std::function<std::unique_ptr<FlowSolver>()>& make_single, long max_iterations,
             double target_drop, StartCache* cache = nullptr);
  // One real step of every case still running.
  void step();
  bool done() const;

  int cases() const { return single_ ? 1 : static_cast<int>(cases_.size()); }
  // Case c broke in the batch (it is to be run on its own).
  bool failed(int c) const;
  const structure::ResponseSeries& response(int c) const;
  const std::string& steps_csv(int c) const;
  long steps_done(int c) const;
  long unconverged_steps(int c) const;
  long total_cycles(int c) const;
  double dtau(int c) const;
  double free_from(int c) const;
  structure::ResponseSummary analyze(int c) const;
  // Real steps of all cases so far (case-steps, for throughput figures).
  long case_steps() const { return case_steps_; }

 private:
  struct Case;
  // The loads of every case c with which[c] != 0 (the others: zero), from one
  // boundary fill and pressure update of the whole batch.
  std::vector<structure::AeroLoads> loads_of(const std::vector<char>& which);
  void fail(int c);
  FlowSolver& s_;
  std::vector<std::unique_ptr<Case>> cases_;
  std::unique_ptr<DualTimeFlow> flow_;
  std::unique_ptr<UnsteadyRun> single_;  // a batch of one
  std::unique_ptr<BatchCase> single_in_;
  bool single_failed_ = false;
  long case_steps_ = 0;
};

// A batch on the host partitions (kernels/host_partitions.hpp): the cases go
// back and forth to `partitions` parts (0: batch_partitions(K)), each run on
// its own partition of the threads, in batches of `cases_per_solver` cases
// one after another, each a FlowSolver and BatchRun built and run to its end
// on that partition's thread, so that each core keeps its cases' fields in its
// own cache. cases_per_solver 0: one (each case its own run) on several
// partitions, all of the part's on one (devices, one thread, Kokkos 4: the one
// batch of all K, each launch covering all of them). On 2 cores 1.86-1.92x the
// runs one after another, 1.70-1.80x with a batch per partition, 1.36x as one
// batch (docs/batch.md, perf/README.md "Host partitions"). Each case equals its
// own run on its partition's threads bit for bit (tests/regression/test_batch.cpp).
class PartitionedBatch {
 public:
  PartitionedBatch(const mesh::Grid& grid, const SolverOptions& so,
                   const std::vector<BatchCase>& cases, int partitions = 0,
                   int cases_per_solver = 0);
  ~PartitionedBatch();
  // Steady starts and real steps of every case to its end. `stop` (called on
  // every partition's thread between real steps, so it must be thread-safe:
  // stop_signal(false) is) returning non-zero stops every partition after its
  // current step; run returns that value (0: every case ran to its end).
  // max_steps >= 0: at most that many real steps per case (benchmarks).
  int run(long max_iterations, double target_drop, const std::function<int()>& stop = {},
          long max_steps = -1);
  int partitions() const { return static_cast<int>(parts_.size()); }
  int cases() const { return static_cast<int>(where_.size()); }
  // Wall time of the last run() in steady starts and in real steps: the most
  // of any partition (each partition's own: step_seconds(p)).
  double start_seconds() const;
  double step_seconds() const;
  double step_seconds(int partition) const;
  long steps() const;  // real steps of the batch that took most
  bool failed(int c) const { return at(c).failed(idx(c)); }
  const structure::ResponseSeries& response(int c) const { return at(c).response(idx(c)); }
  const std::string& steps_csv(int c) const { return at(c).steps_csv(idx(c)); }
  long steps_done(int c) const { return at(c).steps_done(idx(c)); }
  long unconverged_steps(int c) const { return at(c).unconverged_steps(idx(c)); }
  long total_cycles(int c) const { return at(c).total_cycles(idx(c)); }
  double dtau(int c) const { return at(c).dtau(idx(c)); }
  double free_from(int c) const { return at(c).free_from(idx(c)); }
  structure::ResponseSummary analyze(int c) const { return at(c).analyze(idx(c)); }
  long case_steps() const;

 private:
  struct Part;
  struct Where {
    int part = 0, chunk = 0, index = 0;
  };
  const BatchRun& at(int c) const;
  int idx(int c) const { return where_[c].index; }
  const mesh::Grid& grid_;
  SolverOptions so_;
  std::vector<std::unique_ptr<Part>> parts_;
  std::vector<Where> where_;
};

}  // namespace osprey::driver
