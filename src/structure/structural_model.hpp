// The structural side of the coupling loop behind one interface: the elastic
// typical section (modal BDF2), prescribed sinusoidal pitch/heave, and the
// seed's release procedure (forced pitch for a few periods, then free; seed
// §2.4, SPEC §8). The flow driver (or the analytic stand-in) runs
//
//   motion = model.begin_step();           // predicted state at tau + dtau
//   repeat: motion = model.update(loads);  // loads of the current sub-iteration
//   model.accept();
//
// and never needs to know which kind of motion it is coupled to.
#pragma once
#include <memory>
#include <string>

#include "structure/coupling.hpp"
#include "structure/modal_bdf2.hpp"
#include "structure/typical_section.hpp"

namespace osprey::structure {

class StructuralModel {
 public:
  virtual ~StructuralModel() = default;
  virtual double dtau() const = 0;
  virtual double tau() const = 0;  // time of the last accepted state
  // Opens step tau -> tau + dtau and returns the predicted motion there.
  virtual SectionMotion begin_step() = 0;
  // Re-solves the open step with the loads of the current flow sub-iteration.
  virtual SectionMotion update(const AeroLoads& loads) = 0;
  virtual void accept() = 0;
  // Current iterate inside a step, the accepted state outside.
  virtual SectionMotion motion() const = 0;
  // False while the motion is prescribed (sub-iterating on the structure is then pointless).
  virtual bool responds_to_loads() const = 0;
  // Exact (hex-float) text of the whole state; restore() continues bit-identically.
  virtual std::string checkpoint() const = 0;
  virtual void restore(const std::string& state) = 0;
};

// Free elastic section: modal BDF2 of TypicalSection at speed index vf.
class ElasticSection : public StructuralModel {
 public:
  ElasticSection(const TypicalSection& section, double vf, double dtau, StartMethod start);
  // Initial state (h/b, alpha in radians, rates per tau) and, if known, the loads there
  // (used for the first predictor and the reported acceleration).
  void initialize(double h_over_b, double alpha, double hdot, double alphadot, double tau0 = 0.0,
                  const AeroLoads& loads0 = {});
  // Starts from a motion the section actually followed (release): the current
  // state, the one a step earlier, and the loads at both.
  void initialize_from_history(const SectionMotion& prev, const SectionMotion& cur,
                               const AeroLoads& loads_prev, const AeroLoads& loads_cur);

  double dtau() const override { return integ_.dtau(); }
  double tau() const override { return integ_.tau(); }
  SectionMotion begin_step() override;
  SectionMotion update(const AeroLoads& loads) override;
  void accept() override;
  SectionMotion motion() const override;
  bool responds_to_loads() const override { return true; }
  std::string checkpoint() const override;
  void restore(const std::string& state) override;

  const TypicalSection& section() const { return section_; }
  const ModalBdf2& integrator() const { return integ_; }
  double vf() const { return vf_; }
  // BDF2 residual of the open step for these loads (strong-coupling monitor).
  Eigen::Matrix2d residual(const AeroLoads& loads) const;

