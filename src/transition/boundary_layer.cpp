// Station equations and the downstream march of one surface (see
// boundary_layer.hpp). The residuals are written from the integral equations
// of SPEC.md §10 / seed (5.4)-(5.5) multiplied by xi/theta and discretised in
// log differences as IBL_CLOSURE.md §3 describes.
#include "transition/boundary_layer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "transition/newton.hpp"

namespace osprey::transition {
namespace {

using detail::newton_solve;
using detail::NewtonSettings;
using detail::Var;

// One point of the discrete equations: a station or an interpolated
// transition point.
struct Node {
  double xi = 0.0;
  double theta = 0.0;
  double dstar = 0.0;
  double amp = 0.0;  // N (laminar) or S = sqrt(C_tau) (turbulent)
  EdgeState e;
  double tw = 1.0;  // T_w/T_e
};

// Closure values at a node for one regime.
struct Props {
  double h = 0, hk = 0, hs = 0, hss = 0, ret = 0, cf = 0, di = 0;
  double us = 0, delta = 0, cq = 0, cft = 0;
  StationGrowth g;
};

class Marcher {
 public:
  Marcher(const SideProblem& p, const BoundaryLayerModel& m, const MarchControls& c)
      : p_(p), m_(m) {
    ns_.max_iterations = c.max_iterations;
    ns_.tolerance = c.tolerance;
    ns_.max_relative_step = c.max_relative_step;
  }

  SideSolution run();

 private:
  Node make_node(double xi, double u, double theta, double dstar, double amp) const {
    Node n;
    n.xi = xi;
    n.theta = theta;
    n.dstar = dstar;
    n.amp = amp;
    n.e = edge_state(u, p_.fs, m_.viscosity);
    n.tw = m_.tw_te > 0.0 ? m_.tw_te : adiabatic_wall_ratio(n.e.me2, m_.recovery, p_.fs.gamma);
    return n;
  }

  // Linear interpolation of theta, delta* and U_e between two nodes (the
  // transition point of IBL_CLOSURE.md §6.4).
  Node interpolate(const Node& a, const Node& b, double w, double amp) const {
    return make_node(a.xi + w * (b.xi - a.xi), a.e.u + w * (b.e.u - a.e.u),
                     a.theta + w * (b.theta - a.theta), a.dstar + w * (b.dstar - a.dstar), amp);
  }

  Props props(const Node& n, Regime r) const;
  Eigen::Vector2d mom_ke(const Node& a, const Props& pa, const Node& b, const Props& pb, Regime r,
                         bool similarity) const;
  double shear_lag(const Node& a, const Props& pa, const Node& b, const Props& pb) const;
  double mean_rate(const Node& a, const Props& pa, const Node& b, const Props& pb,
                   double nb) const {
    return interval_rate(pa.g, pb.g, 0.5 * (a.theta + b.theta), 0.5 * (a.amp + nb), m_.n_crit,
                         m_.envelope);
  }

  bool solve_similarity(Node& out);
  bool solve_laminar(const Node& a, int k, Node& out);
  double goldstein_weight(int k) const;
  bool solve_turbulent(const Node& a, int k, Node& out, bool& inverse);
  bool solve_transition(const Node& a, int k, const Node& guess, bool free, double& w, Node& out,
                        double& n_tr);
  void store(int k, const Node& n, Regime r, bool inverse, bool converged);

