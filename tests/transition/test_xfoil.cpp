// Regression: osprey_transition driven by XFOIL 6.99's own edge velocity
// reproduces XFOIL's boundary layer and transition (issue 5 acceptance):
// theta and H within 3 % upstream of transition, x_tr within 0.01 chord, for
// NACA 0012, Re 2.88e6, M 0.16, N_crit 9 and 7, alpha 0, 2, 4. The
// comparison uses XFOIL's arc length from the stagnation point (DMP column 1)
// as the common origin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "transition/transition.hpp"
#include "xfoil_data.hpp"

namespace tr = osprey::transition;
namespace tt = osprey::transition::testing;

namespace {

struct Case {
  int ncrit;
  double alpha;
};

struct SideErrors {
  double theta = 0.0, h = 0.0, s = 0.0;
  int stations = 0;
};

// Largest relative theta and H errors over the stations that are laminar in
// XFOIL (x below its transition point), matched by position along the side.
SideErrors compare_side(const tr::TransitionResult& r, const tr::SurfaceResult& sr,
                        const tt::DmpSide& ref, double xtr_ref) {
  SideErrors e;
  const std::size_t n = std::min(sr.faces.size(), ref.s.size());
  for (std::size_t k = 0; k < n; ++k) {
    const tr::FaceResult& f = r.faces[sr.faces[k]];
    e.s = std::max(e.s, std::abs(f.s - ref.s[k]));
    if (ref.x[k] >= xtr_ref) break;
    const double h_ref = ref.dstar[k] / ref.theta[k];
    e.theta = std::max(e.theta, std::abs(f.theta / ref.theta[k] - 1.0));
    e.h = std::max(e.h, std::abs(f.h / h_ref - 1.0));
    ++e.stations;
  }
  return e;
}

class XfoilReproduction : public ::testing::TestWithParam<Case> {};

TEST_P(XfoilReproduction, ThetaHAndTransition) {
  const std::string dir = tt::xfoil_data_dir();
  const Case c = GetParam();
  char pol[256];
  std::snprintf(pol, sizeof pol, "%s/n0012_Re2.88e6_M0.16_N%d/n0012_Re2.88e6_M0.16_N%d.pol",
                dir.c_str(), c.ncrit, c.ncrit);
  double top = 0, bot = 0;
  ASSERT_TRUE(tt::polar_xtr(pol, c.alpha, top, bot));
  const tr::WallSurface w = tt::read_dump(tt::case_path(dir, c.ncrit, c.alpha, "bl"), 0.16, 2.88e6);
  const std::string dmp = tt::case_path(dir, c.ncrit, c.alpha, "bl2");
  for (const tr::ViscosityLaw law : {tr::ViscosityLaw::Sutherland, tr::ViscosityLaw::XfoilSqrtT}) {
    tr::TransitionOptions o;
    o.model.n_crit = c.ncrit;
    o.model.viscosity = law;
    const tr::TransitionResult r = tr::predict_transition(w, o);
    const SideErrors eu = compare_side(r, r.upper, tt::read_dmp_side(dmp, 0), top);
    const SideErrors el = compare_side(r, r.lower, tt::read_dmp_side(dmp, 1), bot);
    std::printf(
        "N%d a%.0f %-10s x_tr upper %.4f (XFOIL %.4f) lower %.4f (XFOIL %.4f) | max err upstream: "
        "theta %.2f%% / %.2f%%, H %.2f%% / %.2f%% over %d / %d stations, |ds| %.1e\n",
        c.ncrit, c.alpha, law == tr::ViscosityLaw::Sutherland ? "sutherland" : "xfoil-mu",
        r.upper.x_tr, top, r.lower.x_tr, bot, 100 * eu.theta, 100 * el.theta, 100 * eu.h,
        100 * el.h, eu.stations, el.stations, std::max(eu.s, el.s));
    EXPECT_EQ(r.upper.kind, tr::TransitionKind::Free);
    EXPECT_EQ(r.lower.kind, tr::TransitionKind::Free);
    EXPECT_NEAR(r.upper.x_tr, top, 0.01);
    EXPECT_NEAR(r.lower.x_tr, bot, 0.01);
    EXPECT_LT(eu.theta, 0.03);
    EXPECT_LT(el.theta, 0.03);
    EXPECT_LT(eu.h, 0.03);
    EXPECT_LT(el.h, 0.03);
    // Same arc-length origin: XFOIL's s from the stagnation point, to the
    // rounding of the DUMP's 5-decimal coordinates.
    EXPECT_LT(std::max(eu.s, el.s), 5e-5);
    // Far tighter than the acceptance, so that a regression shows.
    EXPECT_NEAR(r.upper.x_tr, top, 1e-3);
    EXPECT_NEAR(r.lower.x_tr, bot, 1e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(Naca0012, XfoilReproduction,
                         ::testing::Values(Case{9, 0.0}, Case{9, 2.0}, Case{9, 4.0}, Case{7, 0.0},
                                           Case{7, 2.0}, Case{7, 4.0}),
                         [](const auto& info) {
                           return "N" + std::to_string(info.param.ncrit) + "_a" +
                                  std::to_string(static_cast<int>(info.param.alpha));
                         });

// The other incidences of the reference set. At alpha 8 XFOIL transitions
// inside a laminar separation bubble: the seed's direct method (transition at
// laminar separation, the default) gives an earlier x_tr, the bubble option
// follows XFOIL.
TEST(XfoilReproduction, OtherIncidencesAndLaminarBubbles) {
  const std::string dir = tt::xfoil_data_dir();
  for (const int nc : {9, 7}) {
    char pol[256];
    std::snprintf(pol, sizeof pol, "%s/n0012_Re2.88e6_M0.16_N%d/n0012_Re2.88e6_M0.16_N%d.pol",
                  dir.c_str(), nc, nc);
    for (const double alpha : {1.0, 6.0, 8.0}) {
      double top = 0, bot = 0;
      ASSERT_TRUE(tt::polar_xtr(pol, alpha, top, bot));
      const tr::WallSurface w = tt::read_dump(tt::case_path(dir, nc, alpha, "bl"), 0.16, 2.88e6);
      for (const bool bubbles : {false, true}) {
        tr::TransitionOptions o;
        o.model.n_crit = nc;
        o.model.laminar_bubbles = bubbles;
        const tr::TransitionResult r = tr::predict_transition(w, o);
        std::printf("N%d a%.0f %-10s x_tr upper %.4f (XFOIL %.4f) lower %.4f (XFOIL %.4f)\n", nc,
                    alpha, bubbles ? "bubble" : "transition", r.upper.x_tr, top, r.lower.x_tr, bot);
        if (bubbles || alpha < 7.0) {
          EXPECT_NEAR(r.upper.x_tr, top, 0.01);
          EXPECT_NEAR(r.lower.x_tr, bot, 0.01);
        } else {
          // Transition at laminar separation: ahead of XFOIL's bubble transition.
          EXPECT_EQ(r.upper.kind, tr::TransitionKind::LaminarSeparation);
          EXPECT_LT(r.upper.x_tr, top);
          ASSERT_TRUE(r.upper.x_separation.has_value());
          EXPECT_TRUE(r.upper.separation_laminar);
        }
      }
    }
  }
}

}  // namespace

// The reference data live in the repository: every file the tests read is
// there, and a missing one is an error (it used to be a skip).
TEST(XfoilReferenceData, IsInTheRepositoryAndAMissingFileFails) {
  const std::string dir = tt::xfoil_data_dir();
  for (const int nc : {9, 7}) {
    for (const double alpha : {0.0, 1.0, 2.0, 4.0, 6.0, 8.0}) {
      for (const char* ext : {"bl", "bl2"}) {
        const std::string p = tt::case_path(dir, nc, alpha, ext);
        EXPECT_GT(tt::numeric_rows(p, nullptr).size(), 200u) << p;
      }
    }
  }
  EXPECT_THROW(tt::read_dump(dir + "/no_such_case.bl", 0.16, 2.88e6), std::runtime_error);
  double top = 0, bot = 0;
  EXPECT_THROW(tt::polar_xtr(dir + "/no_such_polar.pol", 0.0, top, bot), std::runtime_error);
}
