// Reduced-order aerodynamics (rom.hpp, rom_flutter.hpp, excitation.hpp):
// the designed excitations, OKID/ERA on systems whose answer is known exactly,
// and the section's eigenproblem with an identified model against the exact
// eigenvalues of the thin-airfoil system it was identified from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "structure/excitation.hpp"
#include "structure/flutter.hpp"
#include "structure/response.hpp"
#include "structure/rom.hpp"
#include "structure/rom_flutter.hpp"
#include "structure/thin_airfoil.hpp"

using namespace osprey::structure;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Pairs every root of `a` with the nearest unused one of `b`; the largest distance.
double pole_distance(std::vector<std::complex<double>> a, std::vector<std::complex<double>> b) {
  double worst = 0.0;
  for (const auto& x : a) {
    auto it = std::min_element(b.begin(), b.end(),
                               [&](auto& p, auto& q) { return std::abs(p - x) < std::abs(q - x); });
    worst = std::max(worst, std::abs(*it - x));
    b.erase(it);
  }
  return worst;
}

// The roots a time-continuous eigenvalue analysis needs: resolved, upper half plane.
std::vector<std::complex<double>> resolved_upper(const std::vector<RomRoot>& roots) {
  std::vector<std::complex<double>> r;
  for (const RomRoot& x : roots)
    if (x.resolved && x.lambda.imag() >= 0) r.push_back(x.lambda);
  return r;
}

RomOptions wagner_design() {
  RomOptions o;  // the defaults: multisine to k 0.5, 12 steps per period of it, 240 semichords
  return o;
}

}  // namespace

TEST(Excitation, MultisineStartsAtRestHasItsPeakAndInterleavedLines) {
  ExcitationSpec x;
  x.alpha_deg = 0.3;
  x.h_over_b = 0.02;
  x.k_max = 0.5;
  x.length = 200.0;
  const Excitation e(x);
  // Harmonics j 2 pi / 200 up to 0.5: j = 1..15, heave odd (8 lines), pitch even (7).
  ASSERT_EQ(e.heave_lines().size(), 8u);
  ASSERT_EQ(e.pitch_lines().size(), 7u);
  EXPECT_NEAR(e.heave_lines()[0], 2 * M_PI / 200.0, 1e-15);
  EXPECT_NEAR(e.pitch_lines()[0], 4 * M_PI / 200.0, 1e-15);
  EXPECT_EQ(e.position(0.0).norm(), 0.0);
  // sin^2 ramp: value and slope zero at s = 0 (|q(s)| = O(s^2)).
  EXPECT_LT(e.position(1e-3).norm(), 1e-6);
  double ph = 0, pa = 0;
  for (int i = 0; i <= 200000; ++i) {
    const Eigen::Vector2d q = e.position(200.0 * i / 200000);
    ph = std::max(ph, std::abs(q(0)));
    pa = std::max(pa, std::abs(q(1)));
  }
  // Normalised on 64 samples per period of k_max: the peak between them is within 0.2 %.
  EXPECT_NEAR(ph / 0.02, 1.0, 2e-3);
  EXPECT_NEAR(pa / (0.3 * M_PI / 180), 1.0, 2e-3);
  ExcitationSpec swapped = x;
  swapped.variant = 1;
  EXPECT_EQ(Excitation(swapped).heave_lines(), e.pitch_lines());
}

TEST(Excitation, SignalsThatCannotFitTheRecordNameTheKey) {
  ExcitationSpec x;
  x.length = 20.0;  // one harmonic below k 0.5
  try {
    Excitation e(x);
    FAIL() << "accepted";
  } catch (const osprey::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("motion.excitation_length"), std::string::npos);
  }
  x.signal = ExcitationSignal::Pulses;
  EXPECT_THROW(Excitation e(x), osprey::InputError);
}

