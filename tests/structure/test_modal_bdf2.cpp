// Modal BDF2 integrator: order of accuracy of amplitude and phase in free
// vibration, decay rate of damped vibration, the residual form used in strong
// coupling, equivalence with the seed's decoupled z-form (2.15)-(2.21), and
// bit-identical checkpoint/restore.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>

#include "core/error.hpp"
#include "structure/modal_bdf2.hpp"
#include "structure/response_analysis.hpp"
#include "structure/state_io.hpp"

using namespace osprey::structure;

namespace {

double wrap(double x) {
  return std::remainder(x, 2.0 * M_PI);
}

struct FreeError {
  double amplitude, phase, state;  // |A - 1|, phase error, max-norm error of (eta, eta'/w)
};

// Undamped mode eta'' + w^2 eta = 0, eta(0) = 1, eta'(0) = 0, integrated over `periods`.
FreeError free_vibration_error(double w, int steps_per_period, int periods, StartMethod start) {
  double dt = 2.0 * M_PI / (w * steps_per_period);
  ModalBdf2 in({w, 2.0 * w}, {0.0, 0.0}, dt, start);
  in.initialize({1.0, 0.0}, {0.0, 0.0});
  long long n = static_cast<long long>(steps_per_period) * periods;
  for (long long k = 0; k < n; ++k) {
    in.begin_step();
    in.solve({0.0, 0.0});
    in.accept();
  }
  double e = in.eta()(0), ed = in.etadot()(0), t = in.tau();
  double amp = std::sqrt(e * e + ed * ed / (w * w));
  double phase = std::atan2(-ed / w, e);  // exact: w t
  double state = std::max(std::abs(e - std::cos(w * t)), std::abs(ed / w + std::sin(w * t)));
  return {std::abs(amp - 1.0), wrap(phase - w * t), state};
}

}  // namespace

TEST(ModalBdf2, FreeVibrationConvergesAtOrderTwo) {
  const double w = 0.7134;  // Isogai mode 1
  const int periods = 10;
  for (StartMethod start : {StartMethod::BackwardEuler, StartMethod::Exact}) {
    FreeError e1 = free_vibration_error(w, 80, periods, start);
    FreeError e2 = free_vibration_error(w, 160, periods, start);
    FreeError e3 = free_vibration_error(w, 320, periods, start);
    double p_phase = std::log2(std::abs(e2.phase) / std::abs(e3.phase));
    double p_amp = std::log2(e2.amplitude / e3.amplitude);
    double p_state = std::log2(e2.state / e3.state);
    std::printf(
        "start %-14s phase error %.3e %.3e %.3e order %.3f | amplitude error %.3e %.3e %.3e "
        "order %.3f | state error order %.3f\n",
        start_method_name(start), e1.phase, e2.phase, e3.phase, p_phase, e1.amplitude, e2.amplitude,
        e3.amplitude, p_amp, p_state);
    EXPECT_NEAR(p_phase, 2.0, 0.05);
    EXPECT_NEAR(p_state, 2.0, 0.05);
    // BDF2's own amplitude error is one order higher for an undamped mode: the principal
    // root has Re(mu) = -(w dt)^4 / 4 per step. A backward-Euler start adds an O(dt^2)
    // loss that takes over on fine grids; either way the amplitude converges at >= 2.
    EXPECT_GT(p_amp, 1.95);
    const double dt = 2.0 * M_PI / (w * 320);
    const double steps = 320.0 * periods;
    if (start == StartMethod::Exact) {
      EXPECT_NEAR(e3.amplitude / (steps * std::pow(w * dt, 4) / 4.0), 1.0, 0.02);
    }
    // Leading phase error of BDF2: omega_h = omega (1 - (omega dt)^2 / 3), so the phase
    // lags by omega^3 dt^2 T / 3.
    double predicted = -std::pow(w, 3) * dt * dt * (periods * 2.0 * M_PI / w) / 3.0;
    EXPECT_NEAR(e3.phase / predicted, 1.0, 0.02);
  }
}

