// Flutter-boundary search: several sign changes of the growth rate, the
// response (peak-fit) path of the search, and end to end: the time-domain
// pipeline (strongly coupled BDF2 run, release excitation, peak fit, V_F search)
// against the eigenvalue analysis of the same linear system, within 0.5%, for
// Isogai case A and the Lee-Price-Wong section.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "structure/flutter.hpp"

using namespace osprey::structure;

namespace {

// Growth rate with zeros at 0.5 (onset), 1.5 (recovery) and 2.5 (onset), as eigenvalues.
class CubicEigenModel : public AeroModel {
 public:
  std::string name() const override { return "cubic"; }
  StabilityEvaluation evaluate(double mach, double vf) override {
    StabilityEvaluation e;
    e.mach = mach;
    e.vf = vf;
    e.eigenvalues = eigenvalues(vf);
    return e;
  }
  virtual std::vector<std::complex<double>> eigenvalues(double vf) const {
    const double g = 0.1 * (vf - 0.5) * (vf - 1.5) * (vf - 2.5);
    return {{g, 1.0 + vf}, {g, -1.0 - vf}, {-0.3, 0.0}};
  }
};

// h/b = 1e-3 e^{g tau} sin(w tau + phase), sampled every dt for tau < t_end.
StabilityEvaluation synthetic_response(double mach, double vf, double g, double w, double phase,
                                       double dt, double t_end) {
  StabilityEvaluation e;
  e.mach = mach, e.vf = vf, e.has_response = true;
  for (int k = 0; k * dt < t_end; ++k) {
    const double t = k * dt;
    e.response.tau.push_back(t);
    e.response.h_over_b.push_back(1e-3 * std::exp(g * t) * std::sin(w * t + phase));
    e.response.alpha_deg.push_back(0.0);
  }
  return e;
}

// A time-domain model whose response grows at 0.02 (vf - 1.2) per unit tau.
class SyntheticResponseModel : public AeroModel {
 public:
  std::string name() const override { return "synthetic response"; }
  StabilityEvaluation evaluate(double mach, double vf) override {
    return synthetic_response(mach, vf, 0.02 * (vf - 1.2), 0.6 + 0.1 * vf, 0.0, 0.05, 400.0);
  }
};

}  // namespace

TEST(FlutterSearch, FindsEverySignChange) {
  CubicEigenModel model;
  for (RefineMethod r :
       {RefineMethod::Secant, RefineMethod::Bisection, RefineMethod::Interpolate}) {
    FlutterSearchOptions o;
    o.vf_min = 0.2;
    o.vf_max = 3.0;
    o.n_sweep = 12;
    o.refine = r;
    o.vf_tolerance = 1e-9;
    FlutterSearchResult res = find_flutter_points(model, 0.8, o);
    ASSERT_EQ(res.points.size(), 3u) << refine_method_name(r);
    const double roots[3] = {0.5, 1.5, 2.5};
    const bool onset[3] = {true, false, true};
    double tol = r == RefineMethod::Interpolate ? 0.02 : 1e-8;  // one linear interpolation
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(res.points[k].vf, roots[k], tol) << refine_method_name(r);
      EXPECT_EQ(res.points[k].onset, onset[k]);
      EXPECT_NEAR(res.points[k].frequency_ratio, 1.0 + roots[k],
                  r == RefineMethod::Interpolate ? 0.03 : 1e-6);
      EXPECT_NEAR(res.points[k].kappa,
                  res.points[k].frequency_ratio / (res.points[k].vf * std::sqrt(60.0)), 1e-12);
      EXPECT_FALSE(res.points[k].mode_change);  // one mode: 1 + V_F across each bracket
    }
  }
}

namespace {

// A mode at omega 0.8 damped at -0.01 whatever V_F, and one at omega 2.5
// growing as 0.1 (V_F - 1.05): below about 0.95 the first is the least
// stable, above the second, and the sign change lies on the second's branch
// inside the bracket where the dominance changes.
class TwoMotionsModel : public CubicEigenModel {
 public:
  std::vector<std::complex<double>> eigenvalues(double vf) const override {
    const double gb = 0.1 * (vf - 1.05);
    return {{-0.01, 0.8}, {-0.01, -0.8}, {gb, 2.5}, {gb, -2.5}};
  }
};

}  // namespace

