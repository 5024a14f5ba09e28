// Free-transition state and updates (see free_transition.hpp).
#include "driver/free_transition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.hpp"
#include "driver/flow_solver.hpp"
#include "mesh/grid.hpp"
#include "structure/state_io.hpp"

namespace osprey::driver {
namespace tr = osprey::transition;

namespace {

const char* kCsvHeader =
    "cycle,step,tau,xtr_upper,xtr_lower,predicted_upper,predicted_lower,n_upper,n_lower,"
    "source_upper,source_lower,laminar_separation_upper,laminar_separation_lower,"
    "stagnation_x_c,status\n";

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

tr::XtrSource source_from(const std::string& w, const std::string& what) {
  for (tr::XtrSource s :
       {tr::XtrSource::None, tr::XtrSource::Free, tr::XtrSource::Forced,
        tr::XtrSource::LaminarSeparation, tr::XtrSource::NoLaminarSolution, tr::XtrSource::Shock})
    if (w == tr::source_name(s)) return s;
  throw InputError(what + ": unknown transition source '" + w + "'");
}

}  // namespace

void add_transition_summary(const FlowSolver& s, nlohmann::json& j, double wall_seconds) {
  if (!s.turbulent()) return;
  const TransitionForcing& t = s.options().viscous.transition;
  if (const FreeTransition* ft = s.free_transition()) {
    ft->add_summary(j);
    j["transition"]["update_fraction"] = wall_seconds > 0 ? ft->seconds() / wall_seconds : 0.0;
    return;
  }
  j["transition_mode"] = t.mode == TransitionMode::Forced ? "forced" : "turbulent";
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  j["xtr_upper"] = opt(t.xtr_upper);
  j["xtr_lower"] = opt(t.xtr_lower);
  j["transition_updates"] = nullptr;
}

void check_free_transition_wall(const WallFaceData& wd) {
  int segments = 0;
  for (std::size_t k = 0; k < wd.x.size(); ++k) {
    if (k == 0 || wd.block[k] != wd.block[k - 1] || wd.seg[k] != wd.seg[k - 1]) ++segments;
    if (wd.side[k] != static_cast<int>(mesh::Side::JMin))
      throw InputError(
          "transition.mode = \"free\": the wall is not on a JMin side of its block (free "
          "transition maps wall faces to the grid columns above a C-grid's airfoil)");
  }
  if (segments != 1)
    throw InputError("transition.mode = \"free\": the grid has " + std::to_string(segments) +
                     " wall segments; free transition needs one airfoil wall (a C-grid)");
}

FreeTransition::FreeTransition(const TransitionForcing& o, const tr::FreeStream& fs)
    : opt_(o.coupling), fs_(fs), csv_(kCsvHeader) {
  st_.upper.x_tr = st_.lower.x_tr = o.xtr_initial;
  // The x_tr of a steady run creeps with the slow modes of the flow: the
  // window spans a number of cycles, not only of updates (docs/transition.md §11.3).
  window_ = std::max<std::size_t>(
      10, static_cast<std::size_t>((o.settle_cycles + o.interval - 1) / std::max(o.interval, 1)));
}

tr::WallSurface FreeTransition::surface(const WallFaceData& wd, const tr::BodyFrame& frame) const {
  tr::WallSurface ws;
  ws.x.assign(wd.x.begin(), wd.x.end());
  ws.y.assign(wd.y.begin(), wd.y.end());
  ws.p_w.assign(wd.pw.begin(), wd.pw.end());
  ws.free_stream = fs_;
  ws.frame = frame;
  return ws;
}

const tr::CouplingUpdate& FreeTransition::update(const WallFaceData& wd, const tr::BodyFrame& frame,
                                                 double relaxation, long cycle, long step,
                                                 double tau) {
  tr::CouplingOptions o = opt_;
  o.relaxation = relaxation;
  last_ = tr::couple_transition(surface(wd, frame), o, st_);
  std::ostringstream row;
  row << cycle << "," << step << "," << num(tau) << "," << num(st_.upper.x_tr) << ","
      << num(st_.lower.x_tr) << ",";
  if (last_.ok) {
    recent_.emplace_back(st_.upper.x_tr, st_.lower.x_tr);
    while (recent_.size() > window_) recent_.pop_front();
    const tr::SurfaceUpdate &u = last_.upper, &l = last_.lower;
    row << num(u.predicted) << "," << num(l.predicted) << "," << num(u.n_tr) << "," << num(l.n_tr)
        << "," << tr::source_name(u.source) << "," << tr::source_name(l.source) << ","
        << (u.laminar_separation ? 1 : 0) << "," << (l.laminar_separation ? 1 : 0) << ","
        << num(last_.result.stagnation.x_c) << ",ok";
    if (u.jump || l.jump) row << " (prediction jumped)";
    if (last_.stagnation_jump) row << " (stagnation point jumped)";
    last_failure_.clear();
  } else {
    // The failure text may hold commas: the status column is the last one,
    // and it is quoted.
    std::string why = last_.failure;
    std::replace(why.begin(), why.end(), '"', '\'');
    std::replace(why.begin(), why.end(), '\n', ' ');
    row << "nan,nan,nan,nan,kept,kept,0,0,nan,\"failed: " << why << "\"";
    last_failure_ = last_.failure;
  }
  row << "\n";
  csv_ += row.str();
  return last_;
}

tr::CouplingUpdate FreeTransition::probe(const WallFaceData& wd, const tr::BodyFrame& frame) const {
  tr::CouplingState st = st_;
  tr::CouplingOptions o = opt_;
  o.relaxation = 0.0;  // x_tr stays where it is; the result's gamma is that of the applied x_tr
  return tr::couple_transition(surface(wd, frame), o, st);
}

double FreeTransition::spread(bool upper, std::size_t n) const {
  if (n == 0 || recent_.size() < n) return -1.0;
  double lo = 1e300, hi = -1e300;
  for (std::size_t k = recent_.size() - n; k < recent_.size(); ++k) {
    const double v = upper ? recent_[k].first : recent_[k].second;
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  return hi - lo;
}

std::string FreeTransition::state_text() const {
  structure::StateWriter w;
  auto surface = [&](const char* name, const tr::SurfaceCoupling& c) {
    const std::string p = std::string(name) + ".";
    w.put(p + "x_tr", c.x_tr);
    w.put(p + "has_predicted", static_cast<long long>(c.predicted.has_value()));
    w.put(p + "predicted", c.predicted.value_or(0.0));
    w.put(p + "source", std::string(tr::source_name(c.source)));
    w.put(p + "n_tr", c.n_tr);
  };
  surface("upper", st_.upper);
  surface("lower", st_.lower);
  w.put("updates", static_cast<long long>(st_.updates));
  w.put("failures", static_cast<long long>(st_.failures));
  w.put("laminar_separations", static_cast<long long>(st_.laminar_separations));
  w.put("shocks", static_cast<long long>(st_.shocks));
  w.put("jumps", static_cast<long long>(st_.jumps));
  w.put("stagnation_jumps", static_cast<long long>(st_.stagnation_jumps));
  w.put("has_stagnation", static_cast<long long>(st_.stagnation_s.has_value()));
  w.put("stagnation_s", st_.stagnation_s.value_or(0.0));
  w.put("stagnation_x_c", st_.stagnation_x_c.value_or(0.0));
  w.put("recent", static_cast<long long>(recent_.size()));
  for (const auto& [u, l] : recent_) {
    w.put("recent_upper", u);
    w.put("recent_lower", l);
  }
  return w.str();
}

void FreeTransition::restore(const std::string& text, const std::string& csv,
                             const std::string& what) {
  structure::StateReader r(text, what);
  tr::CouplingState st;
  auto surface = [&](const char* name, tr::SurfaceCoupling& c) {
    const std::string p = std::string(name) + ".";
    c.x_tr = r.real(p + "x_tr");
    const bool has = r.integer(p + "has_predicted") != 0;
    const double pr = r.real(p + "predicted");
    if (has) c.predicted = pr;
    c.source = source_from(r.word(p + "source"), what);
    c.n_tr = r.real(p + "n_tr");
  };
  surface("upper", st.upper);
  surface("lower", st.lower);
  st.updates = r.integer("updates");
  st.failures = r.integer("failures");
  st.laminar_separations = r.integer("laminar_separations");
  st.shocks = r.integer("shocks");
  st.jumps = r.integer("jumps");
  st.stagnation_jumps = r.integer("stagnation_jumps");
  const bool has_stag = r.integer("has_stagnation") != 0;
  const double ss = r.real("stagnation_s"), sx = r.real("stagnation_x_c");
  if (has_stag) st.stagnation_s = ss, st.stagnation_x_c = sx;
  const long long n = r.integer("recent");
  if (n < 0 || n > static_cast<long long>(window_))
    throw InputError(what + ": damaged free-transition state (recent " + std::to_string(n) + ")");
  std::deque<std::pair<double, double>> recent;
  for (long long k = 0; k < n; ++k) {
    const double u = r.real("recent_upper");
    recent.emplace_back(u, r.real("recent_lower"));
  }
  if (csv.compare(0, std::string(kCsvHeader).size(), kCsvHeader) != 0)
    throw InputError(what + ": its transition.csv record does not start with the expected header");
  st_ = st;
  recent_ = std::move(recent);
  csv_ = csv;
  last_ = tr::CouplingUpdate{};
}

void FreeTransition::add_summary(nlohmann::json& j) const {
  j["transition_mode"] = "free";
  j["xtr_upper"] = st_.upper.x_tr;
  j["xtr_lower"] = st_.lower.x_tr;
  j["transition_updates"] = st_.updates;
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  auto spread_json = [&](bool up, std::size_t n) {
    const double s = spread(up, n);
    return s >= 0 ? nlohmann::json(s) : nlohmann::json(nullptr);
  };
  auto surf = [&](const tr::SurfaceCoupling& c, bool up) {
    return nlohmann::json{{"xtr", c.x_tr},
                          {"predicted", opt(c.predicted)},
                          {"source", tr::source_name(c.source)},
                          {"n_tr", c.n_tr},
                          {"xtr_spread_last10", spread_json(up, 10)},
                          {"xtr_spread_window", spread_json(up, window_)}};
  };
  const tr::BoundaryLayerModel& m = opt_.prediction.model;
  j["transition"] = {{"ncrit", m.n_crit},
                     {"closure", m.closure == tr::ClosureModel::Xfoil699 ? "xfoil" : "drela1987"},
                     {"envelope", m.envelope == tr::EnvelopeModel::Xfoil699         ? "xfoil"
                                  : m.envelope == tr::EnvelopeModel::DrelaGiles1987 ? "drela1987"
                                                                                    : "sturdza"},
                     {"laminar_separation", m.laminar_bubbles ? "bubble" : "transition"},
                     {"no_laminar_solution",
                      m.extrapolate_singular_separation ? "extrapolated" : "interval_start"},
                     {"upper", surf(st_.upper, true)},
                     {"lower", surf(st_.lower, false)},
                     {"updates", st_.updates},
                     {"settle_window_updates", window_},
                     {"failed_updates", st_.failures},
                     {"last_failure", last_failure_.empty() ? nlohmann::json(nullptr)
                                                            : nlohmann::json(last_failure_)},
                     {"laminar_separation_updates", st_.laminar_separations},
                     {"shock_updates", st_.shocks},
                     {"prediction_jumps", st_.jumps},
                     {"stagnation_jumps", st_.stagnation_jumps},
                     {"stagnation_x_c", opt(st_.stagnation_x_c)},
                     {"update_seconds", seconds_}};
}

std::string FreeTransition::describe() const {
  std::ostringstream o;
  o << "free transition: x_tr upper " << num(st_.upper.x_tr) << " ("
    << tr::source_name(st_.upper.source) << "), lower " << num(st_.lower.x_tr) << " ("
    << tr::source_name(st_.lower.source) << "), " << st_.updates << " updates";
  if (st_.failures > 0) o << ", " << st_.failures << " failed (x_tr kept)";
  if (st_.laminar_separations > 0)
    o << ", " << st_.laminar_separations << " surface updates at laminar separation";
  if (st_.shocks > 0) o << ", " << st_.shocks << " at a shock";
  if (st_.jumps + st_.stagnation_jumps > 0)
    o << ", " << st_.jumps << " prediction jumps, " << st_.stagnation_jumps
      << " stagnation-point jumps";
  return o.str();
}

}  // namespace osprey::driver
