// Response analysis: the seed's exponential peak fit reproduces a known growth
// rate, frequency from peaks and spectrum, matrix pencil on a noisy two-mode
// signal, classification (stable/unstable, original/new equilibrium), LCO, and
// the CSV reader's error messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "core/error.hpp"
#include "structure/flutter.hpp"
#include "structure/response_analysis.hpp"

using namespace osprey::structure;

namespace {

ResponseSeries synthetic(double a, double w, double dt, double t_end,
                         double (*shape)(double, double, double) = nullptr) {
  ResponseSeries r;
  for (long long k = 0; k * dt <= t_end; ++k) {
    double t = k * dt;
    double h = shape ? shape(t, a, w) : 0.00335 * std::exp(a * t) * std::sin(w * t + 0.4);
    r.tau.push_back(t);
    r.h_over_b.push_back(h);
    r.alpha_deg.push_back(-40.0 * h);
  }
  return r;
}

// Gaussian noise from a fixed-seed generator with a portable Box-Muller transform.
struct Noise {
  std::mt19937_64 g{20240611};
  double uniform() { return (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53; }
  double operator()() {
    return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * M_PI * uniform());
  }
};

}  // namespace

TEST(ResponseAnalysis, ReproducesTheGrowthRateOfASyntheticResponse) {
  // The last one grows by e^120 over the record: no early peak may be taken for round-off.
  for (double a : {0.007936, -0.0213, 0.05, 0.3}) {
    const double w = 0.7;
    ResponseSeries r = synthetic(a, w, 2 * M_PI / w / 200, 400.0);
    // Through the CSV text, as `osprey analyze` reads it.
    ResponseSeries back = parse_response_csv(response_csv_text(r), "synthetic.csv");
    ResponseSummary s = analyze_response(back);
    std::printf("a = %+.6f: fitted %+.12f (rel. error %.2e), omega peaks %.10f spectrum %.6f, %s\n",
                a, s.growth_rate, std::abs(s.growth_rate / a - 1), s.frequency_ratio,
                s.frequency_ratio_spectrum, s.classification.c_str());
    EXPECT_NEAR(s.growth_rate / a, 1.0, 1e-6);
    EXPECT_NEAR(s.fit.r_squared, 1.0, 1e-9);
    EXPECT_NEAR(s.frequency_ratio, w, 1e-8);
    EXPECT_NEAR(s.frequency_ratio_spectrum, w, 2e-3 * w);
    EXPECT_EQ(s.stable, a < 0);
    EXPECT_FALSE(s.new_equilibrium);
    // Automatic tau0 skips two cycles (four half-cycle peaks) after the start.
    EXPECT_NEAR(s.fit.tau0, s.peaks[4].tau, 1e-12);
    EXPECT_LT(s.peaks.front().tau, 2 * M_PI / w);
  }
}

TEST(ResponseAnalysis, SeedFitFormWithGivenTau0AndH0) {
  // Peaks of h0 C e^{a(tau - tau0)}: the fit returns C and a (seed figure 2.10 form).
  const double a = 0.007936, w = 0.75, tau0 = 11.788, h0 = 0.00335, C = 0.9988;
  ResponseSeries r;
  double dt = 2 * M_PI / w / 400;
  // Choose the phase so that the envelope through the peaks is exactly h0 C e^{a (tau - tau0)}.
  double phi0 = std::atan2(w, a);  // peaks of e^{a t} sin(w t) sit where tan(w t) = -w/a
  double peak_factor = std::abs(std::sin(M_PI - phi0));
  for (long long k = 0; k * dt < 200; ++k) {
    double t = k * dt;
    r.tau.push_back(t);
    r.h_over_b.push_back(h0 * C / peak_factor * std::exp(a * (t - tau0)) * std::sin(w * t));
    r.alpha_deg.push_back(0.0);
  }
  ResponseAnalysisOptions o;
  o.tau0 = tau0;
  o.h0 = h0;
  ResponseSummary s = analyze_response(r, o);
  EXPECT_NEAR(s.growth_rate, a, 1e-9);
  EXPECT_NEAR(s.fit.prefactor, C, 1e-7);
  EXPECT_EQ(s.fit.h0, h0);
  EXPECT_NEAR(s.fit.r_squared, 1.0, 1e-10);
}

