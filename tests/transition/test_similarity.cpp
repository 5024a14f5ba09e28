// Similarity solutions of the integral boundary layer: the laminar flat plate
// (Blasius), the stagnation point (Hiemenz) and the flat-plate transition
// Reynolds number for N_crit = 9, for both closure sets.
//
// The discrete scheme keeps a similarity solution at any station spacing: H
// exactly, theta to O(dln(xi)^2) (only the mid-interval C_f of the momentum
// equation, evaluated at mean theta and Re_theta, departs from it: 0.02 % at the
// spacing below). The marched values are the closure's own asymptotic values,
// compared with the exact solutions:
//            Blasius H   theta sqrt(Re_x)/x   Re_theta C_f  | Hiemenz H   theta sqrt(a/nu) Re_theta
//            C_f
//   exact     2.5911        0.6641               0.4410     |   2.2162       0.2923          0.7206
//   XFOIL     2.5681        0.6660               0.4435     |   2.2295       0.2912          0.7175
//   DG87      2.5904        0.6641               0.4411     |   2.2401       0.2904          0.7149
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "transition/amplification.hpp"
#include "transition/boundary_layer.hpp"
#include "transition/closure.hpp"

namespace tr = osprey::transition;

namespace {

constexpr double kBlasiusH = 2.5911, kBlasiusTheta = 0.6641, kBlasiusRcf = 0.4410;
constexpr double kHiemenzH = 2.2162, kHiemenzTheta = 0.2923, kHiemenzRcf = 0.7206;

// Root of f on [a, b] by bisection.
template <class F>
double bisect(F f, double a, double b) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((f(a) > 0) == (f(m) > 0) ? a : b) = m;
  }
  return 0.5 * (a + b);
}

// The closure's flat-plate similarity: 𝒟 = C_f / 2 (KE equation at constant H).
double flat_plate_h(tr::ClosureModel m) {
  return bisect(
      [m](double h) { return tr::di_laminar(h, 1.0, m) - 0.5 * tr::cf_laminar(h, 1.0, m); }, 2.2,
      3.5);
}

tr::SideProblem flat_plate(double re, int n, double x0, double x1) {
  tr::SideProblem p;
  p.fs.mach = 0.0;
  p.fs.reynolds = re;
  for (int i = 0; i < n; ++i) {
    p.xi.push_back(x0 * std::pow(x1 / x0, static_cast<double>(i) / (n - 1)));
    p.ue.push_back(1.0);
  }
  return p;
}

struct Named {
  tr::ClosureModel closure;
  tr::EnvelopeModel envelope;
  const char* name;
};
const Named kModels[] = {
    {tr::ClosureModel::Xfoil699, tr::EnvelopeModel::Xfoil699, "XFOIL"},
    {tr::ClosureModel::DrelaGiles1987, tr::EnvelopeModel::DrelaGiles1987, "DG87"}};

}  // namespace

TEST(Similarity, LaminarFlatPlateAgainstBlasius) {
  const double re = 1e6;
  for (const Named& md : kModels) {
    tr::BoundaryLayerModel m;
    m.closure = md.closure;
    m.envelope = md.envelope;
    m.similarity_m = 0.0;  // flat plate from its leading edge
    m.n_crit = 1e6;        // stay laminar
    const tr::SideSolution s = tr::march_side(flat_plate(re, 60, 1e-3, 1.0), m);
    const double h_own = flat_plate_h(md.closure);
    const double rcf_own = tr::cf_laminar(h_own, 1.0, md.closure);
    for (const tr::BlStation& st : s.stations) {
      const double rex = re * st.xi;
      EXPECT_NEAR(st.h, h_own, 1e-7);
      EXPECT_NEAR(st.theta * std::sqrt(rex) / st.xi / std::sqrt(rcf_own), 1.0,
                  3e-4);  // theta ~ sqrt(x)
      EXPECT_NEAR(st.re_theta * st.cf / rcf_own, 1.0, 3e-4);
      EXPECT_TRUE(st.converged);
    }
    const tr::BlStation& e = s.stations.back();
    const double th = e.theta * std::sqrt(re * e.xi) / e.xi;
    std::printf("%-5s flat plate: H %.4f  theta sqrt(Re_x)/x %.4f  Re_theta Cf %.4f  H* %.4f\n",
                md.name, e.h, th, e.re_theta * e.cf, e.hstar);
    EXPECT_NEAR(e.h / kBlasiusH, 1.0, 0.01);
    EXPECT_NEAR(th / kBlasiusTheta, 1.0, 0.01);
    EXPECT_NEAR(e.re_theta * e.cf / kBlasiusRcf, 1.0, 0.01);
  }
  // The published closure is exact to 0.1 % at Blasius (it was fitted there).
  EXPECT_NEAR(flat_plate_h(tr::ClosureModel::DrelaGiles1987) / kBlasiusH, 1.0, 1e-3);
}

