// BDF2 time integration of the modal equations (SPEC §8, seed (2.11)-(2.14)):
//   X_i' = A_i X_i + f_i,  X_i = (eta_i, eta_i'),  A_i = [[0, 1], [-omega_i^2, -2 xi_i omega_i]],
//   f_i = (0, Q_i),
// discretised with the same second-order backward difference as the flow (SPEC §7):
//   R*_i(X) = (3 X - 4 X^n + X^{n-1}) / (2 dtau) - A_i X - f_i(Q^{n+1}) = 0.
//
// Real-valued form. The seed diagonalises A_i (2.15)-(2.21) and marches the two
// decoupled complex equations in pseudo time; its eigenvectors contain
// sqrt(xi^2 - 1), imaginary for xi < 1 and singular at xi = 1. Diagonalising
// is a change of variables X = P Z applied to a linear system, so the BDF2
// equations in Z are the BDF2 equations in X multiplied by P^{-1}: both have the
// same solution. This class solves the 2x2 real system per mode directly
// (always non-singular: det = c (c + 2 xi omega) + omega^2 > 0 with c = 3/(2 dtau)),
// which is valid for every xi >= 0 (see docs/structure.md).
//
// Strong coupling: begin_step() opens step n -> n+1, then solve(Q) (or
// pseudo_step(Q, dt*)) any number of times with the loads of the current flow
// sub-iteration, then accept(). The residual can be inspected at any time.
#pragma once
#include <Eigen/Dense>
#include <string>

namespace osprey::structure {

class StateWriter;
class StateReader;

// How the first step is taken when no state before the initial one is known.
enum class StartMethod {
  SteadyState,    // X^{-1} = X^0: BDF2 from the first step; exact when starting from a steady state
  BackwardEuler,  // first step backward Euler, BDF2 afterwards
  Exact           // X^{-1} = exp(-A dtau) X^0: the free (unforced) motion one step earlier
};
const char* start_method_name(StartMethod s);

// exp(A t) for A = [[0, 1], [-omega^2, -2 xi omega]] (any sign of t; xi < 1, = 1, > 1).
Eigen::Matrix2d oscillator_propagator(double omega, double xi, double t);

// What BDF2 makes of an undamped oscillation y' = i omega y (per unit tau, step
// dtau): its principal root z of (3/2 - i omega dtau) z^2 - 2 z + 1/2 = 0 gives
// the growth rate ln|z| / dtau (negative: numerical damping, about
// -omega^4 dtau^3 / 4 for small omega dtau) and the frequency arg z / dtau (a lag).
// The same map applies to every eigenvalue of a linear system marched by BDF2,
// e.g. the coupled aeroelastic modes (docs/unsteady.md, time step).
struct Bdf2Image {
  double growth_rate = 0.0, frequency = 0.0;
};
Bdf2Image bdf2_image(double omega, double dtau);
// The frequency omega whose BDF2 image has the frequency `observed` (the
// inverse of bdf2_image().frequency; observed x dtau must lie below 2.2, as
// arg z never exceeds 3 pi / 4; InputError otherwise).
double bdf2_true_frequency(double observed, double dtau);
// The eigenvalue s = growth_rate + i frequency of y' = s y whose BDF2 principal
// root is z = exp((growth + i frequency) dtau), the per-step factor a fit of a
// BDF2 response measures: s = (3 - 4/z + 1/z^2) / (2 dtau), BDF2's own formula,
// so the inverse is exact. For a linear system marched by BDF2 (flow and
// structure in the coupled runs) it is the time-continuous (dtau -> 0)
// eigenvalue of the fitted mode. frequency x dtau must lie in [0, 2.2) as for
// bdf2_true_frequency (InputError otherwise).
Bdf2Image bdf2_preimage(double growth_rate, double frequency, double dtau);

class ModalBdf2 {
 public:
  ModalBdf2(const Eigen::Vector2d& omega, const Eigen::Vector2d& xi, double dtau,
            StartMethod start);

  // Accepted state at tau0; the state before it follows the start method.
  void initialize(const Eigen::Vector2d& eta, const Eigen::Vector2d& etadot, double tau0 = 0.0);
  // Gives the state one step before the accepted one (a history the structure
  // actually followed, e.g. a prescribed motion before release): BDF2 at once.
  void set_previous(const Eigen::Vector2d& eta_prev, const Eigen::Vector2d& etadot_prev);

  void begin_step();  // the iterate starts from the accepted state
  // R* of the current iterate for modal forces q at tau^{n+1}: row i = mode i,
  // column 0 = the eta equation, column 1 = the eta' equation.
  Eigen::Matrix2d residual(const Eigen::Vector2d& q) const;
  // Sets the iterate to the exact zero of R* for these forces.
  void solve(const Eigen::Vector2d& q);
  // One point-implicit pseudo-time step of dX/dt* = -R*: (I/dt* + dR*/dX) dX = -R*.
  // dt* -> infinity is solve(); repeated steps with fixed q converge to it.
  void pseudo_step(const Eigen::Vector2d& q, double dtstar);
  void accept();

  double dtau() const { return dt_; }
  double tau() const { return tau_; }  // time of the accepted state
  long long steps() const { return steps_; }
  bool in_step() const { return in_step_; }
  // Whether the open (or next) step uses BDF2 weights; false for a backward-Euler start.
  bool bdf2_weights() const { return have_prev_; }
  const Eigen::Vector2d& omega() const { return omega_; }
  const Eigen::Vector2d& xi() const { return xi_; }

  // Current iterate inside a step, the accepted state outside.
  const Eigen::Vector2d& eta() const { return eta_; }
  const Eigen::Vector2d& etadot() const { return etadot_; }
  // eta'' from the modal equation at the iterate (equal to the BDF2 difference
  // of eta' once R* = 0).
  Eigen::Vector2d etaddot(const Eigen::Vector2d& q) const;

  void write(StateWriter& w, const std::string& prefix) const;
  void read(StateReader& r, const std::string& prefix);

 private:
  void weights(double& c0, double& c1, double& c2) const;
  Eigen::Vector2d omega_, xi_;
  double dt_;
  StartMethod start_;
  Eigen::Vector2d eta_n_ = Eigen::Vector2d::Zero(), etadot_n_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d eta_nm1_ = Eigen::Vector2d::Zero(), etadot_nm1_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d eta_ = Eigen::Vector2d::Zero(), etadot_ = Eigen::Vector2d::Zero();
  bool have_prev_ = false;
  bool in_step_ = false;
  double tau0_ = 0.0, tau_ = 0.0;
  long long steps_ = 0;
};

}  // namespace osprey::structure
