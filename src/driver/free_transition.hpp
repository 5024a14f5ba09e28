// Free transition of RANS-SA runs (transition.mode = "free"; SPEC §10,
// docs/transition.md §11): the state of the e^N coupling between updates,
// one update from the wall faces of the current flow, its record
// (transition.csv) and its exact text for checkpoints.
//
// The flow solver owns one FreeTransition and calls update() every
// transition.update_interval cycles of a steady run (from cycle
// transition.first_update on) and once per real step of an unsteady run;
// the wall faces come through gather_wall_faces, so every rank holds the
// whole wall and makes the same (deterministic) update.
#pragma once
#include <deque>
#include <nlohmann/json.hpp>
#include <string>

#include "driver/viscous_model.hpp"
#include "transition/coupling.hpp"

namespace osprey::driver {

class FreeTransition {
 public:
  FreeTransition(const TransitionForcing& o, const transition::FreeStream& fs);

  // One coupling update (transition/coupling.hpp) from the wall faces `wd`
  // of one airfoil wall, in the body frame `frame`, under-relaxed with
  // `relaxation`; `cycle`, `step` and `tau` label the transition.csv row
  // (step 0 and tau NaN in a steady run). On success the per-face
  // intermittency is in last().result.faces[k].gamma, in the order of wd.
  const transition::CouplingUpdate& update(const WallFaceData& wd,
                                           const transition::BodyFrame& frame, double relaxation,
                                           long cycle, long step, double tau);
  // A prediction from the wall faces that changes nothing (outputs: the IBL
  // of the final flow for surface.csv); empty result on failure.
  transition::CouplingUpdate probe(const WallFaceData& wd,
                                   const transition::BodyFrame& frame) const;

  const transition::CouplingUpdate& last() const { return last_; }
  const transition::CouplingState& state() const { return st_; }
  double xtr_upper() const { return st_.upper.x_tr; }
  double xtr_lower() const { return st_.lower.x_tr; }
  double ncrit() const { return opt_.prediction.model.n_crit; }
  // Largest minus smallest applied x_tr over the last `n` successful
  // updates (negative: fewer than n so far).
  double spread(bool upper, std::size_t n) const;
  // Updates of the settling window: the last 10, and at least
  // transition.settle_cycles cycles of a steady run.
  std::size_t window() const { return window_; }
  // x_tr moved less than `tol` on both surfaces over the settling window.
  bool settled(double tol) const {
    const double u = spread(true, window_), l = spread(false, window_);
    return u >= 0 && l >= 0 && u < tol && l < tol;
  }
  // Seconds spent in update() by this process (wall data, IBL, gamma_tr).
  double seconds() const { return seconds_; }
  void add_seconds(double s) { seconds_ += s; }

  std::string csv() const { return csv_; }  // transition.csv
  // Exact state for checkpoints (hex floats) and its inverse; `what` names
  // the checkpoint in errors.
  std::string state_text() const;
  void restore(const std::string& text, const std::string& csv, const std::string& what);

  // summary.json entries: transition_mode, xtr_upper, xtr_lower,
  // transition_updates and a "transition" object with the rules' counts.
  void add_summary(nlohmann::json& j) const;
  // One line for the console.
  std::string describe() const;

 private:
  transition::WallSurface surface(const WallFaceData& wd, const transition::BodyFrame& frame) const;
  transition::CouplingOptions opt_;
  transition::FreeStream fs_;
  transition::CouplingState st_;
  transition::CouplingUpdate last_;
  std::size_t window_ = 10;
  std::deque<std::pair<double, double>> recent_;  // applied x_tr of the last `window_` updates
  std::string csv_;
  std::string last_failure_;
  double seconds_ = 0;
};

class FlowSolver;

// summary.json keys of a RANS-SA run: transition_mode; forced: xtr_upper and
// xtr_lower as given; free: FreeTransition::add_summary, with the fraction
// of `wall_seconds` the updates took (transition.update_fraction).
void add_transition_summary(const FlowSolver& s, nlohmann::json& j, double wall_seconds);

// A wall face list with exactly one wall segment on a JMin side (an airfoil
// C-grid): free transition needs a stagnation point and two surfaces. Throws
// InputError naming transition.mode otherwise.
void check_free_transition_wall(const WallFaceData& wd);

}  // namespace osprey::driver