TEST(MatrixPencil, TwoModesWithOnePercentNoise) {
  // Isogai-like frequencies, damping ratios 2% and 3%, noise sigma = 1% of the peak.
  const double w1 = 0.7134, z1 = 0.02, w2 = 5.3377, z2 = 0.03;
  const double s1 = -z1 * w1, s2 = -z2 * w2;
  const double d1 = w1 * std::sqrt(1 - z1 * z1), d2 = w2 * std::sqrt(1 - z2 * z2);
  const double dt = 0.1;
  std::vector<double> clean, y;
  for (int k = 0; k < 1200; ++k) {
    double t = k * dt;
    clean.push_back(1.0 * std::exp(s1 * t) * std::cos(d1 * t + 0.3) +
                    0.6 * std::exp(s2 * t) * std::cos(d2 * t - 1.0));
  }
  double peak = 0.0;
  for (double v : clean) peak = std::max(peak, std::abs(v));
  Noise noise;
  for (double v : clean) y.push_back(v + 0.01 * peak * noise());
  MatrixPencilOptions o;
  o.order = 4;
  auto modes = matrix_pencil(y, dt, o);
  ASSERT_EQ(modes.size(), 2u);
  const PoleEstimate* m1 = modes[0].frequency < modes[1].frequency ? &modes[0] : &modes[1];
  const PoleEstimate* m2 = m1 == &modes[0] ? &modes[1] : &modes[0];
  std::printf(
      "mode 1: omega %.5f (%.2e) zeta %.5f (%.2e); mode 2: omega %.5f (%.2e) zeta %.5f (%.2e)\n",
      m1->frequency, m1->frequency / d1 - 1, m1->damping_ratio, m1->damping_ratio / z1 - 1,
      m2->frequency, m2->frequency / d2 - 1, m2->damping_ratio, m2->damping_ratio / z2 - 1);
  EXPECT_NEAR(m1->frequency / d1, 1.0, 0.01);
  EXPECT_NEAR(m2->frequency / d2, 1.0, 0.01);
  EXPECT_NEAR(m1->damping_ratio / z1, 1.0, 0.01);
  EXPECT_NEAR(m2->damping_ratio / z2, 1.0, 0.01);
  EXPECT_NEAR(m1->growth_rate / s1, 1.0, 0.01);
  EXPECT_NEAR(m2->growth_rate / s2, 1.0, 0.01);
  EXPECT_NEAR(m1->amplitude, 1.0, 0.02);
  // Noise-free, the poles are exact to round-off.
  auto exact = matrix_pencil(clean, dt, o);
  double wmin = std::min(exact[0].frequency, exact[1].frequency);
  EXPECT_NEAR(wmin, d1, 1e-9);
}

TEST(ResponseAnalysis, NewEquilibriumAndLimitCycle) {
  // Decaying oscillation about a drifting mean: stable about a new equilibrium.
  ResponseSeries r = synthetic(-0.03, 0.8, 0.02, 300.0, [](double t, double a, double w) {
    return 0.028 * (1 - std::exp(-0.2 * t)) + 0.004 * std::exp(a * t) * std::sin(w * t);
  });
  ResponseSummary s = analyze_response(r);
  EXPECT_EQ(s.classification, "stable_about_new");
  EXPECT_NEAR(s.mean_h_over_b, 0.028, 1e-4);
  EXPECT_NEAR(s.mean_alpha_deg, -40 * 0.028, 4e-3);
  // Peaks are measured from the new mean: once the drift has settled (tau0 = 60: the
  // drift is 1/4000 of the oscillation) the fit returns the oscillation's decay rate.
  ResponseAnalysisOptions late;
  late.tau0 = 60.0;
  EXPECT_NEAR(analyze_response(r, late).growth_rate, -0.03, 1e-4);

  // Growth saturating into a limit cycle of amplitude 0.05 about the original equilibrium.
  ResponseSeries c = synthetic(0.05, 0.7, 0.02, 500.0, [](double t, double a, double w) {
    double env = 0.05 / std::sqrt(1 + (0.05 * 0.05 / (0.001 * 0.001) - 1) * std::exp(-2 * a * t));
    return env * std::sin(w * t);
  });
  ResponseSummary l = analyze_response(c);
  EXPECT_EQ(l.classification, "unstable_about_original");
  EXPECT_TRUE(l.lco);
  EXPECT_NEAR(l.lco_h_over_b, 0.05, 5e-4);
  EXPECT_NEAR(l.lco_alpha_deg, 40 * 0.05, 2e-2);
  // The envelope reaches 95% of 0.05 at t = ln((2500 - 1) / (1/0.95^2 - 1)) / (2 a) ~ 101.
  double t95 = std::log((0.05 * 0.05 / 1e-6 - 1) / (1 / (0.95 * 0.95) - 1)) / (2 * 0.05);
  EXPECT_NEAR(l.time_to_lco, t95, 2 * M_PI / 0.7);

  // The same limit cycle (amplitude 0.01) about a shifted mean h/b = 0.02.
  ResponseSeries cn = synthetic(0.05, 0.7, 0.02, 500.0, [](double t, double a, double w) {
    double env = 0.01 / std::sqrt(1 + (0.01 * 0.01 / (0.001 * 0.001) - 1) * std::exp(-2 * a * t));
    return 0.02 * (1 - std::exp(-0.1 * t)) + env * std::sin(w * t);
  });
  ResponseSummary ln = analyze_response(cn);
  EXPECT_EQ(ln.classification, "unstable_about_new");
  EXPECT_TRUE(ln.lco);
  EXPECT_NEAR(ln.mean_h_over_b, 0.02, 1e-4);
  EXPECT_NEAR(ln.reference_h_over_b, 0.02, 1e-6);
  EXPECT_NEAR(ln.lco_h_over_b, 0.01, 1e-4);

  // A plain decay is neither an LCO nor a new equilibrium.
  ResponseSummary d = analyze_response(synthetic(-0.01, 0.7, 0.05, 300.0));
  EXPECT_EQ(d.classification, "stable_about_original");
  EXPECT_FALSE(d.lco);
}

