// Pseudo-time kernels (SPEC §6): local time step, stage residual, implicit
// residual smoothing (scalar tridiagonal solves along i then j lines), and the
// Runge-Kutta stage update W^m = W^0 - alpha_m dt/vol R.
#include "kernels/flow_fields.hpp"
#include "kernels/halo.hpp"
#include "kernels/phase_timer.hpp"

namespace osprey {

void local_time_step(const Geometry& g, const FlowFields& f, Real cfl) {
  const Field3 vol = g.vol, li = f.lam_i, lj = f.lam_j, dt = f.dt;
  for_each_cell(
      "local_time_step", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        dt(b, j, i) = cfl * vol(b, j, i) / (li(b, j, i) + lj(b, j, i));
      });
}

void stage_residual(const Geometry& g, const FlowFields& f) {
  const Field4 rc = f.rc, rd = f.rd, P = f.forcing, res = f.res, w = f.w, ts = f.tsrc;
  const Field3 vol = g.vol;
  const Real tc = f.time_coef;
  for_each_cell(
      "stage_residual", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        for (int v = 0; v < NVAR; ++v) {
          Real r = rc(b, v, j, i) - rd(b, v, j, i) + P(b, v, j, i);
          if (tc > 0.0) r += tc * vol(b, j, i) * w(b, v, j, i) + ts(b, v, j, i);
          res(b, v, j, i) = r;
        }
      });
}

namespace {

// Thomas algorithm on one line of n cells (1 + 2 eps) x_k - eps (x_{k-1} + x_{k+1}) = r_k,
// Neumann ends; `at(k, b, j, i)` maps the line index to a cell (a line may run
// through two blocks). The solution replaces res.
template <class Map>
KOKKOS_INLINE_FUNCTION void solve_line(const SmoothingParams& sp, const Field4& res,
                                       const Field4& dprime, const Field3& cprime,
                                       const Field3& lam_this, const Field3& lam_other, int n,
                                       const Map& at) {
  int b, j, i;
  Real cprev = 0.0;
  for (int k = 0; k < n; ++k) {
    at(k, b, j, i);
    const Real e = smooth_eps(sp, lam_this(b, j, i), lam_other(b, j, i));
    const Real lo = (k > 0) ? -e : 0.0, up = (k < n - 1) ? -e : 0.0;
    const Real diag = 1.0 - lo - up;  // 1 + 2 eps inside, 1 + eps at the ends
    const Real m = diag - lo * cprev;
    const Real c = up / m;
    cprime(b, j, i) = c;
    int bp = b, jp = j, ip = i;
    if (k > 0) at(k - 1, bp, jp, ip);
    for (int v = 0; v < NVAR; ++v) {
      const Real dprev = (k > 0) ? dprime(bp, v, jp, ip) : 0.0;
      dprime(b, v, j, i) = (res(b, v, j, i) - lo * dprev) / m;
    }
    cprev = c;
  }
  for (int k = n - 1; k >= 0; --k) {
    at(k, b, j, i);
    int bn = b, jn = j, in = i;
    if (k < n - 1) at(k + 1, bn, jn, in);
    for (int v = 0; v < NVAR; ++v) {
      const Real next = (k < n - 1) ? res(bn, v, jn, in) : 0.0;
      res(b, v, j, i) = dprime(b, v, j, i) - cprime(b, j, i) * next;
    }
  }
}

struct LineI {
  int b, j;
  KOKKOS_INLINE_FUNCTION void operator()(int k, int& bb, int& jj, int& ii) const {
    bb = b, jj = j, ii = k;
  }
};
struct LineJ {
  int b, i;
  KOKKOS_INLINE_FUNCTION void operator()(int k, int& bb, int& jj, int& ii) const {
    bb = b, jj = k, ii = i;
  }
};
// A j-line through a JMin-JMin connection: down the donor column (bd, id) from its
// far end to the cut, then up column (b, i).
struct LineJThroughCut {
  int bd, id, njd, b, i;
  KOKKOS_INLINE_FUNCTION void operator()(int k, int& bb, int& jj, int& ii) const {
    if (k < njd)
      bb = bd, jj = njd - 1 - k, ii = id;
    else
      bb = b, jj = k - njd, ii = i;
  }
};

}  // namespace