// The bracket's ends are different motions (the case of the M 0.875
// free-transition sweep, docs/viscous_flutter.md: a decaying mode at 0.79
// omega_alpha below, the flow's own oscillation at 2.5 above): the point is
// reported with both frequencies and flagged.
TEST(FlutterSearch, FlagsABracketBetweenDifferentMotions) {
  TwoMotionsModel model;
  FlutterSearchOptions o;
  o.vf_min = 0.1;
  o.vf_max = 2.1;
  o.n_sweep = 11;  // samples every 0.2: the bracket 0.9-1.1
  o.refine = RefineMethod::Interpolate;
  FlutterSearchResult res = find_flutter_points(model, 0.8, o);
  ASSERT_EQ(res.points.size(), 1u);
  const FlutterPoint& p = res.points.front();
  EXPECT_NEAR(p.vf_lo, 0.9, 1e-12);
  EXPECT_NEAR(p.vf_hi, 1.1, 1e-12);
  EXPECT_NEAR(p.frequency_lo, 0.8, 1e-12);
  EXPECT_NEAR(p.frequency_hi, 2.5, 1e-12);
  EXPECT_TRUE(p.mode_change);
  // Interpolated between -0.01 and +0.005: 1.0333, not the second mode's own 1.05.
  EXPECT_NEAR(p.vf, 0.9 + 0.2 * 0.01 / 0.015, 1e-9);
}

namespace {

// Records the batches the search hands to the model.
class BatchRecorder : public CubicEigenModel {
 public:
  std::vector<std::vector<MachVf>> batches;
  int single = 0;
  StabilityEvaluation evaluate(double mach, double vf) override {
    ++single;
    StabilityEvaluation e = CubicEigenModel::evaluate(mach, vf);
    // A Mach dependence, so that mixing up the Mach numbers of a batch shows.
    for (auto& l : e.eigenvalues) l += std::complex<double>(0.0, mach);
    return e;
  }
  std::vector<StabilityEvaluation> evaluate_all(const std::vector<MachVf>& points) override {
    batches.push_back(points);
    return AeroModel::evaluate_all(points);
  }
};

}  // namespace

// A parallel model gets every independent evaluation at once: the sweeps of all
// Mach numbers in one batch, then one evaluation of every open bracket per
// round; the points are those of separate searches at each Mach number.
TEST(FlutterSearch, BatchesIndependentEvaluations) {
  FlutterSearchOptions o;
  o.vf_min = 0.2;
  o.vf_max = 3.0;
  o.n_sweep = 12;
  o.refine = RefineMethod::Secant;
  o.vf_tolerance = 1e-9;
  BatchRecorder all;
  const std::vector<double> machs = {0.7, 0.8};
  const std::vector<FlutterSearchResult> res = find_flutter_boundary(all, machs, o);
  ASSERT_EQ(res.size(), 2u);
  ASSERT_GE(all.batches.size(), 2u);
  ASSERT_EQ(all.batches[0].size(), 24u);  // both sweeps
  EXPECT_EQ(all.batches[0][11].mach, 0.7);
  EXPECT_EQ(all.batches[0][12].mach, 0.8);
  EXPECT_EQ(all.batches[1].size(), 6u);  // three brackets at each Mach number
  size_t total = 0;
  for (size_t b = 0; b < all.batches.size(); ++b) {
    total += all.batches[b].size();
    if (b > 0) {
      EXPECT_LE(all.batches[b].size(), all.batches[b - 1].size());
    }
  }
  EXPECT_EQ(total, res[0].samples.size() + res[1].samples.size());
  EXPECT_EQ(static_cast<size_t>(all.single), total);
  for (size_t m = 0; m < machs.size(); ++m) {
    BatchRecorder one;
    const FlutterSearchResult r = find_flutter_points(one, machs[m], o);
    ASSERT_EQ(r.points.size(), 3u);
    ASSERT_EQ(res[m].points.size(), 3u);
    EXPECT_EQ(r.samples.size(), res[m].samples.size());
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(res[m].points[k].vf, r.points[k].vf);
      EXPECT_EQ(res[m].points[k].iterations, r.points[k].iterations);
      EXPECT_NEAR(res[m].points[k].frequency_ratio, 1.0 + machs[m] + res[m].points[k].vf, 1e-6);
    }
  }
}

