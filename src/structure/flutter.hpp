// Flutter-boundary search over the speed index (SPEC §9). An aerodynamic model
// is a plug-in (AeroModel) that, at (Mach, V_F), returns either the eigenvalues
// of a linear aeroelastic system or a time-domain response of the coupled
// section; both reduce to a growth rate per unit tau and a frequency ratio
// (assess_stability). The search sweeps V_F, brackets every sign change of the
// growth rate (so several flutter points are found when it changes sign more than
// once, seed §2.4) and refines each by the seed's linear interpolation, by
// safeguarded secant (Illinois regula falsi) or by bisection. Independent
// evaluations (the sweep, the brackets' refinements) are handed to the model as
// one batch, which a parallel model runs concurrently.
#pragma once
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "structure/analytic_run.hpp"
#include "structure/response_analysis.hpp"
#include "structure/thin_airfoil.hpp"

namespace osprey::structure {

// What a model returns at one (Mach, V_F).
struct StabilityEvaluation {
  double mach = 0.0, vf = 0.0;
  std::vector<std::complex<double>> eigenvalues;  // per unit tau (eigenvalue models)
  bool has_response = false;                      // time-domain models:
  ResponseSeries response;                        //   the coupled response
  double free_from = 0.0;                         //   end of the forced excitation
  // CFD: real steps marched and those whose inner iterations ended at their
  // cap short of the drop (a flow the pseudo-time solver does not converge).
  long long steps = 0, unconverged_steps = 0;
  // Time-domain: why the run ended before its planned length (the flow diverged
  // during the free response); the response ends at its last good step.
  std::string stopped;
};

struct MachVf {
  double mach = 0.0, vf = 0.0;
  double dtau = 0.0;  // time-domain models: the real time step (0: the model's own)
};

class AeroModel {
 public:
  virtual ~AeroModel() = default;
  virtual std::string name() const = 0;
  virtual StabilityEvaluation evaluate(double mach, double vf) = 0;
  // Time-domain models that can march with a given step (the search asks for
  // one to resolve a response faster than the model's own step does).
  virtual bool sets_time_step() const { return false; }
  virtual StabilityEvaluation evaluate_at_step(double mach, double vf, double dtau);
  // Independent evaluations, results in the order of `points`. A model that can
  // run them concurrently (the CFD model over MPI groups) overrides this; the
  // default evaluates them one after another.
  virtual std::vector<StabilityEvaluation> evaluate_all(const std::vector<MachVf>& points);
};

// Growth rate and frequency of one evaluation. Eigenvalues: the eigenvalue with
// the largest real part; responses: the peak fit of |h/b| (analyze_response).
struct StabilitySample {
  double mach = 0.0, vf = 0.0;
  double growth_rate = std::numeric_limits<double>::quiet_NaN();
  double frequency_ratio = std::numeric_limits<double>::quiet_NaN();
  double kappa = std::numeric_limits<double>::quiet_NaN();
  bool valid = false;
  std::string source;          // "eigenvalues" | "response"
  std::string classification;  // response only
  double r_squared = std::numeric_limits<double>::quiet_NaN();
  int n_peaks = 0;
  // Time-domain: the step, steps per period of the fitted frequency and BDF2's
  // numerical damping at it (ResponseSummary); superseded: run again with a
  // step that resolves its frequency (the rerun follows it in the samples).
  double dtau = std::numeric_limits<double>::quiet_NaN();
  double steps_per_period = std::numeric_limits<double>::quiet_NaN();
  double bdf2_damping = std::numeric_limits<double>::quiet_NaN();
  // The fit with BDF2's error at dtau removed (ResponseSummary::growth_rate_dt0).
  double growth_rate_dt0 = std::numeric_limits<double>::quiet_NaN();
  double frequency_ratio_dt0 = std::numeric_limits<double>::quiet_NaN();
  bool superseded = false;
  bool rerun = false;  // evaluated at a step the search set
  // Fraction of the real steps whose inner iterations did not converge (CFD).
  double unconverged_fraction = std::numeric_limits<double>::quiet_NaN();
  bool diverged = false;    // fitted on the response up to a divergence (evaluation.stopped)
  bool refinement = false;  // evaluated while refining a bracket (not in the sweep)
  // The step the search asked for (MachVf::dtau; 0: the model's own), which
  // names a CFD rerun's folder.
  double requested_dtau = 0.0;
  // Where the motion goes (reported, not used by the search): motion_class()
  // of the response, "diverged" for a run whose flow broke in the free
  // response, and for eigenvalues stable|unstable_about_original by the sign of
  // the growth rate (the linear system about its one equilibrium) or
  // "undetermined". Means: ResponseSummary (NaN for eigenvalues); lco and the
  // LCO amplitudes (half peak-to-peak) only where the class is lco_*.
  std::string motion_class = "undetermined";
  bool new_equilibrium = false, lco = false, saturated = false;
  // The peaks are no one mode's envelope (ResponseSummary::irregular): the
  // growth rate is the raw fit's even with bdf2_correction.
  bool irregular = false;
  double mean_h_over_b = std::numeric_limits<double>::quiet_NaN();
  double mean_alpha_deg = std::numeric_limits<double>::quiet_NaN();
  double mean_cl = std::numeric_limits<double>::quiet_NaN();
  double mean_cm = std::numeric_limits<double>::quiet_NaN();
  double lco_h_over_b = std::numeric_limits<double>::quiet_NaN();
  double lco_alpha_deg = std::numeric_limits<double>::quiet_NaN();
  // CFD: real steps marched and those that ended at the inner cap (StabilityEvaluation).
  long long steps = 0, unconverged_steps = 0;
};
// bdf2_correction: a response's sample takes the fit's dtau -> 0 growth rate
// and frequency (growth_rate_dt0) where they exist, instead of the fitted ones.
StabilitySample assess_stability(const StabilityEvaluation& e, double mu,
                                 const ResponseAnalysisOptions& analysis = {},
                                 bool bdf2_correction = false);

enum class RefineMethod { Interpolate, Secant, Bisection };
const char* refine_method_name(RefineMethod m);

struct FlutterSearchOptions {
  double vf_min = 0.2, vf_max = 3.0;
  int n_sweep = 15;              // uniformly spaced sweep points, ends included
  std::vector<double> vf_sweep;  // explicit ascending sweep points (replace the three above)
  RefineMethod refine = RefineMethod::Secant;
  double vf_tolerance = 1e-5;  // stop when V_F changes by less than this
  int max_iterations = 50;     // per bracket
  double mu = 60.0;            // for kappa
  ResponseAnalysisOptions analysis;
  // A time-domain evaluation whose fitted oscillation has fewer real steps per
  // period than this is run again (by a model that sets_time_step()) with the
  // step giving it this many, and once more if the rerun's frequency moved and
  // left it below 3/4 of them; 0: never. BDF2's numerical damping of an
  // oscillation at N steps per period is about omega (2 pi / N)^3 / 4 per tau.
  int min_steps_per_period = 32;
  // Decide stability and interpolate by the fitted mode's dtau -> 0 growth rate
  // and frequency (bdf2_preimage: exact for a linear response marched by BDF2)
  // instead of the fitted ones.
  bool bdf2_correction = false;
};

struct FlutterPoint {
  double mach = 0.0, vf = 0.0, frequency_ratio = 0.0, kappa = 0.0;
  bool onset = true;                // stable below, unstable above (false: stable again above)
  double vf_lo = 0.0, vf_hi = 0.0;  // final bracket
  int iterations = 0;
  // omega/omega_alpha of the bracket's two samples, and whether they differ by
  // more than kModeChangeRatio: the growth rates then belong to different
  // motions (a decaying mode below, another mode or the flow's own oscillation
  // above), and the sign change interpolated between them is not one mode's
  // flutter point.
  double frequency_lo = 0.0, frequency_hi = 0.0;
  bool mode_change = false;
};
// A mode's frequency varies smoothly with V_F (a few per cent between the
// samples of a sweep, up to about 30 % across a coalescence); a factor 1.5
// between a bracket's ends is another motion.
inline constexpr double kModeChangeRatio = 1.5;

struct FlutterSearchResult {
  double mach = 0.0;
  std::vector<StabilitySample> samples;  // sweep and refinement evaluations, in order
  std::vector<FlutterPoint> points;      // ascending V_F
};

// The search at every Mach number of `machs` (one result each, same order).
// Evaluations that do not depend on each other go to the model together, so a
// parallel model runs them at once: first the sweeps of all Mach numbers, then
// one refinement evaluation of every open bracket per round. Each bracket's
// sequence of evaluations is the one a search of that bracket alone makes.
std::vector<FlutterSearchResult> find_flutter_boundary(AeroModel& model,
                                                       const std::vector<double>& machs,
                                                       const FlutterSearchOptions& opt);
// One Mach number.
FlutterSearchResult find_flutter_points(AeroModel& model, double mach,
                                        const FlutterSearchOptions& opt);

// Settings of the time-domain analytic pipeline.
struct TimeDomainSettings {
  int steps_per_period = 64;  // of the higher natural frequency omega_2
  double periods = 30.0;      // free-response length, in periods of omega_1
  StartMethod start = StartMethod::SteadyState;
  CouplingOptions coupling;
};

// Incompressible thin-airfoil aerodynamics on the typical section (Mach is not
// used): eigenvalues of the state matrix, or the strongly coupled BDF2 response
// to the given excitation.
class AnalyticAeroModel : public AeroModel {
 public:
  enum class Method { Eigenvalues, TimeDomain };
  AnalyticAeroModel(const SectionParams& section, ThinAirfoilKind kind, Method method,
                    const TimeDomainSettings& time = {}, const MotionSpec& excitation = {});
  std::string name() const override;
  StabilityEvaluation evaluate(double mach, double vf) override;
  bool sets_time_step() const override { return method_ == Method::TimeDomain; }
  StabilityEvaluation evaluate_at_step(double mach, double vf, double dtau) override;
  // dtau and step count of a time-domain evaluation (steps: at the step dtau).
  double dtau() const;
  long long steps() const { return steps(dtau()); }
  long long steps(double dtau) const;
  double free_from() const;

 private:
  SectionParams params_;
  TypicalSection section_;
  ThinAirfoilKind kind_;
  Method method_;
  TimeDomainSettings time_;
  MotionSpec excitation_;
};

}  // namespace osprey::structure
