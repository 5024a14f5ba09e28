#include "structure/response_analysis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

#include "core/error.hpp"
#include "structure/modal_bdf2.hpp"

namespace osprey::structure {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Extremum of the polynomial through the samples around index b (quartic through
// five points, parabola through three near the ends). Returns false when the
// local fit does not give a clean extremum next to the sample, so the caller
// keeps the sample itself.
bool refine_extremum(const std::vector<double>& tau, const std::vector<double>& y, double ref,
                     size_t b, Peak& out) {
  const size_t n = tau.size();
  int half = (b >= 2 && b + 2 < n) ? 2 : ((b >= 1 && b + 1 < n) ? 1 : 0);
  if (half == 0) return false;
  const int np = 2 * half + 1;
  const double h = tau[b + 1] - tau[b];
  Eigen::MatrixXd A(np, np);
  Eigen::VectorXd rhs(np);
  for (int r = 0; r < np; ++r) {
    size_t i = b - half + r;
    double s = (tau[i] - tau[b]) / h, p = 1.0;
    for (int c = 0; c < np; ++c) A(r, c) = p, p *= s;
    rhs(r) = y[i] - ref;
  }
  Eigen::VectorXd c = A.fullPivLu().solve(rhs);
  auto deriv = [&](double s, int order) {
    double v = 0.0;
    for (int k = order; k < np; ++k) {
      double f = 1.0;
      for (int j = 0; j < order; ++j) f *= (k - j);
      v += c(k) * f * std::pow(s, k - order);
    }
    return v;
  };
  double s = 0.0;
  for (int it = 0; it < 30; ++it) {
    double d2 = deriv(s, 2);
    if (d2 == 0.0) return false;
    double ds = deriv(s, 1) / d2;
    s -= ds;
    if (std::abs(s) > 1.0) return false;
    if (std::abs(ds) < 1e-14) break;
  }
  double v = deriv(s, 0);
  if (std::abs(v) < std::abs(y[b] - ref)) return false;  // not a maximum of |y - ref|
  out.tau = tau[b] + s * h;
  out.value = v;
  return true;
}

// Radix-2 FFT in place (size a power of two).
void fft(std::vector<std::complex<double>>& a) {
  const size_t n = a.size();
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    double ang = -2.0 * M_PI / static_cast<double>(len);
    std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (size_t k = 0; k < len / 2; ++k) {
        std::complex<double> u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= wl;
      }
    }
  }
}

// Samples at tau >= tau0 on a uniform grid (resampled linearly if the input is not uniform).
bool uniform_tail(const std::vector<double>& tau, const std::vector<double>& y, double tau0,
                  std::vector<double>& out, double& dt) {
  size_t i0 = std::lower_bound(tau.begin(), tau.end(), tau0) - tau.begin();
  size_t n = tau.size() - i0;
  if (n < 16) return false;
  dt = (tau.back() - tau[i0]) / static_cast<double>(n - 1);
  bool uniform = true;
  for (size_t i = i0 + 1; i < tau.size() && uniform; ++i)
    if (std::abs(tau[i] - tau[i - 1] - dt) > 1e-6 * dt) uniform = false;
  out.assign(y.begin() + i0, y.end());
  if (uniform) return true;
  for (size_t k = 0; k < n; ++k) {
    double t = tau[i0] + k * dt;
    size_t j = std::min<size_t>(std::upper_bound(tau.begin() + i0, tau.end(), t) - tau.begin(),
                                tau.size() - 1);
    if (j == i0) j = i0 + 1;
    double f = (t - tau[j - 1]) / (tau[j] - tau[j - 1]);
    out[k] = y[j - 1] + f * (y[j] - y[j - 1]);
  }
  return true;
}

struct WindowStats {
  double mean = 0.0, amplitude = 0.0;
};

WindowStats window_stats(const std::vector<double>& tau, const std::vector<double>& v,
                         double from) {
  WindowStats s;
  size_t i0 = std::lower_bound(tau.begin(), tau.end(), from) - tau.begin();
  if (i0 >= tau.size()) return s;
  double sum = 0.0;
  for (size_t i = i0; i < v.size(); ++i) sum += v[i];
  s.mean = sum / static_cast<double>(v.size() - i0);
  for (size_t i = i0; i < v.size(); ++i)
    s.amplitude = std::max(s.amplitude, std::abs(v[i] - s.mean));
  return s;
}

