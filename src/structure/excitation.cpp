#include "structure/excitation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

#include "core/error.hpp"
#include "structure/state_io.hpp"

namespace osprey::structure {
namespace {

constexpr double kDeg = M_PI / 180.0;

// 1 - cos pulse of unit height on [s0, s0 + w].
double pulse(double s, double s0, double w) {
  if (s <= s0 || s >= s0 + w) return 0.0;
  return 0.5 * (1.0 - std::cos(2.0 * M_PI * (s - s0) / w));
}

// Pulse times (fractions of the record) and signs: heave, pitch, both, pitch.
struct PulseEvent {
  double at, h, alpha;
};
constexpr PulseEvent kPulses[] = {
    {0.05, 1.0, 0.0}, {0.25, 0.0, 1.0}, {0.50, -1.0, 1.0}, {0.75, 0.0, -1.0}};

}  // namespace

const char* excitation_signal_name(ExcitationSignal s) {
  return s == ExcitationSignal::Pulses ? "pulses" : "multisine";
}

Excitation::Excitation(const ExcitationSpec& spec) : spec_(spec) {
  auto bad = [](const std::string& key, const std::string& why) {
    throw InputError("excitation: key 'motion.excitation_" + key + "': " + why);
  };
  if (!(spec.k_max > 0) || !std::isfinite(spec.k_max)) bad("kmax", "must be positive");
  if (!(spec.length > 0) || !std::isfinite(spec.length)) bad("length", "must be positive");
  if (!(spec.alpha_deg >= 0) || !(spec.h_over_b >= 0) || !std::isfinite(spec.alpha_deg) ||
      !std::isfinite(spec.h_over_b))
    bad("alpha_deg", "the amplitudes must be finite and >= 0");
  if (spec.alpha_deg == 0 && spec.h_over_b == 0)
    bad("alpha_deg", "both amplitudes (alpha_deg, h_over_b) are 0: nothing is excited");
  if (spec.variant < 0) bad("variant", "must be >= 0");
  if (spec.signal == ExcitationSignal::Pulses) {
    // The last pulse must end inside the record.
    const double w = 4.0 * M_PI / spec.k_max;
    if (kPulses[3].at * spec.length + w > spec.length)
      bad("length", "pulses of width 4 pi / k_max = " + std::to_string(w) +
                        " semichords need a record of at least 4 widths (" + std::to_string(4 * w) +
                        ")");
    return;
  }
  // Harmonics of the record up to k_max, interleaved between the two DOFs.
  const double dk = 2.0 * M_PI / spec.length;
  const int lines = static_cast<int>(std::floor(spec.k_max / dk + 1e-9));
  if (lines < 4)
    bad("length",
        "a multisine needs at least 4 harmonics of the record below k_max (k_max x "
        "length / (2 pi) = " +
            std::to_string(spec.k_max / dk) + ")");
  const bool heave_odd = spec.variant % 2 == 0;
  for (int j = 1; j <= lines; ++j) ((j % 2 == 1) == heave_odd ? kh_ : ka_).push_back(j * dk);
  // Schroeder's phases phi_j = -pi j (j - 1) / J flatten the envelope of an
  // equal-amplitude multisine; variants >= 2 take reproducible pseudo-random
  // phases (std::mt19937's sequence is fixed by the standard; the mapping to
  // [0, 2 pi) is done here, not by a distribution, whose output is not).
  std::mt19937 gen(static_cast<std::uint32_t>(spec.variant));
  auto phases = [&](size_t n) {
    std::vector<double> p(n);
    for (size_t j = 0; j < n; ++j)
      p[j] = spec.variant < 2 ? -M_PI * static_cast<double>(j * (j + 1)) / static_cast<double>(n)
                              : 2.0 * M_PI * (gen() / 4294967296.0);
    return p;
  };
  ph_h_ = phases(kh_.size());
  ph_a_ = phases(ka_.size());
  ramp_ = spec.ramp > 0 ? std::min(spec.ramp, spec.length) : 0.1 * spec.length;
  // Peak of each unramped sum over the record, sampled at 64 points per period of k_max.
  const int n = static_cast<int>(std::ceil(64.0 * spec.length * spec.k_max / (2.0 * M_PI)));
  double mh = 0.0, ma = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double s = spec.length * i / n;
    mh = std::max(mh, std::abs(multisine(kh_, ph_h_, s)));
    ma = std::max(ma, std::abs(multisine(ka_, ph_a_, s)));
  }
  norm_h_ = mh > 0 ? 1.0 / mh : 0.0;
  norm_a_ = ma > 0 ? 1.0 / ma : 0.0;
}

