// The steady pseudo-time iteration with the bookkeeping every caller needs:
// the residual-drop reference, the divergence stop with the cell location, and
// the point-vortex circulation that follows the current lift. `osprey run`,
// the steady start of unsteady runs, the regression tests and the benchmarks
// all iterate through it.
#pragma once
#include <functional>
#include <string>

#include "driver/flow_solver.hpp"

namespace osprey::driver {

class SteadyIterator {
 public:
  // r0 > 0: continue a run whose first density residual was r0 (restart).
  explicit SteadyIterator(FlowSolver& s, long first_iteration = 0, double r0 = 0.0);

  struct Step {
    long iteration = 0;
    ResidualNorms norms;
    double drop = 0;  // orders of magnitude of the density residual below the reference
  };
  // One cycle. Throws DivergenceError naming the iteration, grid level, block
  // and cells when the state becomes non-physical or the residual is not
  // finite (FlowSolver::diagnose_cycle: the solver then holds the state the
  // cycle started from, and fault() says where it broke).
  Step next();
  // Force coefficients of the current state (after the latest circulation update).
  Coefficients coefficients();
  double reference() const { return r0_; }
  long iteration() const { return it_; }
  long first_iteration() const { return it0_; }
  const StateFault& fault() const { return fault_; }
  FlowSolver& solver() { return s_; }

 private:
  FlowSolver& s_;
  long it_ = 0, it0_ = 0;
  double r0_ = 0;
  bool restarted_ = false;
  Coefficients co_;
  bool co_valid_ = false;
  StateFault fault_;
};

struct SteadyResult {
  long iterations = 0;
  double drop = 0;
  bool converged = false;
  Coefficients co;
};

// What the caller of converge wants after a cycle.
enum class SteadyAction { Continue, Stop };
// Called after every cycle with the step just made (history rows, progress,
// checkpoints, the stop signal); may throw to end the run.
using SteadyObserver = std::function<SteadyAction(const SteadyIterator::Step&, SteadyIterator&)>;

// The steady loop: iterates `it` until the density residual has dropped
// `target_drop` orders (with free transition: and x_tr has settled,
// FlowSolver::transition_settled) or `max_cycles` cycles have run (or `each`
// says Stop).
// `stoppable`: a SIGTERM/SIGINT (interrupt.hpp) ends it after the current
// cycle with osprey::Interrupted (callers with their own checkpoint handling
// poll the signal in `each` instead).
SteadyResult converge(SteadyIterator& it, long max_cycles, double target_drop,
                      const SteadyObserver& each = {}, bool stoppable = false);
// From the solver's present state, counting from iteration 0.
SteadyResult converge(FlowSolver& s, long max_iterations, double target_drop,
                      bool stoppable = false);

// A steady run as `osprey run` makes it without its outputs: the
// full-multigrid start (multigrid.fmg_cycles), then converge. The tests run
// cases through this.
SteadyResult run_steady(FlowSolver& s, long max_iterations, double target_drop);

}  // namespace osprey::driver