 private:
  TypicalSection section_;
  double vf_;
  ModalBdf2 integ_;
  Eigen::Vector2d q_iter_ = Eigen::Vector2d::Zero();  // modal force of the open step
  Eigen::Vector2d q_n_ = Eigen::Vector2d::Zero(), q_nm1_ = Eigen::Vector2d::Zero();
  int n_loads_ = 0;  // accepted modal forces known (0, 1, 2): predictor order
};

// Sinusoidal pitch and heave about a mean, at reduced frequency
// kappa = omega b / U, i.e. omega / omega_alpha = kappa V_F sqrt(mu) (3.1):
//   alpha = alpha_m + alpha_0 sin(omega tau),  h/b = h_m + h_0 sin(omega tau + phi_h).
struct SinusoidSpec {
  double pitch_mean_deg = 0.0;
  double pitch_amplitude_deg = 0.0;
  double heave_mean = 0.0;       // h/b
  double heave_amplitude = 0.0;  // h/b
  double heave_phase_deg = 0.0;
  double reduced_frequency = 0.1;
};

// Seed release procedure: alpha = sign * amplitude * sin(omega_r tau), h = 0, for
// `periods` periods of omega_r (a natural frequency), then the section is free.
struct ReleaseSpec {
  double amplitude_deg = 1.0;
  double periods = 3.0;
  int mode = 1;          // natural frequency of this mode (1 or 2) ...
  double frequency = 0;  // ... unless a positive omega_r / omega_alpha is given here
  int sign = 1;          // +1 nose-up first, -1 nose-down first
};

// Initial state of a free run.
struct InitialState {
  double h_over_b = 0.0, alpha_deg = 0.0, hdot = 0.0, alphadot_deg = 0.0;
};

// A designed small excitation of h/b and alpha for identifying the aerodynamics
// (excitation.hpp): its signal over the reduced time s = U t / b.
enum class ExcitationSignal { Multisine, Pulses };
const char* excitation_signal_name(ExcitationSignal s);

struct ExcitationSpec {
  ExcitationSignal signal = ExcitationSignal::Multisine;
  double alpha_deg = 0.2;  // peak pitch amplitude
  double h_over_b = 0.02;  // peak heave amplitude
  double k_max = 0.5;      // highest reduced frequency omega b / U excited
  double length = 240.0;   // record length, semichords travelled
  double ramp = 0.0;       // multisine: smooth start over this many semichords (0: length / 10)
  int variant = 0;         // multisine: line parity and phases (excitation.hpp)
};

enum class MotionKind { Free, Release, Sinusoidal, Excitation };
const char* motion_kind_name(MotionKind k);

struct MotionSpec {
  MotionKind kind = MotionKind::Release;
  InitialState initial;
  ReleaseSpec release;
  SinusoidSpec sinusoid;
  ExcitationSpec excitation;
};

class PrescribedSinusoid : public StructuralModel {
 public:
  PrescribedSinusoid(const TypicalSection& section, double vf, const SinusoidSpec& spec,
                     double dtau, double tau0 = 0.0);
  double dtau() const override { return dt_; }
  double tau() const override { return tau0_ + static_cast<double>(steps_) * dt_; }
  SectionMotion begin_step() override;
  SectionMotion update(const AeroLoads& loads) override;
  void accept() override;
  SectionMotion motion() const override;
  bool responds_to_loads() const override { return false; }
  std::string checkpoint() const override;
  void restore(const std::string& state) override;
  double omega() const { return omega_; }  // omega / omega_alpha
  SectionMotion at(double tau) const;      // the prescribed motion at any time

 private:
  TypicalSection section_;
  SinusoidSpec spec_;
  double omega_, dt_, tau0_;
  long long steps_ = 0;
  bool in_step_ = false;
};

class ReleaseMotion : public StructuralModel {
 public:
  ReleaseMotion(const TypicalSection& section, double vf, const ReleaseSpec& spec, double dtau,
                StartMethod start);
  double dtau() const override { return dt_; }
  double tau() const override;
  SectionMotion begin_step() override;
  SectionMotion update(const AeroLoads& loads) override;
  void accept() override;
  SectionMotion motion() const override;
  bool responds_to_loads() const override { return released_; }
  std::string checkpoint() const override;
  void restore(const std::string& state) override;

  double release_tau() const { return tau_release_; }  // end of the forced phase (nominal)
  double omega() const { return omega_r_; }
  bool released() const { return released_; }
  SectionMotion forced(double tau) const;  // the forced motion at any time

 private:
  TypicalSection section_;
  ReleaseSpec spec_;
  double omega_r_, tau_release_, dt_;
  ElasticSection elastic_;
  bool released_ = false;
  bool in_step_ = false;
  long long steps_ = 0;  // forced steps taken
  AeroLoads loads_iter_, loads_n_, loads_nm1_;
};

// The model a MotionSpec describes.
std::unique_ptr<StructuralModel> make_structural_model(const TypicalSection& section, double vf,
                                                       const MotionSpec& motion, double dtau,
                                                       StartMethod start);

// Time at which the structure becomes free (0 for a free run, the release time
// for the release procedure, +infinity for a prescribed motion).
double free_response_start(const TypicalSection& section, const MotionSpec& motion);

}  // namespace osprey::structure