TEST(PrescribedExcitation, RatesAndAccelerationsAreBdf2DifferencesOfTheSamples) {
  SectionParams p;
  p.vf = 0.7;
  const TypicalSection s(p);
  ExcitationSpec x;
  const double dtau = 0.05;
  PrescribedExcitation m(s, p.vf, x, dtau);
  const Excitation e(x);
  const double us = s.ustar(p.vf);
  auto q = [&](int n) {
    return n <= 0 ? Eigen::Vector2d::Zero().eval() : e.position(us * dtau * n);
  };
  for (int n = 1; n < 300; ++n) {
    const SectionMotion a = m.begin_step();
    m.accept();
    const SectionMotion b = m.at_step(n - 1), c = m.at_step(n - 2);
    EXPECT_DOUBLE_EQ(a.h_over_b, q(n)(0));
    EXPECT_DOUBLE_EQ(a.alpha, q(n)(1));
    EXPECT_NEAR(a.hdot, (3 * q(n)(0) - 4 * q(n - 1)(0) + q(n - 2)(0)) / (2 * dtau), 1e-15);
    EXPECT_NEAR(a.alphaddot, (3 * a.alphadot - 4 * b.alphadot + c.alphadot) / (2 * dtau), 1e-13);
  }
  // The record covers the length in s = U* tau.
  EXPECT_EQ(m.steps_for_record(), static_cast<long long>(std::ceil(x.length / (us * dtau) - 1e-9)));
}

TEST(OkidEra, RecoversThePolesOfAKnownLinearSystem) {
  // A stable 6-state system, 2 inputs, 2 outputs, direct feedthrough: two
  // lightly damped pairs, a real lag and a pair at the origin side.
  std::vector<std::complex<double>> poles = {std::polar(0.98, 0.12),
                                             std::polar(0.98, -0.12),
                                             std::polar(0.90, 0.55),
                                             std::polar(0.90, -0.55),
                                             {0.95, 0.0},
                                             {-0.4, 0.0}};
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(6, 6);
  for (int i = 0; i < 2; ++i) {  // real blocks [[r cos, r sin], [-r sin, r cos]]
    const std::complex<double> z = poles[2 * i];
    a.block(2 * i, 2 * i, 2, 2) << z.real(), z.imag(), -z.imag(), z.real();
  }
  a(4, 4) = 0.95, a(5, 5) = -0.4;
  std::mt19937 gen(7);
  auto rnd = [&] { return 2.0 * (gen() / 4294967296.0) - 1.0; };
  Eigen::MatrixXd t(6, 6), b(6, 2), c(2, 6), d(2, 2);
  for (int i = 0; i < 36; ++i) t(i / 6, i % 6) = rnd() + (i / 6 == i % 6 ? 3.0 : 0.0);
  for (int i = 0; i < 12; ++i) b(i / 2, i % 2) = rnd(), c(i / 6, i % 6) = rnd();
  d << 0.3, -0.1, 0.05, 0.2;
  StateSpaceRom truth;
  truth.A = t * a * t.inverse();  // the poles hidden in a full matrix
  truth.B = b, truth.C = c, truth.D = d;
  // Inputs: a multisine of each DOF (the identification signal), as samples.
  ExcitationSpec x;
  x.length = 400.0;
  const Excitation e(x);
  IdentificationRecord r;
  r.ds = 1.0;
  r.u.resize(2, 400);
  for (int k = 0; k < 400; ++k) r.u.col(k) = e.position(k * 1.0);
  r.y = simulate(truth, r.u);
  OkidEraOptions o;
  o.observer_order = 6;  // p q = 12 >= 6: a deadbeat observer exists, the fit is exact
  const IdentificationResult id = identify_okid_era(r, o);
  // In exact arithmetic OKID's least squares is consistent (residual 0) and ERA
  // returns a similar realization of order 6; in floating point both errors
  // are of order cond(regressor) x eps, which bounds the pole error up to the
  // poles' own condition (these are simple and well separated).
  const double tol = 100.0 * id.regression_condition * kEps;
  const double err = pole_distance(id.rom.poles(), poles);
  std::printf(
      "OKID/ERA: order %d (rank %d), regression condition %.3g, residual %.2e, "
      "largest pole error %.3e (tolerance %.3e), fit error %.2e %.2e\n",
      id.rom.order(), id.numerical_rank, id.regression_condition, id.regression_residual, err, tol,
      id.fit_error(0), id.fit_error(1));
  EXPECT_EQ(id.rom.order(), 6);
  // The exact Hankel matrix has rank 6: the singular values beyond are the
  // round-off of the Markov parameters (same bound), the sixth is the system's.
  const std::vector<double>& sv = id.hankel_singular_values;
  ASSERT_GT(sv.size(), 6u);
  std::printf("Hankel singular values / largest: 6th %.3e, 7th %.3e\n", sv[5] / sv[0],
              sv[6] / sv[0]);
  EXPECT_LT(sv[6] / sv[0], tol);
  EXPECT_GT(sv[5] / sv[0], 1e3 * tol);
  EXPECT_LT(err, tol);
  EXPECT_LT((id.rom.D - d).norm(), tol);
  EXPECT_LT(id.fit_error.maxCoeff(), tol);
}