namespace {

// Multiplies the residual by dt/V (forward) or V/dt (back): smoothing then acts
// on the update (SmoothingParams::time_step_scaled).
void scale_by_time_step(const Geometry& g, const FlowFields& f, bool forward) {
  const Field4 res = f.res;
  const Field3 dt = f.dt, vol = g.vol;
  for_each_cell(
      "residual_smoothing_scale", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const Real c = forward ? dt(b, j, i) / vol(b, j, i) : vol(b, j, i) / dt(b, j, i);
        for (int v = 0; v < NVAR; ++v) res(b, v, j, i) *= c;
      });
}

// The line solves of an undivided pack (every line whole on this rank).
void smooth_lines(const Geometry& g, const FlowFields& f, const SmoothingParams& sp) {
  const Field4 res = f.res, dp = f.tmp;
  const Field3 cp = f.scratch, li = f.lam_i, lj = f.lam_j;
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  const int nb = g.ext.nb, nimax = g.ext.ni_max, njmax = g.ext.nj_max;
  const SmoothingParams s = sp;
  const auto pb = g.bc.jline_block, pc = g.bc.jline_col;
  prof::Scope ti("lines_i", g.level);
  for_each_line(
      "residual_smoothing_i", nb, njmax, KOKKOS_LAMBDA(int b, int j) {
        if (j >= nj(b)) return;
        solve_line(s, res, dp, cp, li, lj, ni(b), LineI{b, j});
      });
  ti.stop();
  prof::Scope tj("lines_j", g.level);
  for_each_line(
      "residual_smoothing_j", nb, nimax, KOKKOS_LAMBDA(int b, int i) {
        if (i >= ni(b)) return;
        const int d = pb(b, i), c = pc(b, i);
        if (d < 0) {
          solve_line(s, res, dp, cp, lj, li, nj(b), LineJ{b, i});
        } else if (b < d || (b == d && i < c)) {
          // One of the two columns solves the joined line; the other skips it.
          solve_line(s, res, dp, cp, lj, li, nj(d) + nj(b), LineJThroughCut{d, c, nj(d), b, i});
        }
      });
}

}  // namespace

void smooth_residual(const Geometry& g, const FlowFields& f, const SmoothingParams& sp) {
  if (sp.mode == Smoothing::Off) return;
  if (sp.time_step_scaled) scale_by_time_step(g, f, true);
  if (g.halo)
    halo_smooth_residual(g, f, sp);  // lines split over pieces and ranks
  else
    smooth_lines(g, f, sp);
  if (sp.time_step_scaled) scale_by_time_step(g, f, false);
}

void rk_update(const Geometry& g, const FlowFields& f, Real alpha) {
  const Field4 w = f.w, w0 = f.w0, res = f.res;
  const Field3 dt = f.dt, vol = g.vol;
  // Dual time stepping (SPEC §7): the time_coef vol W part of R* is taken
  // point-implicitly at the new stage, which divides the update by
  // 1 + alpha dt* time_coef and keeps the explicit stages stable when dt*
  // exceeds 2 dt / 3 (Melson, Sanetrik & Atkins, NASA CP-3224, 1993).
  const Real tc = f.time_coef;
  for_each_cell(
      "rk_stage_update", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const Real c = alpha * dt(b, j, i) / (vol(b, j, i) * (1.0 + alpha * dt(b, j, i) * tc));
        for (int v = 0; v < NVAR; ++v) w(b, v, j, i) = w0(b, v, j, i) - c * res(b, v, j, i);
      });
}

}  // namespace osprey