// The flutter-boundary class of the motion (motion_class, issue 27) on
// synthetic responses whose answer is known by construction: the three kinds of
// the seed's multiple-equilibrium sweep at M 0.875 (chapter 8) and the plain
// decay and growth about zero. Means and LCO amplitudes are those built in.
TEST(ResponseAnalysis, MotionClassOfSyntheticResponses) {
  // A decaying oscillation about a mean shifted to h/b 0.028 (alpha -1.12 deg).
  const ResponseSummary sn =
      analyze_response(synthetic(-0.03, 0.8, 0.02, 300.0, [](double t, double a, double w) {
        return 0.028 * (1 - std::exp(-0.2 * t)) + 0.004 * std::exp(a * t) * std::sin(w * t);
      }));
  EXPECT_EQ(motion_class(sn), "stable_about_new");
  EXPECT_NEAR(sn.mean_h_over_b, 0.028, 1e-4);
  EXPECT_NEAR(sn.mean_alpha_deg, -40 * 0.028, 4e-3);

  // Growth from 1e-3 saturating on a limit cycle of amplitude 0.05 about zero.
  const ResponseSummary lo =
      analyze_response(synthetic(0.05, 0.7, 0.02, 500.0, [](double t, double a, double w) {
        double env = 0.05 / std::sqrt(1 + (0.05 * 0.05 / 1e-6 - 1) * std::exp(-2 * a * t));
        return env * std::sin(w * t);
      }));
  EXPECT_EQ(motion_class(lo), "lco_about_original");
  EXPECT_NEAR(lo.mean_h_over_b, 0.0, 1e-3);
  EXPECT_NEAR(lo.lco_h_over_b, 0.05, 5e-4);
  EXPECT_NEAR(lo.lco_alpha_deg, 40 * 0.05, 2e-2);

  // The same growth onto a limit cycle of amplitude 0.01 about h/b 0.02.
  const ResponseSummary ln =
      analyze_response(synthetic(0.05, 0.7, 0.02, 500.0, [](double t, double a, double w) {
        double env = 0.01 / std::sqrt(1 + (0.01 * 0.01 / 1e-6 - 1) * std::exp(-2 * a * t));
        return 0.02 * (1 - std::exp(-0.1 * t)) + env * std::sin(w * t);
      }));
  EXPECT_EQ(motion_class(ln), "lco_about_new");
  EXPECT_NEAR(ln.mean_h_over_b, 0.02, 1e-4);
  EXPECT_NEAR(ln.mean_alpha_deg, -40 * 0.02, 4e-3);
  EXPECT_NEAR(ln.lco_h_over_b, 0.01, 1e-4);

  // Plain decay and unbounded growth about zero.
  EXPECT_EQ(motion_class(analyze_response(synthetic(-0.01, 0.7, 0.05, 300.0))),
            "stable_about_original");
  EXPECT_EQ(motion_class(analyze_response(synthetic(0.01, 0.7, 0.05, 300.0))),
            "unstable_about_original");

  // A neutral oscillation (no growth) whose first half cycles are smaller (the
  // exchange between the modes after a release does this at a flutter point):
  // the envelope holds, so the analysis reports lco, but nothing grew to it, so
  // its class is not a limit cycle.
  const ResponseSummary nt =
      analyze_response(synthetic(0.0, 0.7, 0.02, 300.0, [](double t, double, double w) {
        return (t < 2 * M_PI / w ? 0.005 : 0.01) * std::sin(w * t);
      }));
  EXPECT_TRUE(nt.lco);
  EXPECT_NEAR(nt.growth_rate, 0.0, 1e-4);
  EXPECT_EQ(motion_class(nt).rfind("lco", 0), std::string::npos) << motion_class(nt);

  // No peaks to fit: undetermined.
  ResponseSummary none;
  EXPECT_EQ(motion_class(none), "undetermined");
}