// Explicit sweep points bracket the three roots with six evaluations; points
// that do not ascend are refused.
TEST(FlutterSearch, ExplicitSweepPoints) {
  CubicEigenModel model;
  FlutterSearchOptions o;
  o.vf_sweep = {0.3, 0.7, 1.3, 1.8, 2.2, 2.9};
  o.refine = RefineMethod::Interpolate;
  const FlutterSearchResult res = find_flutter_points(model, 0.8, o);
  EXPECT_EQ(res.samples.size(), 6u);
  ASSERT_EQ(res.points.size(), 3u);
  EXPECT_EQ(res.points[0].vf_lo, 0.3);
  EXPECT_EQ(res.points[0].vf_hi, 0.7);
  EXPECT_EQ(res.points[2].vf_lo, 2.2);
  EXPECT_FALSE(res.points[1].onset);
  o.refine = RefineMethod::Secant;
  o.vf_tolerance = 1e-10;
  const FlutterSearchResult fine = find_flutter_points(model, 0.8, o);
  ASSERT_EQ(fine.points.size(), 3u);
  EXPECT_NEAR(fine.points[1].vf, 1.5, 1e-8);
  o.vf_sweep = {0.3, 0.3, 1.0};
  EXPECT_THROW(find_flutter_points(model, 0.8, o), osprey::InputError);
}

TEST(FlutterSearch, WorksFromTimeDomainResponses) {
  SyntheticResponseModel model;
  FlutterSearchOptions o;
  o.vf_min = 0.4;
  o.vf_max = 2.0;
  o.n_sweep = 5;
  o.vf_tolerance = 1e-8;
  FlutterSearchResult res = find_flutter_points(model, 0.0, o);
  ASSERT_EQ(res.points.size(), 1u);
  EXPECT_NEAR(res.points[0].vf, 1.2, 1e-7);
  EXPECT_NEAR(res.points[0].frequency_ratio, 0.72, 1e-6);
  EXPECT_EQ(res.samples.front().source, "response");
}

namespace {

// The synthetic response, but the runs at V_F 0.8 and 1.6 "diverge": 0.8 right
// after the start (too few peaks for a fit), 1.6 at tau 100 (about 12 peaks).
class DivergingResponseModel : public SyntheticResponseModel {
 public:
  StabilityEvaluation evaluate(double mach, double vf) override {
    StabilityEvaluation e = SyntheticResponseModel::evaluate(mach, vf);
    const double end = vf == 0.8 ? 3.0 : vf == 1.6 ? 100.0 : 1e300;
    if (end < e.response.tau.back()) {
      size_t n = 0;
      while (e.response.tau[n] <= end) ++n;
      e.response.tau.resize(n), e.response.h_over_b.resize(n), e.response.alpha_deg.resize(n);
      e.stopped = "diverged";
    }
    return e;
  }
};

}  // namespace

// A run that diverges in its free response ends that evaluation, not the
// search: with enough peaks its growth rate counts, without it is invalid and
// the bracket steps over it (here 0.4 .. 1.6 around the invalid 0.8).
TEST(FlutterSearch, DivergedRunsCountByTheirPeaksOrAreSteppedOver) {
  DivergingResponseModel model;
  FlutterSearchOptions o;
  o.vf_sweep = {0.4, 0.8, 1.6, 2.0};
  o.vf_tolerance = 1e-8;
  FlutterSearchResult res = find_flutter_points(model, 0.0, o);
  ASSERT_GE(res.samples.size(), 4u);
  EXPECT_TRUE(res.samples[1].diverged);
  EXPECT_FALSE(res.samples[1].valid);
  EXPECT_TRUE(res.samples[2].diverged);
  ASSERT_TRUE(res.samples[2].valid);
  EXPECT_NEAR(res.samples[2].growth_rate, 0.02 * (1.6 - 1.2), 1e-6);
  EXPECT_FALSE(res.samples[0].diverged);
  ASSERT_EQ(res.points.size(), 1u);
  EXPECT_TRUE(res.points[0].onset);
  EXPECT_TRUE(res.points[0].vf_lo >= 0.4 && res.points[0].vf_hi <= 1.6);
  EXPECT_NEAR(res.points[0].vf, 1.2, 1e-7);
}

