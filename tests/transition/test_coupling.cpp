// The free-transition coupling update (transition/coupling.hpp, issue 22):
// the under-relaxation is exact algebra, and each rule of SPEC §10 as
// docs/transition.md §11 states it gives the stated outcome on a synthetic
// surface: laminar separation flagged, the shock rule at the sonic point, a
// failing prediction that keeps the state, a stagnation-point jump and a
// prediction jump reported, and the body frame of a moved airfoil.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "synthetic_airfoil.hpp"
#include "transition/coupling.hpp"

namespace tr = osprey::transition;
namespace tt = osprey::transition::testing;

namespace {

double pressure_for(double u, const tr::FreeStream& fs) {
  const double g = fs.gamma;
  return fs.p_inf *
         std::pow(1.0 + 0.5 * (g - 1.0) * fs.mach * fs.mach * (1.0 - u * u), g / (g - 1.0));
}

// The surface as the flow solver hands it: wall pressure, no edge speed.
tr::WallSurface with_pressure(const tr::WallSurface& w) {
  tr::WallSurface p = w;
  p.p_w.clear();
  for (double u : w.ue) p.p_w.push_back(pressure_for(std::abs(u), w.free_stream));
  p.ue.clear();
  return p;
}

}  // namespace

TEST(Coupling, RelaxationIsExactAndTheFixedPointIsThePrediction) {
  const tr::WallSurface w = with_pressure(tt::synthetic_airfoil(100, 0.004, 0.3, 3e6).wall);
  const tr::TransitionResult direct = tr::predict_transition(w, {});
  ASSERT_EQ(direct.upper.kind, tr::TransitionKind::Free);
  for (const double omega : {0.3, 0.5, 1.0}) {
    tr::CouplingOptions o;
    o.relaxation = omega;
    tr::CouplingState st;
    st.upper.x_tr = st.lower.x_tr = 0.0;  // fully turbulent start
    double x = 0.0;
    for (int k = 0; k < 60; ++k) {
      const tr::CouplingUpdate u = tr::couple_transition(w, o, st);
      ASSERT_TRUE(u.ok);
      // The prediction is the march's (no shock, no trip) and does not depend
      // on the applied x_tr: the relaxation is x += omega (p - x), exactly.
      EXPECT_EQ(u.upper.predicted, direct.upper.x_tr);
      EXPECT_EQ(u.upper.previous, x);
      x = x + omega * (direct.upper.x_tr - x);
      EXPECT_EQ(u.upper.applied, x);
      EXPECT_EQ(st.upper.x_tr, x);
      EXPECT_EQ(u.upper.source, tr::XtrSource::Free);
      EXPECT_FALSE(u.upper.laminar_separation);
    }
    // The fixed point is the prediction whatever omega: |x - p| = (1 - omega)^60 |p|.
    EXPECT_NEAR(st.upper.x_tr, direct.upper.x_tr, std::pow(1.0 - omega, 60) + 1e-15);
    EXPECT_EQ(st.updates, 60);
    EXPECT_EQ(st.failures, 0);
  }
}

TEST(Coupling, IntermittencyFollowsTheAppliedLocation) {
  const tr::WallSurface w = with_pressure(tt::synthetic_airfoil(100, 0.004, 0.3, 3e6).wall);
  tr::CouplingOptions o;
  tr::CouplingState st;
  st.upper.x_tr = st.lower.x_tr = 0.1;
  const tr::CouplingUpdate u = tr::couple_transition(w, o, st);
  ASSERT_TRUE(u.ok);
  // gamma is zero ahead of the applied (relaxed) x_tr on each surface and
  // positive behind it; it is not that of the prediction.
  ASSERT_LT(u.upper.applied, u.upper.predicted - 0.05);
  for (const tr::SurfaceResult* s : {&u.result.upper, &u.result.lower}) {
    const double xa = s == &u.result.upper ? u.upper.applied : u.lower.applied;
    for (int f : s->faces) {
      const tr::FaceResult& fr = u.result.faces[f];
      if (fr.x_c < xa - 1e-12) {
        EXPECT_EQ(fr.gamma, 0.0) << fr.x_c;
      }
      if (fr.x_c > xa + 0.05) {
        EXPECT_GT(fr.gamma, 0.0) << fr.x_c;
      }
    }
  }
}