TEST(ModalBdf2, DampedVibrationMatchesExactDecayRate) {
  const double w = 1.0, xi = 0.05, sigma = -xi * w;
  // BDF2 maps lambda dt to the principal root mu with lambda dt = mu - mu^3/3 + mu^4/4 + ...,
  // so lambda_h = lambda + lambda^3 dt^2 / 3 - lambda^4 dt^3 / 4 + O(dt^4).
  std::complex<double> lam(-xi * w, w * std::sqrt(1 - xi * xi));
  std::vector<double> errs;
  for (int spp : {200, 400, 800}) {
    double dt = 2.0 * M_PI / (w * spp);
    ModalBdf2 in({w, 3.0}, {xi, 0.0}, dt, StartMethod::Exact);
    in.initialize({1.0, 0.0}, {0.0, 0.0});
    std::vector<double> t{0.0}, y{1.0};
    for (int s = 0; s < 12 * spp; ++s) {
      in.begin_step();
      in.solve({0.0, 0.0});
      in.accept();
      t.push_back(in.tau());
      y.push_back(in.eta()(0));
    }
    GrowthFit f = fit_growth(half_cycle_peaks(t, y), 0.0, 0.0);
    ASSERT_TRUE(f.ok);
    double predicted = std::real(lam * lam * lam) * dt * dt / 3.0 -
                       std::real(lam * lam * lam * lam) * dt * dt * dt / 4.0;
    errs.push_back(f.growth_rate - sigma);
    std::printf("steps/period %d: decay rate %.10f exact %.10f error %.3e predicted %.3e\n", spp,
                f.growth_rate, sigma, f.growth_rate - sigma, predicted);
    EXPECT_NEAR(f.growth_rate - sigma, predicted, 0.03 * std::abs(predicted));
  }
  EXPECT_NEAR(std::log2(errs[1] / errs[2]), 2.0, 0.1);
  EXPECT_LT(std::abs(errs[2] / sigma), 1e-4);
}

TEST(ModalBdf2, SolveZeroesTheResidualAndPseudoTimeConvergesToIt) {
  ModalBdf2 a({0.7134, 5.3377}, {0.02, 0.1}, 0.05, StartMethod::SteadyState);
  a.initialize({0.1, -0.02}, {0.03, 0.4});
  ModalBdf2 b = a;
  Eigen::Vector2d q(0.3, -1.2);
  a.begin_step();
  a.solve(q);
  EXPECT_LT(a.residual(q).cwiseAbs().maxCoeff(), 1e-13);
  b.begin_step();
  for (int it = 0; it < 60; ++it) b.pseudo_step(q, 0.5);
  EXPECT_LT((b.eta() - a.eta()).norm(), 1e-13);
  EXPECT_LT((b.etadot() - a.etadot()).norm(), 1e-12);
  // A huge pseudo step is the direct solve.
  ModalBdf2 c = a;
  c.accept();
  ModalBdf2 d = c;
  c.begin_step();
  c.solve(q);
  d.begin_step();
  d.pseudo_step(q, 1e30);
  EXPECT_LT((c.eta() - d.eta()).norm(), 1e-13);
}

TEST(ModalBdf2, PropagatorIsTheExactFreeMotion) {
  for (double xi : {0.0, 0.1, 1.0, 2.0}) {
    double w = 1.7, t = 0.83;
    Eigen::Matrix2d e = oscillator_propagator(w, xi, t);
    // Reference: eta(t) for eta(0) = 1, eta'(0) = 0 by the textbook formulas.
    double ref;
    if (xi < 1) {
      double wd = w * std::sqrt(1 - xi * xi);
      ref = std::exp(-xi * w * t) * (std::cos(wd * t) + xi * w / wd * std::sin(wd * t));
    } else if (xi == 1) {
      ref = std::exp(-w * t) * (1 + w * t);
    } else {
      double r1 = w * (-xi + std::sqrt(xi * xi - 1)), r2 = w * (-xi - std::sqrt(xi * xi - 1));
      ref = (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r2 - r1);
    }
    EXPECT_NEAR(e(0, 0), ref, 1e-13) << "xi " << xi;
    // exp(A t) exp(-A t) = I.
    EXPECT_LT((e * oscillator_propagator(w, xi, -t) - Eigen::Matrix2d::Identity()).norm(), 1e-12);
  }
}