namespace {

struct Comparison {
  double time_domain, eigen, freq_td, freq_eig;
  int evaluations;
};

Comparison compare(const SectionParams& p, double vf_min, double vf_max, int n_sweep) {
  FlutterSearchOptions o;
  o.vf_min = vf_min;
  o.vf_max = vf_max;
  o.n_sweep = n_sweep;
  o.mu = p.mu;
  o.vf_tolerance = 1e-6;
  AnalyticAeroModel eig(p, ThinAirfoilKind::Wagner, AnalyticAeroModel::Method::Eigenvalues);
  AnalyticAeroModel td(p, ThinAirfoilKind::Wagner, AnalyticAeroModel::Method::TimeDomain);
  FlutterSearchResult re = find_flutter_points(eig, 0.0, o);
  FlutterSearchResult rt = find_flutter_points(td, 0.0, o);
  EXPECT_GE(re.points.size(), 1u);
  EXPECT_EQ(rt.points.size(), re.points.size());
  if (re.points.empty() || rt.points.empty()) return {};
  return {rt.points[0].vf, re.points[0].vf, rt.points[0].frequency_ratio,
          re.points[0].frequency_ratio, static_cast<int>(rt.samples.size())};
}

}  // namespace

TEST(FlutterEndToEnd, IsogaiCaseATimeDomainMatchesEigenvalues) {
  Comparison c = compare(isogai_case_a(), 1.0, 3.0, 9);
  double rel = (c.time_domain - c.eigen) / c.eigen;
  std::printf(
      "Isogai A (Wagner): V_F time domain %.6f, eigenvalues %.6f, difference %.4f %%; "
      "omega/omega_alpha %.5f vs %.5f; %d time-domain runs\n",
      c.time_domain, c.eigen, 100 * rel, c.freq_td, c.freq_eig, c.evaluations);
  RecordProperty("vf_time_domain", std::to_string(c.time_domain));
  RecordProperty("vf_eigenvalues", std::to_string(c.eigen));
  EXPECT_LT(std::abs(rel), 0.005);
  EXPECT_NEAR(c.freq_td / c.freq_eig, 1.0, 0.01);
}

TEST(FlutterEndToEnd, LeePriceWongSectionTimeDomainMatchesEigenvalues) {
  SectionParams p;
  p.a = -0.5, p.x_alpha = 0.25, p.r_alpha2 = 0.25, p.omega_ratio = 0.2, p.mu = 100.0;
  Comparison c = compare(p, 0.3, 1.0, 8);
  double rel = (c.time_domain - c.eigen) / c.eigen;
  std::printf(
      "Lee-Price-Wong (Wagner): V_F time domain %.6f, eigenvalues %.6f (U* %.5f, published "
      "6.2851), difference %.4f %%; omega/omega_alpha %.5f vs %.5f; %d time-domain runs\n",
      c.time_domain, c.eigen, c.eigen * std::sqrt(p.mu), 100 * rel, c.freq_td, c.freq_eig,
      c.evaluations);
  EXPECT_LT(std::abs(rel), 0.005);
  EXPECT_NEAR(c.eigen * std::sqrt(p.mu), 6.2851, 1e-3);
}

// Isogai case A, Wagner aerodynamics (flutter at omega/omega_alpha 2.6): the
// time-domain model marched at 8 steps per period of omega_2 (about 16 per
// period of the flutter mode), the eigenvalue analysis of the same system, and
// a sweep around the flutter point.
namespace {
TimeDomainSettings eight_steps_per_period() {
  TimeDomainSettings t;
  t.steps_per_period = 8;
  return t;
}
struct CoarseWagnerSearch {
  SectionParams p = isogai_case_a();
  AnalyticAeroModel td{p, ThinAirfoilKind::Wagner, AnalyticAeroModel::Method::TimeDomain,
                       eight_steps_per_period()};
  AnalyticAeroModel eig{p, ThinAirfoilKind::Wagner, AnalyticAeroModel::Method::Eigenvalues};
  FlutterSearchOptions o;
  CoarseWagnerSearch() {
    o.vf_sweep = {1.0, 1.7, 2.4, 3.0};
    o.mu = p.mu;
    o.vf_tolerance = 1e-6;
  }
};
// Relative error of a search's only flutter point (a failure and NaN without exactly one).
double single_point_error(const FlutterSearchResult& r, double exact) {
  EXPECT_EQ(r.points.size(), 1u);
  return r.points.size() == 1 ? r.points[0].vf / exact - 1.0 : std::nan("");
}
}  // namespace