// The search's samples carry the class: "diverged" for a run whose flow broke
// in its free response, the sign of the growth rate about the one equilibrium
// for eigenvalues (no response, so no means).
TEST(ResponseAnalysis, SampleMotionClass) {
  StabilityEvaluation e;
  e.has_response = true;
  e.response = synthetic(0.05, 0.7, 0.02, 100.0);
  e.vf = 1.0;
  StabilitySample s = assess_stability(e, 60.0);
  EXPECT_EQ(s.motion_class, "unstable_about_original");
  EXPECT_TRUE(std::isfinite(s.mean_h_over_b));
  e.stopped = "density < 0 at step 812";
  s = assess_stability(e, 60.0);
  EXPECT_EQ(s.motion_class, "diverged");
  StabilityEvaluation ev;
  ev.vf = 1.0;
  ev.eigenvalues = {{-0.1, 0.5}, {-0.2, 1.5}};
  s = assess_stability(ev, 60.0);
  EXPECT_EQ(s.motion_class, "stable_about_original");
  EXPECT_TRUE(std::isnan(s.mean_h_over_b));
  ev.eigenvalues = {{-0.1, 0.5}, {0.02, 1.5}};
  EXPECT_EQ(assess_stability(ev, 60.0).motion_class, "unstable_about_original");
}

// Stopping a run at its limit cycle (unsteady.stop_at_lco): growth saturating
// at h/b 0.05 (the envelope of NewEquilibriumAndLimitCycle) is not a limit
// cycle while the envelope still grows, is one once three cycles have stayed
// within the 2 % spread (the envelope is within 1 % of 0.05 from tau = 117, so
// the last three cycles settle near tau 117 + 27), and stays one; the record
// cut at any point agrees with the whole analysis. Neither a decaying nor a
// neutral oscillation (the first free peak as large as the last) is one, and a
// record that ends before the release is not analysed.
TEST(ResponseAnalysis, LimitCycleReachedOnThePartialRecord) {
  const double a = 0.05, w = 0.7;
  auto prefix = [](const ResponseSeries& r, double t_end) {
    ResponseSeries p;
    for (size_t i = 0; i < r.size() && r.tau[i] <= t_end; ++i) {
      p.tau.push_back(r.tau[i]);
      p.h_over_b.push_back(r.h_over_b[i]);
      p.alpha_deg.push_back(r.alpha_deg[i]);
    }
    return p;
  };
  ResponseSeries c = synthetic(a, w, 0.02, 300.0, [](double t, double a, double w) {
    double env = 0.05 / std::sqrt(1 + (0.05 * 0.05 / (0.001 * 0.001) - 1) * std::exp(-2 * a * t));
    return env * std::sin(w * t);
  });
  ResponseAnalysisOptions o;
  double first = -1;
  for (double t = 10.0; t <= 300.0; t += 2.0) {
    const bool lco = limit_cycle_reached(prefix(c, t), o);
    if (lco && first < 0) first = t;
    if (first > 0) {
      EXPECT_TRUE(lco) << "tau " << t;  // stays a limit cycle
    }
  }
  const double t95 = std::log((0.05 * 0.05 / 1e-6 - 1) / (1 / (0.95 * 0.95) - 1)) / (2 * a);
  const double t99 = std::log((0.05 * 0.05 / 1e-6 - 1) / (1 / (0.99 * 0.99) - 1)) / (2 * a);
  std::printf("limit cycle from tau %.1f (envelope at 95 %%: %.1f, 99 %%: %.1f)\n", first, t95,
              t99);
  EXPECT_GT(first, t95 + 3 * 2 * M_PI / w);
  EXPECT_LT(first, t99 + 5 * 2 * M_PI / w);
  EXPECT_TRUE(analyze_response(c).lco);

  const ResponseSeries decay = synthetic(-0.01, w, 0.05, 300.0);
  const ResponseSeries neutral = synthetic(0.0, w, 0.05, 300.0);
  for (double t = 20.0; t <= 300.0; t += 20.0) {
    EXPECT_FALSE(limit_cycle_reached(prefix(decay, t), o)) << "tau " << t;
    EXPECT_FALSE(limit_cycle_reached(prefix(neutral, t), o)) << "tau " << t;
  }
  ResponseAnalysisOptions late;
  late.free_from = 400.0;
  EXPECT_FALSE(limit_cycle_reached(c, late));
}