TEST(Coupling, LaminarSeparationBeforeNcritIsFlagged) {
  // A strong deceleration from x/c 0.2 at a low Reynolds number: the laminar
  // layer separates long before N = 9.
  tt::SyntheticAirfoil a = tt::synthetic_airfoil(120, 0.004, 0.2, 2e5);
  for (std::size_t i = 0; i < a.wall.ue.size(); ++i) {
    const double x = a.wall.x[i];
    if (x > 0.2) a.wall.ue[i] *= std::max(0.3, 1.0 - 1.5 * (x - 0.2));
  }
  const tr::WallSurface w = with_pressure(a.wall);
  tr::CouplingOptions o;
  tr::CouplingState st;
  const tr::CouplingUpdate u = tr::couple_transition(w, o, st);
  ASSERT_TRUE(u.ok);
  for (const tr::SurfaceUpdate* s : {&u.upper, &u.lower}) {
    EXPECT_TRUE(s->laminar_separation);
    EXPECT_TRUE(s->source == tr::XtrSource::LaminarSeparation ||
                s->source == tr::XtrSource::NoLaminarSolution);
    EXPECT_LT(s->n_tr, o.prediction.model.n_crit);
    EXPECT_EQ(s->predicted, s->march_x_tr);
    EXPECT_GT(s->predicted, 0.2);
    EXPECT_LT(s->predicted, 0.45);
  }
  EXPECT_EQ(st.laminar_separations, 2);
}

TEST(Coupling, FirstShockIsTheSonicPointOfTheCompression) {
  // Exact algebra of first_shock on hand-made stations: M_e^2 0.8, 1.2, 1.3,
  // 0.9, 0.7 at x/c 0.1 ... 0.5; it falls through 1 at w = 0.3 / 0.4 of
  // (0.3, 0.4).
  tr::SurfaceResult s;
  std::vector<tr::FaceResult> faces(5);
  const double me2[5] = {0.8, 1.2, 1.3, 0.9, 0.7};
  for (int k = 0; k < 5; ++k) {
    faces[k].x_c = 0.1 * (k + 1);
    s.faces.push_back(k);
    tr::BlStation b;
    b.me2 = me2[k];
    s.bl.stations.push_back(b);
  }
  const std::optional<double> x = tr::first_shock(s, faces);
  ASSERT_TRUE(x.has_value());
  EXPECT_NEAR(*x, 0.3 + 0.1 * 0.3 / 0.4, 1e-15);
  for (tr::BlStation& b : s.bl.stations) b.me2 = 0.5;
  EXPECT_FALSE(tr::first_shock(s, faces).has_value());
}

TEST(Coupling, ShockRuleCapsTransitionAtTheShock) {
  // Upper surface at M 0.75: a constant edge speed U_e/U_inf = 1.30 (M_e
  // 1.015) to x/c 0.5, then a weak, smeared compression to 1.26 (M_e 0.97)
  // by x/c 0.6, constant after it. The compression is mild enough for the
  // laminar layer to stay attached, and with N_crit 20 the march alone puts
  // no transition on the upper surface: the rule sets it at the sonic point.
  tt::SyntheticAirfoil a = tt::synthetic_airfoil(150, 0.002, 0.75, 3e6);
  for (std::size_t i = 0; i < a.wall.ue.size(); ++i) {
    const double x = a.wall.x[i];
    if (a.wall.ue[i] > 0.0) {
      const double plateau = x < 0.5 ? 1.30 : std::max(1.26, 1.30 - 0.4 * (x - 0.5));
      a.wall.ue[i] = std::min(a.wall.ue[i] * 1.3, plateau);
    }
  }
  const tr::WallSurface w = with_pressure(a.wall);
  tr::CouplingOptions o;
  o.prediction.model.n_crit = 20.0;
  tr::CouplingState st;
  const tr::CouplingUpdate u = tr::couple_transition(w, o, st);
  ASSERT_TRUE(u.ok);
  ASSERT_TRUE(u.upper.x_shock.has_value());
  EXPECT_GT(*u.upper.x_shock, 0.5);
  EXPECT_LT(*u.upper.x_shock, 0.6);
  EXPECT_GT(u.upper.march_x_tr, *u.upper.x_shock);
  EXPECT_EQ(u.upper.predicted, *u.upper.x_shock);
  EXPECT_EQ(u.upper.source, tr::XtrSource::Shock);
  EXPECT_FALSE(u.upper.laminar_separation);
  EXPECT_GT(u.upper.n_tr, 0.0);
  EXPECT_LT(u.upper.n_tr, 20.0);
  EXPECT_EQ(st.shocks, 1);
  // A strong shock (U_e 1.45 -> 0.92 at x/c 0.55, test_robustness): the
  // laminar layer separates in the compression first; never past the shock.
  tt::SyntheticAirfoil b = tt::synthetic_airfoil(150, 0.002, 0.75, 6e6);
  for (std::size_t i = 0; i < b.wall.ue.size(); ++i) {
    const double x = b.wall.x[i];
    if (b.wall.ue[i] > 0.0)
      b.wall.ue[i] = std::min(b.wall.ue[i] * 1.3, x < 0.55 ? 1.45 + 0.05 * x : 0.92);
  }
  tr::CouplingState sb;
  const tr::CouplingUpdate ub = tr::couple_transition(with_pressure(b.wall), o, sb);
  ASSERT_TRUE(ub.ok);
  ASSERT_TRUE(ub.upper.x_shock.has_value());
  EXPECT_LE(ub.upper.predicted, *ub.upper.x_shock);
  EXPECT_TRUE(ub.upper.laminar_separation);
}

