#include "structure/structural_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "structure/excitation.hpp"
#include "structure/state_io.hpp"

namespace osprey::structure {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Fills the modal coordinates of a motion whose physical state is set.
void set_modal(const TypicalSection& s, SectionMotion& m) {
  Eigen::Vector2d eta = s.to_modal({m.h_over_b, m.alpha});
  Eigen::Vector2d etadot = s.to_modal({m.hdot, m.alphadot});
  m.eta = {eta(0), eta(1)};
  m.etadot = {etadot(0), etadot(1)};
}

void put_loads(StateWriter& w, const std::string& p, const AeroLoads& l) {
  w.put(p + ".cl", l.cl);
  w.put(p + ".cm_ea", l.cm_ea);
  w.put(p + ".cd", l.cd);
}

AeroLoads get_loads(StateReader& r, const std::string& p) {
  AeroLoads l;
  l.cl = r.real(p + ".cl");
  l.cm_ea = r.real(p + ".cm_ea");
  l.cd = r.real(p + ".cd");
  return l;
}

void expect_model(StateReader& r, const std::string& name) {
  std::string m = r.word("model");
  if (m != name)
    throw InputError("structural checkpoint: written by model '" + m + "', restored into '" + name +
                     "'");
}

}  // namespace

const char* motion_kind_name(MotionKind k) {
  switch (k) {
    case MotionKind::Free:
      return "free";
    case MotionKind::Release:
      return "release";
    case MotionKind::Sinusoidal:
      return "sinusoidal";
    case MotionKind::Excitation:
      return "excitation";
  }
  return "?";
}

// ---------------------------------------------------------------- ElasticSection

ElasticSection::ElasticSection(const TypicalSection& section, double vf, double dtau,
                               StartMethod start)
    : section_(section), vf_(vf), integ_(section.omega(), section.damping(), dtau, start) {}

void ElasticSection::initialize(double h_over_b, double alpha, double hdot, double alphadot,
                                double tau0, const AeroLoads& loads0) {
  integ_.initialize(section_.to_modal({h_over_b, alpha}), section_.to_modal({hdot, alphadot}),
                    tau0);
  q_n_ = q_iter_ = section_.modal_force(loads0.cl, loads0.cm_ea, vf_);
  q_nm1_ = q_n_;
  n_loads_ = 1;
}

void ElasticSection::initialize_from_history(const SectionMotion& prev, const SectionMotion& cur,
                                             const AeroLoads& loads_prev,
                                             const AeroLoads& loads_cur) {
  integ_.initialize(section_.to_modal({cur.h_over_b, cur.alpha}),
                    section_.to_modal({cur.hdot, cur.alphadot}), cur.tau);
  integ_.set_previous(section_.to_modal({prev.h_over_b, prev.alpha}),
                      section_.to_modal({prev.hdot, prev.alphadot}));
  q_nm1_ = section_.modal_force(loads_prev.cl, loads_prev.cm_ea, vf_);
  q_n_ = q_iter_ = section_.modal_force(loads_cur.cl, loads_cur.cm_ea, vf_);
  n_loads_ = 2;
}

SectionMotion ElasticSection::begin_step() {
  integ_.begin_step();
  // Predictor: loads extrapolated linearly from the last two accepted steps.
  q_iter_ = n_loads_ >= 2 ? Eigen::Vector2d(2.0 * q_n_ - q_nm1_) : q_n_;
  integ_.solve(q_iter_);
  return motion();
}

SectionMotion ElasticSection::update(const AeroLoads& loads) {
  q_iter_ = section_.modal_force(loads.cl, loads.cm_ea, vf_);
  integ_.solve(q_iter_);
  return motion();
}

Eigen::Matrix2d ElasticSection::residual(const AeroLoads& loads) const {
  return integ_.residual(section_.modal_force(loads.cl, loads.cm_ea, vf_));
}

void ElasticSection::accept() {
  integ_.accept();
  q_nm1_ = q_n_;
  q_n_ = q_iter_;
  n_loads_ = std::min(n_loads_ + 1, 2);
}

SectionMotion ElasticSection::motion() const {
  SectionMotion m;
  m.tau = integ_.tau() + (integ_.in_step() ? integ_.dtau() : 0.0);
  Eigen::Vector2d eta = integ_.eta(), etadot = integ_.etadot();
  Eigen::Vector2d etaddot = integ_.etaddot(integ_.in_step() ? q_iter_ : q_n_);
  Eigen::Vector2d q = section_.to_physical(eta), qd = section_.to_physical(etadot),
                  qdd = section_.to_physical(etaddot);
  m.h_over_b = q(0), m.alpha = q(1);
  m.hdot = qd(0), m.alphadot = qd(1);
  m.hddot = qdd(0), m.alphaddot = qdd(1);
  m.eta = {eta(0), eta(1)};
  m.etadot = {etadot(0), etadot(1)};
  return m;
}