TEST(RomFlutter, WagnerModelGivesTheExactEigenvaluesOfTheThinAirfoilSystem) {
  // The Wagner aerodynamics marched by BDF2 with BDF2 rates is exactly
  // Hc(sigma(z)): the identified model composed with the BDF2 section is BDF2
  // of the continuous system, whose principal roots map back to its eigenvalues.
  const RomOptions o = wagner_design();
  const RomIdentification id = identify_thin_airfoil(-2.0, ThinAirfoilKind::Wagner, o);
  std::printf("Wagner ROM: order %d, observer %d, fit %.2e %.2e, validation %.2e %.2e\n",
              id.id.rom.order(), id.id.observer_order, id.id.fit_error(0), id.id.fit_error(1),
              id.validation_error(0), id.validation_error(1));
  for (double vf : {0.8, 1.5, 2.38695, 3.0}) {
    SectionParams p;
    p.vf = vf;
    const TypicalSection s(p);
    const std::vector<std::complex<double>> exact =
        aeroelastic_eigenvalues(s, ThinAirfoilKind::Wagner, vf);
    const std::vector<RomRoot> roots = rom_aeroelastic_roots(s, id.id.rom, vf, o.band_factor);
    std::vector<std::complex<double>> want;
    for (auto& l : exact)
      if (l.imag() >= 0) want.push_back(l);
    const std::vector<std::complex<double>> got = resolved_upper(roots);
    const double err = pole_distance(want, got);
    std::printf("V_F %.5f: %zu exact roots, %zu resolved, largest difference %.3e\n", vf,
                want.size(), got.size(), err);
    EXPECT_LT(err, 1e-6);
  }
}

TEST(RomFlutter, WagnerRomBoundaryEqualsTheEigenvalueAnalysis) {
  const RomOptions o = wagner_design();
  const RomIdentification id = identify_thin_airfoil(-2.0, ThinAirfoilKind::Wagner, o);
  SectionParams p;
  RomAeroModel rom(p, {id.id.rom}, o.band_factor);
  AnalyticAeroModel exact(p, ThinAirfoilKind::Wagner, AnalyticAeroModel::Method::Eigenvalues);
  FlutterSearchOptions so;
  so.vf_min = 0.5, so.vf_max = 3.0, so.n_sweep = 101, so.vf_tolerance = 1e-10;
  const FlutterSearchResult a = find_flutter_points(rom, 0.0, so);
  const FlutterSearchResult b = find_flutter_points(exact, 0.0, so);
  ASSERT_EQ(a.points.size(), 1u);
  ASSERT_EQ(b.points.size(), 1u);
  std::printf("ROM V_F* %.8f (omega %.6f), eigenvalues %.8f (omega %.6f)\n", a.points[0].vf,
              a.points[0].frequency_ratio, b.points[0].vf, b.points[0].frequency_ratio);
  EXPECT_NEAR(a.points[0].vf / b.points[0].vf, 1.0, 1e-6);
  EXPECT_NEAR(a.points[0].frequency_ratio, b.points[0].frequency_ratio, 1e-5);
}