// The seed diagonalises A_i with P_i (2.16) and applies BDF2 to each component of Z.
// Being a linear change of variables, that gives the same X = P Z as the real solve,
// for xi < 1 (complex P) and xi > 1 (real P) alike.
TEST(ModalBdf2, RealFormEqualsTheSeedDecoupledZForm) {
  using cd = std::complex<double>;
  for (double xi : {0.1, 1.5}) {
    const double w = 2.3, dt = 0.04;
    cd s = std::sqrt(cd(xi * xi - 1.0, 0.0));
    cd lam[2] = {w * (-xi + s), w * (-xi - s)};
    // (2.16): columns (1/lambda, 1) written as in the seed.
    Eigen::Matrix2cd P;
    P << (-xi - s) / w, (-xi + s) / w, 1.0, 1.0;
    Eigen::Matrix2cd Pinv = P.inverse();
    Eigen::Matrix2d A;
    A << 0, 1, -w * w, -2 * xi * w;
    Eigen::Matrix2cd D = Pinv * A.cast<cd>() * P;
    EXPECT_LT(std::abs(D(0, 0) - lam[0]) + std::abs(D(1, 1) - lam[1]) + std::abs(D(0, 1)), 1e-12);

    ModalBdf2 in({w, 1.0}, {xi, 0.0}, dt, StartMethod::SteadyState);
    Eigen::Vector2d x0(0.2, -0.1);
    in.initialize({x0(0), 0.0}, {x0(1), 0.0});
    Eigen::Vector2cd z = Pinv * x0.cast<cd>(), zm1 = z;
    for (int n = 1; n <= 50; ++n) {
      double q = std::sin(0.3 * n * dt);
      in.begin_step();
      in.solve({q, 0.0});
      in.accept();
      Eigen::Vector2cd g = Pinv * Eigen::Vector2cd(0.0, q);
      Eigen::Vector2cd zn;
      for (int k = 0; k < 2; ++k)
        zn(k) = (g(k) + (4.0 * z(k) - zm1(k)) / (2.0 * dt)) / (1.5 / dt - lam[k]);
      zm1 = z;
      z = zn;
      Eigen::Vector2cd x = P * z;
      EXPECT_NEAR(x(0).real(), in.eta()(0), 1e-13) << "xi " << xi << " step " << n;
      EXPECT_NEAR(x(1).real(), in.etadot()(0), 1e-13);
      EXPECT_NEAR(x(0).imag(), 0.0, 1e-13);
    }
  }
}

TEST(ModalBdf2, CheckpointRestoreIsBitIdentical) {
  auto forcing = [](double t) {
    return Eigen::Vector2d(std::sin(1.3 * t), 0.2 * std::cos(0.4 * t));
  };
  ModalBdf2 a({0.7134, 5.3377}, {0.01, 0.03}, 0.0173, StartMethod::BackwardEuler);
  a.initialize({0.01, -0.002}, {0.0, 0.05});
  for (int k = 0; k < 37; ++k) {
    a.begin_step();
    a.solve(forcing(a.tau() + a.dtau()));
    a.accept();
  }
  // Mid-step checkpoint (inside a sub-iteration) as well.
  a.begin_step();
  a.solve(forcing(a.tau() + a.dtau()) * 0.9);
  StateWriter w;
  a.write(w, "s.");
  ModalBdf2 b({0.7134, 5.3377}, {0.01, 0.03}, 0.0173, StartMethod::BackwardEuler);
  StateReader r(w.str(), "test");
  b.read(r, "s.");
  for (ModalBdf2* m : {&a, &b}) {
    m->solve(forcing(m->tau() + m->dtau()));
    m->accept();
    for (int k = 0; k < 200; ++k) {
      m->begin_step();
      m->solve(forcing(m->tau() + m->dtau()));
      m->accept();
    }
  }
  EXPECT_EQ(a.tau(), b.tau());
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(a.eta()(i), b.eta()(i));  // exact equality: bit-identical continuation
    EXPECT_EQ(a.etadot()(i), b.etadot()(i));
  }
}

TEST(StateIo, HexFloatsRoundTripExactly) {
  StateWriter w;
  const double vals[] = {M_PI, -1e-310, 1.0 / 3.0, 6.02214076e23, 0.0, -0.0};
  for (double v : vals) w.put("v", v);
  StateReader r(w.str(), "test");
  for (double v : vals) {
    double back = r.real("v");
    EXPECT_EQ(std::memcmp(&v, &back, sizeof v), 0);
  }
  EXPECT_THROW(r.real("v"), osprey::InputError);
  StateReader r2(w.str(), "test");
  EXPECT_THROW(r2.real("other"), osprey::InputError);
}