std::string ElasticSection::checkpoint() const {
  StateWriter w;
  w.put("model", std::string("elastic"));
  w.put("vf", vf_);
  integ_.write(w, "bdf2.");
  for (int i = 0; i < 2; ++i) {
    std::string k = std::to_string(i + 1);
    w.put("q_iter" + k, q_iter_(i));
    w.put("q_n" + k, q_n_(i));
    w.put("q_nm1" + k, q_nm1_(i));
  }
  w.put("n_loads", static_cast<long long>(n_loads_));
  return w.str();
}

void ElasticSection::restore(const std::string& state) {
  StateReader r(state, "elastic section");
  expect_model(r, "elastic");
  if (r.real("vf") != vf_) throw InputError("elastic section: checkpoint has a different V_F");
  integ_.read(r, "bdf2.");
  for (int i = 0; i < 2; ++i) {
    std::string k = std::to_string(i + 1);
    q_iter_(i) = r.real("q_iter" + k);
    q_n_(i) = r.real("q_n" + k);
    q_nm1_(i) = r.real("q_nm1" + k);
  }
  n_loads_ = static_cast<int>(r.integer("n_loads"));
}

// ---------------------------------------------------------------- PrescribedSinusoid

PrescribedSinusoid::PrescribedSinusoid(const TypicalSection& section, double vf,
                                       const SinusoidSpec& spec, double dtau, double tau0)
    : section_(section),
      spec_(spec),
      omega_(spec.reduced_frequency * section.ustar(vf)),
      dt_(dtau),
      tau0_(tau0) {
  if (!(dtau > 0)) throw InputError("prescribed motion: dtau must be positive");
  if (!(spec.reduced_frequency > 0))
    throw InputError("prescribed motion: motion.reduced_frequency must be positive");
}

SectionMotion PrescribedSinusoid::at(double t) const {
  SectionMotion m;
  m.tau = t;
  double w = omega_, ph = spec_.heave_phase_deg * kDeg;
  double a0 = spec_.pitch_amplitude_deg * kDeg, am = spec_.pitch_mean_deg * kDeg;
  m.alpha = am + a0 * std::sin(w * t);
  m.alphadot = a0 * w * std::cos(w * t);
  m.alphaddot = -a0 * w * w * std::sin(w * t);
  m.h_over_b = spec_.heave_mean + spec_.heave_amplitude * std::sin(w * t + ph);
  m.hdot = spec_.heave_amplitude * w * std::cos(w * t + ph);
  m.hddot = -spec_.heave_amplitude * w * w * std::sin(w * t + ph);
  set_modal(section_, m);
  return m;
}

SectionMotion PrescribedSinusoid::begin_step() {
  if (in_step_) throw std::logic_error("PrescribedSinusoid::begin_step: step not accepted");
  in_step_ = true;
  return motion();
}

SectionMotion PrescribedSinusoid::update(const AeroLoads&) {
  return motion();
}

void PrescribedSinusoid::accept() {
  if (!in_step_) throw std::logic_error("PrescribedSinusoid::accept outside a step");
  in_step_ = false;
  ++steps_;
}

SectionMotion PrescribedSinusoid::motion() const {
  return at(tau() + (in_step_ ? dt_ : 0.0));
}

std::string PrescribedSinusoid::checkpoint() const {
  StateWriter w;
  w.put("model", std::string("sinusoid"));
  w.put("tau0", tau0_);
  w.put("steps", steps_);
  w.put("in_step", static_cast<long long>(in_step_));
  return w.str();
}

void PrescribedSinusoid::restore(const std::string& state) {
  StateReader r(state, "prescribed sinusoid");
  expect_model(r, "sinusoid");
  tau0_ = r.real("tau0");
  steps_ = r.integer("steps");
  in_step_ = r.integer("in_step") != 0;
}

// ---------------------------------------------------------------- ReleaseMotion

ReleaseMotion::ReleaseMotion(const TypicalSection& section, double vf, const ReleaseSpec& spec,
                             double dtau, StartMethod start)
    : section_(section), spec_(spec), dt_(dtau), elastic_(section, vf, dtau, start) {
  if (spec.mode != 1 && spec.mode != 2)
    throw InputError("release motion: motion.release_mode must be 1 or 2");
  if (spec.sign != 1 && spec.sign != -1)
    throw InputError("release motion: motion.release_sign must be +1 or -1");
  if (!(spec.periods >= 0)) throw InputError("release motion: motion.release_periods must be >= 0");
  omega_r_ = spec.frequency > 0 ? spec.frequency : section.omega()(spec.mode - 1);
  tau_release_ = spec.periods * 2.0 * M_PI / omega_r_;
  SectionMotion m0 = forced(0.0);
  elastic_.initialize(m0.h_over_b, m0.alpha, m0.hdot, m0.alphadot, 0.0);
  if (tau_release_ <= 0.0) released_ = true;  // no forcing: a free run from rest
}

