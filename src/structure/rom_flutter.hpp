// The aeroelastic eigenproblem of the typical section with reduced-order
// aerodynamics (rom.hpp; issue 26, docs/rom.md).
//
// Time scales: the model is discrete in reduced time s = U t / b at its step ds;
// the structure's time is tau = omega_alpha t = s / U*, U* = V_F sqrt(mu), so at
// speed index V_F one model step is dtau = ds / U* (fine steps at high V_F,
// coarse ones at low V_F).
//
// The section is marched with BDF2 at that dtau (the integrator of the coupled
// CFD runs, SPEC §8) and coupled to the model like a strongly coupled run,
//
//   x_{n+1} = A x_n + B q_n,   y_{n+1} = C x_{n+1} + D q_{n+1},
//   M sigma^2 q + C_s sigma q + K q = (V_F^2 / pi) (-dC_l, 2 dC_m)  at n+1,
//
// with sigma the BDF2 difference in tau; its state (x, q_n, q_{n-1}, q'_n,
// q'_{n-1}) has the transition matrix whose eigenvalues z are the coupled
// per-step factors. Since the model's rates are BDF2 differences too, this is
// BDF2 applied to the time-continuous coupled system, and every principal root
// z maps back exactly to its eigenvalue lambda = sigma(z) / dtau per unit tau
// (BDF2's formula; structure::bdf2_preimage for the same map on a fitted
// response). Roots that are BDF2's parasitic roots, or whose |lambda dtau|
// exceeds the model's band (band_factor x k_max x ds: beyond the frequencies the
// identification excited, where the model extrapolates), are unresolved:
// they are reported with ln(z) / dtau, the discrete system's own growth.
#pragma once
#include <complex>
#include <map>
#include <string>
#include <vector>

#include "structure/flutter.hpp"
#include "structure/rom.hpp"
#include "structure/typical_section.hpp"

namespace osprey::structure {

struct RomRoot {
  std::complex<double> lambda;  // per unit tau: growth rate + i omega/omega_alpha
  std::complex<double> z;       // the coupled per-step factor at dtau = ds / U*
  bool resolved = false;
};

// Every root of the coupled system at V_F (conjugate pairs both), and the
// transition matrix's dimension (model order + 8).
std::vector<RomRoot> rom_aeroelastic_roots(const TypicalSection& section, const StateSpaceRom& rom,
                                           double vf, double band_factor);
// The transition matrix itself (for tests: its powers march the coupled system).
Eigen::MatrixXd rom_aeroelastic_transition(const TypicalSection& section, const StateSpaceRom& rom,
                                           double vf);

// One root on a traced branch.
struct RomModeSample {
  double vf = 0.0;
  int branch = 0;
  std::string label;  // "mode 1", "mode 2" (continued from the natural modes) or "aero N"
  double growth_rate = 0.0, frequency_ratio = 0.0;
  bool resolved = false;
};
// The roots with Im >= 0 at each of the ascending `vfs`, tracked into branches
// by nearest continuation from one V_F to the next (the natural modes label the
// branches that start nearest i omega_1 and i omega_2).
std::vector<RomModeSample> trace_rom_modes(const TypicalSection& section, const StateSpaceRom& rom,
                                           const std::vector<double>& vfs, double band_factor);

// Where a traced branch's growth rate changes sign between two consecutive
// resolved samples: linear interpolation between them (the crossing lies in
// [vf_lo, vf_hi]). Every branch, so a mode that is not the least stable one
// has its crossings too.
struct RomModeCrossing {
  int branch = 0;
  std::string label;
  double vf = 0.0, vf_lo = 0.0, vf_hi = 0.0, frequency_ratio = 0.0;
  bool onset = true;  // stable below, unstable above
};
std::vector<RomModeCrossing> rom_mode_crossings(const std::vector<RomModeSample>& samples);

// The flutter search's aerodynamic model: eigenvalues of the section with the
// model of each Mach number (a model of Mach 0, the incompressible stand-in,
// serves every Mach number). The search decides by the resolved roots, and by
// any unresolved root outside the unit circle (a discrete instability of the
// coupled system, which no resolved root explains: reported, never ignored).
class RomAeroModel : public AeroModel {
 public:
  RomAeroModel(const SectionParams& section, std::vector<StateSpaceRom> models, double band_factor);
  std::string name() const override { return "rom"; }
  StabilityEvaluation evaluate(double mach, double vf) override;
  const StateSpaceRom& model(double mach) const;  // InputError when there is none

 private:
  SectionParams params_;
  std::vector<StateSpaceRom> models_;
  double band_factor_;
};

}  // namespace osprey::structure