// A response that grows exponentially and then saturates into a limit cycle
// (as the Isogai case at M 0.875, V_F 2.7 does, docs/unsteady.md): the growth
// rate is that of the growing phase. Envelope min(1e-3 e^{a t}, 0.05): the
// peaks before the limit cycle are exactly exponential, so the fit returns a
// to round-off of the peak location; a fit through the whole record (the
// limit-cycle peaks included) would report a third of it.
TEST(ResponseAnalysis, GrowthRateBeforeTheLimitCycle) {
  const double a = 0.1, w = 4.0;
  ResponseSeries r = synthetic(a, w, 2 * M_PI / w / 400, 150.0, [](double t, double a, double w) {
    return std::min(1e-3 * std::exp(a * t), 0.05) * std::sin(w * t + 0.3);
  });
  ResponseSummary s = analyze_response(r);
  ASSERT_TRUE(s.lco);
  const double t_sat = std::log(50.0) / a;  // 39.1: the envelope reaches 0.05
  EXPECT_NEAR(s.time_to_lco, t_sat, 2 * M_PI / w);
  EXPECT_LT(s.fit.tau_end, t_sat + 2 * M_PI / w);
  EXPECT_GE(s.fit.n_peaks, 20);
  EXPECT_NEAR(s.growth_rate / a, 1.0, 1e-3);
  EXPECT_EQ(s.classification, "unstable_about_original");
  const GrowthFit whole = fit_growth(s.peaks, s.fit.tau0, 0.0);
  std::printf("growth phase: %.6f (%d peaks, tau < %.3f); whole record: %.6f (%d peaks)\n",
              s.growth_rate, s.fit.n_peaks, s.fit.tau_end, whole.growth_rate, whole.n_peaks);
  EXPECT_LT(whole.growth_rate, 0.5 * a);
}

// A violently unstable response that saturates within the transient into a
// large irregular motion (the CFD Lee-Price-Wong section at M 0.3, V_F 0.7,
// docs/unsteady.md): the whole-window fit from tau0 is negative, so the
// response would be classed stable; the growth-phase fit recovers the rate.
// Envelope 1e-3 e^{a t} up to 0.6, then a wandering 0.1-0.35.
TEST(ResponseAnalysis, GrowthThatSaturatesInTheTransient) {
  const double a = 0.15, w = 0.5;
  ResponseSeries r = synthetic(a, w, 2 * M_PI / w / 200, 250.0, [](double t, double a, double w) {
    const double ts = std::log(600.0) / a;
    const double env =
        t < ts ? 1e-3 * std::exp(a * t) : 0.6 * (0.375 + 0.2 * std::cos(0.23 * (t - ts) + 1.3));
    return env * std::sin(w * t + 0.3);
  });
  ResponseSummary s = analyze_response(r);
  EXPECT_FALSE(s.lco);
  ASSERT_TRUE(s.saturated);
  EXPECT_NEAR(s.growth_rate / a, 1.0, 1e-3);
  EXPECT_NEAR(s.frequency_ratio / w, 1.0, 1e-3);
  EXPECT_EQ(s.classification, "unstable_about_original");
  EXPECT_GE(s.fit.n_peaks, 3);
  // tau0 of the automatic window: 2 cycles after the first peak.
  const GrowthFit whole = fit_growth(s.peaks, s.peaks[4].tau, 0.0);
  std::printf("growth phase: %.6f (%d peaks from tau %.3f); whole window: %.6f (%d peaks)\n",
              s.growth_rate, s.fit.n_peaks, s.fit.tau0, whole.growth_rate, whole.n_peaks);
  EXPECT_LT(whole.growth_rate, 0.0);
  // The same growth saturating about a new centre (h/b 0.1): about that centre
  // the small early oscillations do not cross the reference, so the growth is
  // fitted on the peaks about the original equilibrium.
  ResponseSeries rn = synthetic(a, w, 2 * M_PI / w / 200, 250.0, [](double t, double a, double w) {
    const double ts = std::log(600.0) / a;
    if (t < ts) return 1e-3 * std::exp(a * t) * std::sin(w * t + 0.3);
    const double c = 0.1 * (1.0 - std::exp(-(t - ts) / 10.0));
    return c + 0.6 * (0.375 + 0.2 * std::cos(0.23 * (t - ts) + 1.3)) * std::sin(w * t + 0.3);
  });
  ResponseSummary sn = analyze_response(rn);
  EXPECT_TRUE(sn.new_equilibrium);
  ASSERT_TRUE(sn.saturated);
  EXPECT_NEAR(sn.growth_rate / a, 1.0, 1e-3);
  EXPECT_EQ(sn.classification, "unstable_about_new");
  bool about_original = false;
  for (const auto& n : sn.notes)
    about_original |= n.find("original equilibrium") != std::string::npos;
  EXPECT_TRUE(about_original);
  // A decaying response is left alone.
  ResponseSummary d = analyze_response(synthetic(-0.02, w, 2 * M_PI / w / 200, 250.0));
  EXPECT_FALSE(d.saturated);
  EXPECT_NEAR(d.growth_rate, -0.02, 1e-5);
}