TEST(Similarity, HiemenzStagnationStart) {
  const double re = 1e6, a = 1.0;  // U_e = a xi
  for (const Named& md : kModels) {
    tr::BoundaryLayerModel m;
    m.closure = md.closure;
    m.n_crit = 1e6;
    tr::SideProblem p;
    p.fs.mach = 0.0;
    p.fs.reynolds = re;
    for (int i = 1; i <= 20; ++i) {
      p.xi.push_back(1e-3 * i);
      p.ue.push_back(a * 1e-3 * i);
    }
    const tr::SideSolution s = tr::march_side(p, m);
    const double th = s.stations[0].theta * std::sqrt(a * re);  // theta sqrt(a/nu)
    const double rcf = s.stations[0].re_theta * s.stations[0].cf;
    std::printf("%-5s Hiemenz: H %.4f  theta sqrt(a/nu) %.4f  Re_theta Cf %.4f\n", md.name,
                s.stations[0].h, th, rcf);
    // U_e ~ xi keeps theta and H constant along the march.
    for (const tr::BlStation& st : s.stations) {
      EXPECT_NEAR(st.h, s.stations[0].h, 1e-7);
      EXPECT_NEAR(st.theta / s.stations[0].theta, 1.0, 1e-7);
    }
    const double tol = md.closure == tr::ClosureModel::Xfoil699 ? 0.01 : 0.015;
    EXPECT_NEAR(s.stations[0].h / kHiemenzH, 1.0, tol);
    EXPECT_NEAR(th / kHiemenzTheta, 1.0, tol);
    EXPECT_NEAR(rcf / kHiemenzRcf, 1.0, tol);
  }
}

// Transition Reynolds number on a flat plate for N_crit = 9, compared with the
// quadrature of the envelope along the similarity solution:
//   N(Re_theta) = (dN/dRe_theta) F(H) / (c/2) int R(Re_theta) dRe_theta,
// with c = Re_theta C_f, since theta dRe_theta/dxi = c/2 and the envelope's own
// conversion factor is F(H); Re_x = Re_theta^2 / c. (XFOIL ~4.0e6, DG87 ~2.9e6:
// the XFOIL closure's flat-plate H of 2.568 raises Re_theta0 from 285 to 348.)
TEST(Similarity, FlatPlateTransitionReynoldsNumber) {
  const double re = 1e6;
  for (const Named& md : kModels) {
    tr::BoundaryLayerModel m;
    m.closure = md.closure;
    m.envelope = md.envelope;
    m.similarity_m = 0.0;
    m.n_crit = 9.0;
    const tr::SideSolution s = tr::march_side(flat_plate(re, 1500, 1e-4, 10.0), m);
    ASSERT_EQ(s.kind, tr::TransitionKind::Free);
    const double rex_tr = re * s.xi_tr;
    // Quadrature estimate.
    const double h = flat_plate_h(md.closure);
    const double c = tr::cf_laminar(h, 1.0, md.closure);
    const double re0 = tr::onset_re_theta(h, md.envelope);
    const double k =
        tr::dn_dre_theta(h, md.envelope) * tr::theta_dre_theta_dxi(h, md.envelope) / (0.5 * c);
    double n = 0.0, ret = re0 * 0.8;
    const double d = 0.05;
    while (n < 9.0) {
      n += k * d * tr::station_growth(h, ret + 0.5 * d, 1.0, md.envelope).rate /
           tr::station_growth(h, ret + 0.5 * d, 1.0, md.envelope).ungated;
      ret += d;
    }
    const double rex_q = ret * ret / c;
    std::printf("%-5s flat plate N_crit 9: Re_x,tr %.4g (quadrature %.4g), Re_theta,tr %.1f\n",
                md.name, rex_tr, rex_q, s.re_theta_tr);
    EXPECT_NEAR(rex_tr / rex_q, 1.0, 0.01);
    EXPECT_GT(rex_tr, 2.5e6);
    EXPECT_LT(rex_tr, 4.5e6);
  }
}