TEST(Coupling, FailedPredictionKeepsTheState) {
  tr::WallSurface w = with_pressure(tt::synthetic_airfoil(100, 0.004, 0.3, 3e6).wall);
  tr::CouplingOptions o;
  tr::CouplingState st;
  st.upper.x_tr = 0.3;
  st.lower.x_tr = 0.4;
  ASSERT_TRUE(tr::couple_transition(w, o, st).ok);
  const tr::CouplingState before = st;
  for (int bad = 0; bad < 2; ++bad) {
    tr::WallSurface b = w;
    if (bad == 0) {
      b.p_w[17] = std::nan("");  // a non-finite wall pressure
    } else {
      b.x.resize(5), b.y.resize(5), b.p_w.resize(5);  // too few faces
    }
    const tr::CouplingUpdate u = tr::couple_transition(b, o, st);
    EXPECT_FALSE(u.ok);
    EXPECT_FALSE(u.failure.empty());
    EXPECT_TRUE(u.result.faces.empty());
    EXPECT_EQ(st.upper.x_tr, before.upper.x_tr);
    EXPECT_EQ(st.lower.x_tr, before.lower.x_tr);
    EXPECT_EQ(st.updates, before.updates);
    EXPECT_EQ(st.failures, bad + 1);
  }
}

TEST(Coupling, JumpsOfThePredictionAndTheStagnationPointAreReported) {
  tr::CouplingOptions o;
  tr::CouplingState st;
  const tr::WallSurface w0 = with_pressure(tt::synthetic_airfoil(100, 0.004, 0.3, 3e6).wall);
  ASSERT_TRUE(tr::couple_transition(w0, o, st).ok);
  // The same surface again: nothing moves.
  tr::CouplingUpdate u = tr::couple_transition(w0, o, st);
  EXPECT_FALSE(u.upper.jump || u.lower.jump || u.stagnation_jump);
  EXPECT_EQ(u.stagnation_move, 0.0);
  // The stagnation point 0.06 chords of arc length further down the lower
  // surface (beyond `jump` = 0.05).
  const tr::WallSurface w1 = with_pressure(tt::synthetic_airfoil(100, 0.064, 0.3, 3e6).wall);
  u = tr::couple_transition(w1, o, st);
  ASSERT_TRUE(u.ok);
  EXPECT_TRUE(u.stagnation_jump);
  EXPECT_NEAR(u.stagnation_move, 0.06, 0.01);
  EXPECT_EQ(st.stagnation_jumps, 1);
  // A trip far ahead of the free transition: the upper prediction jumps.
  ASSERT_TRUE(tr::couple_transition(w1, o, st).ok);  // settled on w1
  const long jumps = st.jumps;
  o.prediction.forced_xtr_upper = 0.05;
  u = tr::couple_transition(w1, o, st);
  ASSERT_TRUE(u.ok);
  EXPECT_EQ(u.upper.source, tr::XtrSource::Forced);
  EXPECT_TRUE(u.upper.jump);
  EXPECT_FALSE(u.lower.jump);
  EXPECT_EQ(st.jumps, jumps + 1);
}

TEST(Coupling, MovedAirfoilGivesTheSameTransitionInItsBodyFrame) {
  const tr::WallSurface w = with_pressure(tt::synthetic_airfoil(100, 0.004, 0.3, 3e6).wall);
  tr::CouplingOptions o;
  tr::CouplingState a, b;
  const tr::CouplingUpdate ua = tr::couple_transition(w, o, a);
  // Pitched 5 degrees nose-up about (0.25, 0) and heaved by -0.1.
  tr::WallSurface m = w;
  const double th = -5.0 * M_PI / 180.0, px = 0.25, dy = -0.1;
  for (std::size_t i = 0; i < w.x.size(); ++i) {
    const double x = w.x[i] - px, y = w.y[i];
    m.x[i] = px + x * std::cos(th) - y * std::sin(th);
    m.y[i] = dy + x * std::sin(th) + y * std::cos(th);
  }
  m.frame.x_le = px - px * std::cos(th);
  m.frame.y_le = dy - px * std::sin(th);
  m.frame.angle = th;
  const tr::CouplingUpdate ub = tr::couple_transition(m, o, b);
  ASSERT_TRUE(ua.ok && ub.ok);
  EXPECT_NEAR(ub.upper.predicted, ua.upper.predicted, 1e-9);
  EXPECT_NEAR(ub.lower.predicted, ua.lower.predicted, 1e-9);
  EXPECT_NEAR(*b.stagnation_x_c, *a.stagnation_x_c, 1e-9);
}
