// Coupling interface: unit conversions between flow and structure, rigid grid
// motion and grid velocities, moment transfer, prescribed and release motions,
// strong coupling convergence and bit-identical restart of a coupled run.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "structure/analytic_run.hpp"
#include "structure/coupling.hpp"
#include "structure/structural_model.hpp"

using namespace osprey::structure;

namespace {
constexpr double kDeg = M_PI / 180.0;
}

TEST(FlowUnits, TauAndFlowTime) {
  FlowUnits u{0.825, 0.6, 60.0};
  // SPEC §8: tau = 2 t+ / (V_F sqrt(mu)), t+ = M t_flow.
  EXPECT_NEAR(u.dtau_dtflow(), 2 * 0.825 / (0.6 * std::sqrt(60.0)), 1e-15);
  double t = 12.5;
  EXPECT_NEAR(u.tflow_from_tau(u.tau_from_tflow(t)), t, 1e-13);
  EXPECT_NEAR(u.tplus_from_tau(u.tau_from_tflow(t)), 0.825 * t, 1e-12);
  FlowUnits bad{0.0, 0.6, 60.0};
  EXPECT_THROW(bad.dtau_dtflow(), osprey::InputError);
}

TEST(RigidGridMotion, SignsOfPitchAndHeave) {
  SectionGeometry g;  // chord 1, LE at the origin, a = -2: EA at x = -0.5
  EXPECT_DOUBLE_EQ(g.x_ea(), -0.5);
  FlowUnits u{0.8, 0.5, 60.0};
  SectionMotion m;
  m.alpha = 2.0 * kDeg;
  m.h_over_b = 0.1;  // down
  RigidGridMotion r = rigid_grid_motion(m, g, u);
  auto le = r.position(0.0, 0.0), te = r.position(1.0, 0.0), ea = r.position(g.x_ea(), 0.0);
  EXPECT_NEAR(ea[1], -0.05, 1e-15);                      // h/b = 0.1 moves the EA down by 0.1 b
  EXPECT_NEAR(le[1] - te[1], std::sin(m.alpha), 1e-15);  // nose-up: LE above TE
  EXPECT_LT(le[1], ea[1]);  // the whole airfoil lies aft of this EA: nose-up lowers it
  // Distances are preserved by the rigid motion.
  EXPECT_NEAR(std::hypot(te[0] - le[0], te[1] - le[1]), 1.0, 1e-15);
}

TEST(RigidGridMotion, GridVelocityIsTheTimeDerivativeOfPosition) {
  SectionGeometry g;
  g.a = -0.5;
  FlowUnits u{0.755, 0.9, 40.0};
  // A smooth motion in tau with consistent rates.
  auto motion = [](double tau) {
    SectionMotion m;
    m.tau = tau;
    m.alpha = 0.05 * std::sin(0.7 * tau + 0.3);
    m.alphadot = 0.05 * 0.7 * std::cos(0.7 * tau + 0.3);
    m.h_over_b = 0.02 * std::cos(1.1 * tau);
    m.hdot = -0.02 * 1.1 * std::sin(1.1 * tau);
    return m;
  };
  double t = 3.0, dt = 1e-5;  // flow time
  double k = u.dtau_dtflow();
  RigidGridMotion r0 = rigid_grid_motion(motion(t * k), g, u);
  RigidGridMotion rp = rigid_grid_motion(motion((t + dt) * k), g, u);
  RigidGridMotion rm = rigid_grid_motion(motion((t - dt) * k), g, u);
  for (auto [x0, y0] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {0.3, 0.06}, {-4.0, 7.0}}) {
    auto p = rp.position(x0, y0), q = rm.position(x0, y0), c = r0.position(x0, y0);
    auto v = r0.velocity(c[0], c[1]);
    EXPECT_NEAR(v[0], (p[0] - q[0]) / (2 * dt), 1e-8);
    EXPECT_NEAR(v[1], (p[1] - q[1]) / (2 * dt), 1e-8);
  }
}

TEST(Coupling, MomentTransfer) {
  // Lift at the quarter chord, EA half a chord ahead of the LE: C_m,ea = -0.75 C_l.
  EXPECT_NEAR(transfer_moment(0.0, 0.4, 0.0, 0.25, 0.0, -0.5, 0.0), -0.3, 1e-15);
  // Drag acting 0.1 c above the new point pitches nose-up.
  EXPECT_NEAR(transfer_moment(0.0, 0.0, 0.02, 0.25, 0.1, 0.25, 0.0), 0.002, 1e-15);
}

