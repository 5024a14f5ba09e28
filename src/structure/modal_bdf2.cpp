#include "structure/modal_bdf2.hpp"

#include <cmath>
#include <complex>
#include <string>

#include "core/error.hpp"
#include "structure/state_io.hpp"

namespace osprey::structure {

const char* start_method_name(StartMethod s) {
  switch (s) {
    case StartMethod::SteadyState:
      return "steady";
    case StartMethod::BackwardEuler:
      return "backward_euler";
    case StartMethod::Exact:
      return "exact";
  }
  return "?";
}

Bdf2Image bdf2_image(double omega, double dtau) {
  // z = (2 + sqrt(1 + 2x)) / (3 - 2x), x = i omega dtau: the root that tends to 1 as dtau -> 0.
  const std::complex<double> x(0.0, omega * dtau);
  const std::complex<double> z = (2.0 + std::sqrt(1.0 + 2.0 * x)) / (3.0 - 2.0 * x);
  return {std::log(std::abs(z)) / dtau, std::arg(z) / dtau};
}

double bdf2_true_frequency(double observed, double dtau) {
  // arg z rises monotonically from 0 to 3 pi / 4 as omega dtau goes from 0 to infinity.
  const double target = observed * dtau;
  if (!(dtau > 0) || !(target >= 0) || !(target < 2.2))
    throw InputError("bdf2_true_frequency: observed frequency x dtau must lie in [0, 2.2), got " +
                     std::to_string(target));
  double lo = target, hi = target;  // the image lags: omega >= observed
  while (bdf2_image(hi, 1.0).frequency < target) hi *= 2.0, lo = hi / 2.0;
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (bdf2_image(mid, 1.0).frequency < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) / dtau;
}

Bdf2Image bdf2_preimage(double growth_rate, double frequency, double dtau) {
  if (!(dtau > 0) || !std::isfinite(growth_rate) || !(frequency * dtau >= 0) ||
      !(frequency * dtau < 2.2))
    throw InputError(
        "bdf2_preimage: needs dtau > 0, a finite growth rate and frequency x dtau "
        "in [0, 2.2), got growth " +
        std::to_string(growth_rate) + ", frequency x dtau " + std::to_string(frequency * dtau));
  const std::complex<double> zi = std::exp(-std::complex<double>(growth_rate, frequency) * dtau);
  const std::complex<double> s = (3.0 - 4.0 * zi + zi * zi) / (2.0 * dtau);
  return {s.real(), s.imag()};
}

Eigen::Matrix2d oscillator_propagator(double omega, double xi, double t) {
  // A - sI (s = tr A / 2 = -xi omega) squares to d^2 I with d^2 = omega^2 (xi^2 - 1), so
  // exp(A t) = e^{s t} [g0 I + g1 (A - s I)], g0 = cosh(d t), g1 = sinh(d t)/d, which
  // become cos/sin of the damped frequency for xi < 1. Near xi = 1 the series is used.
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -omega * omega, -2.0 * xi * omega;
  double s = -xi * omega;
  double d2 = omega * omega * (xi * xi - 1.0);
  double g0, g1;
  double z = std::abs(d2) * t * t;
  if (z < 1e-8) {
    g0 = 1.0 + d2 * t * t / 2.0 + d2 * d2 * t * t * t * t / 24.0;
    g1 = t * (1.0 + d2 * t * t / 6.0 + d2 * d2 * t * t * t * t / 120.0);
  } else if (d2 < 0) {
    double wd = std::sqrt(-d2);
    g0 = std::cos(wd * t);
    g1 = std::sin(wd * t) / wd;
  } else {
    double d = std::sqrt(d2);
    g0 = std::cosh(d * t);
    g1 = std::sinh(d * t) / d;
  }
  return std::exp(s * t) *
         (g0 * Eigen::Matrix2d::Identity() + g1 * (a - s * Eigen::Matrix2d::Identity()));
}

ModalBdf2::ModalBdf2(const Eigen::Vector2d& omega, const Eigen::Vector2d& xi, double dtau,
                     StartMethod start)
    : omega_(omega), xi_(xi), dt_(dtau), start_(start) {
  if (!(dtau > 0) || !std::isfinite(dtau))
    throw InputError("modal integrator: the time step dtau must be positive and finite");
  initialize(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 0.0);
}

void ModalBdf2::initialize(const Eigen::Vector2d& eta, const Eigen::Vector2d& etadot, double tau0) {
  eta_n_ = eta_ = eta;
  etadot_n_ = etadot_ = etadot;
  tau_ = tau0_ = tau0;
  steps_ = 0;
  in_step_ = false;
  switch (start_) {
    case StartMethod::SteadyState:
      eta_nm1_ = eta;
      etadot_nm1_ = etadot;
      have_prev_ = true;
      break;
    case StartMethod::BackwardEuler:
      eta_nm1_ = eta;
      etadot_nm1_ = etadot;
      have_prev_ = false;
      break;
    case StartMethod::Exact:
      for (int i = 0; i < 2; ++i) {
        Eigen::Vector2d x =
            oscillator_propagator(omega_(i), xi_(i), -dt_) * Eigen::Vector2d(eta(i), etadot(i));
        eta_nm1_(i) = x(0);
        etadot_nm1_(i) = x(1);
      }
      have_prev_ = true;
      break;
  }
}

void ModalBdf2::set_previous(const Eigen::Vector2d& eta_prev, const Eigen::Vector2d& etadot_prev) {
  eta_nm1_ = eta_prev;
  etadot_nm1_ = etadot_prev;
  have_prev_ = true;
}

void ModalBdf2::weights(double& c0, double& c1, double& c2) const {
  if (have_prev_) {
    c0 = 1.5, c1 = 2.0, c2 = 0.5;  // BDF2
  } else {
    c0 = 1.0, c1 = 1.0, c2 = 0.0;  // backward Euler
  }
}

void ModalBdf2::begin_step() {
  if (in_step_) throw std::logic_error("ModalBdf2::begin_step: previous step not accepted");
  eta_ = eta_n_;
  etadot_ = etadot_n_;
  in_step_ = true;
}

Eigen::Matrix2d ModalBdf2::residual(const Eigen::Vector2d& q) const {
  double c0, c1, c2;
  weights(c0, c1, c2);
  Eigen::Matrix2d r;
  for (int i = 0; i < 2; ++i) {
    double w = omega_(i), z = xi_(i);
    r(i, 0) = (c0 * eta_(i) - c1 * eta_n_(i) + c2 * eta_nm1_(i)) / dt_ - etadot_(i);
    r(i, 1) = (c0 * etadot_(i) - c1 * etadot_n_(i) + c2 * etadot_nm1_(i)) / dt_ + w * w * eta_(i) +
              2.0 * z * w * etadot_(i) - q(i);
  }
  return r;
}

void ModalBdf2::solve(const Eigen::Vector2d& q) {
  if (!in_step_) throw std::logic_error("ModalBdf2::solve outside a step");
  double c0, c1, c2;
  weights(c0, c1, c2);
  double c = c0 / dt_;
  for (int i = 0; i < 2; ++i) {
    double w = omega_(i), z = xi_(i);
    // (c I - A) X = f + (c1 X^n - c2 X^{n-1}) / dtau, solved in closed form.
    double r1 = (c1 * eta_n_(i) - c2 * eta_nm1_(i)) / dt_;
    double r2 = (c1 * etadot_n_(i) - c2 * etadot_nm1_(i)) / dt_ + q(i);
    double det = c * (c + 2.0 * z * w) + w * w;
    eta_(i) = ((c + 2.0 * z * w) * r1 + r2) / det;
    etadot_(i) = (c * r2 - w * w * r1) / det;
  }
}

void ModalBdf2::pseudo_step(const Eigen::Vector2d& q, double dtstar) {
  if (!in_step_) throw std::logic_error("ModalBdf2::pseudo_step outside a step");
  if (!(dtstar > 0)) throw InputError("modal integrator: the pseudo time step must be positive");
  double c0, c1, c2;
  weights(c0, c1, c2);
  double cs = c0 / dt_ + 1.0 / dtstar;
  Eigen::Matrix2d r = residual(q);
  for (int i = 0; i < 2; ++i) {
    double w = omega_(i), z = xi_(i);
    double det = cs * (cs + 2.0 * z * w) + w * w;
    double d1 = (-(cs + 2.0 * z * w) * r(i, 0) - r(i, 1)) / det;
    double d2 = (-cs * r(i, 1) + w * w * r(i, 0)) / det;
    eta_(i) += d1;
    etadot_(i) += d2;
  }
}

void ModalBdf2::accept() {
  if (!in_step_) throw std::logic_error("ModalBdf2::accept outside a step");
  eta_nm1_ = eta_n_;
  etadot_nm1_ = etadot_n_;
  eta_n_ = eta_;
  etadot_n_ = etadot_;
  have_prev_ = true;
  in_step_ = false;
  ++steps_;
  // tau0 + steps * dtau rather than repeated addition: sample times do not drift.
  tau_ = tau0_ + static_cast<double>(steps_) * dt_;
}

Eigen::Vector2d ModalBdf2::etaddot(const Eigen::Vector2d& q) const {
  Eigen::Vector2d a;
  for (int i = 0; i < 2; ++i)
    a(i) = q(i) - 2.0 * xi_(i) * omega_(i) * etadot_(i) - omega_(i) * omega_(i) * eta_(i);
  return a;
}

void ModalBdf2::write(StateWriter& w, const std::string& p) const {
  w.put(p + "dtau", dt_);
  w.put(p + "tau0", tau0_);
  w.put(p + "tau", tau_);
  w.put(p + "steps", steps_);
  w.put(p + "have_prev", static_cast<long long>(have_prev_));
  w.put(p + "in_step", static_cast<long long>(in_step_));
  for (int i = 0; i < 2; ++i) {
    std::string m = p + "mode" + std::to_string(i + 1) + ".";
    w.put(m + "eta_n", eta_n_(i));
    w.put(m + "etadot_n", etadot_n_(i));
    w.put(m + "eta_nm1", eta_nm1_(i));
    w.put(m + "etadot_nm1", etadot_nm1_(i));
    w.put(m + "eta", eta_(i));
    w.put(m + "etadot", etadot_(i));
  }
}

void ModalBdf2::read(StateReader& r, const std::string& p) {
  double dt = r.real(p + "dtau");
  if (dt != dt_) throw InputError("modal integrator: checkpoint was written with a different dtau");
  tau0_ = r.real(p + "tau0");
  tau_ = r.real(p + "tau");
  steps_ = r.integer(p + "steps");
  have_prev_ = r.integer(p + "have_prev") != 0;
  in_step_ = r.integer(p + "in_step") != 0;
  for (int i = 0; i < 2; ++i) {
    std::string m = p + "mode" + std::to_string(i + 1) + ".";
    eta_n_(i) = r.real(m + "eta_n");
    etadot_n_(i) = r.real(m + "etadot_n");
    eta_nm1_(i) = r.real(m + "eta_nm1");
    etadot_nm1_(i) = r.real(m + "etadot_nm1");
    eta_(i) = r.real(m + "eta");
    etadot_(i) = r.real(m + "etadot");
  }
}

}  // namespace osprey::structure