// bdf2_image is what the integrator does: with xi = 0 the BDF2 step is a
// rational function of A, so the component eta - i eta'/omega along A's
// eigenvector for +i omega is multiplied by exactly z each step once the
// spurious root (|z| ~ 1/3) has died out.
TEST(Bdf2Image, IsTheIntegratorsGrowthAndFrequencyPerStep) {
  for (int steps : {6, 10, 32, 128}) {
    const double w = 1.7, dt = 2.0 * M_PI / (w * steps);
    ModalBdf2 in({w, 2.0 * w}, {0.0, 0.0}, dt, StartMethod::Exact);
    in.initialize({1.0, 0.0}, {0.0, 0.0});
    std::complex<double> q_prev;
    for (int k = 0; k < 400; ++k) {
      q_prev = {in.eta()(0), -in.etadot()(0) / w};
      in.begin_step();
      in.solve({0.0, 0.0});
      in.accept();
    }
    const std::complex<double> z = std::complex<double>(in.eta()(0), -in.etadot()(0) / w) / q_prev;
    const Bdf2Image img = bdf2_image(w, dt);
    EXPECT_NEAR(std::log(std::abs(z)) / dt, img.growth_rate, 1e-11 * w) << steps;
    EXPECT_NEAR(std::arg(z) / dt, img.frequency, 1e-11 * w) << steps;
    EXPECT_LT(img.growth_rate, 0.0);
    EXPECT_LT(img.frequency, w);
    EXPECT_NEAR(bdf2_true_frequency(img.frequency, dt), w, 1e-12 * w) << steps;
  }
  // Small steps: the leading error terms, damping -omega^4 dt^3 / 4 and the lag
  // omega (1 - (omega dt)^2 / 3), to O((omega dt)^2) relative.
  const double w = 2.0, dt = 0.005;
  const Bdf2Image img = bdf2_image(w, dt);
  const double th = w * dt;
  EXPECT_NEAR(img.growth_rate / (-std::pow(w, 4) * std::pow(dt, 3) / 4.0), 1.0, 5 * th * th);
  EXPECT_NEAR((w - img.frequency) / (w * th * th / 3.0), 1.0, 5 * th * th);
  EXPECT_THROW(bdf2_true_frequency(3.0, 1.0), osprey::InputError);
}

// bdf2_preimage undoes the map: for a damped mode (xi = 0.05) marched by the
// integrator, the per-step factor z of the component along the eigenvector of
// lambda = -xi omega + i omega sqrt(1 - xi^2) gives back lambda itself, however
// coarse the step, while ln z / dt carries BDF2's damping and lag.
TEST(Bdf2Preimage, RecoversTheEigenvalueFromTheMarchedFactor) {
  const double w = 1.7, xi = 0.05;
  const std::complex<double> lam(-xi * w, w * std::sqrt(1.0 - xi * xi));
  for (int steps : {6, 10, 32, 128}) {
    const double dt = 2.0 * M_PI / (w * steps);
    ModalBdf2 in({w, 2.0 * w}, {xi, 0.0}, dt, StartMethod::Exact);
    in.initialize({1.0, 0.0}, {0.0, 0.0});
    // X = c v + conj(c) conj(v), v = (1, lambda):
    // c = (eta' - conj(lambda) eta) / (lambda - conj(lambda)).
    auto component = [&] {
      return (in.etadot()(0) - std::conj(lam) * in.eta()(0)) / (lam - std::conj(lam));
    };
    std::complex<double> c_prev;
    for (int k = 0; k < 200; ++k) {
      c_prev = component();
      in.begin_step();
      in.solve({0.0, 0.0});
      in.accept();
    }
    const std::complex<double> z = component() / c_prev;
    const double g = std::log(std::abs(z)) / dt, f = std::arg(z) / dt;
    const Bdf2Image s = bdf2_preimage(g, f, dt);
    EXPECT_NEAR(s.growth_rate, lam.real(), 1e-10 * w) << steps;
    EXPECT_NEAR(s.frequency, lam.imag(), 1e-10 * w) << steps;
    if (steps <= 10) {
      EXPECT_GT(std::abs(g - lam.real()), 0.01 * w) << steps;  // what it removes
    }
  }
  // The undamped image maps back to (0, omega).
  const double w2 = 3.0, dt2 = 0.2;
  const Bdf2Image img = bdf2_image(w2, dt2);
  const Bdf2Image back = bdf2_preimage(img.growth_rate, img.frequency, dt2);
  EXPECT_NEAR(back.growth_rate, 0.0, 1e-12 * w2);
  EXPECT_NEAR(back.frequency, w2, 1e-12 * w2);
  EXPECT_THROW(bdf2_preimage(0.0, 3.0, 1.0), osprey::InputError);
}
