#include "structure/rom.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "structure/excitation.hpp"

namespace osprey::structure {
namespace {

constexpr int kIn = 2, kOut = 2;

double rms(const Eigen::VectorXd& v) {
  return v.size() > 0 ? std::sqrt(v.squaredNorm() / static_cast<double>(v.size())) : 0.0;
}

// The balanced realization of order n from the Hankel SVD (ERA).
StateSpaceRom realise(const Eigen::MatrixXd& u, const Eigen::VectorXd& sv, const Eigen::MatrixXd& v,
                      const Eigen::MatrixXd& h1, const Eigen::MatrixXd& d, int n) {
  const Eigen::VectorXd sh = sv.head(n).cwiseSqrt();
  const Eigen::VectorXd sih = sh.cwiseInverse();
  StateSpaceRom r;
  r.A = sih.asDiagonal() * (u.leftCols(n).transpose() * h1 * v.leftCols(n)) * sih.asDiagonal();
  r.B = (sh.asDiagonal() * v.leftCols(n).transpose()).leftCols(kIn);
  r.C = (u.leftCols(n) * sh.asDiagonal()).topRows(kOut);
  r.D = d;
  return r;
}

// Why a model is not admissible ("" when it is): a discrete pole on or outside
// the unit circle, or a resolved one (principal BDF2 root within the band)
// whose time-continuous preimage is not in the left half plane.
std::string inadmissible(const StateSpaceRom& r, double band) {
  const Eigen::VectorXcd z = r.A.eigenvalues();
  for (int i = 0; i < z.size(); ++i) {
    if (!(std::abs(z(i)) < 1.0)) return "pole |z| = " + std::to_string(std::abs(z(i))) + " >= 1";
    if (std::abs(z(i)) < 1e-12 || !bdf2_principal(z(i))) continue;
    const std::complex<double> w = bdf2_sigma(z(i));
    if (std::abs(w) <= band && !(w.real() < 0.0))
      return "resolved pole with Re(s ds) = " + std::to_string(w.real()) + " >= 0";
  }
  return "";
}

// The Markov parameters of the observer gains `theta` (q x npar, from the
// least squares of regressor phi with its SVD `ls`), the ERA and the order
// criterion; `regularization` is recorded (0: plain least squares).
IdentificationResult okid_era_from(const Eigen::BDCSVD<Eigen::MatrixXd>& ls,
                                   const Eigen::MatrixXd& theta, double regularization,
                                   const Eigen::MatrixXd& phi, const Eigen::MatrixXd& us,
                                   const Eigen::MatrixXd& ys, const Eigen::Vector2d& su,
                                   const Eigen::Vector2d& sy, const IdentificationRecord& rec,
                                   int p, const OkidEraOptions& o);

}  // namespace

std::vector<std::complex<double>> StateSpaceRom::poles() const {
  const Eigen::VectorXcd z = A.eigenvalues();
  return {z.data(), z.data() + z.size()};
}

std::complex<double> bdf2_sigma(std::complex<double> z) {
  const std::complex<double> zi = 1.0 / z;
  return (3.0 - 4.0 * zi + zi * zi) / 2.0;
}

bool bdf2_principal(std::complex<double> z) {
  // The roots of (3 - 2w) z^2 - 4 z + 1 = 0 are 1 / (2 -+ r), r = sqrt(1 + 2w)
  // (the product form avoids 0/0 at w = 3/2); 1 / (2 - r) with the principal
  // square root tends to 1 as w -> 0 (the parasitic root to 1/3).
  const std::complex<double> r = std::sqrt(1.0 + 2.0 * bdf2_sigma(z));
  const std::complex<double> zp = 1.0 / (2.0 - r), zq = 1.0 / (2.0 + r);
  return std::abs(z - zp) <= std::abs(z - zq);
}

Eigen::MatrixXd simulate(const StateSpaceRom& rom, const Eigen::MatrixXd& u) {
  if (u.rows() != rom.B.cols())
    throw InputError("rom: the inputs have " + std::to_string(u.rows()) + " channels, the model " +
                     std::to_string(rom.B.cols()));
  Eigen::MatrixXd y(rom.C.rows(), u.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(rom.A.rows());
  for (Eigen::Index k = 0; k < u.cols(); ++k) {
    y.col(k) = rom.C * x + rom.D * u.col(k);
    x = rom.A * x + rom.B * u.col(k);
  }
  return y;
}

Eigen::VectorXd relative_error(const Eigen::MatrixXd& y, const Eigen::MatrixXd& yhat) {
  Eigen::VectorXd e(y.rows());
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    const double n = y.row(i).norm();
    e(i) = n > 0 ? (y.row(i) - yhat.row(i)).norm() / n : 0.0;
  }
  return e;
}

IdentificationRecord record_from_response(const ResponseSeries& r, double ds) {
  IdentificationRecord rec;
  const long n = static_cast<long>(r.size());
  rec.ds = ds;
  rec.u.resize(2, n);
  rec.y.resize(2, n);
  for (long k = 0; k < n; ++k) {
    rec.u.col(k) << r.h_over_b[k], r.alpha_deg[k] * M_PI / 180.0;
    rec.y.col(k) << r.cl[k] - r.cl[0], r.cm[k] - r.cm[0];
  }
  return rec;
}

IdentificationResult identify_okid_era(const IdentificationRecord& rec, const OkidEraOptions& o) {
  const long n_s = rec.size();
  if (rec.u.rows() != kIn || rec.y.rows() != kOut || rec.y.cols() != n_s)
    throw InputError(
        "rom identification: a record needs 2 input and 2 output rows of equal length");
  if (!rec.u.allFinite() || !rec.y.allFinite())
    throw InputError("rom identification: the record holds a non-finite value");
  if (!(rec.ds > 0)) throw InputError("rom identification: the record's step must be positive");
  // Per-channel scaling: h/b, alpha, C_l and C_m differ by orders of magnitude.
  Eigen::Vector2d su, sy;
  for (int i = 0; i < 2; ++i) {
    su(i) = rms(rec.u.row(i).transpose());
    sy(i) = rms(rec.y.row(i).transpose());
    if (!(su(i) > 0))
      throw InputError(std::string("rom identification: the input ") + (i == 0 ? "h/b" : "alpha") +
                       " is zero throughout: not identifiable");
    if (!(sy(i) > 0))
      throw InputError(std::string("rom identification: the output ") + (i == 0 ? "C_l" : "C_m") +
                       " is zero throughout");
  }
  const Eigen::MatrixXd us = su.cwiseInverse().asDiagonal() * rec.u;
  const Eigen::MatrixXd ys = sy.cwiseInverse().asDiagonal() * rec.y;

  // OKID: y_k = D u_k + sum_{i=1..p} (P_i u_{k-i} + Q_i y_{k-i}), the observer
  // form with the observer's poles at the origin for p q >= n (deadbeat), so
  // that p past samples determine y_k exactly for noise-free data. The record
  // starts from rest: samples before k = 0 are zero, and every k is an equation.
  const int m = kIn, q = kOut;
  int p = o.observer_order;
  if (p <= 0) p = std::clamp(static_cast<int>((n_s / 4 - m) / (m + q)), 2, 40);
  const int npar = m + p * (m + q);
  if (n_s < 2 * npar)
    throw InputError("rom identification: a record of " + std::to_string(n_s) +
                     " samples is too short for rom.observer_order = " + std::to_string(p) + " (" +
                     std::to_string(npar) +
                     " unknowns per output; give a longer rom.length or a smaller order)");
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(n_s, npar);
  for (long k = 0; k < n_s; ++k) {
    phi.block(k, 0, 1, m) = us.col(k).transpose();
    for (int i = 1; i <= p && k - i >= 0; ++i) {
      phi.block(k, m + (i - 1) * (m + q), 1, m) = us.col(k - i).transpose();
      phi.block(k, m + (i - 1) * (m + q) + m, 1, q) = ys.col(k - i).transpose();
    }
  }
  Eigen::BDCSVD<Eigen::MatrixXd> ls(phi, Eigen::ComputeThinU | Eigen::ComputeThinV);
  try {
    return okid_era_from(ls, ls.solve(ys.transpose()).transpose(), 0.0, phi, us, ys, su, sy, rec, p,
                         o);
  } catch (const InputError& plain) {
    // Outputs that move almost in proportion (C_m ~ -0.9 C_l when the load
    // acts at a fixed point, as with the shocks near the trailing edge at
    // M 0.95) make the regressor nearly singular: the minimum-norm least
    // squares then gives large, cancelling observer gains Q_i whose recursion
    // for the system Markov parameters grows without bound. Tikhonov
    // regularisation, theta = V S (S^2 + lambda^2)^-1 U^T y, bounds the gains;
    // of the lambdas (relative to the largest singular value) whose model is
    // admissible, the one with the smallest fit error of the identification
    // record is taken (never the validation record, which stays independent).
    const Eigen::VectorXd sv = ls.singularValues();
    const Eigen::MatrixXd uty = ls.matrixU().transpose() * ys.transpose();
    IdentificationResult best;
    bool found = false;
    for (double rel : {1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3}) {
      const double lam = rel * sv(0);
      const Eigen::VectorXd f =
          sv.array() / (sv.array().square() + lam * lam);  // filter factors / s
      const Eigen::MatrixXd theta = (ls.matrixV() * f.asDiagonal() * uty).transpose();
      try {
        IdentificationResult r = okid_era_from(ls, theta, rel, phi, us, ys, su, sy, rec, p, o);
        if (!found || r.fit_error.mean() < best.fit_error.mean()) best = std::move(r);
        found = true;
      } catch (const InputError&) {
      }
    }
    if (!found)
      throw InputError(std::string(plain.what()) +
                       "; regularised least squares (lambda 1e-9 to 1e-3 of the largest singular "
                       "value) gave no admissible model either");
    return best;
  }
}

namespace {

IdentificationResult okid_era_from(const Eigen::BDCSVD<Eigen::MatrixXd>& ls,
                                   const Eigen::MatrixXd& theta, double regularization,
                                   const Eigen::MatrixXd& phi, const Eigen::MatrixXd& us,
                                   const Eigen::MatrixXd& ys, const Eigen::Vector2d& su,
                                   const Eigen::Vector2d& sy, const IdentificationRecord& rec,
                                   int p, const OkidEraOptions& o) {
  const int m = kIn, q = kOut;
  IdentificationResult res;
  res.observer_order = p;
  res.regularization = regularization;
  const Eigen::VectorXd lsv = ls.singularValues();
  // Condition over the singular values the solve uses (the regressor is rank
  // deficient by design when p q exceeds the system's order).
  int used = 0;
  while (used < lsv.size() && lsv(used) > ls.threshold() * lsv(0)) ++used;
  res.regression_condition = used > 0 ? lsv(0) / lsv(used - 1) : INFINITY;
  res.regression_residual = (phi * theta.transpose() - ys.transpose()).norm() / ys.norm();

  // System Markov parameters Y_k = C A^{k-1} B from the observer's:
  // Y_0 = D, Y_k = P_k + sum_{i=1..min(k,p)} Q_i Y_{k-i} (P_k = 0 beyond p).
  int blocks = o.markov_blocks > 0 ? o.markov_blocks : std::max(2 * p, 20);
  res.markov_blocks = blocks;
  std::vector<Eigen::MatrixXd> y(2 * blocks + 2);
  y[0] = theta.leftCols(m);
  for (int k = 1; k < static_cast<int>(y.size()); ++k) {
    y[k] = k <= p ? Eigen::MatrixXd(theta.block(0, m + (k - 1) * (m + q), q, m))
                  : Eigen::MatrixXd::Zero(q, m);
    for (int i = 1; i <= std::min(k, p); ++i)
      y[k] += theta.block(0, m + (i - 1) * (m + q) + m, q, q) * y[k - i];
  }
  // ERA: H(0)_{ij} = Y_{i+j+1}, H(1)_{ij} = Y_{i+j+2}.
  Eigen::MatrixXd h0(q * blocks, m * blocks), h1(q * blocks, m * blocks);
  for (int i = 0; i < blocks; ++i)
    for (int j = 0; j < blocks; ++j) {
      h0.block(q * i, m * j, q, m) = y[i + j + 1];
      h1.block(q * i, m * j, q, m) = y[i + j + 2];
    }
  Eigen::BDCSVD<Eigen::MatrixXd> hsvd(h0, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = hsvd.singularValues();
  res.hankel_singular_values.assign(sv.data(), sv.data() + sv.size());
  // Orders beyond the numerical rank of H(0) have no realization (S^{-1/2} of
  // round-off): singular values below 1e-12 of the largest, about what the
  // least squares leaves of noise-free data.
  int rank = 0;
  while (rank < sv.size() && sv(rank) > 1e-12 * sv(0)) ++rank;
  res.numerical_rank = rank;
  int nmax = o.max_order > 0 ? o.max_order : std::min(p * q, 60);
  nmax = std::min(nmax, rank);
  if (o.order > 0 && o.order > rank)
    throw InputError("rom identification: key 'rom.order': " + std::to_string(o.order) +
                     " exceeds the numerical rank " + std::to_string(rank) +
                     " of the Hankel matrix");
  const int lo = o.order > 0 ? o.order : 1, hi = o.order > 0 ? o.order : nmax;
  double best = INFINITY;
  std::vector<StateSpaceRom> models;
  for (int n = lo; n <= hi; ++n) {
    StateSpaceRom r = realise(hsvd.matrixU(), sv, hsvd.matrixV(), h1, y[0], n);
    OrderCandidate c;
    c.order = n;
    c.why = inadmissible(r, o.band);
    c.admissible = c.why.empty();
    c.fit_error = relative_error(ys, simulate(r, us)).mean();
    if (!std::isfinite(c.fit_error)) c.admissible = false, c.why = "non-finite response";
    if (c.admissible) best = std::min(best, c.fit_error);
    res.candidates.push_back(c);
    models.push_back(std::move(r));
  }
  // Errors below kRoundoff are equal: round-off of the least squares and of
  // the realization, not a property of the data.
  constexpr double kRoundoff = 1e-10;
  int chosen = -1;
  for (size_t i = 0; i < res.candidates.size() && chosen < 0; ++i)
    if (res.candidates[i].admissible &&
        res.candidates[i].fit_error <= std::max((1.0 + o.order_tolerance) * best, kRoundoff))
      chosen = static_cast<int>(i);
  if (chosen < 0)
    throw InputError(
        "rom identification: no admissible model among orders " + std::to_string(lo) + "-" +
        std::to_string(hi) + " (" +
        (res.candidates.empty() ? std::string("none tried") : res.candidates.back().why) + ")");
  StateSpaceRom r = models[chosen];
  // Back to physical units: u_s = S_u^{-1} u, y = S_y y_s.
  r.B = r.B * su.cwiseInverse().asDiagonal();
  r.C = sy.asDiagonal() * r.C;
  r.D = sy.asDiagonal() * r.D * su.cwiseInverse().asDiagonal();
  r.ds = rec.ds;
  res.rom = r;
  res.fit_error = relative_error(rec.y, simulate(r, rec.u));
  return res;
}

}  // namespace

// ---------------------------------------------------------------- design

double RomOptions::ds() const {
  return 2.0 * M_PI / (k_max * steps_per_period);
}

ExcitationSpec RomOptions::identification_signal() const {
  ExcitationSpec x;
  x.signal = signal;
  x.alpha_deg = alpha_deg;
  x.h_over_b = h_over_b;
  x.k_max = k_max;
  x.length = length;
  x.variant = 0;
  return x;
}

ExcitationSpec RomOptions::validation_signal_spec() const {
  ExcitationSpec x = identification_signal();
  x.signal = validation_signal;
  x.length = validation_length > 0 ? validation_length : length;
  x.variant = 1;  // a multisine: other phases, heave and pitch lines swapped
  return x;
}

ExcitationSpec RomOptions::linearity_signal() const {
  ExcitationSpec x = identification_signal();
  x.alpha_deg *= linearity_factor;
  x.h_over_b *= linearity_factor;
  return x;
}

OkidEraOptions RomOptions::okid_era() const {
  OkidEraOptions o;
  o.observer_order = observer_order;
  o.max_order = max_order;
  o.order = order;
  o.order_tolerance = order_tolerance;
  o.band = band_factor * k_max * ds();
  return o;
}

// ---------------------------------------------------------------- analytic stand-in

IdentificationRecord thin_airfoil_record(double a, ThinAirfoilKind kind, const ExcitationSpec& x,
                                         double ds) {
  // U* = 1: tau is the reduced time s, and the excitation's step in tau is ds.
  SectionParams p;
  p.vf = 1.0 / std::sqrt(p.mu);
  const TypicalSection section(p);
  PrescribedExcitation motion(section, p.vf, x, ds);
  ThinAirfoilAero aero(kind, a, 1.0, ds, StartMethod::SteadyState);
  const long long steps = motion.steps_for_record();
  IdentificationRecord r;
  r.ds = ds;
  r.u = Eigen::MatrixXd::Zero(2, steps + 1);
  r.y = Eigen::MatrixXd::Zero(2, steps + 1);
  const AeroLoads l0 = aero.initialize(motion.motion());  // at rest: zero loads
  r.y.col(0) << l0.cl, l0.cm_ea;
  for (long long n = 1; n <= steps; ++n) {
    const SectionMotion m = motion.begin_step();
    aero.begin_step();
    const AeroLoads l = aero.evaluate(m);
    aero.accept();
    motion.accept();
    r.u.col(n) << m.h_over_b, m.alpha;
    r.y.col(n) << l.cl, l.cm_ea;
  }
  return r;
}

RomIdentification identify_and_validate(IdentificationRecord identification,
                                        IdentificationRecord validation,
                                        IdentificationRecord linearity, const RomOptions& o,
                                        double mach, double cl0, double cm0) {
  RomIdentification r;
  r.id = identify_okid_era(identification, o.okid_era());
  r.id.rom.mach = mach;
  r.id.rom.k_max = o.k_max;
  r.id.rom.cl0 = cl0;
  r.id.rom.cm0 = cm0;
  r.identification_model = simulate(r.id.rom, identification.u);
  if (validation.size() > 0) {
    if (validation.ds != identification.ds)
      throw InputError("rom: the validation record has another step than the identification");
    r.validation_model = simulate(r.id.rom, validation.u);
    r.validation_error = relative_error(validation.y, r.validation_model);
  }
  if (linearity.size() > 0) {
    if (linearity.size() != identification.size())
      throw InputError("rom: the linearity record differs in length from the identification");
    // Same signal at f times the amplitude: a linear response is f times the first.
    r.linearity_difference = relative_error(identification.y, linearity.y / o.linearity_factor);
  }
  r.identification = std::move(identification);
  r.validation = std::move(validation);
  r.linearity = std::move(linearity);
  return r;
}

RomIdentification identify_thin_airfoil(double a, ThinAirfoilKind kind, const RomOptions& o) {
  const double ds = o.ds();
  IdentificationRecord lin;
  if (o.linearity_check) lin = thin_airfoil_record(a, kind, o.linearity_signal(), ds);
  return identify_and_validate(thin_airfoil_record(a, kind, o.identification_signal(), ds),
                               thin_airfoil_record(a, kind, o.validation_signal_spec(), ds),
                               std::move(lin), o, 0.0, 0.0, 0.0);
}

}  // namespace osprey::structure