// A rise that ends in an envelope still creeping up (the free-transition
// Isogai section at M 0.875, V_F 2.4, docs/viscous_flutter.md: |h/b| peaks
// rising by a factor 9 in 4 peaks, then an irregular motion drifting from 0.09
// to 0.14): the late envelope holds, so the rise's rate is reported though
// later peaks exceed 1.5 times the rise's last. Envelope 0.01 e^{a t} up to
// 0.09, then 0.09 (1 + 0.55 (1 - e^{-(t - ts)/15})) (1 + 0.06 sin 0.37 (t - ts)):
// the rise's peaks are exactly exponential (ratio e^{a pi / w}).
TEST(ResponseAnalysis, GrowthThatSaturatesIntoACreepingEnvelope) {
  const double a = 0.3, w = 1.5;
  auto shape = [](double t, double a, double w) {
    const double ts = std::log(9.0) / a;
    const double env = t < ts ? 0.01 * std::exp(a * t)
                              : 0.09 * (1.0 + 0.55 * (1.0 - std::exp(-(t - ts) / 15.0))) *
                                    (1.0 + 0.06 * std::sin(0.37 * (t - ts)));
    return env * std::sin(w * t + 0.3);
  };
  ResponseSeries r = synthetic(a, w, 2 * M_PI / w / 400, 100.0, shape);
  ResponseSummary s = analyze_response(r);
  EXPECT_FALSE(s.lco);
  ASSERT_TRUE(s.saturated);
  EXPECT_NEAR(s.growth_rate / a, 1.0, 1e-3);
  EXPECT_EQ(s.classification, "unstable_about_original");
  double later = 0.0, rise_end = 0.0;
  for (const auto& p : s.peaks) {
    if (p.tau > s.fit.tau_end) later = std::max(later, std::abs(p.value));
    if (p.tau <= s.fit.tau_end) rise_end = std::abs(p.value);
  }
  std::printf("rise %.6f (%d peaks to tau %.3f, last %.4f); later peaks up to %.4f\n",
              s.growth_rate, s.fit.n_peaks, s.fit.tau_end, rise_end, later);
  EXPECT_GT(later, 1.5 * rise_end);  // what the earlier test (later <= 1.5 x) missed
  // The same rise held at 2.7 times the release (as the M 0.875 V_F 2.0 record): not
  // beyond a transient exchange between the modes, so not taken for saturated growth.
  ResponseSeries low =
      synthetic(0.1, w, 2 * M_PI / w / 400, 100.0, [](double t, double a, double w) {
        return 0.01 * std::min(std::exp(a * t), 2.7) * (1.0 + 0.06 * std::sin(0.37 * t)) *
               std::sin(w * t + 0.3);
      });
  EXPECT_FALSE(analyze_response(low).saturated);
}

// A pitch release that turns violent within its first half cycle (the
// free-transition Isogai section at M 0.875, V_F 2.8: alpha forced to 1 deg,
// released at h/b 0, |h/b| 0.136 at the first peak, then an irregular motion
// of alpha +-10 deg): h/b has no rise to fit, so the growth shows in alpha
// against the forcing: the mean rate ln(level / 1 deg) / (tau of the first
// peak - free_from), positive, where the whole-window fit is about zero.
TEST(ResponseAnalysis, PitchReleaseThatSaturatesWithinTheFirstHalfCycle) {
  const double w = 1.9, dt = 0.01, t_free = 10.0, t_end = 90.0;
  ResponseSeries r;
  for (long long k = 0; k * dt <= t_end; ++k) {
    const double t = k * dt, u = t - t_free, sliver = M_PI / 12.0;
    double h = 0.0, alpha = std::sin(w * t);  // forced: 1 deg, h/b 0
    if (u >= 0.0) {
      h = u < sliver ? 0.004 * std::sin(12.0 * u)
                     : -0.13 * (1.0 - std::exp(-4.0 * (u - sliver))) *
                           (1.0 + 0.1 * std::sin(0.3 * u)) * std::sin(w * (u - sliver));
      alpha = -80.0 * h;
    }
    r.tau.push_back(t);
    r.h_over_b.push_back(h);
    r.alpha_deg.push_back(alpha);
  }
  ResponseAnalysisOptions o;
  o.free_from = t_free;
  ResponseSummary s = analyze_response(r, o);
  ASSERT_TRUE(s.saturated);
  EXPECT_EQ(s.classification, "unstable_about_original");
  ASSERT_FALSE(s.peaks.empty());
  const double expected = std::log(80.0 * 0.13) / (s.peaks.front().tau - t_free);
  const GrowthFit whole = fit_growth(s.peaks, s.peaks[4].tau, 0.0);
  std::printf("rate %.4f (expected about %.4f); whole window %.6f; omega %.4f\n", s.growth_rate,
              expected, whole.growth_rate, s.frequency_ratio);
  EXPECT_NEAR(s.growth_rate / expected, 1.0, 0.03);
  EXPECT_LT(std::abs(whole.growth_rate), 0.01);
  EXPECT_NEAR(s.frequency_ratio / w, 1.0, 0.02);
  bool said = false;
  for (const auto& n : s.notes) said |= n.find("first half cycle") != std::string::npos;
  EXPECT_TRUE(said);
}

