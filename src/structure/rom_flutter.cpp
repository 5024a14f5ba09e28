#include "structure/rom_flutter.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/error.hpp"

namespace osprey::structure {

Eigen::MatrixXd rom_aeroelastic_transition(const TypicalSection& section, const StateSpaceRom& rom,
                                           double vf) {
  const double us = section.ustar(vf);
  if (!(us > 0) || !(rom.ds > 0))
    throw InputError("rom aeroelastic analysis: V_F must be positive");
  const int nr = rom.order(), n = nr + 8;
  const double dt = rom.ds / us, c0 = 1.5 / dt;
  const Eigen::Matrix2d& m = section.mass();
  const Eigen::Matrix2d& k = section.stiffness();
  const Eigen::Matrix2d cs = section.damping_matrix();
  // F = (V_F^2 / pi) T (dC_l, dC_m), T = diag(-1, 2) (SPEC §8).
  const Eigen::Matrix2d ft = (vf * vf / M_PI) * Eigen::Vector2d(-1.0, 2.0).asDiagonal();
  const Eigen::Matrix2d id = Eigen::Matrix2d::Identity();
  // State (x_n, q_n, q_{n-1}, q'_n, q'_{n-1}); blocks of the maps from it.
  const int iq = nr, iqm = nr + 2, iv = nr + 4, ivm = nr + 6;
  Eigen::MatrixXd xn = Eigen::MatrixXd::Zero(nr, n);  // x_{n+1} = A x_n + B q_n
  xn.leftCols(nr) = rom.A;
  xn.block(0, iq, nr, 2) = rom.B;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(2, n), h = Eigen::MatrixXd::Zero(2, n);
  g.block(0, iq, 2, 2) = (2.0 / dt) * id;  // (4 q_n - q_{n-1}) / (2 dtau)
  g.block(0, iqm, 2, 2) = (-0.5 / dt) * id;
  h.block(0, iv, 2, 2) = (2.0 / dt) * id;  // (4 q'_n - q'_{n-1}) / (2 dtau)
  h.block(0, ivm, 2, 2) = (-0.5 / dt) * id;
  // q'_{n+1} = c0 q_{n+1} - g and M (c0 q'_{n+1} - h) + C_s q'_{n+1} + K q_{n+1} = F_{n+1}:
  // [c0 (c0 M + C_s) + K - F_T D] q_{n+1} = (c0 M + C_s) g + M h + F_T C x_{n+1}.
  const Eigen::Matrix2d mc = c0 * m + cs;
  const Eigen::Matrix2d s = c0 * mc + k - ft * rom.D;
  const Eigen::MatrixXd rhs = mc * g + m * h + ft * rom.C * xn;
  const Eigen::MatrixXd qn = s.fullPivLu().solve(rhs);
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(n, n);
  phi.topRows(nr) = xn;
  phi.block(iq, 0, 2, n) = qn;
  phi.block(iqm, iq, 2, 2) = id;
  phi.block(iv, 0, 2, n) = c0 * qn - g;
  phi.block(ivm, iv, 2, 2) = id;
  return phi;
}

std::vector<RomRoot> rom_aeroelastic_roots(const TypicalSection& section, const StateSpaceRom& rom,
                                           double vf, double band_factor) {
  const Eigen::MatrixXd phi = rom_aeroelastic_transition(section, rom, vf);
  Eigen::EigenSolver<Eigen::MatrixXd> es(phi, false);
  if (es.info() != Eigen::Success) throw InputError("rom aeroelastic analysis: eigenvalues failed");
  const double dt = rom.ds / section.ustar(vf);
  const double band = band_factor * rom.k_max * rom.ds;  // in |lambda dtau| = |s ds|
  std::vector<RomRoot> out;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    RomRoot r;
    r.z = es.eigenvalues()(i);
    if (std::abs(r.z) < 1e-300) {
      // A pure delay state of the model: infinitely fast, no continuous counterpart.
      r.lambda = {-INFINITY, 0.0};
      out.push_back(r);
      continue;
    }
    const std::complex<double> w = bdf2_sigma(r.z);
    r.resolved = bdf2_principal(r.z) && std::abs(w) <= band;
    r.lambda = r.resolved ? w / dt : std::log(r.z) / dt;
    out.push_back(r);
  }
  return out;
}