double max_abs_after(const std::vector<double>& tau, const std::vector<double>& v, double from) {
  double m = 0.0;
  for (size_t i = 0; i < v.size(); ++i)
    if (tau[i] >= from) m = std::max(m, std::abs(v[i]));
  return m;
}

// Centre of the late oscillation of y, starting from a guess (the window mean).
// The window mean of a growing or decaying oscillation is off its centre by a
// fraction ~|a|/omega of the local amplitude; three successive extrema of
// m + A r^k (-1)^k give the centre exactly (Aitken's delta-squared,
// m = (p1 p3 - p2^2) / (p1 + p3 - 2 p2)), averaged over the last few triples.
double oscillation_centre(const std::vector<double>& tau, const std::vector<double>& y,
                          double guess, double from_tau) {
  std::vector<Peak> pk = half_cycle_peaks(tau, y, guess, from_tau);
  if (pk.size() < 3) return guess;
  double sum = 0.0;
  int n = 0;
  for (size_t k = pk.size() - 1; k >= 2 && n < 4; --k, ++n) {
    double p1 = pk[k - 2].value, p2 = pk[k - 1].value, p3 = pk[k].value;
    double den = p1 + p3 - 2.0 * p2;
    if (den == 0.0) break;
    sum += (p1 * p3 - p2 * p2) / den;  // relative to the guess
  }
  if (n == 0 || !(std::abs(sum / n) < 0.5 * std::abs(pk.back().value))) return guess;
  return guess + sum / n;
}

}  // namespace

std::vector<Peak> half_cycle_peaks(const std::vector<double>& tau, const std::vector<double>& y,
                                   double ref, double from_tau) {
  std::vector<Peak> peaks;
  const size_t n = std::min(tau.size(), y.size());
  int last_sign = 0;
  bool complete = false;  // the current half cycle began at a sign change
  size_t best = 0;
  // Largest |y - ref| so far: a peak below 1e-10 of it is round-off of a decayed
  // signal. Causal on purpose, so the early peaks of a growing signal are kept.
  double ymax = 0.0, ymax_at_start = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (tau[i] < from_tau) continue;
    double d = y[i] - ref;
    ymax = std::max(ymax, std::abs(d));
    if (d == 0.0) continue;
    int sg = d > 0 ? 1 : -1;
    if (last_sign == 0) {
      last_sign = sg;
      best = i;
    } else if (sg != last_sign) {
      if (complete) {
        Peak p{tau[best], y[best] - ref};
        Peak r;
        if (refine_extremum(tau, y, ref, best, r)) p = r;
        if (std::abs(p.value) > 1e-10 * ymax_at_start) peaks.push_back(p);
      }
      complete = true;
      last_sign = sg;
      best = i;
      ymax_at_start = ymax;
    } else if (std::abs(d) > std::abs(y[best] - ref)) {
      best = i;
    }
  }
  return peaks;
}

GrowthFit fit_growth(const std::vector<Peak>& peaks, double tau0, double h0, double tau_end) {
  GrowthFit f;
  f.tau0 = tau0;
  f.tau_end = tau_end;
  std::vector<const Peak*> use;
  for (auto& p : peaks)
    if (p.tau >= tau0 - 1e-12 * std::abs(tau0) && p.tau < tau_end) use.push_back(&p);
  f.n_peaks = static_cast<int>(use.size());
  if (use.size() < 3) return f;
  f.h0 = (std::isnan(h0) || h0 <= 0) ? std::abs(use.front()->value) : h0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, m = static_cast<double>(use.size());
  for (auto* p : use) {
    double x = p->tau - tau0, yv = std::log(std::abs(p->value));
    sx += x, sy += yv, sxx += x * x, sxy += x * yv;
  }
  double den = m * sxx - sx * sx;
  if (!(den > 0)) return f;
  double a = (m * sxy - sx * sy) / den, c = (sy - a * sx) / m;
  double ss_res = 0, ss_tot = 0, ym = sy / m;
  for (auto* p : use) {
    double x = p->tau - tau0, yv = std::log(std::abs(p->value));
    ss_res += (yv - c - a * x) * (yv - c - a * x);
    ss_tot += (yv - ym) * (yv - ym);
  }
  f.ok = true;
  f.growth_rate = a;
  f.prefactor = std::exp(c) / f.h0;
  f.r_squared = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
  f.ln_scatter = std::sqrt(ss_res / m);
  return f;
}

