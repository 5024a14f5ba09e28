// Reduced-order unsteady aerodynamics identified from designed small motions
// (issue 26, docs/rom.md): a discrete-time state-space model of the loads
// (C_l, C_m about the elastic axis, minus their steady values) against the
// section's position (h/b, alpha) and, implicitly, its rates,
//
//   x_{k+1} = A x_k + B u_k,   y_k = C x_k + D u_k,   u = (h/b, alpha [rad]),  y = (dC_l, dC_m),
//
// in reduced time s = U t / b at the identification step ds (semichords). The
// rates are the BDF2 differences of the positions at that step (the
// identification runs prescribe exactly those, excitation.hpp), so the model
// maps the position samples to the loads as the flow marched by BDF2 does:
// for the linearised flow x' = J x + G_q q + G_v q', y = H x + E q, its
// transfer function is Hd(z) = Hc(sigma(z)) with Hc(s) = H (s - J)^{-1} (G_q + s G_v) + E
// and sigma(z) = (3 - 4/z + 1/z^2) / (2 ds), the BDF2 difference operator.
//
// Identification: OKID (observer/Kalman filter identification; Juang, Phan,
// Horta & Longman 1993, J. Guid. Control Dyn. 16(2), 320-329): a least-squares
// fit of the observer Markov parameters of an ARX-type model with p past
// samples (exact for noise-free data of a system of order <= p q from rest),
// recovery of the system Markov parameters Y_k = C A^{k-1} B, then ERA
// (eigensystem realization algorithm; Juang & Pappa 1985, J. Guid. Control
// Dyn. 8(5), 620-627): SVD of the block Hankel matrix of the Y_k and the
// balanced realization of order n, A = S^{-1/2} U_n^T H(1) V_n S^{-1/2},
// B = S^{1/2} V_n^T E_m, C = E_q^T U_n S^{1/2}, D = Y_0. The data are scaled
// per channel by their RMS for the fit and the model is scaled back.
//
// Order criterion: among the orders up to the numerical rank of the Hankel
// matrix (singular values above 1e-12 of the largest) whose model is
// admissible (every pole inside the unit circle; every pole whose BDF2
// preimage w = sigma(z) ds lies within the excited band has Re w < 0, i.e.
// the time-continuous model is stable), the smallest whose simulated fit error
// of the identification record (mean over C_l and C_m of ||y - y_model|| / ||y||)
// is within (1 + order_tolerance) of the smallest error of them all (errors
// below 1e-10, round-off of the fit and the realization, count as equal).
#pragma once
#include <Eigen/Dense>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "structure/response.hpp"
#include "structure/structural_model.hpp"
#include "structure/thin_airfoil.hpp"