// A time step too coarse for the flutter mode damps it (BDF2: about
// omega (2 pi / N)^3 / 4 per tau at N steps per period) and moves the flutter
// point; the search runs such responses again at a step that resolves them.
TEST(FlutterSearch, RerunsResponsesTheStepDoesNotResolve) {
  CoarseWagnerSearch c;
  AnalyticAeroModel& td = c.td;
  FlutterSearchOptions& o = c.o;
  const double exact = find_flutter_points(c.eig, 0.0, o).points.at(0).vf;
  o.min_steps_per_period = 0;
  const FlutterSearchResult as_is = find_flutter_points(td, 0.0, o);
  o.min_steps_per_period = 64;
  const FlutterSearchResult resolved = find_flutter_points(td, 0.0, o);
  ASSERT_EQ(as_is.points.size(), 1u);
  ASSERT_EQ(resolved.points.size(), 1u);
  const double err_coarse = as_is.points[0].vf / exact - 1.0;
  const double err_resolved = resolved.points[0].vf / exact - 1.0;
  std::printf(
      "Isogai A, 8 steps per period of omega_2: V_F %.6f (%.3f %%), rerun at 64 per "
      "response period %.6f (%.3f %%), eigenvalues %.6f\n",
      as_is.points[0].vf, 100 * err_coarse, resolved.points[0].vf, 100 * err_resolved, exact);
  int superseded = 0, reruns = 0;
  for (const StabilitySample& s : as_is.samples) EXPECT_FALSE(s.superseded || s.rerun);
  for (size_t k = 0; k < resolved.samples.size(); ++k) {
    const StabilitySample& s = resolved.samples[k];
    if (s.superseded) {
      ++superseded;
      EXPECT_LT(s.steps_per_period, 64.0);
      EXPECT_LT(s.bdf2_damping, 0.0);
      // Its rerun follows it, at a step that gives the response 64 steps or more.
      ASSERT_LT(k + 1, resolved.samples.size());
      EXPECT_TRUE(resolved.samples[k + 1].rerun);
      EXPECT_EQ(resolved.samples[k + 1].vf, s.vf);
    }
    if (s.rerun) {
      ++reruns;
      EXPECT_FALSE(s.superseded);
      EXPECT_GE(s.steps_per_period, 64.0 * 0.99);
      EXPECT_LT(s.dtau, td.dtau());
    }
  }
  EXPECT_GE(superseded, 4);  // the whole sweep
  EXPECT_GE(reruns, superseded);
  // The error is BDF2's damping, ~N^-3: going from the coarse runs' N steps per
  // period near the point to 64 shrinks it by (N / 64)^3 (within a factor 2 for
  // the fit and the interpolation). The coarse set-up must be under-resolved
  // for this to mean anything.
  double n_coarse = 0.0, nearest = 1e300;
  for (const StabilitySample& s : as_is.samples)
    if (std::abs(s.vf - as_is.points[0].vf) < nearest)
      nearest = std::abs(s.vf - as_is.points[0].vf), n_coarse = s.steps_per_period;
  std::printf(
      "coarse runs: %.1f steps per period near the point; predicted error ratio %.4f, "
      "measured %.4f\n",
      n_coarse, std::pow(n_coarse / 64.0, 3), err_resolved / err_coarse);
  ASSERT_GT(std::abs(err_coarse), 0.002);
  ASSERT_LT(n_coarse, 32.0);
  EXPECT_LT(std::abs(err_resolved), 2.0 * std::pow(n_coarse / 64.0, 3) * std::abs(err_coarse));
}