double frequency_from_peaks(const std::vector<Peak>& peaks, double tau0, double tau_end) {
  std::vector<double> t;
  for (auto& p : peaks)
    if (p.tau >= tau0 - 1e-12 * std::abs(tau0) && p.tau < tau_end) t.push_back(p.tau);
  if (t.size() < 3) return kNaN;
  double m = static_cast<double>(t.size()), sk = 0, st = 0, skk = 0, skt = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    double kk = static_cast<double>(k);
    sk += kk, st += t[k], skk += kk * kk, skt += kk * t[k];
  }
  double half_period = (m * skt - sk * st) / (m * skk - sk * sk);
  return half_period > 0 ? M_PI / half_period : kNaN;
}

double frequency_from_spectrum(const std::vector<double>& tau, const std::vector<double>& y,
                               double tau0) {
  std::vector<double> v;
  double dt;
  if (!uniform_tail(tau, y, tau0, v, dt)) return kNaN;
  // A constant signal has no spectral peak (the largest bin would be round-off or bin 1).
  if (std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); })) return kNaN;
  const size_t n = v.size();
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(n);
  std::vector<double> w(n);
  for (size_t i = 0; i < n; ++i)
    w[i] = (v[i] - mean) * 0.5 * (1.0 - std::cos(2.0 * M_PI * i / static_cast<double>(n - 1)));
  size_t p = 1;
  while (p < 4 * n) p <<= 1;
  std::vector<std::complex<double>> a(p, 0.0);
  for (size_t i = 0; i < n; ++i) a[i] = w[i];
  fft(a);
  size_t kmax = 1;
  for (size_t k = 1; k < p / 2; ++k)
    if (std::abs(a[k]) > std::abs(a[kmax])) kmax = k;
  const double dw = 2.0 * M_PI / (static_cast<double>(p) * dt);
  // Golden-section maximisation of the windowed Fourier sum between the neighbouring bins.
  auto mag = [&](double om) {
    std::complex<double> s = 0.0, rot(std::cos(-om * dt), std::sin(-om * dt)), e = 1.0;
    for (size_t i = 0; i < n; ++i) {
      s += w[i] * e;
      e *= rot;
      if ((i & 1023) == 1023) e /= std::abs(e);  // keep the rotation on the unit circle
    }
    return std::abs(s);
  };
  double lo = (static_cast<double>(kmax) - 1.0) * dw, hi = (static_cast<double>(kmax) + 1.0) * dw;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = mag(x1), f2 = mag(x2);
  for (int it = 0; it < 60 && hi - lo > 1e-12 * hi; ++it) {
    if (f1 > f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = mag(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = mag(x2);
    }
  }
  return 0.5 * (lo + hi);
}