  const SideProblem& p_;
  const BoundaryLayerModel& m_;
  NewtonSettings ns_;
  SideSolution sol_;
};

Props Marcher::props(const Node& n, Regime r) const {
  Props q;
  const ClosureModel cm = m_.closure;
  q.h = n.dstar / n.theta;
  q.hk = kinematic_shape(q.h, n.e.me2);
  q.hss = density_shape(q.hk, n.e.me2);
  q.ret = reynolds_theta(n.e, n.theta, p_.fs);
  if (r == Regime::Laminar) {
    q.hs = hstar_laminar(q.hk, cm);
    q.cf = cf_laminar(q.hk, q.ret, cm);
    q.di = di_laminar(q.hk, q.ret, cm);
    q.g = station_growth(q.hk, q.ret, n.theta, m_.envelope, n.tw);
    return q;
  }
  q.hs = hstar_turbulent(q.hk, q.ret, n.e.me2, cm);
  q.cft = cf_turbulent(q.hk, q.ret, n.e.me2, p_.fs.gamma);
  q.cf = cf_turbulent_wall(q.hk, q.ret, n.e.me2, p_.fs.gamma, cm);
  q.us = slip_velocity(q.hs, q.hk, q.h, m_.lag);
  q.delta = bl_thickness(n.theta, q.hk, n.dstar);
  q.cq = sqrt_ctau_eq(q.hk, q.h, q.hs, q.us, q.ret, cm, m_.lag);
  q.di = di_turbulent(q.hk, q.ret, q.hs, q.us, n.amp, q.cft, cm);
  return q;
}

// Momentum and kinetic-energy residuals of the interval a -> b.
//   momentum: dln(theta) + (2 + H - M_e^2) dln(U_e) - dln(xi) (C_f xi/theta)/2 = 0
//   KE:       dln(H*) + (2 H**/H* + 1 - H) dln(U_e) + dln(xi) xi/theta (C_f/2 - 𝒟) = 0
// A similarity station (a = b) takes U_e ~ xi^m: dln(xi) = 1, dln(U_e) = m,
// dln(theta) = (1 - m)/2, dln(H*) = 0.
Eigen::Vector2d Marcher::mom_ke(const Node& a, const Props& pa, const Node& b, const Props& pb,
                                Regime r, bool similarity) const {
  double xlog, ulog, tlog, hlog;
  if (similarity) {
    xlog = 1.0;
    ulog = m_.similarity_m;
    tlog = 0.5 * (1.0 - m_.similarity_m);
    hlog = 0.0;
  } else {
    xlog = std::log(b.xi / a.xi);
    ulog = std::log(b.e.u / a.e.u);
    tlog = std::log(b.theta / a.theta);
    hlog = std::log(pb.hs / pa.hs);
  }
  const double ha = 0.5 * (pa.h + pb.h);
  const double ma = 0.5 * (a.e.me2 + b.e.me2);
  const double hsa = 0.5 * (pa.hs + pb.hs);
  const double hssa = 0.5 * (pa.hss + pb.hss);
  const double xa = 0.5 * (a.xi + b.xi);
  const double ta = 0.5 * (a.theta + b.theta);
  const double hka = 0.5 * (pa.hk + pb.hk);
  const double reta = 0.5 * (pa.ret + pb.ret);
  const double cfm = r == Regime::Laminar
                         ? cf_laminar(hka, reta, m_.closure)
                         : cf_turbulent_wall(hka, reta, ma, p_.fs.gamma, m_.closure);
  const double xot_a = a.xi / a.theta, xot_b = b.xi / b.theta;
  // Mid-interval C_f plus the two end values: second order, and exact at a
  // similarity station.
  const double cfx = 0.5 * cfm * xa / ta + 0.25 * (pa.cf * xot_a + pb.cf * xot_b);
  Eigen::Vector2d res;
  res[0] = tlog + (2.0 + ha - ma) * ulog - 0.5 * xlog * cfx;
  const double w = upwind_weight(pa.hk, pb.hk, 5.0);
  const double cfu = (1.0 - w) * pa.cf * xot_a + w * pb.cf * xot_b;
  const double diu = (1.0 - w) * pa.di * xot_a + w * pb.di * xot_b;
  res[1] = hlog + (2.0 * hssa / hsa + 1.0 - ha) * ulog + xlog * (0.5 * cfu - diu);
  return res;
}

// Shear-lag residual of a turbulent interval, the IBL_CLOSURE.md §5.5 equation
//   (2 delta/S) dS/dxi = K_C (C_tau,EQ^(1/2) - S)
//      + 2 delta D_U { [C_f/2 - (Hhat/(G_A H_k))^2] / (G_B delta*) - dU_e/dxi / U_e }
// multiplied by dxi (DG87: K_C = 5.6, Hhat = H_k - 1).
double Marcher::shear_lag(const Node& a, const Props& pa, const Node& b, const Props& pb) const {
  const LagConstants& c = m_.lag;
  const double w = upwind_weight(pa.hk, pb.hk, 5.0);
  const double s_up = (1.0 - w) * a.amp + w * b.amp;
  const double cq_up = (1.0 - w) * pa.cq + w * pb.cq;
  const double cf_up = (1.0 - w) * pa.cf + w * pb.cf;
  const double hk_up = (1.0 - w) * pa.hk + w * pb.hk;
  const double us_m = 0.5 * (pa.us + pb.us);
  const double delta_m = 0.5 * (pa.delta + pb.delta);
  const double dstar_m = 0.5 * (a.dstar + b.dstar);
  const double ret_m = 0.5 * (pa.ret + pb.ret);
  const bool xf = m_.closure == ClosureModel::Xfoil699;
  const double kc = xf ? c.sc * 1.333 / (1.0 + us_m) : 5.6;
  const double hl = hk_lag(hk_up, ret_m, m_.closure, c);
  const double ga = xf ? c.ga : 6.7, gb = xf ? c.gb : 0.75, dux = xf ? c.dux : 1.0;
  const double q = hl / (ga * hk_up);
  const double uq = (0.5 * cf_up - q * q) / (gb * dstar_m);
  const double dxi = b.xi - a.xi;
  const double slog = std::log(b.amp / a.amp);
  const double ulog = std::log(b.e.u / a.e.u);
  return kc * (cq_up - s_up) * dxi - 2.0 * delta_m * slog + 2.0 * delta_m * dux * (uq * dxi - ulog);
}

bool Marcher::solve_similarity(Node& out) {
  const double xi = p_.xi[0], u = p_.ue[0];
  const EdgeState e = edge_state(u, p_.fs, m_.viscosity);
  // Thwaites' estimate theta^2 = 0.45 nu xi / ((5m + 1) U_e) as the first guess.
  const double th0 =
      std::sqrt(0.45 * kinematic_viscosity(e, p_.fs) * xi / ((5.0 * m_.similarity_m + 1.0) * u));
  Eigen::Vector2d x(th0, 2.2 * th0);
  auto f = [&](const Eigen::Vector2d& v) {
    const Node n = make_node(xi, u, v[0], v[1], 0.0);
    const Props q = props(n, Regime::Laminar);
    return mom_ke(n, q, n, q, Regime::Laminar, true);
  };
  const auto r = newton_solve<2>(x, f, {Var::Positive, Var::Positive}, ns_);
  out = make_node(xi, u, x[0], x[1], 0.0);
  return r.converged;
}

bool Marcher::solve_laminar(const Node& a, int k, Node& out) {
  const double xi = p_.xi[k], u = p_.ue[k];
  const Props pa = props(a, Regime::Laminar);
  auto f = [&](const Eigen::Vector3d& v) {
    const Node b = make_node(xi, u, v[0], v[1], v[2]);
    const Props pb = props(b, Regime::Laminar);
    const Eigen::Vector2d mk = mom_ke(a, pa, b, pb, Regime::Laminar, false);
    const double ra = v[2] - a.amp - mean_rate(a, pa, b, pb, v[2]) * (xi - a.xi);
    return Eigen::Vector3d(mk[0], mk[1], ra);
  };
  const double n0 = a.amp + pa.g.rate * (xi - a.xi);
  Eigen::Vector3d x(a.theta, a.dstar, n0);
  const auto r = newton_solve<3>(x, f, {Var::Positive, Var::Positive, Var::Free}, ns_);
  out = make_node(xi, u, x[0], x[1], x[2]);
  if (!m_.laminar_bubbles) return r.converged;
  if (r.converged && props(out, Regime::Laminar).hk < 3.5 && pa.hk < 3.5) return true;
  // Near laminar separation (the minimum of H*(H_k)) the direct equations
  // have an attached and a separated root, and Newton from the previous state
  // may find either. Further starts at larger H collect both; the root
  // nearest the H_k extrapolated from the two previous stations continues the
  // solution smoothly (into a bubble or out of it).
  double hk_pred = pa.hk;
  if (k >= 2) {
    const BlStation& p2 = sol_.stations[k - 2];
    hk_pred += (pa.hk - p2.hk) * (xi - a.xi) / (a.xi - p2.xi);
  }
  bool found = false;
  double best = 1e300;
  auto consider = [&](const Eigen::Vector3d& y) {
    const Node b = make_node(xi, u, y[0], y[1], y[2]);
    const double d = std::abs(props(b, Regime::Laminar).hk - hk_pred);
    if (d < best) {
      best = d;
      out = b;
      found = true;
    }
  };
  if (r.converged) consider(x);
  const double ha = a.dstar / a.theta;
  for (const double hstart : {ha - 0.3, ha + 0.3, ha + 1.0, 5.0, 7.0}) {
    Eigen::Vector3d y(a.theta, std::max(hstart, 2.0) * a.theta, n0);
    if (newton_solve<3>(y, f, {Var::Positive, Var::Positive, Var::Free}, ns_).converged)
      consider(y);
  }
  return found;
}

bool Marcher::solve_turbulent(const Node& a, int k, Node& out, bool& inverse) {
  const double xi = p_.xi[k];
  const Props pa = props(a, Regime::Turbulent);
  inverse = false;
  {
    // Two starts, as for the transition interval: the previous state and a
    // lower H; the attached (smaller H_k) root is kept.
    const double u = p_.ue[k];
    auto f = [&](const Eigen::Vector3d& v) {
      const Node b = make_node(xi, u, v[0], v[1], v[2]);
      const Props pb = props(b, Regime::Turbulent);
      const Eigen::Vector2d mk = mom_ke(a, pa, b, pb, Regime::Turbulent, false);
      return Eigen::Vector3d(mk[0], mk[1], shear_lag(a, pa, b, pb));
    };
    const double ha = a.dstar / a.theta;
    double best_hk = 1e300;
    for (const double hstart : {ha, std::min(ha, 1.8)}) {
      Eigen::Vector3d x(a.theta, hstart * a.theta, a.amp);
      const auto r = newton_solve<3>(x, f, {Var::Positive, Var::Positive, Var::Positive}, ns_);
      if (!r.converged) continue;
      const Node b = make_node(xi, u, x[0], x[1], x[2]);
      const double hk = props(b, Regime::Turbulent).hk;
      if (hk < best_hk) {
        best_hk = hk;
        out = b;
      }
      if (hk <= std::max(m_.turbulent_hk_max, pa.hk)) return true;
    }
  }
  // Inverse mode: H_k held at the limit, U_e becomes an unknown. The prescribed
  // U_e decelerates faster than an attached layer can follow; the layer is
  // treated as separated and U_e is what the held H_k allows.
  inverse = true;
  const double target = std::max(m_.turbulent_hk_max, pa.hk);
  Eigen::Vector4d x(a.theta, a.dstar, a.amp, std::min(a.e.u, p_.ue[k]));
  auto f = [&](const Eigen::Vector4d& v) {
    const Node b = make_node(xi, v[3], v[0], v[1], v[2]);
    const Props pb = props(b, Regime::Turbulent);
    const Eigen::Vector2d mk = mom_ke(a, pa, b, pb, Regime::Turbulent, false);
    return Eigen::Vector4d(mk[0], mk[1], shear_lag(a, pa, b, pb), pb.hk - target);
  };
  const auto r =
      newton_solve<4>(x, f, {Var::Positive, Var::Positive, Var::Positive, Var::Positive}, ns_);
  out = make_node(xi, x[3], x[0], x[1], x[2]);
  return r.converged;
}

// Transition interval (a laminar, station k turbulent). With `free` the
// transition weight w is an unknown fixed by N_crit - N_a = Abar(a, T) (xi_T -
// xi_a) (IBL_CLOSURE.md §6.4); otherwise w is given (trip, laminar separation).
bool Marcher::solve_transition(const Node& a, int k, const Node& guess, bool free, double& w,
                               Node& out, double& n_tr) {
  const double xi = p_.xi[k], u = p_.ue[k];
  const Props pa = props(a, Regime::Laminar);
  // Residual for the state (theta_k, delta*_k, S_k) and weight ww.
  auto residual = [&](double th, double ds, double s, double ww, double* amp_eq, double* n_at_t) {
    const Node b = make_node(xi, u, th, ds, s);
    const Node tl = interpolate(a, b, ww, m_.n_crit);
    const Props ptl = props(tl, Regime::Laminar);
    const Eigen::Vector2d rl = mom_ke(a, pa, tl, ptl, Regime::Laminar, false);
    // The turbulent part starts at T with S = C_TR(H_k) C_tau,EQ^(1/2) (§5.6);
    // C_tau,EQ does not depend on S, so one closure call gives it.
    Node tt = tl;
    tt.amp = 1.0;
    const Props ptt0 = props(tt, Regime::Turbulent);
    tt.amp = sqrt_ctau_transition(ptt0.hk, ptt0.cq, m_.lag);
    const Props ptt = props(tt, Regime::Turbulent);
    const Props pb = props(b, Regime::Turbulent);
    const Eigen::Vector2d rt = mom_ke(tt, ptt, b, pb, Regime::Turbulent, false);
    const double n_mean = free ? m_.n_crit : a.amp;
    const double abar = mean_rate(a, pa, tl, ptl, n_mean);
    if (amp_eq) *amp_eq = m_.n_crit - a.amp - abar * (tl.xi - a.xi);
    if (n_at_t) *n_at_t = a.amp + abar * (tl.xi - a.xi);
    return Eigen::Vector3d(rl[0] + rt[0], rl[1] + rt[1], shear_lag(tt, ptt, b, pb));
  };
  // Start S from the transition value at the guessed state.
  Node t0 = interpolate(a, guess, w, 1.0);
  const Props pt0 = props(t0, Regime::Turbulent);
  const double s0 = sqrt_ctau_transition(pt0.hk, pt0.cq, m_.lag);
  // The interval equations also have a separated turbulent root (H_k ~ 10);
  // a start below the laminar H finds the attached one, which XFOIL's solutions
  // follow. Both starts are tried; the first attached root wins, else the
  // one with the smaller H_k.
  const double hk_a = pa.hk;
  bool ok = false;
  double ww = w;
  Eigen::Vector3d xs(guess.theta, guess.dstar, s0);
  double best_hk = 1e300;
  for (const double hstart :
       {std::min(guess.dstar / guess.theta, 2.5), guess.dstar / guess.theta}) {
    Eigen::Vector3d xt(guess.theta, hstart * guess.theta, s0);
    double wt = w;
    bool conv;
    if (free) {
      Eigen::Vector4d x(xt[0], xt[1], xt[2], w);
      auto f = [&](const Eigen::Vector4d& v) {
        double r4 = 0.0;
        const Eigen::Vector3d r = residual(v[0], v[1], v[2], v[3], &r4, nullptr);
        return Eigen::Vector4d(r[0], r[1], r[2], r4);
      };
      conv = newton_solve<4>(x, f, {Var::Positive, Var::Positive, Var::Positive, Var::Unit}, ns_)
                 .converged;
      xt = x.head<3>();
      wt = x[3];
    } else {
      auto f = [&](const Eigen::Vector3d& v) {
        return residual(v[0], v[1], v[2], w, nullptr, nullptr);
      };
      conv = newton_solve<3>(xt, f, {Var::Positive, Var::Positive, Var::Positive}, ns_).converged;
    }
    if (!conv) continue;
    const double hk2 = props(make_node(xi, u, xt[0], xt[1], xt[2]), Regime::Turbulent).hk;
    if (hk2 < best_hk) {
      best_hk = hk2;
      xs = xt;
      ww = wt;
      ok = true;
    }
    if (hk2 <= std::max(hk_a, 2.5)) break;
  }
  w = ww;
  residual(xs[0], xs[1], xs[2], ww, nullptr, &n_tr);
  if (free) n_tr = m_.n_crit;
  out = make_node(xi, u, xs[0], xs[1], xs[2]);
  return ok;
}

void Marcher::store(int k, const Node& n, Regime r, bool inverse, bool converged) {
  const Props q = props(n, r);
  BlStation& s = sol_.stations[k];
  s.xi = n.xi;
  s.ue = n.e.u;
  s.theta = n.theta;
  s.dstar = n.dstar;
  s.h = q.h;
  s.hk = q.hk;
  s.hstar = q.hs;
  s.cf = q.cf;
  s.re_theta = q.ret;
  s.me2 = n.e.me2;
  s.nu = kinematic_viscosity(n.e, p_.fs);
  s.tw_te = n.tw;
  s.regime = r;
  s.inverse = inverse;
  s.converged = converged;
  if (r == Regime::Laminar) {
    s.n = n.amp;
    s.s = 0.0;
  } else {
    s.n = sol_.n_tr;
    s.s = n.amp;
  }
  if (!converged) ++sol_.newton_failures;
  if (inverse) ++sol_.inverse_stations;
}

// Weight in (xi_{k-1}, xi_k] of the separation of an interval without a
// laminar solution: C_f^2 of the laminar stations k-2 and k-1 extrapolated
// linearly to 0 (Goldstein 1948: C_f ~ (xi_s - xi)^(1/2) ahead of a
// separation), clamped to [0, 1]; 0 (the interval start) unless both stations
// are converged laminar ones with C_f falling.
double Marcher::goldstein_weight(int k) const {
  if (k < 2) return 0.0;
  const BlStation& s1 = sol_.stations[k - 2];
  const BlStation& s2 = sol_.stations[k - 1];
  if (s1.regime != Regime::Laminar || s2.regime != Regime::Laminar || !s1.converged ||
      !s2.converged || !(s2.cf > 0.0) || !(s1.cf > s2.cf))
    return 0.0;
  const double c1 = s1.cf * s1.cf, c2 = s2.cf * s2.cf;
  const double xs = s2.xi + c2 / (c1 - c2) * (s2.xi - s1.xi);
  return std::clamp((xs - s2.xi) / (p_.xi[k] - s2.xi), 0.0, 1.0);
}

SideSolution Marcher::run() {
  const int n = static_cast<int>(p_.xi.size());
  sol_.stations.assign(n, BlStation{});
  Node a;
  bool ok = solve_similarity(a);
  store(0, a, Regime::Laminar, false, ok);
  Regime regime = Regime::Laminar;
  // A trip at or ahead of the first station acts in the first interval.
  std::optional<double> xi_f = p_.xi_forced;
  for (int k = 1; k < n; ++k) {
    const double xa = p_.xi[k - 1], xb = p_.xi[k];
    Node b;
    if (regime == Regime::Turbulent) {
      bool inv = false;
      ok = solve_turbulent(a, k, b, inv);
      if (!ok) b = make_node(xb, a.e.u, a.theta, a.dstar, a.amp);  // keep the last good state
      store(k, b, Regime::Turbulent, inv, ok);
      const BlStation& s = sol_.stations[k];
      if (!sol_.xi_turbulent_separation && (s.cf <= 0.0 || inv)) {
        const double cfa = sol_.stations[k - 1].cf;
        double xs = xb;
        if (s.cf <= 0.0 && cfa > 0.0) xs = xa + cfa / (cfa - s.cf) * (xb - xa);
        sol_.xi_turbulent_separation = xs;
      }
      a = b;
      continue;
    }
    Node lam;
    const bool lam_ok = solve_laminar(a, k, lam);
    // Candidate transition points in (xa, xb] as weights; the earliest wins.
    const double w_forced =
        xi_f && *xi_f <= xb ? std::clamp((*xi_f - xa) / (xb - xa), 0.0, 1.0) : 2.0;
    // Laminar separation: transition is set there (seed 5.1, direct method).
    // Without a converged laminar solution the layer cannot follow the
    // prescribed deceleration: the separation is put at the interval start.
    double w_sep = 2.0;
    if (!lam_ok) {
      w_sep = m_.extrapolate_singular_separation ? goldstein_weight(k) : 0.0;
    } else {
      const double cfb = props(lam, Regime::Laminar).cf;
      const double cfa = sol_.stations[k - 1].cf;
      if (cfb <= 0.0) w_sep = cfa > 0.0 ? cfa / (cfa - cfb) : 0.0;
    }
    if (m_.laminar_bubbles && lam_ok) {
      // Record the first laminar separation and march on through the bubble.
      if (w_sep <= 1.0 && !sol_.xi_laminar_separation)
        sol_.xi_laminar_separation = xa + w_sep * (xb - xa);
      w_sep = 2.0;
    }
    // Free transition. When the laminar solution reaches N_crit the interval
    // is solved with the transition point as an unknown. When there is no
    // laminar solution at all, N may still reach N_crit inside the interval
    // (the edge speed then already carries the turbulent layer's
    // displacement, as XFOIL's does): the same solve is tried, and the
    // separation point is only the fallback.
    const Node guess = lam_ok ? lam : make_node(xb, p_.ue[k], a.theta, a.dstar, a.amp);
    double w_free = 2.0, n_free = 0.0;
    Node b_free;
    bool free_ok = false;
    const bool reaches = lam_ok && lam.amp > m_.n_crit;
    if (reaches || !lam_ok) {
      const double rate = props(a, Regime::Laminar).g.rate;
      double w0 = reaches ? (m_.n_crit - a.amp) / (lam.amp - a.amp)
                          : (m_.n_crit - a.amp) / std::max(rate * (xb - xa), 1e-300);
      w0 = std::clamp(w0, 0.0, 1.0);
      w_free = w0;
      free_ok = solve_transition(a, k, guess, true, w_free, b_free, n_free);
      if (!free_ok) w_free = reaches ? w0 : 2.0;
      // Without a laminar solution the separation point is only a fallback.
      if (!lam_ok && free_ok) w_sep = 2.0;
    }
    double w = std::min({w_forced, w_free, w_sep});
    TransitionKind kind = TransitionKind::None;
    if (w <= 1.0) {
      kind = w == w_free     ? TransitionKind::Free
             : w == w_forced ? TransitionKind::Forced
                             : TransitionKind::LaminarSeparation;
    }
    if (kind == TransitionKind::None) {
      store(k, lam, Regime::Laminar, false, true);
      a = lam;
      continue;
    }
    double n_tr = 0.0;
    double wt = w;
    if (kind == TransitionKind::Free && free_ok) {
      b = b_free;
      n_tr = n_free;
      ok = true;
    } else {
      ok = solve_transition(a, k, guess, false, wt, b, n_tr);
      if (kind == TransitionKind::Free) n_tr = m_.n_crit;
    }
    sol_.kind = kind;
    sol_.transition_station = k;
    sol_.transition_weight = wt;
    sol_.xi_tr = xa + wt * (xb - xa);
    sol_.n_tr = n_tr;
    {
      const Node t = interpolate(a, ok ? b : guess, wt, n_tr);
      const Props pt = props(t, Regime::Laminar);
      sol_.re_theta_tr = pt.ret;
      sol_.ue_tr = t.e.u;
      sol_.nu_tr = kinematic_viscosity(t.e, p_.fs);
    }
    if (kind == TransitionKind::LaminarSeparation) {
      sol_.xi_laminar_separation = sol_.xi_tr;
      sol_.laminar_singular = !lam_ok;
    }
    if (!ok) {
      // Keep going from a turbulent state built on the laminar guess.
      const Node t = interpolate(a, guess, wt, 1.0);
      const Props pt = props(t, Regime::Turbulent);
      b = make_node(xb, guess.e.u, guess.theta, guess.dstar,
                    sqrt_ctau_transition(pt.hk, pt.cq, m_.lag));
    }
    store(k, b, Regime::Turbulent, false, ok);
    regime = Regime::Turbulent;
    a = b;
  }
  return sol_;
}

}  // namespace

SideSolution march_side(const SideProblem& problem, const BoundaryLayerModel& model,
                        const MarchControls& controls) {
  const std::size_t n = problem.xi.size();
  if (n < 2 || problem.ue.size() != n) {
    throw InputError(
        "boundary layer: a surface needs at least 2 stations with matching xi and U_e (got " +
        std::to_string(n) + " and " + std::to_string(problem.ue.size()) + ")");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(problem.xi[i] > 0.0) || !std::isfinite(problem.xi[i]) ||
        (i > 0 && !(problem.xi[i] > problem.xi[i - 1]))) {
      throw InputError(
          "boundary layer: arc length must be positive and strictly increasing (station " +
          std::to_string(i) + ")");
    }
    if (!(problem.ue[i] > 0.0) || !std::isfinite(problem.ue[i])) {
      throw InputError("boundary layer: edge speed must be positive and finite (station " +
                       std::to_string(i) + ")");
    }
  }
  validate(problem.fs);
  Marcher m(problem, model, controls);
  return m.run();
}

}  // namespace osprey::transition
