// Flutter analysis of a response time series (SPEC §9, seed §2.4 and (2.64)):
// peak detection, the seed's least-squares exponential fit of the |h/b| peaks
// (growth rate per unit tau, fitted h_0, R^2, given or automatic tau_0),
// frequency from the peaks and from a spectrum, matrix-pencil modes of the
// generalized coordinates, classification (stable / unstable, about the
// original or a new equilibrium, with the new means) and the LCO amplitude and
// the time to reach it.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "structure/matrix_pencil.hpp"
#include "structure/response.hpp"

namespace osprey::structure {

// Extremum of y - ref within one half cycle (between two sign changes of y - ref).
struct Peak {
  double tau = 0.0;
  double value = 0.0;  // signed, relative to the reference level
};

// One peak per complete half cycle of y - ref with tau >= from_tau (half cycles cut
// by the ends of the record are dropped), refined by a local quartic through
// five samples. A peak below 1e-10 of the largest |y - ref| before its half cycle
// is dropped as round-off (of a decayed signal).
std::vector<Peak> half_cycle_peaks(const std::vector<double>& tau, const std::vector<double>& y,
                                   double ref = 0.0,
                                   double from_tau = -std::numeric_limits<double>::infinity());

// |h/b| = h0 C e^{a (tau - tau0)} fitted by least squares to ln|peak| for peaks at
// tau0 <= tau < tau_end (seed (2.64), figure 2.10: h/h0 = 0.9988 exp(0.007936 (tau - tau0))).
struct GrowthFit {
  bool ok = false;
  double growth_rate = std::numeric_limits<double>::quiet_NaN();  // a, per unit tau
  double tau0 = std::numeric_limits<double>::quiet_NaN();
  double h0 = std::numeric_limits<double>::quiet_NaN();
  double prefactor = std::numeric_limits<double>::quiet_NaN();  // C
  double r_squared = std::numeric_limits<double>::quiet_NaN();
  // rms of ln|peak| about the fitted line: how far the peaks are from one
  // exponential envelope (R^2 does not say: a clean neutral oscillation has R^2 ~ 0).
  double ln_scatter = std::numeric_limits<double>::quiet_NaN();
  double tau_end = std::numeric_limits<double>::infinity();
  int n_peaks = 0;
};
// h0 <= 0 or NaN: |first peak at or after tau0|. Needs 3 peaks.
GrowthFit fit_growth(const std::vector<Peak>& peaks, double tau0, double h0,
                     double tau_end = std::numeric_limits<double>::infinity());

// omega from the half-cycle spacing (least squares of peak time against index) of the
// peaks at tau0 <= tau < tau_end, NaN if < 3 peaks.
double frequency_from_peaks(const std::vector<Peak>& peaks, double tau0,
                            double tau_end = std::numeric_limits<double>::infinity());
// omega at the largest peak of the Hann-windowed periodogram of y - mean for tau >= tau0,
// refined by maximising the windowed Fourier sum between bins; NaN if < 16 samples
// or if y is constant there.
double frequency_from_spectrum(const std::vector<double>& tau, const std::vector<double>& y,
                               double tau0);

struct ResponseAnalysisOptions {
  double tau0 = std::numeric_limits<double>::quiet_NaN();  // NaN: automatic
  double h0 = std::numeric_limits<double>::quiet_NaN();    // NaN: |peak at tau0|
  double free_from = 0.0;  // start of the free response (end of a forced excitation)
  int skip_cycles = 2;     // automatic tau0: cycles skipped after free_from
  double vf = std::numeric_limits<double>::quiet_NaN();  // for kappa (3.1)
  double mu = 60.0;
  double lco_tolerance = 0.02;  // relative spread of the last peaks that counts as a limit cycle
  // GrowthFit::ln_scatter above which the peaks are not one free mode's envelope
  // (ResponseSummary::irregular): a factor 1.42 rms. Clean free responses of the
  // viscous Isogai runs scatter by at most 0.11, the flow-forced ones by 0.73-1.26
  // (docs/structure.md, section 6).
  double irregular_scatter = 0.35;
  bool modal = true;  // matrix pencil on eta1, eta2
  MatrixPencilOptions pencil;
};

struct ResponseSummary {
  GrowthFit fit;
  double growth_rate = std::numeric_limits<double>::quiet_NaN();
  double frequency_ratio = std::numeric_limits<double>::quiet_NaN();  // omega/omega_alpha of h/b
  double frequency_ratio_spectrum = std::numeric_limits<double>::quiet_NaN();
  double kappa = std::numeric_limits<double>::quiet_NaN();
  // Time resolution of the fitted oscillation (uniform records): the step, the
  // steps per period of frequency_ratio, and the growth rate BDF2 at that step
  // gives an undamped oscillation of this frequency (bdf2_image; negative, the
  // numerical damping contained in growth_rate).
  double dtau = std::numeric_limits<double>::quiet_NaN();
  double steps_per_period = std::numeric_limits<double>::quiet_NaN();
  double bdf2_damping = std::numeric_limits<double>::quiet_NaN();
  // The fitted growth rate and frequency with BDF2's error at dtau removed
  // (bdf2_preimage): the dtau -> 0 values of a linear response, NaN without a fit.
  double growth_rate_dt0 = std::numeric_limits<double>::quiet_NaN();
  double frequency_ratio_dt0 = std::numeric_limits<double>::quiet_NaN();
  // The fitted peaks scatter about their exponential by more than
  // opt.irregular_scatter: not the envelope of one free oscillation (a motion
  // driven by the flow's own unsteadiness, several modes). Its BDF2 correction
  // is not made (the preimage maps one free mode's step error): growth_rate_dt0
  // and frequency_ratio_dt0 stay NaN, and a note says so.
  bool irregular = false;
  // Stability needs the growth-rate fit (fit.ok: 3 peaks of |h/b| from tau0).
  // Without it (a zero, constant or too short record) the response is
  // undetermined: determined false, classification "undetermined", stable
  // false (not shown stable; JSON writers should give null), growth rate and every
  // frequency NaN, and undetermined_reason (also in notes) says why. A summary
  // analyze_response has not filled is undetermined too.
  bool determined = false;
  bool stable = false;
  std::string undetermined_reason;
  bool new_equilibrium = false;
  std::string classification = "undetermined";  // stable|unstable + _about_original|_about_new
  double reference_h_over_b = 0.0;              // level the peaks are measured from
  double mean_h_over_b = 0.0, mean_alpha_deg = 0.0;
  double mean_cl = std::numeric_limits<double>::quiet_NaN();
  double mean_cm = std::numeric_limits<double>::quiet_NaN();
  double mean_window_start = 0.0;
  bool lco = false;
  double lco_h_over_b = std::numeric_limits<double>::quiet_NaN();  // amplitude (half peak-to-peak)
  double lco_alpha_deg = std::numeric_limits<double>::quiet_NaN();
  double time_to_lco = std::numeric_limits<double>::quiet_NaN();  // from free_from
  // The envelope grew to its largest peak and then stayed below it without a regular
  // limit cycle (large, irregular motion): the fit covers the growing phase only.
  bool saturated = false;
  std::vector<Peak> peaks;  // of h/b - reference, tau >= free_from
  std::vector<PoleEstimate> modes_eta1, modes_eta2;
  std::vector<std::string> notes;  // why something could not be determined
};

ResponseSummary analyze_response(const ResponseSeries& r, const ResponseAnalysisOptions& opt = {});

// Whether the record so far has settled on a limit cycle by the criterion of
// analyze_response (ResponseSummary::lco: the last three cycles of peaks agree
// within lco_tolerance and exceed 1.2 x the first free peak), for stopping a run
// there. Skips the matrix pencil; false while the record ends before free_from.
bool limit_cycle_reached(const ResponseSeries& r, ResponseAnalysisOptions opt);

// The class of the motion in the flutter-boundary vocabulary (docs/structure.md,
// "Classes of the motion"), one word per sample so that a sweep over V_F shows
// where the motion bifurcates to another equilibrium (seed chapter 8):
//   stable_about_original | stable_about_new     decays (growth rate <= 0)
//   lco_about_original    | lco_about_new        settled on a limit cycle (lco)
//   unstable_about_original | unstable_about_new grows (also saturated growth)
//   undetermined                                 no growth-rate fit
// "about_new": the late motion is centred on a new equilibrium (new_equilibrium).
// A limit cycle (lco, reached by growth: growth_rate x time_to_lco >= ln(1.2)/2,
// which a neutral linear oscillation at a flutter point is not) wins over the
// sign of the growth rate, which is that of the growing phase before it. (The
// flutter search adds "diverged": the flow broke during the free response,
// StabilitySample::motion_class.)
std::string motion_class(const ResponseSummary& s);

}  // namespace osprey::structure