// A free mode that decays below a motion driven by the flow's own unsteadiness
// (the M 0.875 free-transition records: the shock-foot transition point jumping at
// 2.4-3.3 omega_alpha): narrow-band noise there, 12 tones of random phase and
// amplitude, marched at the records' step (about 17 steps per period of the noise).
// Its peaks scatter about any exponential (Rayleigh-like envelope), and BDF2's
// step-error correction, which maps one free mode's per-step factor, would turn the
// fit's small decay into growth: the analysis flags the record irregular and keeps
// the raw rate. The same mode without the noise, and a clean neutral oscillation
// (R^2 ~ 0 with a flat envelope), are regular and corrected.
TEST(ResponseAnalysis, FlowForcedMotionIsIrregularAndNotStepCorrected) {
  const double dt = 0.137616422069, t_free = 26.42, t_end = 105.7;
  Noise noise;
  std::vector<double> wn, an, ph;
  for (int k = 0; k < 12; ++k) {
    wn.push_back(2.4 + 0.9 * noise.uniform());
    an.push_back(0.0008 * (0.5 + noise.uniform()));
    ph.push_back(2.0 * M_PI * noise.uniform());
  }
  auto record = [&](double a, double amp_noise) {
    ResponseSeries r;
    for (long long k = 0; k * dt <= t_end; ++k) {
      const double t = k * dt, u = t - t_free;
      double h = 0.0, alpha = std::sin(0.8 * t);  // forced pitch, h/b 0
      if (u >= 0.0) {
        h = 0.01 * std::exp(a * u) * std::sin(0.8 * u);
        for (size_t j = 0; j < wn.size(); ++j) h += amp_noise * an[j] * std::sin(wn[j] * t + ph[j]);
        alpha = -40.0 * h;
      }
      r.tau.push_back(t);
      r.h_over_b.push_back(h);
      r.alpha_deg.push_back(alpha);
    }
    return r;
  };
  ResponseAnalysisOptions o;
  o.free_from = t_free;
  o.modal = false;
  const ResponseSummary forced = analyze_response(record(-0.06, 1.0), o);
  const ResponseSummary clean = analyze_response(record(-0.06, 0.0), o);
  const ResponseSummary neutral = analyze_response(record(0.0, 0.0), o);
  std::printf(
      "forced: rate %+.5f, R^2 %.3f, ln scatter %.3f, omega %.3f (%.1f steps per period)\n"
      "clean: rate %+.6f -> %+.6f, ln scatter %.2e; neutral: R^2 %.3f, ln scatter %.2e\n",
      forced.growth_rate, forced.fit.r_squared, forced.fit.ln_scatter, forced.frequency_ratio,
      forced.steps_per_period, clean.growth_rate, clean.growth_rate_dt0, clean.fit.ln_scatter,
      neutral.fit.r_squared, neutral.fit.ln_scatter);
  ASSERT_TRUE(forced.determined);
  EXPECT_GT(forced.frequency_ratio, 2.0);  // the fit follows the noise, not the mode
  EXPECT_GT(forced.fit.ln_scatter, o.irregular_scatter);
  EXPECT_TRUE(forced.irregular);
  EXPECT_TRUE(std::isnan(forced.growth_rate_dt0));
  EXPECT_TRUE(std::isfinite(forced.bdf2_damping));  // the step's damping is still reported
  bool said = false;
  for (const auto& n : forced.notes) said |= n.find("not removed") != std::string::npos;
  EXPECT_TRUE(said);
  for (const ResponseSummary* c : {&clean, &neutral}) {
    EXPECT_FALSE(c->irregular);
    EXPECT_LT(c->fit.ln_scatter, 1e-3);  // the quartic refinement's error only
    EXPECT_TRUE(std::isfinite(c->growth_rate_dt0));
  }
  EXPECT_LT(neutral.fit.r_squared, 0.5);  // why R^2 is not the test

  // The search's sample keeps the raw rate of an irregular record even with the
  // correction asked for, and says so in sweep.csv's irregular column.
  StabilityEvaluation e;
  e.has_response = true;
  e.free_from = t_free;
  e.vf = 1.0;
  e.response = record(-0.06, 1.0);
  const StabilitySample s = assess_stability(e, 60.0, o, true);
  EXPECT_TRUE(s.irregular);
  EXPECT_EQ(s.growth_rate, forced.growth_rate);
  e.response = record(-0.06, 0.0);
  const StabilitySample sc = assess_stability(e, 60.0, o, true);
  EXPECT_FALSE(sc.irregular);
  EXPECT_EQ(sc.growth_rate, clean.growth_rate_dt0);
}