TEST(PrescribedSinusoid, ReducedFrequencyInFlowTime) {
  // AGARD CT case 5 style pitching: alpha = 0.016 + 2.51 sin(2 kappa t+) degrees.
  SectionParams p = isogai_case_a();
  TypicalSection s(p);
  SinusoidSpec spec;
  spec.pitch_mean_deg = 0.016;
  spec.pitch_amplitude_deg = 2.51;
  spec.reduced_frequency = 0.0814;
  double vf = 0.7, mach = 0.755;
  FlowUnits u{mach, vf, p.mu};
  double dtau = 0.01;
  PrescribedSinusoid m(s, vf, spec, dtau);
  EXPECT_FALSE(m.responds_to_loads());
  for (int n = 0; n < 500; ++n) {
    SectionMotion pred = m.begin_step();
    SectionMotion after = m.update(AeroLoads{1.0, 2.0, 3.0});  // loads do not move it
    EXPECT_EQ(pred.alpha, after.alpha);
    m.accept();
  }
  SectionMotion x = m.motion();
  double tplus = mach * u.tflow_from_tau(x.tau);
  EXPECT_NEAR(x.alpha / kDeg, 0.016 + 2.51 * std::sin(2 * 0.0814 * tplus), 1e-12);
  // Rates are d/dtau.
  EXPECT_NEAR(x.alphadot, 2.51 * kDeg * m.omega() * std::cos(m.omega() * x.tau), 1e-14);
}

namespace {
// Release (no aerodynamic loads) and one period of mode 1 of free vibration; returns the
// largest h/b error against the exact modal solution from the state at the release.
double release_error(const TypicalSection& s, int spp, bool check_forced) {
  const double w1 = s.omega()(0), T1 = 2 * M_PI / w1, dtau = T1 / spp;
  ReleaseSpec spec;  // 1 degree, three periods of mode 1, nose-up first
  ReleaseMotion up(s, 0.6, spec, dtau, StartMethod::SteadyState);
  spec.sign = -1;
  ReleaseMotion down(s, 0.6, spec, dtau, StartMethod::SteadyState);
  EXPECT_NEAR(up.release_tau(), 3 * T1, 1e-12);
  AeroLoads none;
  auto step = [&]() {
    for (ReleaseMotion* m : {&up, &down}) {
      m->begin_step();
      m->update(none);
      m->accept();
    }
  };
  for (int n = 0; n < 3 * spp; ++n) {
    step();
    if (!check_forced) continue;
    SectionMotion a = up.motion();
    EXPECT_EQ(a.h_over_b, 0.0);
    EXPECT_NEAR(a.alpha, 1.0 * kDeg * std::sin(w1 * a.tau), 1e-15);
    EXPECT_EQ(down.motion().alpha, -a.alpha);
    EXPECT_FALSE(up.responds_to_loads());
  }
  SectionMotion r = up.motion();
  Eigen::Vector2d eta0 = s.to_modal({r.h_over_b, r.alpha}),
                  etad0 = s.to_modal({r.hdot, r.alphadot});
  double worst = 0.0;
  for (int n = 0; n < spp; ++n) {
    step();
    EXPECT_TRUE(up.released() && up.responds_to_loads());
    SectionMotion a = up.motion();
    EXPECT_EQ(down.motion().h_over_b, -a.h_over_b);  // the sign flips the whole response
    Eigen::Vector2d eta;
    for (int i = 0; i < 2; ++i)
      eta(i) = (oscillator_propagator(s.omega()(i), 0.0, a.tau - r.tau) *
                Eigen::Vector2d(eta0(i), etad0(i)))(0);
    worst = std::max(worst, std::abs(s.to_physical(eta)(0) - a.h_over_b));
  }
  return worst;
}
}  // namespace

TEST(ReleaseMotion, ForcedPitchThenFreeVibrationAtOrderTwo) {
  TypicalSection s(isogai_case_a());
  double e1 = release_error(s, 400, true), e2 = release_error(s, 800, false),
         e3 = release_error(s, 1600, false);
  double p = std::log2(e2 / e3);
  std::printf("release: h/b error after one period %.3e %.3e %.3e, order %.3f\n", e1, e2, e3, p);
  // The elastic BDF2 continues the forced history; the acceleration jump at the
  // release costs nothing beyond the scheme's second order.
  EXPECT_NEAR(p, 2.0, 0.1);
}