SectionMotion ReleaseMotion::forced(double t) const {
  SectionMotion m;
  m.tau = t;
  double amp = spec_.sign * spec_.amplitude_deg * kDeg, w = omega_r_;
  m.alpha = amp * std::sin(w * t);
  m.alphadot = amp * w * std::cos(w * t);
  m.alphaddot = -amp * w * w * std::sin(w * t);
  set_modal(section_, m);
  return m;
}

double ReleaseMotion::tau() const {
  return released_ ? elastic_.tau() : static_cast<double>(steps_) * dt_;
}

SectionMotion ReleaseMotion::begin_step() {
  if (in_step_) throw std::logic_error("ReleaseMotion::begin_step: step not accepted");
  in_step_ = true;
  // Release at the first step boundary at or after the nominal release time;
  // the elastic BDF2 continues the history the forced motion actually had.
  if (!released_ && tau() >= tau_release_ - 1e-9 * dt_) {
    double t = tau();
    elastic_.initialize_from_history(forced(t - dt_), forced(t), loads_nm1_, loads_n_);
    released_ = true;
  }
  if (released_) return elastic_.begin_step();
  return forced(tau() + dt_);
}

SectionMotion ReleaseMotion::update(const AeroLoads& loads) {
  if (released_) return elastic_.update(loads);
  loads_iter_ = loads;
  return forced(tau() + dt_);
}

void ReleaseMotion::accept() {
  if (!in_step_) throw std::logic_error("ReleaseMotion::accept outside a step");
  in_step_ = false;
  if (released_) {
    elastic_.accept();
    return;
  }
  loads_nm1_ = loads_n_;
  loads_n_ = loads_iter_;
  ++steps_;
}

SectionMotion ReleaseMotion::motion() const {
  if (released_) return elastic_.motion();
  return forced(tau() + (in_step_ ? dt_ : 0.0));
}

std::string ReleaseMotion::checkpoint() const {
  StateWriter w;
  w.put("model", std::string("release"));
  w.put("released", static_cast<long long>(released_));
  w.put("in_step", static_cast<long long>(in_step_));
  w.put("steps", steps_);
  put_loads(w, "loads_iter", loads_iter_);
  put_loads(w, "loads_n", loads_n_);
  put_loads(w, "loads_nm1", loads_nm1_);
  return w.str() + elastic_.checkpoint();
}

void ReleaseMotion::restore(const std::string& state) {
  StateReader r(state, "release motion");
  expect_model(r, "release");
  released_ = r.integer("released") != 0;
  in_step_ = r.integer("in_step") != 0;
  steps_ = r.integer("steps");
  loads_iter_ = get_loads(r, "loads_iter");
  loads_n_ = get_loads(r, "loads_n");
  loads_nm1_ = get_loads(r, "loads_nm1");
  // The elastic part follows as its own record.
  auto at = state.find("model elastic");
  if (at == std::string::npos)
    throw InputError("release motion: checkpoint lacks the elastic state");
  elastic_.restore(state.substr(at));
}

// ---------------------------------------------------------------- factory

std::unique_ptr<StructuralModel> make_structural_model(const TypicalSection& section, double vf,
                                                       const MotionSpec& motion, double dtau,
                                                       StartMethod start) {
  switch (motion.kind) {
    case MotionKind::Free: {
      auto e = std::make_unique<ElasticSection>(section, vf, dtau, start);
      const InitialState& s = motion.initial;
      e->initialize(s.h_over_b, s.alpha_deg * kDeg, s.hdot, s.alphadot_deg * kDeg, 0.0);
      return e;
    }
    case MotionKind::Release:
      return std::make_unique<ReleaseMotion>(section, vf, motion.release, dtau, start);
    case MotionKind::Sinusoidal:
      return std::make_unique<PrescribedSinusoid>(section, vf, motion.sinusoid, dtau);
    case MotionKind::Excitation:
      return std::make_unique<PrescribedExcitation>(section, vf, motion.excitation, dtau);
  }
  throw std::logic_error("unknown motion kind");
}

double free_response_start(const TypicalSection& section, const MotionSpec& motion) {
  switch (motion.kind) {
    case MotionKind::Free:
      return 0.0;
    case MotionKind::Release: {
      const ReleaseSpec& r = motion.release;
      double w = r.frequency > 0 ? r.frequency : section.omega()(std::clamp(r.mode, 1, 2) - 1);
      return r.periods * 2.0 * M_PI / w;
    }
    case MotionKind::Sinusoidal:
    case MotionKind::Excitation:
      return std::numeric_limits<double>::infinity();
  }
  return 0.0;
}

}  // namespace osprey::structure