TEST(ResponseCsv, ErrorsNameTheProblem) {
  auto msg = [](const std::string& text) {
    try {
      parse_response_csv(text, "r.csv");
    } catch (const osprey::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg("tau,h_over_b\n0,0\n1,0\n2,0\n").find("'alpha_deg'"), std::string::npos);
  std::string m = msg("tau,h_over_b,alpha_deg\n0,0,0\n1,x,0\n2,0,0\n");
  EXPECT_NE(m.find("line 3"), std::string::npos) << m;
  EXPECT_NE(m.find("'h_over_b'"), std::string::npos) << m;
  EXPECT_NE(msg("tau,h_over_b,alpha_deg\n0,0,0\n0,0,0\n2,0,0\n").find("increase"),
            std::string::npos);
  EXPECT_NE(msg("tau,h_over_b,alpha_deg\n0,0,0\n").find("fewer than 3"), std::string::npos);
  EXPECT_NE(msg("").find("empty"), std::string::npos);
  // Column order is free, extra columns are ignored, comments are skipped.
  ResponseSeries r = parse_response_csv(
      "# run 7\nalpha_deg, tau ,x,h_over_b\n1,0,9,0.1\n2,1,9,0.2\n3,2,9,0.3\n", "r.csv");
  EXPECT_EQ(r.tau[2], 2.0);
  EXPECT_EQ(r.h_over_b[1], 0.2);
  EXPECT_EQ(r.alpha_deg[0], 1.0);
  EXPECT_FALSE(r.has_eta);
}

// Issue 21: a response without the 3 peaks of |h/b| a growth rate needs (an
// all-zero or constant record, or one too short for 3 half cycles) has no
// stability: it is "undetermined", with no growth rate and no frequency,
// instead of "stable" (the zero record used to get omega 0.0446 from the
// spectrum of nothing). The flutter search counts it as an invalid sample.
TEST(ResponseAnalysis, TooFewPeaksAreUndetermined) {
  const double w = 0.7, dt = 2 * M_PI / w / 200;
  const ResponseSeries zero =
      synthetic(0.0, w, dt, 100.0, [](double, double, double) { return 0.0; });
  const ResponseSeries constant =
      synthetic(0.0, w, dt, 100.0, [](double, double, double) { return 0.01; });
  // 1.8 periods: two complete half cycles, two peaks.
  const ResponseSeries short_record = synthetic(0.0, w, dt, 1.8 * 2 * M_PI / w);
  for (const ResponseSeries* r : {&zero, &constant, &short_record}) {
    const ResponseSummary s = analyze_response(*r);
    EXPECT_EQ(s.classification, "undetermined");
    EXPECT_TRUE(std::isnan(s.growth_rate));
    EXPECT_TRUE(std::isnan(s.frequency_ratio));
    EXPECT_TRUE(std::isnan(s.frequency_ratio_spectrum));
    EXPECT_TRUE(std::isnan(s.kappa));
    EXPECT_FALSE(s.fit.ok);
    EXPECT_FALSE(s.determined);
    EXPECT_FALSE(s.stable);  // not shown stable
    ASSERT_FALSE(s.notes.empty());
    EXPECT_NE(std::find(s.notes.begin(), s.notes.end(), s.undetermined_reason), s.notes.end());
  }
  EXPECT_EQ(analyze_response(zero).undetermined_reason,
            "h/b is constant (0) from tau = 0: no oscillation, so no growth rate, frequency or "
            "stability");
  EXPECT_EQ(analyze_response(constant).undetermined_reason,
            "h/b is constant (0.01) from tau = 0: no oscillation, so no growth rate, frequency or "
            "stability");
  const ResponseSummary two = analyze_response(short_record);
  EXPECT_EQ(two.peaks.size(), 2u);
  EXPECT_EQ(two.undetermined_reason.rfind("2 peaks of |h/b| about the original equilibrium from "
                                          "tau0 = ",
                                          0),
            0u)
      << two.undetermined_reason;
  EXPECT_TRUE(analyze_response(zero).peaks.empty());
  // frequency_from_spectrum of a constant is no frequency.
  EXPECT_TRUE(std::isnan(frequency_from_spectrum(zero.tau, zero.h_over_b, 0.0)));
  EXPECT_TRUE(std::isnan(frequency_from_spectrum(constant.tau, constant.h_over_b, 0.0)));
  // Three peaks are enough: 2 periods of a decay are classified as before.
  const ResponseSummary three = analyze_response(synthetic(-0.02, w, dt, 2.0 * 2 * M_PI / w));
  ASSERT_TRUE(three.fit.ok);
  EXPECT_TRUE(three.determined);
  EXPECT_TRUE(three.undetermined_reason.empty());
  EXPECT_EQ(three.fit.n_peaks, 3);
  EXPECT_EQ(three.classification, "stable_about_original");
  EXPECT_NEAR(three.growth_rate, -0.02, 1e-4);
  // The flutter search: an undetermined response is an invalid sample.
  StabilityEvaluation e;
  e.has_response = true;
  e.response = zero;
  const StabilitySample z = assess_stability(e, 60.0, ResponseAnalysisOptions{}, false);
  EXPECT_FALSE(z.valid);
  EXPECT_EQ(z.classification, "undetermined");
  EXPECT_TRUE(std::isnan(z.growth_rate));
}