TEST(AnalyticCoupledRun, StrongCouplingConverges) {
  TypicalSection s(isogai_case_a());
  MotionSpec m;
  m.release.periods = 1.0;
  double dtau = 2 * M_PI / s.omega()(1) / 64;
  AnalyticCoupledRun run(s, 1.5, m, ThinAirfoilKind::Wagner, dtau, StartMethod::SteadyState);
  run.run(1000);
  const CouplingStats& st = run.stats();
  EXPECT_EQ(st.unconverged_steps, 0);
  // Added-mass ratio ~ 1/mu: a fixed point contracting by ~0.02 per sub-iteration.
  EXPECT_LE(st.max_subiterations_used, 12);
}

// The loop a flow driver runs: begin the step, re-solve with each sub-iteration's
// loads, accept. Converged, the BDF2 residual with the final loads vanishes.
TEST(ElasticSection, SubIterationsDriveTheResidualToZero) {
  TypicalSection s(isogai_case_a());
  const double vf = 2.0, dtau = 0.02;
  ElasticSection e(s, vf, dtau, StartMethod::SteadyState);
  e.initialize(0.0, 1.0 * kDeg, 0.0, 0.0);
  ThinAirfoilAero aero(ThinAirfoilKind::Wagner, s.params().a, s.ustar(vf), dtau,
                       StartMethod::SteadyState);
  aero.initialize(e.motion());
  for (int n = 0; n < 200; ++n) {
    SectionMotion m = e.begin_step();
    aero.begin_step();
    double r0 = e.residual(aero.evaluate(m)).cwiseAbs().maxCoeff();  // after the predictor
    AeroLoads l;
    for (int it = 0; it < 12; ++it) {
      l = aero.evaluate(m);
      m = e.update(l);
    }
    l = aero.evaluate(m);
    double r = e.residual(l).cwiseAbs().maxCoeff();
    // Loads and states are O(1e-2): round-off level, far below the predictor's residual.
    EXPECT_LT(r, 1e-14) << "step " << n << " predictor residual " << r0;
    EXPECT_GT(r0, 1e3 * r);
    e.accept();
    aero.accept();
  }
}

TEST(AnalyticCoupledRun, CheckpointRestoreContinuesBitIdentically) {
  TypicalSection s(isogai_case_a());
  MotionSpec m;
  m.release.periods = 1.0;
  double dtau = 2 * M_PI / s.omega()(1) / 32;
  const double vf = 1.0;
  long long release_step = static_cast<long long>(std::ceil(2 * M_PI / s.omega()(0) / dtau));
  for (long long cut : {release_step / 2, release_step + 100}) {
    AnalyticCoupledRun a(s, vf, m, ThinAirfoilKind::Wagner, dtau, StartMethod::SteadyState);
    a.run(cut);
    std::string state = a.checkpoint();
    a.run(1200);
    AnalyticCoupledRun b(s, vf, m, ThinAirfoilKind::Wagner, dtau, StartMethod::SteadyState);
    b.restore(state);
    b.run(1200);
    SectionMotion x = a.motion(), y = b.motion();
    EXPECT_EQ(x.tau, y.tau);
    EXPECT_EQ(x.h_over_b, y.h_over_b);
    EXPECT_EQ(x.alpha, y.alpha);
    EXPECT_EQ(x.hdot, y.hdot);
    EXPECT_EQ(x.alphadot, y.alphadot);
    EXPECT_EQ(a.loads().cl, b.loads().cl);
    EXPECT_EQ(a.loads().cm_ea, b.loads().cm_ea);
    // The whole continued history matches sample by sample.
    const auto& ra = a.response();
    const auto& rb = b.response();
    ASSERT_EQ(rb.size(), 1201u);  // restarts at the restored state
    for (size_t k = 0; k < rb.size(); ++k) {
      ASSERT_EQ(ra.h_over_b[cut + k], rb.h_over_b[k]) << "cut " << cut << " sample " << k;
      ASSERT_EQ(ra.cl[cut + k], rb.cl[k]);
    }
    // A checkpoint of another model is refused.
    AnalyticCoupledRun c(s, vf, MotionSpec{MotionKind::Free, {0.01}, {}, {}, {}},
                         ThinAirfoilKind::Wagner, dtau, StartMethod::SteadyState);
    EXPECT_THROW(c.restore(state), osprey::InputError);
  }
}
