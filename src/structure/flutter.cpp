#include "structure/flutter.hpp"

#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "structure/modal_bdf2.hpp"

namespace osprey::structure {
namespace {

bool is_stable(const StabilitySample& s) {
  return !(s.growth_rate > 0.0);
}

double lerp_at(double x, double x0, double y0, double x1, double y1) {
  if (x1 == x0) return y0;
  return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

// Zero of the straight line through two samples of opposite sign.
double linear_zero(const StabilitySample& a, const StabilitySample& b) {
  double den = b.growth_rate - a.growth_rate;
  if (den == 0.0) return 0.5 * (a.vf + b.vf);
  return a.vf - a.growth_rate * (b.vf - a.vf) / den;
}

}  // namespace

const char* refine_method_name(RefineMethod m) {
  switch (m) {
    case RefineMethod::Interpolate:
      return "interpolate";
    case RefineMethod::Secant:
      return "secant";
    case RefineMethod::Bisection:
      return "bisection";
  }
  return "?";
}

StabilitySample assess_stability(const StabilityEvaluation& e, double mu,
                                 const ResponseAnalysisOptions& analysis, bool bdf2_correction) {
  StabilitySample s;
  s.mach = e.mach;
  s.vf = e.vf;
  if (!e.eigenvalues.empty()) {
    s.source = "eigenvalues";
    const std::complex<double>* best = &e.eigenvalues.front();
    for (auto& l : e.eigenvalues)
      if (l.real() > best->real()) best = &l;
    s.growth_rate = best->real();
    s.frequency_ratio = std::abs(best->imag());
    s.valid = std::isfinite(s.growth_rate);
    if (s.valid)
      s.motion_class = s.growth_rate > 0 ? "unstable_about_original" : "stable_about_original";
  } else if (e.has_response) {
    s.source = "response";
    ResponseAnalysisOptions a = analysis;
    a.free_from = e.free_from;
    a.vf = e.vf;
    a.mu = mu;
    a.modal = false;  // the search needs only the peak fit
    ResponseSummary r = analyze_response(e.response, a);
    // The dtau -> 0 eigenvalue of the fitted mode (bdf2_preimage) where asked and known.
    const bool dt0 = bdf2_correction && std::isfinite(r.growth_rate_dt0);
    s.growth_rate = dt0 ? r.growth_rate_dt0 : r.growth_rate;
    s.frequency_ratio = dt0 ? r.frequency_ratio_dt0 : r.frequency_ratio;
    s.classification = r.classification;
    s.r_squared = r.fit.r_squared;
    s.n_peaks = r.fit.n_peaks;
    s.dtau = r.dtau;
    s.steps_per_period = r.steps_per_period;
    s.bdf2_damping = r.bdf2_damping;
    s.growth_rate_dt0 = r.growth_rate_dt0;
    s.frequency_ratio_dt0 = r.frequency_ratio_dt0;
    if (e.steps > 0) s.unconverged_fraction = static_cast<double>(e.unconverged_steps) / e.steps;
    // A run that diverged in its free response counts by the peaks it reached;
    // with too few of them for a fit it is invalid and the search skips it.
    s.diverged = !e.stopped.empty();
    s.valid = r.fit.ok;
    // The class's stable/unstable is the sign the search decides by (the
    // dtau -> 0 growth rate with bdf2_correction), so that a flutter point
    // always lies between a stable and an unstable sample.
    ResponseSummary rc = r;
    rc.growth_rate = s.growth_rate;
    if (rc.determined) rc.stable = !(s.growth_rate > 0.0);
    s.motion_class = s.diverged ? "diverged" : motion_class(rc);
    s.new_equilibrium = r.new_equilibrium;
    // The limit cycle as the class has it: not the neutral oscillation of a
    // linear response at a flutter point (motion_class), whose envelope also holds.
    s.lco = s.motion_class.rfind("lco", 0) == 0;
    s.saturated = r.saturated;
    s.irregular = r.irregular;
    s.mean_h_over_b = r.mean_h_over_b;
    s.mean_alpha_deg = r.mean_alpha_deg;
    s.mean_cl = r.mean_cl;
    s.mean_cm = r.mean_cm;
    if (s.lco) {
      s.lco_h_over_b = r.lco_h_over_b;
      s.lco_alpha_deg = r.lco_alpha_deg;
    }
    s.steps = e.steps;
    s.unconverged_steps = e.unconverged_steps;
  } else {
    throw InputError(
        "flutter search: the aerodynamic model returned neither eigenvalues nor a response");
  }
  if (e.vf > 0 && mu > 0) s.kappa = s.frequency_ratio / (e.vf * std::sqrt(mu));
  return s;
}

StabilityEvaluation AeroModel::evaluate_at_step(double, double, double) {
  throw std::logic_error("flutter search: model " + name() + " cannot set its time step");
}

std::vector<StabilityEvaluation> AeroModel::evaluate_all(const std::vector<MachVf>& points) {
  std::vector<StabilityEvaluation> out;
  out.reserve(points.size());
  for (const MachVf& p : points)
    out.push_back(p.dtau > 0 ? evaluate_at_step(p.mach, p.vf, p.dtau) : evaluate(p.mach, p.vf));
  return out;
}

namespace {

// One sign change of the growth rate being refined (Illinois regula falsi keeps
// the bracket and halves the function value of an end retained twice: superlinear,
// never leaves the bracket; bisection halves it).
struct Bracket {
  size_t mach_index = 0;
  StabilitySample lo, hi;
  double g_lo = 0.0, g_hi = 0.0, x_prev = 0.0, x = 0.0;
  int last = 0;  // -1: the low end moved last, +1: the high end
  bool open = true;
  double dtau = 0.0;  // step of its evaluations: the smallest an end was rerun at (0: the model's)
  void take_step(const StabilitySample& s) {
    if (s.rerun && (dtau == 0.0 || s.dtau < dtau)) dtau = s.dtau;
  }
  FlutterPoint p;
};

double next_guess(const Bracket& b, RefineMethod refine) {
  double x = refine == RefineMethod::Bisection
                 ? 0.5 * (b.lo.vf + b.hi.vf)
                 : b.lo.vf - b.g_lo * (b.hi.vf - b.lo.vf) / (b.g_hi - b.g_lo);
  if (!(x > b.lo.vf && x < b.hi.vf)) x = 0.5 * (b.lo.vf + b.hi.vf);
  return x;
}

// Takes the evaluation at b.x into the bracket; false when the bracket is done.
bool update_bracket(Bracket& b, const StabilitySample& s, const FlutterSearchOptions& opt) {
  b.p.iterations += 1;
  if (!s.valid) return false;  // keep the last good bracket
  b.take_step(s);
  if (is_stable(s) == is_stable(b.lo)) {
    b.lo = s, b.g_lo = s.growth_rate;
    if (b.last == -1) b.g_hi *= 0.5;
    b.last = -1;
  } else {
    b.hi = s, b.g_hi = s.growth_rate;
    if (b.last == +1) b.g_lo *= 0.5;
    b.last = +1;
  }
  const bool done = std::abs(b.x - b.x_prev) < opt.vf_tolerance ||
                    b.hi.vf - b.lo.vf < opt.vf_tolerance || s.growth_rate == 0.0;
  b.x_prev = b.x;
  return !done && b.p.iterations < opt.max_iterations;
}

}  // namespace

std::vector<FlutterSearchResult> find_flutter_boundary(AeroModel& model,
                                                       const std::vector<double>& machs,
                                                       const FlutterSearchOptions& opt) {
  std::vector<double> vfs = opt.vf_sweep;
  if (vfs.empty()) {
    if (!(opt.vf_min > 0) || !(opt.vf_max > opt.vf_min))
      throw InputError("flutter search: need 0 < flutter.vf_min < flutter.vf_max");
    if (opt.n_sweep < 2) throw InputError("flutter search: flutter.n_sweep must be at least 2");
    for (int i = 0; i < opt.n_sweep; ++i)
      vfs.push_back(opt.vf_min + (opt.vf_max - opt.vf_min) * i / (opt.n_sweep - 1));
  }
  if (vfs.size() < 2 || !(vfs.front() > 0))
    throw InputError("flutter search: flutter.vf_sweep needs at least two positive speed indices");
  for (size_t k = 1; k < vfs.size(); ++k)
    if (!(vfs[k] > vfs[k - 1])) throw InputError("flutter search: flutter.vf_sweep must ascend");
  const size_t ns = vfs.size();
  if (!(opt.vf_tolerance > 0))
    throw InputError("flutter search: flutter.vf_tolerance must be positive");

  std::vector<FlutterSearchResult> res(machs.size());
  auto run_batch = [&](const std::vector<MachVf>& pts, bool refinement) {
    std::vector<StabilityEvaluation> ev = model.evaluate_all(pts);
    if (ev.size() != pts.size())
      throw std::logic_error("flutter search: the model returned a wrong number of evaluations");
    std::vector<StabilitySample> out;
    for (size_t k = 0; k < ev.size(); ++k) {
      out.push_back(assess_stability(ev[k], opt.mu, opt.analysis, opt.bdf2_correction));
      out.back().refinement = refinement;
      out.back().rerun = pts[k].dtau > 0;
      out.back().requested_dtau = pts[k].dtau;
    }
    return out;
  };
  // Evaluates a batch and files each sample under its Mach number. A response
  // that the step does not resolve (fewer than min_steps_per_period steps per
  // period: BDF2 damps it by ~omega (2 pi / N)^3 / 4 per tau, which moves the
  // flutter points of fast modes) is run again, all such together, at the step
  // that gives its frequency min_steps_per_period steps (the frequency first
  // freed of BDF2's lag). A rerun whose frequency moved with the step (a fast
  // mode the coarse step had damped away) and left it with fewer than 3/4 of
  // them is run once more the same way.
  auto eval = [&](const std::vector<MachVf>& pts, const std::vector<size_t>& mach_of,
                  bool refinement) {
    std::vector<StabilitySample> out = run_batch(pts, refinement);
    std::vector<std::vector<StabilitySample>> superseded(out.size());
    const double n = opt.min_steps_per_period;
    for (int pass = 0; pass < 2 && n > 0 && model.sets_time_step(); ++pass) {
      std::vector<MachVf> again;
      std::vector<size_t> which;
      for (size_t k = 0; k < out.size(); ++k) {
        const StabilitySample& s = out[k];
        const double enough = pass == 0 ? n : 0.75 * n;
        if (!s.valid || s.source != "response" || (pass > 0 && !s.rerun) ||
            !(s.steps_per_period < enough) || !(s.frequency_ratio * s.dtau < 2.2))
          continue;
        // With bdf2_correction the sample's frequency is already freed of the lag.
        const double omega = opt.bdf2_correction && std::isfinite(s.frequency_ratio_dt0)
                                 ? s.frequency_ratio
                                 : bdf2_true_frequency(s.frequency_ratio, s.dtau);
        again.push_back({pts[k].mach, pts[k].vf, 2.0 * M_PI / (omega * n)});
        which.push_back(k);
      }
      if (again.empty()) break;
      const std::vector<StabilitySample> redo = run_batch(again, refinement);
      for (size_t j = 0; j < which.size(); ++j) {
        superseded[which[j]].push_back(out[which[j]]);
        superseded[which[j]].back().superseded = true;
        out[which[j]] = redo[j];
      }
    }
    for (size_t k = 0; k < out.size(); ++k) {
      for (const StabilitySample& s : superseded[k]) res[mach_of[k]].samples.push_back(s);
      res[mach_of[k]].samples.push_back(out[k]);
    }
    return out;
  };

  // The sweeps of all Mach numbers in one batch.
  std::vector<MachVf> pts;
  std::vector<size_t> mach_of;
  for (size_t m = 0; m < machs.size(); ++m) {
    res[m].mach = machs[m];
    for (double vf : vfs) {
      pts.push_back({machs[m], vf});
      mach_of.push_back(m);
    }
  }
  const std::vector<StabilitySample> sweep = eval(pts, mach_of, false);

  std::vector<Bracket> brackets;
  // Brackets between consecutive valid sweep samples: an invalid one (no fit,
  // e.g. a run that diverged before enough peaks) is stepped over.
  for (size_t m = 0; m < machs.size(); ++m)
    for (size_t i = 0, j; i < ns; i = j) {
      for (j = i + 1; j < ns && !sweep[m * ns + j].valid; ++j) {
      }
      if (j >= ns) break;
      const StabilitySample& lo = sweep[m * ns + i];
      const StabilitySample& hi = sweep[m * ns + j];
      if (!lo.valid || is_stable(lo) == is_stable(hi)) continue;
      Bracket b;
      b.mach_index = m;
      b.lo = lo, b.hi = hi;
      b.g_lo = lo.growth_rate, b.g_hi = hi.growth_rate, b.x_prev = lo.vf;
      b.open = opt.refine != RefineMethod::Interpolate && opt.max_iterations > 0;
      b.p.mach = machs[m];
      b.p.onset = is_stable(lo);
      b.take_step(lo), b.take_step(hi);
      brackets.push_back(b);
    }

  // Refinement rounds: the next evaluation of every open bracket, together.
  for (;;) {
    pts.clear(), mach_of.clear();
    std::vector<Bracket*> open;
    for (Bracket& b : brackets)
      if (b.open) {
        b.x = next_guess(b, opt.refine);
        pts.push_back({machs[b.mach_index], b.x, b.dtau});
        mach_of.push_back(b.mach_index);
        open.push_back(&b);
      }
    if (open.empty()) break;
    const std::vector<StabilitySample> got = eval(pts, mach_of, true);
    for (size_t k = 0; k < open.size(); ++k) open[k]->open = update_bracket(*open[k], got[k], opt);
  }

  for (Bracket& b : brackets) {
    FlutterPoint p = b.p;
    p.vf_lo = b.lo.vf;
    p.vf_hi = b.hi.vf;
    p.vf = linear_zero(b.lo, b.hi);
    p.frequency_ratio = lerp_at(p.vf, b.lo.vf, b.lo.frequency_ratio, b.hi.vf, b.hi.frequency_ratio);
    p.frequency_lo = b.lo.frequency_ratio, p.frequency_hi = b.hi.frequency_ratio;
    const double f_min = std::min(p.frequency_lo, p.frequency_hi);
    const double f_max = std::max(p.frequency_lo, p.frequency_hi);
    p.mode_change = f_min > 0.0 && f_max > kModeChangeRatio * f_min;
    p.kappa = opt.mu > 0 ? p.frequency_ratio / (p.vf * std::sqrt(opt.mu)) : 0.0;
    res[b.mach_index].points.push_back(p);
  }
  return res;
}

FlutterSearchResult find_flutter_points(AeroModel& model, double mach,
                                        const FlutterSearchOptions& opt) {
  return find_flutter_boundary(model, {mach}, opt).front();
}

// ---------------------------------------------------------------- AnalyticAeroModel

AnalyticAeroModel::AnalyticAeroModel(const SectionParams& section, ThinAirfoilKind kind,
                                     Method method, const TimeDomainSettings& time,
                                     const MotionSpec& excitation)
    : params_(section),
      section_(section),
      kind_(kind),
      method_(method),
      time_(time),
      excitation_(excitation) {
  if (method == Method::TimeDomain) {
    if (time.steps_per_period < 8)
      throw InputError("analytic aerodynamics: analytic.steps_per_period must be at least 8");
    if (!(time.periods > 0))
      throw InputError("analytic aerodynamics: analytic.periods must be positive");
    if (excitation.kind == MotionKind::Sinusoidal)
      throw InputError(
          "analytic aerodynamics: a prescribed sinusoidal motion never frees the "
          "structure; use motion.kind = \"release\" or \"free\" for a flutter search");
    const InitialState& s = excitation.initial;
    if (excitation.kind == MotionKind::Free && s.h_over_b == 0 && s.alpha_deg == 0 && s.hdot == 0 &&
        s.alphadot_deg == 0)
      throw InputError(
          "analytic aerodynamics: motion.kind = \"free\" from rest never moves; give "
          "an initial displacement or rate");
  }
}

std::string AnalyticAeroModel::name() const {
  return std::string("analytic ") + thin_airfoil_kind_name(kind_) +
         (method_ == Method::Eigenvalues ? " (eigenvalues)" : " (time domain)");
}

double AnalyticAeroModel::dtau() const {
  return 2.0 * M_PI / (section_.omega()(1) * time_.steps_per_period);
}

double AnalyticAeroModel::free_from() const {
  return free_response_start(section_, excitation_);
}

long long AnalyticAeroModel::steps(double dtau) const {
  double t_end = free_from() + time_.periods * 2.0 * M_PI / section_.omega()(0);
  return static_cast<long long>(std::ceil(t_end / dtau));
}

StabilityEvaluation AnalyticAeroModel::evaluate(double mach, double vf) {
  return evaluate_at_step(mach, vf, 0.0);
}

StabilityEvaluation AnalyticAeroModel::evaluate_at_step(double mach, double vf, double dtau) {
  if (!(dtau >= 0)) throw InputError("analytic aerodynamics: the time step must be positive");
  if (dtau == 0.0) dtau = this->dtau();
  SectionParams p = params_;
  p.vf = vf;
  TypicalSection s(p);
  StabilityEvaluation e;
  e.mach = mach;
  e.vf = vf;
  if (method_ == Method::Eigenvalues) {
    e.eigenvalues = aeroelastic_eigenvalues(s, kind_, vf);
    return e;
  }
  AnalyticCoupledRun run(s, vf, excitation_, kind_, dtau, time_.start, time_.coupling);
  run.run(steps(dtau));
  e.has_response = true;
  e.response = run.response();
  e.free_from = free_from();
  return e;
}

}  // namespace osprey::structure