// The same under-resolved runs, no reruns, deciding by each response's
// dtau -> 0 eigenvalue (bdf2_preimage of the fitted per-step factor): the
// analytic model marches the section and the Wagner states by BDF2, so the
// map removes BDF2's error; what remains is the peak fit's own.
TEST(FlutterSearch, Bdf2CorrectionRemovesTheStepError) {
  CoarseWagnerSearch c;
  AnalyticAeroModel& td = c.td;
  FlutterSearchOptions& o = c.o;
  o.min_steps_per_period = 0;
  const double exact = find_flutter_points(c.eig, 0.0, o).points.at(0).vf;
  const FlutterSearchResult as_is = find_flutter_points(td, 0.0, o);
  o.bdf2_correction = true;
  const FlutterSearchResult corrected = find_flutter_points(td, 0.0, o);
  const double err_coarse = single_point_error(as_is, exact);
  const double err_corr = single_point_error(corrected, exact);
  std::printf(
      "Isogai A, 8 steps per period of omega_2: V_F %.3f %% from the eigenvalues as is, "
      "%.6f %% with the BDF2 correction\n",
      100 * err_coarse, 100 * err_corr);
  for (const StabilitySample& s : corrected.samples) {
    EXPECT_TRUE(std::isfinite(s.growth_rate_dt0));
    EXPECT_EQ(s.growth_rate, s.growth_rate_dt0);
    // The class of the motion follows the sign the search decides by (the
    // corrected one), so the flutter point lies between stable and unstable.
    EXPECT_EQ(s.motion_class,
              s.growth_rate > 0 ? "unstable_about_original" : "stable_about_original")
        << s.vf;
  }
  // Better than running every response again at 64 steps per period of its own
  // frequency (RerunsResponsesTheStepDoesNotResolve: error ratio 0.0192), at no extra run.
  ASSERT_GT(std::abs(err_coarse), 0.002);  // false for NaN too
  EXPECT_LT(std::abs(err_corr), 0.01 * std::abs(err_coarse));
  // With the reruns as well: each at the step that gives the superseded run's
  // (already lag-free) dtau -> 0 frequency 64 steps per period.
  o.min_steps_per_period = 64;
  const FlutterSearchResult both = find_flutter_points(td, 0.0, o);
  EXPECT_LT(std::abs(single_point_error(both, exact)), 0.01 * std::abs(err_coarse));
  int reruns = 0;
  for (size_t k = 0; k + 1 < both.samples.size(); ++k) {
    const StabilitySample &a = both.samples[k], &b = both.samples[k + 1];
    if (!a.superseded) continue;
    ++reruns;
    EXPECT_TRUE(b.rerun);
    const double dtau = 2.0 * M_PI / (a.frequency_ratio * 64.0);
    EXPECT_NEAR(b.dtau, dtau, 1e-9 * dtau) << a.vf;
  }
  EXPECT_GE(reruns, 4);
}

namespace {

// A model whose fast mode shows only at a fine step (as a coarse BDF2 step
// damps it away): the response oscillates at 2 for dtau >= 0.1 and at 4 below.
class FastModeModel : public AeroModel {
 public:
  std::string name() const override { return "fast mode"; }
  bool sets_time_step() const override { return true; }
  StabilityEvaluation evaluate(double mach, double vf) override {
    return evaluate_at_step(mach, vf, 0.2);
  }
  StabilityEvaluation evaluate_at_step(double mach, double vf, double dtau) override {
    return synthetic_response(mach, vf, 0.02 * (vf - 1.2), dtau >= 0.1 ? 2.0 : 4.0, M_PI / 2, dtau,
                              200.0);
  }
};

}  // namespace

// The first rerun (at the step for 32 steps per period of omega 2, 0.098)
// reveals the mode at 4 with 16 steps per period: it is run once more, at the
// step for 32 of those, and no further.
TEST(FlutterSearch, RerunsAgainWhenTheFrequencyMovesWithTheStep) {
  FastModeModel model;
  FlutterSearchOptions o;
  o.vf_sweep = {1.0, 1.4};
  o.refine = RefineMethod::Interpolate;
  const FlutterSearchResult res = find_flutter_points(model, 0.0, o);
  ASSERT_EQ(res.samples.size(), 6u);  // per V_F: the first run, the first rerun, the second
  for (size_t v = 0; v < 2; ++v) {
    const StabilitySample* s = &res.samples[3 * v];
    EXPECT_TRUE(s[0].superseded && !s[0].rerun);
    EXPECT_NEAR(s[0].frequency_ratio, 2.0, 0.05);
    EXPECT_TRUE(s[1].superseded && s[1].rerun);
    EXPECT_LT(s[1].dtau, 0.1);
    EXPECT_NEAR(s[1].frequency_ratio, 4.0, 0.05);
    EXPECT_LT(s[1].steps_per_period, 24.0);
    EXPECT_TRUE(!s[2].superseded && s[2].rerun);
    EXPECT_GE(s[2].steps_per_period, 24.0);
    EXPECT_EQ(s[0].vf, s[2].vf);
  }
  ASSERT_EQ(res.points.size(), 1u);
  EXPECT_NEAR(res.points[0].vf, 1.2, 1e-6);
  EXPECT_NEAR(res.points[0].frequency_ratio, 4.0, 0.05);
}