TEST(RomFlutter, TracedModeOneCrossesWhereTheExactSystemFlutters) {
  // The traced branches' sign changes: mode 1 of the Wagner section crosses
  // once in 0.5-3.0, inside the sweep interval that holds the exact V_F*.
  const RomOptions o = wagner_design();
  const RomIdentification id = identify_thin_airfoil(-2.0, ThinAirfoilKind::Wagner, o);
  std::vector<double> vfs;
  for (int i = 0; i <= 50; ++i) vfs.push_back(0.5 + 0.05 * i);
  SectionParams p;
  const TypicalSection s(p);
  const auto x = rom_mode_crossings(trace_rom_modes(s, id.id.rom, vfs, o.band_factor));
  ASSERT_EQ(x.size(), 1u);
  EXPECT_EQ(x[0].label, "mode 1");
  EXPECT_TRUE(x[0].onset);
  AnalyticAeroModel exact(p, ThinAirfoilKind::Wagner, AnalyticAeroModel::Method::Eigenvalues);
  FlutterSearchOptions so;
  so.vf_min = 0.5, so.vf_max = 3.0, so.n_sweep = 51, so.vf_tolerance = 1e-10;
  const FlutterSearchResult e = find_flutter_points(exact, 0.0, so);
  ASSERT_EQ(e.points.size(), 1u);
  const double kExact = e.points[0].vf;
  EXPECT_LE(x[0].vf_lo, kExact);
  EXPECT_GE(x[0].vf_hi, kExact);
  EXPECT_NEAR(x[0].vf_hi - x[0].vf_lo, 0.05, 1e-12);
}

// The fully turbulent M 0.95 records (tests/structure/data/README.md): C_m
// moves with -0.9 C_l (correlation 0.999), the regressor is nearly singular
// and the plain least squares' observer gains give system Markov parameters
// that grow without bound (no admissible order: the identification failed).
// The regularised least squares gives an admissible model that reproduces the
// identification record to the inner iterations' error (0.04 % measured; the
// test allows 0.5 %) and predicts the independent pulse record to 0.3 %
// (allowed: 1 %).
TEST(OkidEra, NearlyProportionalOutputsNeedTheRegularisedLeastSquares) {
  auto record = [](const char* name) {
    // rom.kmax 0.5, rom.steps_per_period 16: ds = 2 pi / 8
    return record_from_response(
        read_response_csv(std::string(OSPREY_SOURCE_DIR) + "/tests/structure/data/" + name),
        2.0 * M_PI / (0.5 * 16));
  };
  const IdentificationRecord id = record("rom_sa_m095_identification.csv");
  const IdentificationRecord val = record("rom_sa_m095_validation.csv");
  Eigen::Matrix2Xd y = id.y;
  const double corr =
      (y.row(0).array() * y.row(1).array()).sum() / y.row(0).norm() / y.row(1).norm();
  EXPECT_LT(corr, -0.99);
  RomOptions o;  // the design of the runs: k_max 0.5, 16 steps per period
  const IdentificationResult r = identify_okid_era(id, o.okid_era());
  EXPECT_GT(r.regularization, 0.0);
  EXPECT_LT(r.fit_error.maxCoeff(), 5e-3);
  for (const auto& z : r.rom.poles()) EXPECT_LT(std::abs(z), 1.0);
  const Eigen::VectorXd ev = relative_error(val.y, simulate(r.rom, val.u));
  EXPECT_LT(ev.maxCoeff(), 1e-2) << ev.transpose();
}
