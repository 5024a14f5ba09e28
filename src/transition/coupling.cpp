// One free-transition coupling update (see coupling.hpp).
#include "transition/coupling.hpp"

#include <cmath>
#include <exception>

namespace osprey::transition {

const char* source_name(XtrSource s) {
  switch (s) {
    case XtrSource::Free:
      return "free";
    case XtrSource::Forced:
      return "forced";
    case XtrSource::LaminarSeparation:
      return "laminar_separation";
    case XtrSource::NoLaminarSolution:
      return "no_laminar_solution";
    case XtrSource::Shock:
      return "shock";
    default:
      return "none";
  }
}

std::optional<double> first_shock(const SurfaceResult& s, const std::vector<FaceResult>& faces) {
  const std::vector<BlStation>& st = s.bl.stations;
  bool supersonic = false;
  for (std::size_t k = 0; k < st.size() && k < s.faces.size(); ++k) {
    if (st[k].me2 > 1.0) {
      supersonic = true;
      continue;
    }
    if (supersonic && k > 0) {
      // M_e^2 falls through 1 in (k-1, k]: the sonic point of the compression.
      const double a = st[k - 1].me2, b = st[k].me2;
      const double w = (a - 1.0) / (a - b);
      const double xa = faces[s.faces[k - 1]].x_c, xb = faces[s.faces[k]].x_c;
      return xa + w * (xb - xa);
    }
  }
  return std::nullopt;
}

double amplification_at(const SurfaceResult& s, const std::vector<FaceResult>& faces, double x_c) {
  for (std::size_t k = 0; k < s.faces.size(); ++k) {
    const FaceResult& f = faces[s.faces[k]];
    if (f.regime != Regime::Laminar) return s.n_tr;
    if (f.x_c >= x_c) {
      if (k == 0) return f.n;
      const FaceResult& p = faces[s.faces[k - 1]];
      return p.n + (x_c - p.x_c) / (f.x_c - p.x_c) * (f.n - p.n);
    }
  }
  return s.faces.empty() ? 0.0 : faces[s.faces.back()].n;
}

namespace {

XtrSource source_of(const SurfaceResult& s) {
  switch (s.kind) {
    case TransitionKind::Free:
      return XtrSource::Free;
    case TransitionKind::Forced:
      return XtrSource::Forced;
    case TransitionKind::LaminarSeparation:
      return s.bl.laminar_singular ? XtrSource::NoLaminarSolution : XtrSource::LaminarSeparation;
    default:
      return XtrSource::None;
  }
}

// The prediction of one surface with the shock rule; false if not finite.
bool predict_surface(const SurfaceResult& s, const std::vector<FaceResult>& faces,
                     SurfaceUpdate& u) {
  u.source = source_of(s);
  u.march_x_tr = s.kind == TransitionKind::None ? 1.0 : s.x_tr;
  u.predicted = u.march_x_tr;
  u.n_tr = s.kind == TransitionKind::None ? amplification_at(s, faces, 1.0) : s.n_tr;
  u.laminar_separation =
      u.source == XtrSource::LaminarSeparation || u.source == XtrSource::NoLaminarSolution;
  u.x_separation = s.x_separation;
  u.x_shock = first_shock(s, faces);
  if (u.x_shock && *u.x_shock < u.predicted) {
    u.predicted = *u.x_shock;
    u.source = XtrSource::Shock;
    u.laminar_separation = false;
    u.n_tr = amplification_at(s, faces, *u.x_shock);
  }
  return std::isfinite(u.predicted) && std::isfinite(u.n_tr);
}

void advance(SurfaceCoupling& c, SurfaceUpdate& u, const CouplingOptions& o, CouplingState& st) {
  u.previous = c.x_tr;
  u.applied = u.previous + o.relaxation * (u.predicted - u.previous);
  if (c.predicted && std::fabs(u.predicted - *c.predicted) > o.jump) {
    u.jump = true;
    ++st.jumps;
  }
  if (u.laminar_separation) ++st.laminar_separations;
  if (u.source == XtrSource::Shock) ++st.shocks;
  c.x_tr = u.applied;
  c.predicted = u.predicted;
  c.source = u.source;
  c.n_tr = u.n_tr;
}

}  // namespace

CouplingUpdate couple_transition(const WallSurface& wall, const CouplingOptions& options,
                                 CouplingState& state) {
  CouplingUpdate u;
  try {
    u.result = predict_transition(wall, options.prediction);
  } catch (const std::exception& e) {
    u.failure = e.what();
  }
  if (u.failure.empty()) {
    const bool up = predict_surface(u.result.upper, u.result.faces, u.upper);
    const bool lo = predict_surface(u.result.lower, u.result.faces, u.lower);
    if (!up || !lo) u.failure = "the boundary-layer march gave a non-finite transition location";
  }
  if (!u.failure.empty()) {
    ++state.failures;
    u.result = TransitionResult{};
    return u;
  }
  u.ok = true;
  advance(state.upper, u.upper, options, state);
  advance(state.lower, u.lower, options, state);
  const StagnationPoint& sp = u.result.stagnation;
  if (state.stagnation_s) {
    u.stagnation_move = std::fabs(sp.s - *state.stagnation_s);
    if (u.stagnation_move > options.jump) {
      u.stagnation_jump = true;
      ++state.stagnation_jumps;
    }
  }
  state.stagnation_s = sp.s;
  state.stagnation_x_c = sp.x_c;
  ++state.updates;
  apply_intermittency(u.result, state.upper.x_tr, state.lower.x_tr);
  return u;
}

}  // namespace osprey::transition
