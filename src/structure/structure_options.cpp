#include "structure/structure_options.hpp"

#include "core/error.hpp"
#include "structure/excitation.hpp"

namespace osprey::structure {

void declare_structure_options(Schema& s) {
  s.section("structure",
            "Isogai-type pitch/heave typical section (SPEC §8); the defaults are Isogai case A. "
            "Non-dimensional: lengths in semichords b, time tau = omega_alpha t.");
  s.add("structure.a", OptType::Real, "elastic axis position, semichords aft of mid-chord")
      .def(-2.0);
  s.add("structure.x_alpha", OptType::Real,
        "static unbalance: CG aft of the elastic axis, semichords")
      .def(1.8);
  s.add("structure.r_alpha2", OptType::Real,
        "squared radius of gyration about the elastic axis, semichords^2 (must exceed x_alpha^2)")
      .def(3.48)
      .positive();
  s.add("structure.omega_ratio", OptType::Real, "uncoupled frequency ratio omega_h / omega_alpha")
      .def(1.0)
      .positive();
  s.add("structure.mu", OptType::Real, "mass ratio m / (pi rho_inf b^2)").def(60.0).positive();
  s.add("structure.vf", OptType::Real,
        "speed index V_F = U_inf / (b omega_alpha sqrt(mu)) of a single run (a flutter search "
        "sweeps it)")
      .def(0.5)
      .positive();
  s.add("structure.damping", OptType::RealList, "modal damping ratios [xi_1, xi_2] (seed (2.11))")
      .def(std::vector<double>{0.0, 0.0})
      .min(0.0);
  s.choice("structure.start", {"steady", "backward_euler", "exact"},
           "first BDF2 step: from a steady state (X^-1 = X^0), backward Euler, or the exact free "
           "motion one step back")
      .def("steady");
}

void declare_motion_options(Schema& s) {
  s.section("motion",
            "How the section is excited. `release`: the seed's procedure (forced pitch of the "
            "given amplitude for some periods at a natural frequency, then free); `free`: free "
            "from an initial state; `sinusoidal`: prescribed pitch and heave.");
  s.choice("motion.kind", {"release", "free", "sinusoidal", "excitation"},
           "excitation (`excitation`: a designed small motion of h/b and alpha for identifying "
           "the aerodynamics, case.type = \"forced\"; `osprey identify` runs it, docs/rom.md)")
      .def("release");
  s.add("motion.release_amplitude_deg", OptType::Real, "forced pitch amplitude")
      .def(1.0)
      .positive()
      .unit("deg");
  s.add("motion.release_periods", OptType::Real, "forced periods before the release")
      .def(3.0)
      .min(0.0);
  s.add("motion.release_mode", OptType::Int, "natural mode whose frequency forces the pitch")
      .def(1)
      .range(1, 2);
  s.add("motion.release_frequency", OptType::Real,
        "forcing frequency omega / omega_alpha; 0 = the natural frequency of release_mode")
      .def(0.0)
      .min(0.0);
  s.add("motion.release_sign", OptType::Int,
        "+1: nose-up first, -1: nose-down first (selects the sign of an asymmetric equilibrium)")
      .def(1)
      .range(-1, 1);
  s.add("motion.initial_h_over_b", OptType::Real, "free run: initial h/b (positive down)").def(0.0);
  s.add("motion.initial_alpha_deg", OptType::Real, "free run: initial pitch (nose-up)")
      .def(0.0)
      .unit("deg");
  s.add("motion.initial_hdot", OptType::Real, "free run: initial d(h/b)/dtau").def(0.0);
  s.add("motion.initial_alphadot_deg", OptType::Real, "free run: initial d(alpha)/dtau")
      .def(0.0)
      .unit("deg");
  s.add("motion.pitch_mean_deg", OptType::Real, "sinusoidal: mean pitch").def(0.0).unit("deg");
  s.add("motion.pitch_amplitude_deg", OptType::Real, "sinusoidal: pitch amplitude")
      .def(0.0)
      .unit("deg");
  s.add("motion.heave_mean", OptType::Real, "sinusoidal: mean h/b").def(0.0);
  s.add("motion.heave_amplitude", OptType::Real, "sinusoidal: h/b amplitude").def(0.0);
  s.add("motion.heave_phase_deg", OptType::Real, "sinusoidal: heave phase lead over the pitch")
      .def(0.0)
      .unit("deg");
  s.add("motion.reduced_frequency", OptType::Real,
        "sinusoidal: kappa = omega b / U_inf (omega / omega_alpha = kappa V_F sqrt(mu))")
      .def(0.1)
      .positive();
  const ExcitationSpec x{};
  s.choice("motion.excitation_signal", {"multisine", "pulses"},
           "excitation: a multisine on the record's harmonics up to excitation_kmax (heave and "
           "pitch on interleaved lines) or four smooth 1 - cos pulses (heave, pitch, both, pitch)")
      .def(excitation_signal_name(x.signal));
  s.add("motion.excitation_alpha_deg", OptType::Real, "excitation: peak pitch amplitude")
      .def(x.alpha_deg)
      .min(0.0)
      .unit("deg");
  s.add("motion.excitation_h_over_b", OptType::Real, "excitation: peak heave amplitude h/b")
      .def(x.h_over_b)
      .min(0.0);
  s.add("motion.excitation_kmax", OptType::Real,
        "excitation: highest reduced frequency omega b / U excited (the run's reference "
        "frequency: unsteady.steps_per_period counts steps per period of it)")
      .def(x.k_max)
      .positive();
  s.add("motion.excitation_length", OptType::Real,
        "excitation: record length in semichords travelled, s = U t / b (sets the run's "
        "length; unsteady.periods is not used)")
      .def(x.length)
      .positive();
  s.add("motion.excitation_ramp", OptType::Real,
        "excitation, multisine: smooth (sin^2) start over this many semichords; 0: a tenth of "
        "the record")
      .def(x.ramp)
      .min(0.0);
  s.add("motion.excitation_variant", OptType::Int,
        "excitation, multisine: 0 Schroeder phases with heave on the odd harmonics, 1 the same "
        "with the lines swapped, >= 2 pseudo-random phases (odd: swapped)")
      .def(x.variant)
      .range(0, 1000000);
}

void declare_rom_options(Schema& s) {
  const RomOptions d{};
  s.section("rom",
            "Reduced-order aerodynamics identified from small designed motions (docs/rom.md): "
            "`osprey identify`, and `flutter.aero = \"rom\"` in a boundary file. The model is "
            "discrete in reduced time s = U t / b at the identification step; OKID/ERA "
            "(Juang et al. 1993, Juang & Pappa 1985).");
  s.choice("rom.source", {"auto", "analytic", "cfd"},
           "flutter.aero = rom: identify from coupled-free CFD runs of flutter.case (cfd) or from "
           "the thin-airfoil model of [analytic] (analytic); auto: cfd when flutter.case is given")
      .def("auto");
  s.choice("rom.signal", {"multisine", "pulses"}, "signal of the identification run")
      .def(excitation_signal_name(d.signal));
  s.choice("rom.validation_signal", {"pulses", "multisine"},
           "signal of the validation run (a multisine there takes the next variant: other "
           "phases, heave and pitch lines swapped)")
      .def(excitation_signal_name(d.validation_signal));
  s.add("rom.alpha_deg", OptType::Real, "peak pitch amplitude of the excitation")
      .def(d.alpha_deg)
      .positive()
      .unit("deg");
  s.add("rom.h_over_b", OptType::Real, "peak heave amplitude h/b of the excitation")
      .def(d.h_over_b)
      .positive();
  s.add("rom.kmax", OptType::Real, "highest reduced frequency omega b / U excited")
      .def(d.k_max)
      .positive();
  s.add("rom.length", OptType::Real, "identification record, semichords travelled")
      .def(d.length)
      .positive();
  s.add("rom.validation_length", OptType::Real, "validation record; 0: rom.length")
      .def(d.validation_length)
      .min(0.0);
  s.add("rom.steps_per_period", OptType::Int,
        "real steps per period of rom.kmax: the identification step ds = 2 pi / (kmax N) in "
        "semichords")
      .def(d.steps_per_period)
      .range(4, 10000);
  s.add("rom.observer_order", OptType::Int,
        "OKID: past samples p of the observer model; 0: automatic (the most the record supports "
        "with 4 samples per unknown, at most 40)")
      .def(d.observer_order)
      .range(0, 10000);
  s.add("rom.max_order", OptType::Int, "ERA: highest model order tried; 0: automatic")
      .def(d.max_order)
      .range(0, 10000);
  s.add("rom.order", OptType::Int, "ERA: model order; 0: by the criterion (rom.order_tolerance)")
      .def(d.order)
      .range(0, 10000);
  s.add("rom.order_tolerance", OptType::Real,
        "order criterion: the smallest admissible (stable) order whose fit error of the "
        "identification record is within (1 + this) of the smallest over all orders tried")
      .def(d.order_tolerance)
      .positive();
  s.add("rom.linearity_check", OptType::Bool,
        "run the identification signal once more at rom.linearity_factor times the amplitude and "
        "report the difference of the scaled loads")
      .def(d.linearity_check);
  s.add("rom.linearity_factor", OptType::Real, "amplitude factor of the linearity run")
      .def(d.linearity_factor)
      .positive();
  s.add("rom.band_factor", OptType::Real,
        "eigenvalues are taken from the model up to |s ds| = band_factor x kmax x ds (the "
        "excited band, widened); faster roots are reported as unresolved")
      .def(d.band_factor)
      .min(1.0);
  s.add("rom.n_sweep", OptType::Int,
        "flutter.aero = rom: V_F points of the eigenvalue sweep over the file's V_F range (cheap)")
      .def(d.n_sweep)
      .range(3, 1000000);
  s.add("rom.vf_min", OptType::Real, "osprey identify: lowest V_F of the V-g analysis")
      .def(d.vf_min)
      .positive();
  s.add("rom.vf_max", OptType::Real, "osprey identify: highest V_F of the V-g analysis")
      .def(d.vf_max)
      .positive();
  s.add("rom.models", OptType::StringList,
        "flutter.aero = rom: rom.json files of `osprey identify` to use instead of identifying "
        "(each holds its Mach number; Mach numbers without one are identified)")
      .def(std::vector<std::string>{});
  s.add("rom.confirm", OptType::Bool,
        "flutter.aero = rom: after the ROM boundary, run the time-domain model (CFD or analytic) "
        "at V_F (1 -+ rom.confirm_margin) around every ROM flutter point")
      .def(d.confirm);
  s.add("rom.confirm_margin", OptType::Real,
        "relative distance of the confirming runs from the ROM flutter point")
      .def(d.confirm_margin)
      .range(1e-6, 0.5);
  s.add("rom.max_validation_error", OptType::Real,
        "a model whose relative validation error of C_l or C_m exceeds this is not valid: "
        "flutter.aero = rom reports its points with valid = 0 (boundary.csv, summary.json) and "
        "takes no flutter speed index from them; osprey identify marks rom.json")
      .def(d.max_validation_error)
      .positive();
}

void declare_flutter_options(Schema& s) {
  s.section("flutter",
            "Flutter-boundary search over V_F (SPEC §9): a sweep brackets every sign change of "
            "the growth rate, each bracket is refined.");
  s.choice("flutter.aero", {"analytic", "cfd", "rom"},
           "aerodynamic model: analytic thin-airfoil theory, cfd (a coupled `osprey run` of "
           "flutter.case per evaluation, docs/unsteady.md), or rom (eigenvalues of the section "
           "with reduced-order aerodynamics identified per Mach number from the CFD of "
           "flutter.case or from [analytic]; [rom], docs/rom.md)")
      .def("analytic");
  s.add("flutter.case", OptType::File,
        "aero = cfd: the aeroelastic case file (grid, numerics, [unsteady], [motion]) run at each "
        "(Mach, V_F); its [structure] is replaced by this file's")
      .optional();
  s.add("flutter.periods", OptType::Real,
        "aero = cfd: length of every coupled run in periods of its reference frequency, release "
        "included (replaces the case's unsteady.periods; a search needs a shorter record than a "
        "single documented run); unset: the case's")
      .optional()
      .positive();
  s.add("flutter.case_set", OptType::StringList,
        "aero = cfd: `KEY=VALUE` overrides of flutter.case in every run (a `--case-set` on the "
        "command line is applied after them)")
      .def(std::vector<std::string>{});
  s.add("flutter.mach_case_set", OptType::StringList,
        "aero = cfd: `MACH: KEY=VALUE` overrides of flutter.case in the runs at that Mach number "
        "of flutter.mach only, after flutter.case_set (settings that converge at some Mach "
        "numbers only)")
      .def(std::vector<std::string>{});
  s.add("flutter.group_size", OptType::Int,
        "aero = cfd under mpiexec: MPI ranks per coupled run; the ranks are split into groups "
        "that run the independent evaluations (a sweep, the brackets' refinements) concurrently")
      .def(1)
      .min(1);
  s.add("flutter.mach", OptType::RealList,
        "Mach numbers of the boundary (the analytic model is incompressible and ignores it)")
      .def(std::vector<double>{0.0})
      .range(0.0, 5.0);
  s.add("flutter.vf_min", OptType::Real, "lowest speed index of the sweep").def(0.2).positive();
  s.add("flutter.vf_max", OptType::Real, "highest speed index of the sweep").def(3.0).positive();
  s.add("flutter.n_sweep", OptType::Int, "sweep points, ends included (uniform in V_F)")
      .def(15)
      .min(2);
  s.add("flutter.vf_sweep", OptType::RealList,
        "explicit sweep points, ascending (replace vf_min, vf_max and n_sweep): brackets "
        "where the flutter points are expected save whole runs")
      .optional()
      .positive();
  s.choice("flutter.refine", {"secant", "bisection", "interpolate"},
           "bracket refinement: safeguarded secant, bisection, or the seed's single linear "
           "interpolation")
      .def("secant");
  s.add("flutter.vf_tolerance", OptType::Real, "refinement stops when V_F moves less than this")
      .def(1e-5)
      .positive();
  s.add("flutter.max_iterations", OptType::Int, "refinement evaluations per bracket")
      .def(50)
      .min(1);
  s.add("flutter.min_steps_per_period", OptType::Int,
        "a time-domain run with fewer real steps per period of its fitted oscillation is run "
        "again at the step that gives it this many, once more if that left it below 3/4 of "
        "them (BDF2 damps an oscillation by about omega (2 pi / N)^3 / 4 per tau); 0: never")
      .def(32)
      .min(0);
  s.add("flutter.bdf2_correction", OptType::Bool,
        "decide by each time-domain response's growth rate and frequency with BDF2's error at "
        "its step removed (the fitted per-step factor z mapped back by s = (3 - 4/z + 1/z^2) / "
        "(2 dtau), exact for a linear response; sweep.csv growth_rate_dt0); not for an irregular "
        "record, whose peaks are no one mode's envelope (sweep.csv irregular)")
      .def(false);
  s.add("flutter.tau0", OptType::Real,
        "start of the growth fit (absolute tau); unset: automatic (skip_cycles after the release)")
      .optional();
  s.add("flutter.skip_cycles", OptType::Int, "automatic tau0: transient cycles skipped")
      .def(2)
      .min(0);
  s.add("flutter.plots", OptType::Bool, "write flutter_sweep.png (needs python3-matplotlib)")
      .def(true);
  s.add("flutter.write_responses", OptType::Bool,
        "time-domain models: write every response to responses/*.csv")
      .def(false);

  s.section("analytic",
            "Incompressible thin-airfoil aerodynamics (Theodorsen non-circulatory terms; "
            "circulatory lift quasi-steady or with R. T. Jones' two-lag Wagner function).");
  s.choice("analytic.model", {"wagner", "quasi_steady"}, "circulatory lift model").def("wagner");
  s.choice("analytic.method", {"time_domain", "eigenvalues"},
           "growth rate from the coupled BDF2 response (peak fit) or from the state-matrix "
           "eigenvalues")
      .def("time_domain");
  s.add("analytic.steps_per_period", OptType::Int,
        "time-domain: BDF2 steps per period of the higher natural frequency")
      .def(64)
      .min(8);
  s.add("analytic.periods", OptType::Real,
        "time-domain: free-response length in periods of the lower natural frequency")
      .def(30.0)
      .positive();
  s.add("analytic.max_subiterations", OptType::Int, "time-domain: coupling sub-iterations per step")
      .def(30)
      .min(1);
  s.add("analytic.coupling_tolerance", OptType::Real,
        "time-domain: sub-iterations stop when the modal state changes less than this (relative)")
      .def(1e-12)
      .positive();
}

Schema flutter_boundary_schema() {
  Schema s;
  declare_structure_options(s);
  declare_motion_options(s);
  declare_flutter_options(s);
  declare_rom_options(s);
  return s;
}

SectionParams section_from_config(const Config& c) {
  SectionParams p;
  p.a = c.real("structure.a");
  p.x_alpha = c.real("structure.x_alpha");
  p.r_alpha2 = c.real("structure.r_alpha2");
  p.omega_ratio = c.real("structure.omega_ratio");
  p.mu = c.real("structure.mu");
  p.vf = c.real("structure.vf");
  auto d = c.reals("structure.damping");
  if (d.size() != 2)
    throw InputError(c.source() +
                     ": key 'structure.damping': expected 2 values [xi_1, xi_2], got " +
                     std::to_string(d.size()));
  p.damping = {d[0], d[1]};
  TypicalSection check(p);  // the physical checks (mass matrix definite, ...) with their messages
  return p;
}

StartMethod start_from_config(const Config& c) {
  std::string s = c.string("structure.start");
  if (s == "backward_euler") return StartMethod::BackwardEuler;
  if (s == "exact") return StartMethod::Exact;
  return StartMethod::SteadyState;
}

MotionSpec motion_from_config(const Config& c) {
  MotionSpec m;
  std::string k = c.string("motion.kind");
  m.kind = k == "free"         ? MotionKind::Free
           : k == "sinusoidal" ? MotionKind::Sinusoidal
           : k == "excitation" ? MotionKind::Excitation
                               : MotionKind::Release;
  m.release.amplitude_deg = c.real("motion.release_amplitude_deg");
  m.release.periods = c.real("motion.release_periods");
  m.release.mode = static_cast<int>(c.integer("motion.release_mode"));
  m.release.frequency = c.real("motion.release_frequency");
  m.release.sign = static_cast<int>(c.integer("motion.release_sign"));
  if (m.release.sign == 0)
    throw InputError(c.source() + ": key 'motion.release_sign': must be +1 or -1, not 0");
  m.initial.h_over_b = c.real("motion.initial_h_over_b");
  m.initial.alpha_deg = c.real("motion.initial_alpha_deg");
  m.initial.hdot = c.real("motion.initial_hdot");
  m.initial.alphadot_deg = c.real("motion.initial_alphadot_deg");
  m.sinusoid.pitch_mean_deg = c.real("motion.pitch_mean_deg");
  m.sinusoid.pitch_amplitude_deg = c.real("motion.pitch_amplitude_deg");
  m.sinusoid.heave_mean = c.real("motion.heave_mean");
  m.sinusoid.heave_amplitude = c.real("motion.heave_amplitude");
  m.sinusoid.heave_phase_deg = c.real("motion.heave_phase_deg");
  m.sinusoid.reduced_frequency = c.real("motion.reduced_frequency");
  m.excitation.signal = c.string("motion.excitation_signal") == "pulses"
                            ? ExcitationSignal::Pulses
                            : ExcitationSignal::Multisine;
  m.excitation.alpha_deg = c.real("motion.excitation_alpha_deg");
  m.excitation.h_over_b = c.real("motion.excitation_h_over_b");
  m.excitation.k_max = c.real("motion.excitation_kmax");
  m.excitation.length = c.real("motion.excitation_length");
  m.excitation.ramp = c.real("motion.excitation_ramp");
  m.excitation.variant = static_cast<int>(c.integer("motion.excitation_variant"));
  if (m.kind == MotionKind::Excitation) {
    try {
      Excitation check(m.excitation);  // the signal's own limits, with the file named
    } catch (const InputError& e) {
      throw InputError(c.source() + ": " + e.what());
    }
  }
  return m;
}

FlutterSearchOptions flutter_search_from_config(const Config& c) {
  FlutterSearchOptions o;
  o.vf_min = c.real("flutter.vf_min");
  o.vf_max = c.real("flutter.vf_max");
  if (!(o.vf_max > o.vf_min))
    throw InputError(c.source() + ": key 'flutter.vf_max': must exceed flutter.vf_min");
  o.n_sweep = static_cast<int>(c.integer("flutter.n_sweep"));
  if (c.has("flutter.vf_sweep")) {
    o.vf_sweep = c.reals("flutter.vf_sweep");
    if (o.vf_sweep.size() < 2)
      throw InputError(c.source() + ": key 'flutter.vf_sweep': give at least two speed indices");
    for (size_t k = 1; k < o.vf_sweep.size(); ++k)
      if (!(o.vf_sweep[k] > o.vf_sweep[k - 1]))
        throw InputError(c.source() + ": key 'flutter.vf_sweep': the speed indices must ascend");
  }
  std::string r = c.string("flutter.refine");
  o.refine = r == "bisection"
                 ? RefineMethod::Bisection
                 : (r == "interpolate" ? RefineMethod::Interpolate : RefineMethod::Secant);
  o.vf_tolerance = c.real("flutter.vf_tolerance");
  o.max_iterations = static_cast<int>(c.integer("flutter.max_iterations"));
  o.min_steps_per_period = static_cast<int>(c.integer("flutter.min_steps_per_period"));
  o.bdf2_correction = c.boolean("flutter.bdf2_correction");
  o.mu = c.real("structure.mu");
  if (c.has("flutter.tau0")) o.analysis.tau0 = c.real("flutter.tau0");
  o.analysis.skip_cycles = static_cast<int>(c.integer("flutter.skip_cycles"));
  return o;
}

TimeDomainSettings time_domain_from_config(const Config& c) {
  TimeDomainSettings t;
  t.steps_per_period = static_cast<int>(c.integer("analytic.steps_per_period"));
  t.periods = c.real("analytic.periods");
  t.start = start_from_config(c);
  t.coupling.max_subiterations = static_cast<int>(c.integer("analytic.max_subiterations"));
  t.coupling.tolerance = c.real("analytic.coupling_tolerance");
  return t;
}

ThinAirfoilKind thin_airfoil_from_config(const Config& c) {
  return c.string("analytic.model") == "quasi_steady" ? ThinAirfoilKind::QuasiSteady
                                                      : ThinAirfoilKind::Wagner;
}

RomOptions rom_options_from_config(const Config& c) {
  RomOptions o;
  auto signal = [&](const char* key) {
    return c.string(key) == "pulses" ? ExcitationSignal::Pulses : ExcitationSignal::Multisine;
  };
  o.signal = signal("rom.signal");
  o.validation_signal = signal("rom.validation_signal");
  o.alpha_deg = c.real("rom.alpha_deg");
  o.h_over_b = c.real("rom.h_over_b");
  o.k_max = c.real("rom.kmax");
  o.length = c.real("rom.length");
  o.validation_length = c.real("rom.validation_length");
  o.steps_per_period = static_cast<int>(c.integer("rom.steps_per_period"));
  o.observer_order = static_cast<int>(c.integer("rom.observer_order"));
  o.max_order = static_cast<int>(c.integer("rom.max_order"));
  o.order = static_cast<int>(c.integer("rom.order"));
  o.order_tolerance = c.real("rom.order_tolerance");
  o.linearity_check = c.boolean("rom.linearity_check");
  o.linearity_factor = c.real("rom.linearity_factor");
  o.band_factor = c.real("rom.band_factor");
  o.n_sweep = static_cast<int>(c.integer("rom.n_sweep"));
  o.vf_min = c.real("rom.vf_min");
  o.vf_max = c.real("rom.vf_max");
  if (!(o.vf_max > o.vf_min))
    throw InputError(c.source() + ": key 'rom.vf_max': must exceed rom.vf_min");
  o.models = c.strings("rom.models");
  o.confirm = c.boolean("rom.confirm");
  o.confirm_margin = c.real("rom.confirm_margin");
  o.max_validation_error = c.real("rom.max_validation_error");
  // The signals' own limits (enough harmonics, pulses inside the record), named by [rom] key.
  for (const auto& [x, key] : {std::pair{o.identification_signal(), "rom.length"},
                               std::pair{o.validation_signal_spec(), "rom.validation_length"}}) {
    try {
      Excitation check(x);
    } catch (const InputError& e) {
      throw InputError(c.source() + ": key '" + key +
                       "' with rom.kmax = " + std::to_string(o.k_max) + ": " + e.what());
    }
  }
  return o;
}

AnalyticAeroModel::Method analytic_method_from_config(const Config& c) {
  return c.string("analytic.method") == "eigenvalues" ? AnalyticAeroModel::Method::Eigenvalues
                                                      : AnalyticAeroModel::Method::TimeDomain;
}

}  // namespace osprey::structure