namespace {

// The release: the largest |y - ref| from from_tau to the first sign change
// of y - ref (the half cycle half_cycle_peaks drops, cut by the start of the
// free response), with its tau; value 0 if the record never changes sign.
// half_cycle: the time from from_tau to that sign change.
Peak release_peak(const std::vector<double>& tau, const std::vector<double>& y, double ref,
                  double from_tau, double& half_cycle) {
  Peak best;
  int sign = 0;
  for (size_t i = 0; i < std::min(tau.size(), y.size()); ++i) {
    if (tau[i] < from_tau) continue;
    const double d = y[i] - ref;
    if (d == 0.0) continue;
    const int sg = d > 0 ? 1 : -1;
    if (sign != 0 && sg != sign) {
      half_cycle = tau[i] - from_tau;
      return best;
    }
    sign = sg;
    if (std::abs(d) > std::abs(best.value)) best = {tau[i], d};
  }
  return {};
}

// Growth that saturated into a large motion without a regular limit cycle:
// over the last half of the free response (from t_half, at least 6 peaks) the
// envelope holds (the median |peak| of its two halves within a factor 1.5 of
// each other) at a level L (the median |peak| there) of at least 4 times the
// release amplitude (beyond what a transient exchange between the modes
// gives). A fit through the whole window mixes the growth with the saturated
// motion: it comes out near zero or even negative (a violently unstable case
// classed as neutral or stable). The growth is that of the rise: the peaks
// rising monotonically up to the first that reaches L/2, fitted when they are
// at least 3 and exponential (R^2 >= 0.9), otherwise the mean rate
// ln|p_e/p_s| / (tau_e - tau_s) of the last two (r_squared NaN, the note says
// so). A violent instability reaches L/2 within the half cycle after the
// release, before any peak: then the rise is from the release (rel, the peak
// of that cut half cycle, used only when it lasted a quarter period; its
// amplitude is the reference L is compared with), else the larger of rel and
// the first peak is. A record with a forced part (a release of given
// amplitude) also counts as grown when alpha's late level (the median |alpha
// peak| about its centre over the last half) is at least 4 times the largest
// |alpha| of the forcing; when the rise then took less than the first half
// cycle (h/b cannot show it: a pitch release starts at h 0), the rate is
// alpha's mean ln(level / forcing) / (tau_e - free_from). Not ok when any of
// this fails. The rise may lie in the cycles the fit window skips.
// Limit: a beat of two decaying modes of close frequencies that starts at its
// minimum looks the same over its first rise, but not over a held late half;
// the note names the peaks fitted.
struct SaturationReference {
  Peak release;               // of h/b about the reference (release_peak)
  double alpha_forced = 0.0;  // largest |alpha| before free_from
  double alpha_level = 0.0;   // median |alpha peak| about its centre over the last half
  double free_from = 0.0;
};

GrowthFit saturated_growth(const std::vector<Peak>& p, const SaturationReference& sr, double t_half,
                           double h0, std::string& note) {
  const Peak& rel = sr.release;
  size_t kl = 0;
  while (kl < p.size() && p[kl].tau < t_half) ++kl;
  if (kl == 0 || p.size() - kl < 6) return {};
  // Medians of |peak| (robust to the uneven peaks of a motion that does not
  // always cross the reference): the late half, and its two halves.
  auto median = [&](size_t a, size_t e) {
    std::vector<double> v;
    for (size_t k = a; k < e; ++k) v.push_back(std::abs(p[k].value));
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const size_t km = kl + (p.size() - kl) / 2;
  const double level = median(kl, p.size()), m1 = median(kl, km), m2 = median(km, p.size());
  if (!(m2 < 1.5 * m1 && m1 < 1.5 * m2)) return {};
  size_t ke = 0;
  while (ke < kl && std::abs(p[ke].value) < 0.5 * level) ++ke;
  if (ke >= kl) return {};
  // The rise: peaks from ks (or the release, ks == npos) to ke.
  const size_t npos = static_cast<size_t>(-1);
  size_t ks = ke;
  while (ks > 0 && std::abs(p[ks - 1].value) < std::abs(p[ks].value)) --ks;
  const double ref =
      ke == 0 ? std::abs(rel.value) : std::max(std::abs(rel.value), std::abs(p.front().value));
  const bool grown_h = ref > 0.0 && level >= 4.0 * ref;
  const bool grown_alpha = sr.alpha_forced > 0.0 && sr.alpha_level >= 4.0 * sr.alpha_forced;
  if (!grown_h && !grown_alpha) return {};
  if (ke == 0) ks = npos;
  if (ks == npos && !grown_h) {
    // Within the release's half cycle, seen in alpha only.
    GrowthFit g;
    g.ok = true;
    g.tau0 = sr.free_from;
    g.tau_end = p[ke].tau + 1e-9 * std::abs(p[ke].tau);
    g.n_peaks = 1;
    g.h0 = std::abs(p[ke].value);
    g.prefactor = 1.0;
    g.growth_rate = std::log(sr.alpha_level / sr.alpha_forced) / (p[ke].tau - sr.free_from);
    char b[320];
    std::snprintf(b, sizeof b,
                  "the motion grew within the first half cycle after the release (|h/b| %.3g at "
                  "tau %.6g) and saturated at |h/b| %.3g, |alpha| %.3g deg (released at %.3g): too "
                  "fast a rise to fit, the growth rate is alpha's mean rate to tau %.6g",
                  std::abs(p[ke].value), p[ke].tau, level, sr.alpha_level, sr.alpha_forced,
                  p[ke].tau);
    note = b;
    return g;
  }
  const Peak& e = p[ke];
  char b[320];
  GrowthFit g;
  if (ks != npos && ke >= ks + 2) {
    g = fit_growth(p, p[ks].tau, h0, e.tau + 1e-9 * std::abs(e.tau));
    if (!g.ok || g.r_squared < 0.9) return {};
    std::snprintf(b, sizeof b,
                  "|h/b| grew by a factor %.3g until tau = %.6g and saturated at %.3g: growth rate "
                  "fitted over the growing phase (tau %.6g to %.6g)",
                  std::abs(e.value) / std::abs(p[ks].value), e.tau, level, p[ks].tau, e.tau);
  } else {
    const Peak& s0 = ke == 0 ? rel : p[ke - 1];
    g.ok = true;
    g.tau0 = s0.tau;
    g.tau_end = e.tau + 1e-9 * std::abs(e.tau);
    g.n_peaks = 2;
    g.h0 = std::abs(s0.value);
    g.prefactor = 1.0;
    g.growth_rate = std::log(std::abs(e.value) / g.h0) / (e.tau - s0.tau);
    std::snprintf(b, sizeof b,
                  "|h/b| grew by a factor %.3g within one half cycle (tau %.6g%s to %.6g) and "
                  "saturated at %.3g: too fast a rise to fit, the growth rate is the mean rate "
                  "of its two peaks",
                  std::abs(e.value) / g.h0, s0.tau, ke == 0 ? ", the release" : "", e.tau, level);
  }
  note = b;
  return g;
}

}  // namespace

ResponseSummary analyze_response(const ResponseSeries& r, const ResponseAnalysisOptions& opt) {
  if (r.size() < 3) throw InputError("response analysis: fewer than 3 samples");
  ResponseSummary s;
  const auto& tau = r.tau;
  const double free_from = std::max(opt.free_from, tau.front());
  const double tend = tau.back();
  if (!(free_from < tend))
    throw InputError("response analysis: the free response starts after the end of the record");

  // 1. Dominant frequency about the original equilibrium, for the averaging window.
  std::vector<Peak> peaks0 = half_cycle_peaks(tau, r.h_over_b, 0.0, free_from);
  double w_est = frequency_from_peaks(peaks0, free_from);
  if (std::isnan(w_est)) w_est = frequency_from_spectrum(tau, r.h_over_b, free_from);

  // 2. Means over the last three periods (at most the last half of the free record).
  double span = tend - free_from;
  double window = std::isfinite(w_est) && w_est > 0 ? std::min(3.0 * 2.0 * M_PI / w_est, 0.5 * span)
                                                    : 0.25 * span;
  s.mean_window_start = tend - window;
  WindowStats hs = window_stats(tau, r.h_over_b, s.mean_window_start);
  WindowStats as = window_stats(tau, r.alpha_deg, s.mean_window_start);
  s.mean_h_over_b = hs.mean;
  s.mean_alpha_deg = as.mean;
  if (r.has_loads) {
    s.mean_cl = window_stats(tau, r.cl, s.mean_window_start).mean;
    s.mean_cm = window_stats(tau, r.cm, s.mean_window_start).mean;
  }
  // A new equilibrium: the centre of the late oscillation stands out from both the
  // late oscillation and the scale of the whole free response (a decayed signal
  // about zero has neither).
  double hmax = max_abs_after(tau, r.h_over_b, free_from);
  double amax = max_abs_after(tau, r.alpha_deg, free_from);
  double hc = oscillation_centre(tau, r.h_over_b, hs.mean, free_from);
  double ac = oscillation_centre(tau, r.alpha_deg, as.mean, free_from);
  bool new_h = std::abs(hc) > std::max(0.1 * hs.amplitude, 0.05 * hmax) && hmax > 0;
  bool new_a = std::abs(ac) > std::max(0.1 * as.amplitude, 0.05 * amax) && amax > 0;
  s.new_equilibrium = new_h || new_a;

  // 3. Peaks about the equilibrium the motion oscillates about.
  s.reference_h_over_b = s.new_equilibrium ? hc : 0.0;
  s.peaks = s.new_equilibrium ? half_cycle_peaks(tau, r.h_over_b, s.reference_h_over_b, free_from)
                              : peaks0;
  double tau0 = opt.tau0;
  if (std::isnan(tau0)) {
    size_t skip = static_cast<size_t>(std::max(0, 2 * opt.skip_cycles));
    if (s.peaks.size() >= skip + 3)
      tau0 = s.peaks[skip].tau;
    else if (!s.peaks.empty())
      tau0 = s.peaks.front().tau, s.notes.push_back("too few peaks to skip the transient cycles");
    else
      tau0 = free_from;
  }
  // Limit cycle: an envelope that grew and then stopped changing.
  const size_t nl = 6;  // three cycles
  if (s.peaks.size() >= nl + 2) {
    double lo = 1e300, hi = 0.0, sum = 0.0;
    for (size_t k = s.peaks.size() - nl; k < s.peaks.size(); ++k) {
      double v = std::abs(s.peaks[k].value);
      lo = std::min(lo, v), hi = std::max(hi, v), sum += v;
    }
    double lco_amp = sum / static_cast<double>(nl);
    double first = std::abs(s.peaks.front().value);
    if ((hi - lo) <= opt.lco_tolerance * lco_amp && lco_amp > 1.2 * first) {
      s.lco = true;
      s.lco_h_over_b = lco_amp;
      for (auto& p : s.peaks)
        if (std::abs(p.value) >= (1.0 - 2.5 * opt.lco_tolerance) * lco_amp) {
          s.time_to_lco = p.tau - free_from;
          break;
        }
      double aref = s.new_equilibrium ? ac : 0.0;
      auto ap = half_cycle_peaks(tau, r.alpha_deg, aref, free_from);
      if (ap.size() >= nl) {
        double asum = 0.0;
        for (size_t k = ap.size() - nl; k < ap.size(); ++k) asum += std::abs(ap[k].value);
        s.lco_alpha_deg = asum / static_cast<double>(nl);
      }
    }
  }

  // The growth rate is that of the growing phase: once the envelope has
  // reached a limit cycle the peaks stop growing, and a fit through both would
  // report neither rate. With fewer than 3 peaks before the limit cycle (it was
  // reached within the transient) the whole window is fitted.
  s.fit = fit_growth(s.peaks, tau0, opt.h0);
  if (s.lco) {
    const double tau_lco = free_from + s.time_to_lco;
    const GrowthFit g = fit_growth(s.peaks, tau0, opt.h0, tau_lco);
    if (g.ok && g.n_peaks < s.fit.n_peaks) {
      s.fit = g;
      s.notes.push_back("growth rate fitted before the limit cycle (tau < " +
                        std::to_string(tau_lco) + ")");
    }
  }
  // Growth that saturated into a large motion without a limit cycle (saturated_growth).
  // The growth from the original equilibrium is seen in the peaks about zero even
  // when the late motion is centred elsewhere (about a new centre the small early
  // oscillations do not even cross the reference).
  double fit_end = s.fit.tau_end;
  const std::vector<Peak>* fit_peaks = &s.peaks;
  if (!s.lco) {
    std::string note;
    const double t_half = 0.5 * (free_from + tend);
    // The release's half cycle counts when it lasted a quarter period (not a sliver
    // cut just before a zero crossing).
    SaturationReference sr;
    sr.free_from = free_from;
    for (size_t i = 0; i < tau.size() && tau[i] < free_from; ++i)
      sr.alpha_forced = std::max(sr.alpha_forced, std::abs(r.alpha_deg[i]));
    {
      std::vector<Peak> ap =
          half_cycle_peaks(tau, r.alpha_deg, s.new_equilibrium ? ac : 0.0, t_half);
      std::vector<double> v;
      for (const auto& q : ap) v.push_back(std::abs(q.value));
      if (v.size() >= 6) {
        std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
        sr.alpha_level = v[v.size() / 2];
      }
    }
    auto release = [&](double ref) {
      double half_cycle = 0.0;
      sr.release = release_peak(tau, r.h_over_b, ref, free_from, half_cycle);
      const double quarter = std::isfinite(w_est) && w_est > 0 ? 0.5 * M_PI / w_est : 0.0;
      if (half_cycle < quarter) sr.release = {};
      return sr;
    };
    GrowthFit g = saturated_growth(s.peaks, release(s.reference_h_over_b), t_half, opt.h0, note);
    if (!g.ok && s.new_equilibrium) {
      g = saturated_growth(peaks0, release(0.0), t_half, opt.h0, note);
      if (g.ok) fit_peaks = &peaks0, note += " (peaks about the original equilibrium)";
    }
    if (g.ok) {
      s.notes.push_back(note);
      s.fit = g;
      s.saturated = true;
      fit_end = g.tau_end;
    }
  }
  // Without a fit (fewer than 3 peaks: a constant, zero or too short record)
  // nothing says whether the motion grows, and the spectrum of less than two
  // cycles (or of nothing) is no frequency: stability, growth rate and
  // frequency are undetermined. The flutter search counts such a sample as
  // invalid (StabilitySample::valid is fit.ok).
  s.determined = s.fit.ok;
  if (!s.determined) {
    const double h_first =
        r.h_over_b[std::lower_bound(tau.begin(), tau.end(), free_from) - tau.begin()];
    bool constant = true;
    for (size_t i = 0; i < tau.size(); ++i)
      if (tau[i] >= free_from && r.h_over_b[i] != h_first) constant = false;
    char b[300];
    if (constant)
      std::snprintf(b, sizeof b,
                    "h/b is constant (%.6g) from tau = %.6g: no oscillation, so no growth rate, "
                    "frequency or stability",
                    h_first, free_from);
    else
      std::snprintf(b, sizeof b,
                    "%d peak%s of |h/b| about the %s equilibrium from tau0 = %.6g, the growth-rate "
                    "fit needs 3: no growth rate, frequency or stability",
                    s.fit.n_peaks, s.fit.n_peaks == 1 ? "" : "s",
                    s.new_equilibrium ? "new" : "original", tau0);
    s.undetermined_reason = b;
    s.notes.push_back(b);
  }
  s.growth_rate = s.fit.growth_rate;
  s.irregular = s.determined && s.fit.ln_scatter > opt.irregular_scatter;
  if (s.irregular) {
    char b[300];
    std::snprintf(b, sizeof b,
                  "the %d peaks scatter by %.3g (rms of ln) about the fitted exponential: not the "
                  "envelope of one free oscillation (forced by the flow's own unsteadiness?), so "
                  "BDF2's step error is not removed",
                  s.fit.n_peaks, s.fit.ln_scatter);
    s.notes.push_back(b);
  }
  if (s.determined) {
    // The frequency of the phase the growth rate describes (all peaks from tau0 unless
    // the motion saturated).
    s.frequency_ratio = s.saturated ? frequency_from_peaks(*fit_peaks, s.fit.tau0, fit_end)
                                    : frequency_from_peaks(s.peaks, tau0);
    // A rise too short for three peaks: the frequency of the saturated motion.
    if (s.saturated && std::isnan(s.frequency_ratio))
      s.frequency_ratio = frequency_from_peaks(*fit_peaks, fit_end);
    // Spectrum of the oscillation with the fitted envelope divided out: a strongly
    // growing (or decaying) record would otherwise be all end (or all start). A
    // saturated record's envelope is not the rise's exponential: left as it is.
    std::vector<double> flat(r.h_over_b);
    const double flatten = s.saturated ? 0.0 : s.growth_rate;
    for (size_t i = 0; i < flat.size(); ++i)
      flat[i] = (flat[i] - s.reference_h_over_b) * std::exp(-flatten * (tau[i] - tau0));
    s.frequency_ratio_spectrum = frequency_from_spectrum(tau, flat, tau0);
    if (std::isnan(s.frequency_ratio)) s.frequency_ratio = s.frequency_ratio_spectrum;
  }
  if (std::isfinite(opt.vf) && opt.vf > 0 && opt.mu > 0)
    s.kappa = s.frequency_ratio / (opt.vf * std::sqrt(opt.mu));
  if (tau.size() >= 2 && std::isfinite(s.frequency_ratio) && s.frequency_ratio > 0) {
    s.dtau = tau.back() - tau[tau.size() - 2];
    s.steps_per_period = 2.0 * M_PI / (s.frequency_ratio * s.dtau);
    if (s.frequency_ratio * s.dtau < 2.2) {
      const double omega = bdf2_true_frequency(s.frequency_ratio, s.dtau);
      s.bdf2_damping = bdf2_image(omega, s.dtau).growth_rate;
      if (s.fit.ok && !s.irregular) {
        const Bdf2Image c = bdf2_preimage(s.growth_rate, s.frequency_ratio, s.dtau);
        s.growth_rate_dt0 = c.growth_rate;
        s.frequency_ratio_dt0 = c.frequency;
      }
    }
    if (s.steps_per_period < 20.0) {
      char b[200];
      std::snprintf(b, sizeof b,
                    "%.1f steps per period of the response: BDF2 damps it by %.3g per tau "
                    "(a smaller unsteady.dtau resolves it)",
                    s.steps_per_period, -s.bdf2_damping);
      s.notes.push_back(b);
    }
  }

  // 4. Stability: the sign of the fitted growth rate.
  if (s.determined) {
    s.stable = !(s.growth_rate > 0.0);
    s.classification = std::string(s.stable ? "stable" : "unstable") +
                       (s.new_equilibrium ? "_about_new" : "_about_original");
  } else {
    s.stable = false;
    s.classification = "undetermined";
  }

  // 5. Modes of the generalized coordinates.
  if (opt.modal && r.has_eta) {
    double dt;
    std::vector<double> v1, v2;
    if (uniform_tail(tau, r.eta1, tau0, v1, dt) && uniform_tail(tau, r.eta2, tau0, v2, dt)) {
      try {
        s.modes_eta1 = matrix_pencil(v1, dt, opt.pencil);
        s.modes_eta2 = matrix_pencil(v2, dt, opt.pencil);
      } catch (const InputError& e) {
        s.notes.push_back(std::string("matrix pencil: ") + e.what());
      }
    } else {
      s.notes.push_back("too few samples after tau0 for the matrix pencil");
    }
  }
  return s;
}

std::string motion_class(const ResponseSummary& s) {
  if (!s.determined) return "undetermined";
  const char* about = s.new_equilibrium ? "_about_new" : "_about_original";
  // A limit cycle is an envelope that grew and then held (nonlinear saturation).
  // Within a few 1e-5 of a flutter point a linear response is a neutral
  // oscillation whose envelope also holds, and the exchange between the modes
  // after the release can raise it past the 1.2 x first peak of the lco test:
  // counted as a limit cycle only when the fitted growth before it accounts for
  // at least half (in ln) of that rise; otherwise the sign of the growth rate.
  const bool grown = s.growth_rate * s.time_to_lco >= 0.5 * std::log(1.2);
  if (s.lco && grown) return std::string("lco") + about;
  return std::string(s.stable ? "stable" : "unstable") + about;
}

bool limit_cycle_reached(const ResponseSeries& r, ResponseAnalysisOptions opt) {
  if (r.size() < 3 || !(r.tau.back() > std::max(opt.free_from, r.tau.front()))) return false;
  opt.modal = false;
  return analyze_response(r, opt).lco;
}

}  // namespace osprey::structure
