#include "driver/steady_run.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "driver/interrupt.hpp"

namespace osprey::driver {

SteadyIterator::SteadyIterator(FlowSolver& s, long first_iteration, double r0)
    : s_(s), it_(first_iteration), it0_(first_iteration), r0_(r0), restarted_(r0 > 0) {}

SteadyIterator::Step SteadyIterator::next() {
  Step st;
  st.norms = s_.iterate();
  st.iteration = ++it_;
  co_valid_ = false;
  const StateFault bad = s_.check_state();
  if (bad.found || !std::isfinite(st.norms.rms[0])) {
    fault_ = s_.diagnose_cycle();
    throw DivergenceError("iteration " + std::to_string(it_) + ": " +
                          (fault_.found ? fault_.describe() : "the residual is not finite"));
  }
  if (r0_ <= 0) r0_ = st.norms.rms[0];
  // Viscous flow from a uniform start has almost no density residual in the
  // first cycle (only the wall shear acts): the reference is the largest of the
  // first ten cycles instead.
  if (s_.viscous() && !restarted_ && it_ - it0_ <= 10) r0_ = std::max(r0_, st.norms.rms[0]);
  st.drop = std::log10(r0_ / st.norms.rms[0]);
  if (s_.options().bc.far.vortex) {
    // The far-field circulation follows the lift, every cycle, as it converges.
    const Coefficients c = coefficients();
    s_.set_circulation_from_lift(c.cl);
  }
  return st;
}

Coefficients SteadyIterator::coefficients() {
  if (!co_valid_) {
    co_ = s_.coefficients();
    co_valid_ = true;
  }
  return co_;
}

SteadyResult converge(SteadyIterator& it, long max_cycles, double target_drop,
                      const SteadyObserver& each, bool stoppable) {
  FlowSolver& s = it.solver();
  SteadyResult r;
  r.iterations = it.iteration();
  for (long k = 0; k < max_cycles; ++k) {
    const SteadyIterator::Step st = it.next();
    r.iterations = st.iteration;
    r.drop = st.drop;
    // Free transition: the transition locations must have settled too.
    r.converged = st.drop >= target_drop && s.transition_settled();
    if (each && each(st, it) == SteadyAction::Stop) break;
    if (r.converged) break;
    if (stoppable) {
      if (const int sig = stop_signal(s.decomposition() != nullptr))
        throw Interrupted(sig, signal_name(sig) + " in the steady iterations, cycle " +
                                   std::to_string(st.iteration));
    }
  }
  r.co = s.coefficients();
  return r;
}

SteadyResult converge(FlowSolver& s, long max_iterations, double target_drop, bool stoppable) {
  SteadyIterator it(s);
  return converge(it, max_iterations, target_drop, {}, stoppable);
}

SteadyResult run_steady(FlowSolver& s, long max_iterations, double target_drop) {
  s.full_multigrid_start();
  return converge(s, max_iterations, target_drop);
}

}  // namespace osprey::driver