double Excitation::multisine(const std::vector<double>& k, const std::vector<double>& phase,
                             double s) const {
  double v = 0.0;
  for (size_t j = 0; j < k.size(); ++j) v += std::sin(k[j] * s + phase[j]);
  return v;
}

Eigen::Vector2d Excitation::position(double s) const {
  if (!(s > 0)) return Eigen::Vector2d::Zero();
  const double ah = spec_.h_over_b, aa = spec_.alpha_deg * kDeg;
  if (spec_.signal == ExcitationSignal::Pulses) {
    const double w = 4.0 * M_PI / spec_.k_max;
    Eigen::Vector2d q = Eigen::Vector2d::Zero();
    for (const PulseEvent& e : kPulses) {
      const double p = pulse(s, e.at * spec_.length, w);
      q(0) += e.h * ah * p;
      q(1) += e.alpha * aa * p;
    }
    return q;
  }
  // The ramp starts every line from zero value and zero slope (sin^2).
  const double r = s < ramp_ ? std::pow(std::sin(0.5 * M_PI * s / ramp_), 2) : 1.0;
  return {r * ah * norm_h_ * multisine(kh_, ph_h_, s), r * aa * norm_a_ * multisine(ka_, ph_a_, s)};
}

// ---------------------------------------------------------------- PrescribedExcitation

PrescribedExcitation::PrescribedExcitation(const TypicalSection& section, double vf,
                                           const ExcitationSpec& spec, double dtau)
    : section_(section), signal_(spec), ustar_(section.ustar(vf)), dt_(dtau) {
  if (!(dtau > 0)) throw InputError("excitation: dtau must be positive");
}

long long PrescribedExcitation::steps_for_record() const {
  return static_cast<long long>(std::ceil(signal_.spec().length / (ustar_ * dt_) - 1e-9));
}

Eigen::Vector2d PrescribedExcitation::q(long long n) const {
  return n <= 0 ? Eigen::Vector2d::Zero() : signal_.position(ustar_ * dt_ * static_cast<double>(n));
}

Eigen::Vector2d PrescribedExcitation::qdot(long long n) const {
  return (3.0 * q(n) - 4.0 * q(n - 1) + q(n - 2)) / (2.0 * dt_);
}

SectionMotion PrescribedExcitation::at_step(long long n) const {
  const Eigen::Vector2d p = q(n), v = qdot(n);
  const Eigen::Vector2d a = (3.0 * v - 4.0 * qdot(n - 1) + qdot(n - 2)) / (2.0 * dt_);
  SectionMotion m;
  m.tau = static_cast<double>(n) * dt_;
  m.h_over_b = p(0), m.alpha = p(1);
  m.hdot = v(0), m.alphadot = v(1);
  m.hddot = a(0), m.alphaddot = a(1);
  const Eigen::Vector2d eta = section_.to_modal(p), etadot = section_.to_modal(v);
  m.eta = {eta(0), eta(1)};
  m.etadot = {etadot(0), etadot(1)};
  return m;
}

SectionMotion PrescribedExcitation::begin_step() {
  if (in_step_) throw std::logic_error("PrescribedExcitation::begin_step: step not accepted");
  in_step_ = true;
  return motion();
}

SectionMotion PrescribedExcitation::update(const AeroLoads&) {
  return motion();
}

void PrescribedExcitation::accept() {
  if (!in_step_) throw std::logic_error("PrescribedExcitation::accept outside a step");
  in_step_ = false;
  ++steps_;
}

SectionMotion PrescribedExcitation::motion() const {
  return at_step(steps_ + (in_step_ ? 1 : 0));
}

std::string PrescribedExcitation::checkpoint() const {
  StateWriter w;
  w.put("model", std::string("excitation"));
  w.put("steps", steps_);
  w.put("in_step", static_cast<long long>(in_step_));
  return w.str();
}

void PrescribedExcitation::restore(const std::string& state) {
  StateReader r(state, "prescribed excitation");
  if (r.word("model") != "excitation")
    throw InputError("prescribed excitation: checkpoint of another structural model");
  steps_ = r.integer("steps");
  in_step_ = r.integer("in_step") != 0;
}

}  // namespace osprey::structure