namespace osprey::structure {

// One excitation run: inputs and outputs at s_k = k ds, k = 0..N-1, from rest
// at k = 0 (zero state, zero inputs before).
struct IdentificationRecord {
  double ds = 0.0;    // step, semichords
  Eigen::MatrixXd u;  // 2 x N: h/b, alpha [rad]
  Eigen::MatrixXd y;  // 2 x N: C_l - C_l0, C_m - C_m0 (about the elastic axis)
  long size() const { return static_cast<long>(u.cols()); }
};

struct StateSpaceRom {
  Eigen::MatrixXd A, B, C, D;
  double ds = 0.0;              // step in semichords travelled (s = U t / b)
  double k_max = 0.0;           // highest reduced frequency of the identification signal
  double mach = 0.0;            // the flow it describes (0 for the incompressible model)
  double cl0 = 0.0, cm0 = 0.0;  // steady loads it is linearised about
  int order() const { return static_cast<int>(A.rows()); }
  // Poles z of A, and their BDF2 preimages w = sigma(z) ds (per step).
  std::vector<std::complex<double>> poles() const;
};

struct OkidEraOptions {
  int observer_order = 0;  // p; 0: automatic
  int markov_blocks = 0;   // block rows and columns of the Hankel matrix; 0: automatic
  int max_order = 0;       // 0: automatic (p q, at most 60, at most the numerical rank)
  int order = 0;           // 0: by the criterion
  double order_tolerance = 0.1;
  double band = 1.0;  // |w| = |sigma(z) ds| up to which a pole counts as resolved
};

struct OrderCandidate {
  int order = 0;
  double fit_error = 0.0;  // mean relative error of the simulated identification record
  bool admissible = false;
  std::string why;  // why not admissible
};

struct IdentificationResult {
  StateSpaceRom rom;
  int observer_order = 0, markov_blocks = 0, numerical_rank = 0;
  double regression_condition = 0.0;  // of the scaled OKID regressor
  double regression_residual = 0.0;   // relative residual of the OKID least squares
  // Tikhonov lambda of the least squares relative to its largest singular
  // value: 0 unless the plain least squares gave no admissible model.
  double regularization = 0.0;
  std::vector<double> hankel_singular_values;
  std::vector<OrderCandidate> candidates;
  Eigen::Vector2d fit_error = Eigen::Vector2d::Zero();  // per output, identification record
};

// The (h/b, alpha [rad]) -> (C_l, C_m) record of a response series, the loads
// relative to its first sample, at step ds in s = U t / b.
IdentificationRecord record_from_response(const ResponseSeries& r, double ds);

// Identifies a model from one record (InputError when the record is too short
// for the requested observer order, or no order is admissible).
IdentificationResult identify_okid_era(const IdentificationRecord& r, const OkidEraOptions& o);

// The model's outputs for inputs u (2 x N) from rest.
Eigen::MatrixXd simulate(const StateSpaceRom& rom, const Eigen::MatrixXd& u);
// ||y_i - yhat_i|| / ||y_i|| per output row i (0 where y_i is zero).
Eigen::VectorXd relative_error(const Eigen::MatrixXd& y, const Eigen::MatrixXd& yhat);

// BDF2 difference operator at z per step: w = sigma(z) ds = (3 - 4/z + 1/z^2) / 2.
std::complex<double> bdf2_sigma(std::complex<double> z);
// Whether z is the principal root (the one tending to 1 as w -> 0) of
// (3 - 2 w) z^2 - 4 z + 1 = 0 for its own w = bdf2_sigma(z), not the parasitic one.
bool bdf2_principal(std::complex<double> z);

// The identification design and the model's use (the [rom] options).
struct RomOptions {
  ExcitationSignal signal = ExcitationSignal::Multisine;
  ExcitationSignal validation_signal = ExcitationSignal::Pulses;
  double alpha_deg = 0.2, h_over_b = 0.02;
  double k_max = 0.5;
  double length = 240.0, validation_length = 0.0;
  int steps_per_period = 12;
  int observer_order = 0, max_order = 0, order = 0;
  double order_tolerance = 0.1;
  bool linearity_check = false;
  double linearity_factor = 0.5;
  double band_factor = 2.0;
  int n_sweep = 401;
  double vf_min = 0.2, vf_max = 4.0;
  bool confirm = false;
  double confirm_margin = 0.05;
  // A model that misses its validation record (C_l or C_m) by more than this
  // relative error is not a valid description of the flow (a flow that jumps
  // between states, a nonlinear response): its points are reported, flagged.
  double max_validation_error = 0.2;
  std::vector<std::string> models;

  double ds() const;  // identification step, semichords
  ExcitationSpec identification_signal() const;
  ExcitationSpec validation_signal_spec() const;
  ExcitationSpec linearity_signal() const;  // the identification signal, amplitudes scaled
  OkidEraOptions okid_era() const;
};

// A record of the incompressible thin-airfoil aerodynamics (thin_airfoil.hpp)
// for an excitation: the exactly linear stand-in for the CFD. The model runs
// with U* = 1, so that tau = s.
IdentificationRecord thin_airfoil_record(double a, ThinAirfoilKind kind, const ExcitationSpec& x,
                                         double ds);

// The result of identifying and validating one model (both sources).
struct RomIdentification {
  IdentificationResult id;
  IdentificationRecord identification, validation, linearity;  // linearity: empty unless run
  Eigen::MatrixXd identification_model, validation_model;      // the model's outputs
  Eigen::Vector2d validation_error = Eigen::Vector2d::Zero();
  // Linearity: ||y_small / f - y|| / ||y|| per output (f the amplitude factor), NaN unless run.
  Eigen::Vector2d linearity_difference =
      Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
};
// Whether a model's validation errors (C_l, C_m) are within rom.max_validation_error
// (a NaN error, a failed validation, is not).
inline bool validation_within(const Eigen::Vector2d& error, double max_error) {
  return error(0) <= max_error && error(1) <= max_error;
}
// Identifies from the records and validates (the linearity record may be empty).
RomIdentification identify_and_validate(IdentificationRecord identification,
                                        IdentificationRecord validation,
                                        IdentificationRecord linearity, const RomOptions& o,
                                        double mach, double cl0, double cm0);
// The analytic stand-in: all records from thin_airfoil_record.
RomIdentification identify_thin_airfoil(double a, ThinAirfoilKind kind, const RomOptions& o);

}  // namespace osprey::structure