// Sturdza's variant along a whole march: identical to DG87 at T_w = T_e (to the
// last bit), and a heated (here adiabatic, M_e = 0.5) wall moves transition
// downstream.
TEST(Similarity, SturdzaTransitionOnAFlatPlate) {
  const double re = 1e6;
  tr::SideProblem p = flat_plate(re, 800, 1e-4, 10.0);
  p.fs.mach = 0.5;
  tr::BoundaryLayerModel m;
  m.closure = tr::ClosureModel::DrelaGiles1987;
  m.envelope = tr::EnvelopeModel::DrelaGiles1987;
  m.similarity_m = 0.0;
  const tr::SideSolution d = tr::march_side(p, m);
  m.envelope = tr::EnvelopeModel::Sturdza;
  m.tw_te = 1.0;
  const tr::SideSolution s1 = tr::march_side(p, m);
  EXPECT_EQ(s1.xi_tr, d.xi_tr);
  for (std::size_t i = 0; i < d.stations.size(); ++i) {
    EXPECT_EQ(s1.stations[i].n, d.stations[i].n);
    EXPECT_EQ(s1.stations[i].theta, d.stations[i].theta);
  }
  m.tw_te = 0.0;  // adiabatic wall: T_aw/T_e = 1 + r (gamma-1)/2 M_e^2 = 1.042
  const tr::SideSolution sa = tr::march_side(p, m);
  EXPECT_NEAR(sa.stations[0].tw_te, 1.0 + std::sqrt(0.72) * 0.2 * 0.25, 1e-12);
  std::printf("flat plate M 0.5, N_crit 9: Re_x,tr DG87 %.4g, Sturdza adiabatic %.4g\n",
              re * d.xi_tr, re * sa.xi_tr);
  EXPECT_GT(sa.xi_tr, 1.2 * d.xi_tr);
}

// Howarth's linearly retarded flow U_e = 1 - x/L from a flat plate's leading
// edge: on a coarse station spacing the direct laminar march finds no solution
// in the interval before separation (the Goldstein singularity). The default
// rule puts the separation at that interval's start; the extrapolated one
// where C_f^2 of the last two laminar stations falls linearly to 0, exactly
// that algebra on the stored stations, inside the interval and nearer the
// separation the same march converges to on fine spacings (x/L 0.1237 for
// this closure; the exact Howarth value is 0.1199).
TEST(Similarity, HowarthSeparationWithoutALaminarSolution) {
  auto howarth = [](double slope, int n) {
    tr::SideProblem p;
    p.fs.mach = 0.0;
    p.fs.reynolds = 1e6;
    const double x0 = 1e-3, x1 = 0.216 * slope;
    for (int i = 0; i < n; ++i) {
      const double x = x0 + (x1 - x0) * i / (n - 1.0);
      p.xi.push_back(x);
      p.ue.push_back(1.0 - x / slope);
    }
    return p;
  };
  tr::BoundaryLayerModel m;
  m.similarity_m = 0.0;
  m.n_crit = 1e6;  // separation, not N_crit, ends the laminar layer
  const double fine = tr::march_side(howarth(0.5, 640), m).xi_tr / 0.5;
  EXPECT_NEAR(fine, 0.1237, 5e-4);
  int singular = 0;
  for (double slope : {8.0, 2.0, 0.5})
    for (int n : {40, 80, 160}) {
      const tr::SideProblem p = howarth(slope, n);
      m.extrapolate_singular_separation = false;
      const tr::SideSolution a = tr::march_side(p, m);
      m.extrapolate_singular_separation = true;
      const tr::SideSolution b = tr::march_side(p, m);
      ASSERT_EQ(a.kind, tr::TransitionKind::LaminarSeparation);
      ASSERT_EQ(b.kind, tr::TransitionKind::LaminarSeparation);
      if (!a.laminar_singular) {
        // A laminar solution everywhere up to C_f = 0: the option changes nothing.
        EXPECT_EQ(a.xi_tr, b.xi_tr);
        continue;
      }
      ++singular;
      ASSERT_TRUE(b.laminar_singular);
      const int k = a.transition_station;
      ASSERT_EQ(b.transition_station, k);
      ASSERT_GE(k, 2);
      EXPECT_EQ(a.xi_tr, p.xi[k - 1]);  // the interval start
      const tr::BlStation &s1 = b.stations[k - 2], &s2 = b.stations[k - 1];
      const double c1 = s1.cf * s1.cf, c2 = s2.cf * s2.cf;
      const double xs = s2.xi + c2 / (c1 - c2) * (s2.xi - s1.xi);
      const double w = std::clamp((xs - p.xi[k - 1]) / (p.xi[k] - p.xi[k - 1]), 0.0, 1.0);
      std::printf(
          "U_e = 1 - x/%g, %d stations: x_sep/L interval start %.5f, extrapolated %.5f "
          "(weight %.3f), fine spacing %.5f\n",
          slope, n, a.xi_tr / slope, b.xi_tr / slope, w, fine);
      EXPECT_NEAR(b.xi_tr, p.xi[k - 1] + w * (p.xi[k] - p.xi[k - 1]), 1e-12 * p.xi[k]);
      EXPECT_GT(b.xi_tr, a.xi_tr);
      EXPECT_LT(std::abs(b.xi_tr / slope - fine), std::abs(a.xi_tr / slope - fine));
    }
  EXPECT_GE(singular, 3);  // the case this is about occurs
}
