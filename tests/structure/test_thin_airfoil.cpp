// Analytic thin-airfoil aerodynamics: steady limit, Wagner indicial response
// (R. T. Jones' approximation) integrated at second order, a published flutter
// speed from the same model, and the identity of the coupled time-domain step
// with BDF2 on the monolithic state-space system the eigenvalue analysis uses.
#include <gtest/gtest.h>

#include <cmath>

#include "structure/analytic_run.hpp"
#include "structure/thin_airfoil.hpp"

using namespace osprey::structure;

TEST(ThinAirfoil, SteadyLiftAndMomentAboutTheElasticAxis) {
  SectionMotion m;
  m.alpha = 0.1;
  for (double a : {-2.0, -0.5, 0.3}) {
    AeroLoads l = thin_airfoil_coefficients(a, 5.0, m, three_quarter_downwash(a, 5.0, m));
    EXPECT_NEAR(l.cl, 2 * M_PI * 0.1, 1e-15);
    // Lift at the quarter chord, (a + 1/2) b ahead of the EA: C_m = C_l (a + 1/2) / 2 (c = 2b).
    EXPECT_NEAR(l.cm_ea, l.cl * (a + 0.5) / 2, 1e-15);
  }
}

TEST(ThinAirfoil, WagnerIndicialLiftAtSecondOrder) {
  // Step in alpha at tau = 0, held: C_l(s) = 2 pi alpha phi(s) for s > 0 (no
  // non-circulatory part once alpha' = 0), phi = 1 - A1 e^{-b1 s} - A2 e^{-b2 s}.
  const double a = -0.5, us = 4.0, alpha = 0.01, s_end = 12.0;
  WagnerApproximation wg;
  auto phi = [&](double s) {
    return 1 - wg.A1 * std::exp(-wg.b1 * s) - wg.A2 * std::exp(-wg.b2 * s);
  };
  double err[3];
  int k = 0;
  for (int n : {100, 200, 400}) {
    double dtau = s_end / us / n;
    ThinAirfoilAero aero(ThinAirfoilKind::Wagner, a, us, dtau, StartMethod::SteadyState);
    SectionMotion m;
    m.alpha = alpha;
    AeroLoads l0 = aero.initialize(m);
    EXPECT_NEAR(l0.cl, 2 * M_PI * alpha * 0.5,
                1e-15);  // phi(0) = 1/2: half the steady lift at once
    AeroLoads l;
    for (int i = 0; i < n; ++i) {
      aero.begin_step();
      l = aero.evaluate(m);
      aero.accept();
    }
    err[k++] = l.cl / (2 * M_PI * alpha) - phi(s_end);
  }
  std::printf("Wagner indicial lift error at s = 12: %.3e %.3e %.3e\n", err[0], err[1], err[2]);
  EXPECT_NEAR(std::log2(err[1] / err[2]), 2.0, 0.15);
  EXPECT_LT(std::abs(err[2]), 1e-4);
}

namespace {
double max_growth(const TypicalSection& s, double vf) {
  double g = -1e300;
  for (auto& l : aeroelastic_eigenvalues(s, ThinAirfoilKind::Wagner, vf)) g = std::max(g, l.real());
  return g;
}
}  // namespace

// Lee, Price & Wong (1999, Prog. Aerosp. Sci. 35, §2) use the same Wagner/Jones model for
// the section a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_xi/omega_alpha = 0.2,
// mu = 100 and quote the linear flutter speed U* = U/(b omega_alpha) = 6.2851.
TEST(ThinAirfoil, PublishedLinearFlutterSpeedOfLeePriceWong) {
  SectionParams p;
  p.a = -0.5, p.x_alpha = 0.25, p.r_alpha2 = 0.25, p.omega_ratio = 0.2, p.mu = 100.0;
  TypicalSection s(p);
  double lo = 0.5, hi = 0.7;
  ASSERT_LT(max_growth(s, lo), 0.0);
  ASSERT_GT(max_growth(s, hi), 0.0);
  for (int i = 0; i < 60; ++i) {
    double m = 0.5 * (lo + hi);
    (max_growth(s, m) > 0 ? hi : lo) = m;
  }
  double ustar = 0.5 * (lo + hi) * std::sqrt(p.mu);
  std::printf("Lee-Price-Wong section: U*_F = %.6f (published 6.2851)\n", ustar);
  EXPECT_NEAR(ustar, 6.2851, 0.5e-4 + 1e-6);
}

TEST(ThinAirfoil, CoupledStepIsBdf2OnTheMonolithicSystem) {
  TypicalSection s(isogai_case_a());
  const double vf = 1.8, dtau = 0.03;
  const int n = 400;
  // Start from rest with a heave offset (zero downwash: BDF2 from a steady history
  // everywhere) and from a pitch offset (an impulsive start: backward Euler first).
  struct Case {
    InitialState init;
    StartMethod start;
  };
  for (Case c : {Case{{0.01, 0.0, 0.0, 0.0}, StartMethod::SteadyState},
                 Case{{0.01, 1.0, 0.0, 0.0}, StartMethod::BackwardEuler}}) {
    for (ThinAirfoilKind kind : {ThinAirfoilKind::Wagner, ThinAirfoilKind::QuasiSteady}) {
      MotionSpec m{MotionKind::Free, c.init, {}, {}, {}};
      CouplingOptions co;
      co.tolerance = 1e-15;
      co.max_subiterations = 60;
      AnalyticCoupledRun run(s, vf, m, kind, dtau, c.start, co);
      run.run(n);

      Eigen::MatrixXd A = aeroelastic_state_matrix(s, kind, vf);
      const int d = static_cast<int>(A.rows());
      Eigen::VectorXd x = Eigen::VectorXd::Zero(d);
      x(0) = c.init.h_over_b, x(1) = c.init.alpha_deg * M_PI / 180.0;
      Eigen::MatrixXd I = Eigen::MatrixXd::Identity(d, d);
      Eigen::VectorXd xm1 = x;
      if (c.start == StartMethod::BackwardEuler) {
        xm1 = x;
        x = (I / dtau - A).partialPivLu().solve(x / dtau);
      }
      Eigen::PartialPivLU<Eigen::MatrixXd> lu(1.5 / dtau * I - A);
      for (int k = (c.start == StartMethod::BackwardEuler ? 1 : 0); k < n; ++k) {
        Eigen::VectorXd xn = lu.solve((4.0 * x - xm1) / (2.0 * dtau));
        xm1 = x;
        x = xn;
      }
      SectionMotion r = run.motion();
      double scale = x.head(4).cwiseAbs().maxCoeff();
      std::string what =
          std::string(thin_airfoil_kind_name(kind)) + " " + start_method_name(c.start);
      EXPECT_NEAR(r.h_over_b, x(0), 1e-11 * scale) << what;
      EXPECT_NEAR(r.alpha, x(1), 1e-11 * scale) << what;
      EXPECT_NEAR(r.hdot, x(2), 1e-11 * scale) << what;
      EXPECT_NEAR(r.alphadot, x(3), 1e-11 * scale) << what;
    }
  }
}