std::vector<RomModeSample> trace_rom_modes(const TypicalSection& section, const StateSpaceRom& rom,
                                           const std::vector<double>& vfs, double band_factor) {
  struct Branch {
    int id;
    std::string label;
    std::complex<double> last;
    bool active;
  };
  std::vector<Branch> br;
  std::vector<RomModeSample> out;
  int aero = 0;
  for (size_t k = 0; k < vfs.size(); ++k) {
    std::vector<RomRoot> roots;
    for (const RomRoot& r : rom_aeroelastic_roots(section, rom, vfs[k], band_factor))
      if (r.lambda.imag() >= 0.0 && std::isfinite(r.lambda.real())) roots.push_back(r);
    std::vector<int> owner(roots.size(), -1);
    if (k == 0) {
      // The natural modes: the roots nearest i omega_1 and i omega_2.
      for (int mode = 0; mode < 2; ++mode) {
        const std::complex<double> target(0.0, section.omega()(mode));
        int best = -1;
        for (size_t j = 0; j < roots.size(); ++j)
          if (owner[j] < 0 && (best < 0 || std::abs(roots[j].lambda - target) <
                                               std::abs(roots[best].lambda - target)))
            best = static_cast<int>(j);
        if (best < 0) continue;
        owner[best] = static_cast<int>(br.size());
        br.push_back({static_cast<int>(br.size()), "mode " + std::to_string(mode + 1),
                      roots[best].lambda, true});
      }
    } else {
      // Greedy nearest continuation: the closest (branch, root) pairs first.
      std::vector<std::tuple<double, int, int>> pairs;
      for (size_t b = 0; b < br.size(); ++b)
        if (br[b].active)
          for (size_t j = 0; j < roots.size(); ++j)
            pairs.emplace_back(std::abs(roots[j].lambda - br[b].last), static_cast<int>(b),
                               static_cast<int>(j));
      std::sort(pairs.begin(), pairs.end());
      std::vector<char> taken(br.size(), 0);
      for (const auto& [d, b, j] : pairs)
        if (!taken[b] && owner[j] < 0) taken[b] = 1, owner[j] = b;
      for (size_t b = 0; b < br.size(); ++b)
        if (!taken[b]) br[b].active = false;
    }
    for (size_t j = 0; j < roots.size(); ++j) {
      if (owner[j] < 0) {
        owner[j] = static_cast<int>(br.size());
        br.push_back(
            {static_cast<int>(br.size()), "aero " + std::to_string(++aero), roots[j].lambda, true});
      }
      Branch& b = br[owner[j]];
      b.last = roots[j].lambda;
      out.push_back({vfs[k], b.id, b.label, roots[j].lambda.real(), roots[j].lambda.imag(),
                     roots[j].resolved});
    }
  }
  return out;
}

std::vector<RomModeCrossing> rom_mode_crossings(const std::vector<RomModeSample>& samples) {
  std::map<int, std::vector<const RomModeSample*>> by_branch;
  for (const RomModeSample& s : samples)
    if (s.resolved) by_branch[s.branch].push_back(&s);
  std::vector<RomModeCrossing> out;
  for (const auto& [b, v] : by_branch)
    for (size_t i = 1; i < v.size(); ++i) {
      const RomModeSample &a = *v[i - 1], &c = *v[i];
      if (!((a.growth_rate < 0) != (c.growth_rate < 0))) continue;
      const double t = a.growth_rate / (a.growth_rate - c.growth_rate);
      out.push_back({b, a.label, a.vf + t * (c.vf - a.vf), a.vf, c.vf,
                     a.frequency_ratio + t * (c.frequency_ratio - a.frequency_ratio),
                     c.growth_rate >= 0});
    }
  std::sort(out.begin(), out.end(), [](auto& x, auto& y) { return x.vf < y.vf; });
  return out;
}

// ---------------------------------------------------------------- RomAeroModel

RomAeroModel::RomAeroModel(const SectionParams& section, std::vector<StateSpaceRom> models,
                           double band_factor)
    : params_(section), models_(std::move(models)), band_factor_(band_factor) {
  if (models_.empty()) throw InputError("rom aerodynamics: no model");
  TypicalSection check(section);
}

const StateSpaceRom& RomAeroModel::model(double mach) const {
  for (const StateSpaceRom& m : models_)
    if (std::abs(m.mach - mach) <= 1e-9) return m;
  if (models_.size() == 1 && models_.front().mach == 0.0) return models_.front();  // incompressible
  throw InputError("rom aerodynamics: no identified model for Mach " + std::to_string(mach));
}

StabilityEvaluation RomAeroModel::evaluate(double mach, double vf) {
  SectionParams p = params_;
  p.vf = vf;
  const TypicalSection s(p);
  StabilityEvaluation e;
  e.mach = mach;
  e.vf = vf;
  for (const RomRoot& r : rom_aeroelastic_roots(s, model(mach), vf, band_factor_))
    if (r.resolved || std::abs(r.z) >= 1.0) e.eigenvalues.push_back(r.lambda);
  if (e.eigenvalues.empty())
    throw InputError("rom aerodynamics: no root of the coupled system at V_F " +
                     std::to_string(vf) + " lies in the identified band");
  return e;
}

}  // namespace osprey::structure
