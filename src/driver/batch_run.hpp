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
  // `s`: a FlowSolver built with cases = cases.size().
  BatchRun(FlowSolver& s, const std::vector<BatchCase>& cases);
  ~BatchRun();

  // The steady start of every case: `make_single` builds a solver of one case
  // (the grid and options of the batch), on which each distinct start
  // position is converged as UnsteadyRun::start converges it.
  void start(const std::function<std::unique_ptr<FlowSolver>()>& make_single, long max_iterations,
             double target_drop);
  // One real step of every case still running.
  void step();
  bool done() const;

  int cases() const { return static_cast<int>(cases_.size()); }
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
  long case_steps_ = 0;
};

}  // namespace osprey::driver
