// Designed small excitations of the typical section for identifying the
// unsteady aerodynamics (issue 26; docs/rom.md): prescribed histories of h/b and
// alpha in reduced time s = U t / b (semichords travelled; s = U* tau in the
// structure's units, s = 2 M t_flow in the flow's), from rest at s = 0.
//
//   multisine: a sum of sines on the harmonics k_j = j 2 pi / length of the
//              record up to k_max (k = omega b / U, the reduced frequency),
//              heave and pitch on interleaved harmonics (odd / even, swapped by
//              an odd `variant`), so one run excites both DOFs with inputs that
//              are orthogonal over the record; Schroeder's phases
//              (Schroeder 1970, IEEE Trans. Inf. Theory 16, 85-89) for a low
//              crest factor, pseudo-random ones for variants >= 2; a smooth
//              sin^2 ramp over the first `ramp` semichords.
//   pulses:    smooth 1 - cos pulses of width 4 pi / k_max (their first
//              spectral zero at k_max): heave, pitch, both at once (opposite
//              signs), pitch again negative, at 5, 25, 50 and 75 % of the record.
//
// The rates given to the flow are the BDF2 differences of the sampled
// positions, (3 q_n - 4 q_{n-1} + q_{n-2}) / (2 dtau), and the accelerations
// those of the rates, not the analytic derivatives: the flow then sees exactly
// the motion a BDF2-coupled section would give it, so the identified discrete
// model composed with the BDF2 structure is a BDF2 discretisation of the
// time-continuous aeroelastic system and BDF2's map s = (3 - 4/z + 1/z^2) /
// (2 dtau) recovers its eigenvalues exactly (rom_flutter.hpp). For smooth
// signals the difference to the analytic rates is O(dtau^2).
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "structure/structural_model.hpp"  // ExcitationSpec, StructuralModel

namespace osprey::structure {

// The position history of a spec (validated on construction: InputError naming
// the motion.excitation_* key).
class Excitation {
 public:
  explicit Excitation(const ExcitationSpec& spec);
  const ExcitationSpec& spec() const { return spec_; }
  // (h/b, alpha [rad]) at reduced time s; zero for s <= 0.
  Eigen::Vector2d position(double s) const;
  // Multisine: the reduced frequencies of the heave and pitch lines.
  const std::vector<double>& heave_lines() const { return kh_; }
  const std::vector<double>& pitch_lines() const { return ka_; }

 private:
  double multisine(const std::vector<double>& k, const std::vector<double>& phase, double s) const;
  ExcitationSpec spec_;
  std::vector<double> kh_, ph_h_, ka_, ph_a_;
  double norm_h_ = 1.0, norm_a_ = 1.0, ramp_ = 0.0;
};

// A prescribed excitation as a structural model of the coupling loop: position
// samples q_n = excitation(U* tau_n), BDF2-difference rates and accelerations
// (q_n = 0 for n < 0: the section rests before s = 0). Loads are ignored.
class PrescribedExcitation : public StructuralModel {
 public:
  PrescribedExcitation(const TypicalSection& section, double vf, const ExcitationSpec& spec,
                       double dtau);
  double dtau() const override { return dt_; }
  double tau() const override { return static_cast<double>(steps_) * dt_; }
  SectionMotion begin_step() override;
  SectionMotion update(const AeroLoads& loads) override;
  void accept() override;
  SectionMotion motion() const override;
  bool responds_to_loads() const override { return false; }
  std::string checkpoint() const override;
  void restore(const std::string& state) override;
  // The motion at step n (tau = n dtau).
  SectionMotion at_step(long long n) const;
  // Real steps that cover the record (s from 0 to spec.length).
  long long steps_for_record() const;
  double ustar() const { return ustar_; }

 private:
  Eigen::Vector2d q(long long n) const;
  Eigen::Vector2d qdot(long long n) const;
  TypicalSection section_;
  Excitation signal_;
  double ustar_, dt_;
  long long steps_ = 0;
  bool in_step_ = false;
};

}  // namespace osprey::structure
