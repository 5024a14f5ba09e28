// Pseudo-time kernels (SPEC §6): local time step, stage residual, implicit
// residual smoothing (scalar tridiagonal solves along i then j lines), and the
// Runge-Kutta stage update W^m = W^0 - alpha_m dt/vol R.
#include "kernels/flow_fields.hpp"
#include "kernels/halo.hpp"
#include "kernels/phase_timer.hpp"

namespace osprey {

void local_time_step(const Geometry& g, const FlowFields& f, Real cfl) {
  const Field3 vol = g.vol, li = f.lam_i, lj = f.lam_j, dt = f.dt;
  for_each_cell_vec(
      "local_time_step", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        dt(b, j, i) = cfl * vol(b, j, i) / (li(b, j, i) + lj(b, j, i));
      });
}

namespace {
// Unsteady (a BDF source) and PerBlock (a batch's time coefficients) as
// template parameters: no load under a runtime condition in the row loop.
template <bool Unsteady, bool PerBlock>
void stage(const Geometry& g, const FlowFields& f) {
  const Field4 rc = f.rc, rd = f.rd, P = f.forcing, res = f.res, w = f.w, ts = f.tsrc;
  const Field3 vol = g.vol;
  const Real tc0 = f.time_coef;
  const RealView1 tcb = f.time_coef_b;
  for_each_cell_vec(
      "stage_residual", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const Real tc = PerBlock ? tcb(b) : tc0;
        OSPREY_UNROLL_VARS
        for (int v = 0; v < NVAR; ++v) {
          Real r = rc(b, v, j, i) - rd(b, v, j, i) + P(b, v, j, i);
          if (Unsteady && tc > 0.0) r += tc * vol(b, j, i) * w(b, v, j, i) + ts(b, v, j, i);
          res(b, v, j, i) = r;
        }
      });
}
}  // namespace

void stage_residual(const Geometry& g, const FlowFields& f) {
  // time_coef is the largest of a batch's coefficients (flow_fields.hpp).
  const bool per_block = f.time_coef_b.extent(0) > 0;
  if (f.time_coef > 0.0)
    per_block ? stage<true, true>(g, f) : stage<true, false>(g, f);
  else
    per_block ? stage<false, true>(g, f) : stage<false, false>(g, f);
}

namespace {

// Row k of the tridiagonal system of a line of n cells,
// (1 + 2 eps) x_k - eps (x_{k-1} + x_{k+1}) = r_k with Neumann ends: the
// sub-diagonal lo, the eliminated pivot m and the super-diagonal ratio
// c = up / m of the Thomas algorithm, from the previous row's c.
KOKKOS_INLINE_FUNCTION void thomas_row(Real e, int k, int n, Real cprev, Real& lo, Real& m,
                                       Real& c) {
  lo = (k > 0) ? -e : 0.0;
  const Real up = (k < n - 1) ? -e : 0.0;
  const Real diag = 1.0 - lo - up;  // 1 + 2 eps inside, 1 + eps at the ends
  m = diag - lo * cprev;
  c = up / m;
}

// Thomas algorithm on one line of n cells with the cells' own coefficients
// (variable smoothing); `at(k, b, j, i)` maps the line index to a cell (a line
// may run through two blocks). The solution replaces res.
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
    Real lo, m, c;
    thomas_row(e, k, n, cprev, lo, m, c);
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

// Row k of the constant-coefficient elimination of a line of n cells: the
// sub-diagonal lo and the pivot m (from the table `coef` except at the line's
// end, whose pivot depends on n).
KOKKOS_INLINE_FUNCTION void constant_row(Real e, const Kokkos::View<Real**, Layout, MemSpace>& coef,
                                         int k, int n, Real& lo, Real& m) {
  if (k < n - 1) {
    lo = (k > 0) ? -e : 0.0;
    m = coef(0, k);
  } else {
    Real c;
    thomas_row(e, k, n, k > 0 ? coef(1, k - 1) : 0.0, lo, m, c);
  }
}

// The same solve with one constant coefficient e (constant smoothing): the
// pivots m_k and ratios c_k do not depend on the line, only on k (and on the
// line's end, k = n - 1), so they come from the table `coef` (row 0: m, row 1:
// c, for a line longer than k + 1) and the elimination runs in place in res.
// Per cell the solve then reads and writes res alone (no d', c' traffic);
// the arithmetic is that of solve_line, so the results are the same.
template <class Map>
KOKKOS_INLINE_FUNCTION void solve_line_constant(Real e, const Field4& res,
                                                const Kokkos::View<Real**, Layout, MemSpace>& coef,
                                                int n, const Map& at) {
  int b, j, i, bp = 0, jp = 0, ip = 0;
  for (int k = 0; k < n; ++k) {
    at(k, b, j, i);
    Real lo, m;
    constant_row(e, coef, k, n, lo, m);
    for (int v = 0; v < NVAR; ++v) {
      const Real dprev = (k > 0) ? res(bp, v, jp, ip) : 0.0;
      res(b, v, j, i) = (res(b, v, j, i) - lo * dprev) / m;
    }
    bp = b, jp = j, ip = i;
  }
  // x_{n-1} = d'_{n-1}; x_k = d'_k - c_k x_{k+1}.
  for (int k = n - 2; k >= 0; --k) {
    at(k, b, j, i);
    int bn, jn, in;
    at(k + 1, bn, jn, in);
    const Real c = coef(1, k);
    for (int v = 0; v < NVAR; ++v) res(b, v, j, i) = res(b, v, j, i) - c * res(bn, v, jn, in);
  }
}

// solve_line_constant for the columns [i0, i1) of block b at once (j-lines
// of n cells each): the same arithmetic, row by row, the columns innermost.
KOKKOS_FORCEINLINE_FUNCTION void solve_lines_constant_j(
    Real e, const Field4& res, const Kokkos::View<Real**, Layout, MemSpace>& coef, int b, int i0,
    int i1, int n) {
  for (int k = 0; k < n; ++k) {
    Real lo, m;
    constant_row(e, coef, k, n, lo, m);
    if (k == 0) {
#if defined(_OPENMP)
#pragma omp simd
#endif
      for (int i = i0; i < i1; ++i) {
        OSPREY_UNROLL_VARS
        for (int v = 0; v < NVAR; ++v) res(b, v, 0, i) = (res(b, v, 0, i) - lo * 0.0) / m;
      }
      continue;
    }
#if defined(_OPENMP)
#pragma omp simd
#endif
    for (int i = i0; i < i1; ++i) {
      OSPREY_UNROLL_VARS
      for (int v = 0; v < NVAR; ++v)
        res(b, v, k, i) = (res(b, v, k, i) - lo * res(b, v, k - 1, i)) / m;
    }
  }
  for (int k = n - 2; k >= 0; --k) {
    const Real c = coef(1, k);
#if defined(_OPENMP)
#pragma omp simd
#endif
    for (int i = i0; i < i1; ++i) {
      OSPREY_UNROLL_VARS
      for (int v = 0; v < NVAR; ++v) res(b, v, k, i) = res(b, v, k, i) - c * res(b, v, k + 1, i);
    }
  }
}

// solve_line_constant for L j-lines joined through a cut at once (a C-grid's
// wake): line l runs down column cd[l] of block bd (njd cells, from its far
// end to the cut), then up column ci[l] of block b (nj cells). The same
// arithmetic, the lines innermost, as solve_lines_constant_i: the columns of
// the two sides run in opposite directions, so loads and stores stay scalar,
// but the lines' chains of dependent divisions overlap.
template <int L>
KOKKOS_FORCEINLINE_FUNCTION void solve_lines_constant_cut(
    Real e, const Field4& res, const Kokkos::View<Real**, Layout, MemSpace>& coef, int bd,
    const int* cd, int njd, int b, const int* ci, int nj) {
  const int n = njd + nj;
  Real x[NVAR][L];
  for (int v = 0; v < NVAR; ++v)
    for (int l = 0; l < L; ++l) x[v][l] = 0.0;
  // Forward elimination: x_k = (r_k - lo_k x_{k-1}) / m_k, in place.
  const auto forward = [&](int k, int bb, int jj, const int* col) {
    Real lo, m;
    constant_row(e, coef, k, n, lo, m);
    for (int v = 0; v < NVAR; ++v)
      for (int l = 0; l < L; ++l) {
        x[v][l] = (res(bb, v, jj, col[l]) - lo * x[v][l]) / m;
        res(bb, v, jj, col[l]) = x[v][l];
      }
  };
  for (int k = 0; k < njd; ++k) forward(k, bd, njd - 1 - k, cd);
  for (int k = njd; k < n; ++k) forward(k, b, k - njd, ci);
  // Back substitution: x_k = d'_k - c_k x_{k+1}.
  const auto back = [&](int k, int bb, int jj, const int* col) {
    const Real c = coef(1, k);
    for (int v = 0; v < NVAR; ++v)
      for (int l = 0; l < L; ++l) {
        x[v][l] = res(bb, v, jj, col[l]) - c * x[v][l];
        res(bb, v, jj, col[l]) = x[v][l];
      }
  };
  for (int k = n - 2; k >= njd; --k) back(k, b, k - njd, ci);
  for (int k = njd - 1; k >= 0; --k) back(k, bd, njd - 1 - k, cd);  // nj >= 1
}

// solve_line_constant for the i-lines of the rows [j0, j0 + kLineBatchI)
// of block b at once (n cells each): the same arithmetic, the rows innermost.
// One i-line is a chain of dependent divisions (each cell waits for its
// predecessor's); the rows' chains are independent, so taken together they
// fill the vector lanes and overlap instead of waiting on each other. The
// loads and stores stay scalar (the rows are a row stride apart).
template <int L>
KOKKOS_FORCEINLINE_FUNCTION void solve_lines_constant_i(
    Real e, const Field4& res, const Kokkos::View<Real**, Layout, MemSpace>& coef, int b, int j0,
    int n) {
  Real x[NVAR][L];
  for (int v = 0; v < NVAR; ++v)
    for (int l = 0; l < L; ++l) x[v][l] = 0.0;
  for (int k = 0; k < n; ++k) {
    Real lo, m;
    constant_row(e, coef, k, n, lo, m);
    for (int v = 0; v < NVAR; ++v) {
#if defined(_OPENMP)
#pragma omp simd
#endif
      for (int l = 0; l < L; ++l) {
        x[v][l] = (res(b, v, j0 + l, k) - lo * x[v][l]) / m;
        res(b, v, j0 + l, k) = x[v][l];
      }
    }
  }
  for (int k = n - 2; k >= 0; --k) {
    const Real c = coef(1, k);
    for (int v = 0; v < NVAR; ++v) {
#if defined(_OPENMP)
#pragma omp simd
#endif
      for (int l = 0; l < L; ++l) {
        x[v][l] = res(b, v, j0 + l, k) - c * x[v][l];
        res(b, v, j0 + l, k) = x[v][l];
      }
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

// Compile-time variants of the cell loops below: a captured bool would be
// loaded in every iteration, which keeps GCC from vectorising the loop.
template <bool Forward>
void scale_by(const Geometry& g, const FlowFields& f) {
  const Field4 res = f.res;
  const Field3 dt = f.dt, vol = g.vol;
  for_each_cell_vec(
      "residual_smoothing_scale", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const Real c = Forward ? dt(b, j, i) / vol(b, j, i) : vol(b, j, i) / dt(b, j, i);
        OSPREY_UNROLL_VARS
        for (int v = 0; v < NVAR; ++v) res(b, v, j, i) *= c;
      });
}

}  // namespace

void scale_residual(const Geometry& g, const FlowFields& f, bool forward) {
  if (forward)
    scale_by<true>(g, f);
  else
    scale_by<false>(g, f);
}

namespace {

// Pivots and ratios of the constant-coefficient solve (solve_line_constant)
// for lines of up to coef.extent(1) + 1 cells: one serial recurrence, a few
// hundred steps, recomputed per call (the residual and the correction
// smoothing use different coefficients).
void constant_coefficients(const FlowFields& f, Real e) {
  const auto coef = f.smooth_coef;
  const int n = static_cast<int>(coef.extent(1));
  for_each_index(
      "residual_smoothing_coefficients", 1, KOKKOS_LAMBDA(int) {
        Real cprev = 0.0;
        for (int k = 0; k < n; ++k) {
          Real lo, m, c;
          thomas_row(e, k, n + 1, cprev, lo, m, c);  // an interior row (k < length - 1)
          coef(0, k) = m;
          coef(1, k) = c;
          cprev = c;
        }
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
  const bool constant = sp.mode == Smoothing::Constant;
  const Real e = sp.eps;
  const auto coef = f.smooth_coef;
  const long cells = static_cast<long>(nb) * nimax * njmax;
  if (constant) constant_coefficients(f, e);
  prof::Scope ti("lines_i", g.level);
  if (constant) {
    // Batches of neighbouring rows (solve_lines_constant_i); a block's last
    // rows that do not fill a batch, one by one.
    constexpr int nbi = kLineBatchI;
    const int nbatch_i = (njmax + nbi - 1) / nbi;
    for_each_line(
        "residual_smoothing_i", nb, nbatch_i,
        KOKKOS_LAMBDA(int b, int kb) {
          const int j0 = kb * nbi, n_j = nj(b);
          if (j0 >= n_j) return;
          if (nbi > 1 && j0 + nbi <= n_j)
            return solve_lines_constant_i<nbi>(e, res, coef, b, j0, ni(b));
          for (int j = j0; j < n_j && j < j0 + nbi; ++j)
            solve_line_constant(e, res, coef, ni(b), LineI{b, j});
        },
        cells);
  } else {
    for_each_line(
        "residual_smoothing_i", nb, njmax,
        KOKKOS_LAMBDA(int b, int j) {
          if (j >= nj(b)) return;
          solve_line(s, res, dp, cp, li, lj, ni(b), LineI{b, j});
        },
        cells);
  }
  ti.stop();
  prof::Scope tj("lines_j", g.level);
  // Constant coefficients: a batch of neighbouring columns per work item,
  // eliminated row by row with the columns innermost (vectorised across the
  // columns, unit stride); the column pairs joined through a cut, per column.
  constexpr int nbat = kLineBatch;
  const int nbatch = (nimax + nbat - 1) / nbat;
  if (constant) {
    for_each_line(
        "residual_smoothing_j", nb, nbatch,
        KOKKOS_LAMBDA(int b, int k) {
          const int i0 = k * nbat, i1 = i0 + nbat < ni(b) ? i0 + nbat : ni(b);
          bool whole = true;  // every column of the batch a line of its own
          for (int i = i0; i < i1; ++i) whole = whole && pb(b, i) < 0;
          if (whole) return solve_lines_constant_j(e, res, coef, b, i0, i1, nj(b));
          // A full batch of columns joined to columns of one donor block,
          // each solved from this side.
          const int d0 = pb(b, i0);
          bool joined = nbat > 1 && i1 - i0 == nbat && d0 >= 0;
          int cd[nbat], ci[nbat];
          for (int l = 0; joined && l < nbat; ++l) {
            ci[l] = i0 + l, cd[l] = pc(b, i0 + l);
            joined = pb(b, i0 + l) == d0 && (b < d0 || (b == d0 && ci[l] < cd[l]));
          }
          if (joined)
            return solve_lines_constant_cut<nbat>(e, res, coef, d0, cd, nj(d0), b, ci, nj(b));
          for (int i = i0; i < i1; ++i) {
            const int d = pb(b, i), c = pc(b, i);
            if (d < 0)
              solve_line_constant(e, res, coef, nj(b), LineJ{b, i});
            else if (b < d || (b == d && i < c))  // one column of the pair solves it
              solve_line_constant(e, res, coef, nj(d) + nj(b), LineJThroughCut{d, c, nj(d), b, i});
          }
        },
        cells);
    return;
  }
  for_each_line(
      "residual_smoothing_j", nb, nimax,
      KOKKOS_LAMBDA(int b, int i) {
        if (i >= ni(b)) return;
        const int d = pb(b, i), c = pc(b, i);
        if (d < 0) {
          solve_line(s, res, dp, cp, lj, li, nj(b), LineJ{b, i});
        } else if (b < d || (b == d && i < c)) {
          // One of the two columns solves the joined line; the other skips it.
          solve_line(s, res, dp, cp, lj, li, nj(d) + nj(b), LineJThroughCut{d, c, nj(d), b, i});
        }
      },
      cells);
}

}  // namespace

void smooth_residual_lines(const Geometry& g, const FlowFields& f, const SmoothingParams& sp) {
  if (sp.mode == Smoothing::Off) return;
  if (g.halo)
    halo_smooth_residual(g, f, sp);  // lines split over pieces and ranks
  else
    smooth_lines(g, f, sp);
}

void smooth_residual(const Geometry& g, const FlowFields& f, const SmoothingParams& sp) {
  if (sp.mode == Smoothing::Off) return;
  if (sp.time_step_scaled) scale_residual(g, f, true);
  smooth_residual_lines(g, f, sp);
  if (sp.time_step_scaled) scale_residual(g, f, false);
}

namespace {

// Batch: the fields carry a batch's per-block time coefficients or mask. A
// separate instantiation keeps the single-run loop free of the per-cell
// branch, which stopped it vectorising (4 % more CPU time per Euler cycle).
template <bool First, bool Unscale, bool Batch>
void update(const Geometry& g, const FlowFields& f, Real alpha) {
  const Field4 w = f.w, w0 = f.w0, res = f.res;
  const Field3 dt = f.dt, vol = g.vol;
  // Dual time stepping (SPEC §7): the time_coef vol W part of R* is taken
  // point-implicitly at the new stage, which divides the update by
  // 1 + alpha dt* time_coef and keeps the explicit stages stable when dt*
  // exceeds 2 dt / 3 (Melson, Sanetrik & Atkins, NASA CP-3224, 1993).
  const Real tc0 = f.time_coef;
  const RealView1 tcb = f.time_coef_b;
  const IntView1 act = f.active;
  const bool per_block = tcb.extent(0) > 0, masked = act.extent(0) > 0;
  for_each_cell_vec(
      "rk_stage_update", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        if (Batch && masked && act(b) == 0) return;  // a case of a batch that stopped its cycles
        const Real tc = Batch && per_block ? tcb(b) : tc0;
        const Real c = alpha * dt(b, j, i) / (vol(b, j, i) * (1.0 + alpha * dt(b, j, i) * tc));
        // The smoothing's scaling back (V / dt), as smooth_residual applies it.
        const Real u = Unscale ? vol(b, j, i) / dt(b, j, i) : 1.0;
        OSPREY_UNROLL_VARS
        for (int v = 0; v < NVAR; ++v) {
          const Real r = Unscale ? res(b, v, j, i) * u : res(b, v, j, i);
          // The first stage copies W^0 = W here instead of in a pass of its own.
          const Real base = First ? w(b, v, j, i) : w0(b, v, j, i);
          if (First) w0(b, v, j, i) = base;
          w(b, v, j, i) = base - c * r;
        }
      });
}

template <bool Batch>
void rk_update_batch(const Geometry& g, const FlowFields& f, Real alpha, bool first, bool unscale) {
  if (first)
    unscale ? update<true, true, Batch>(g, f, alpha) : update<true, false, Batch>(g, f, alpha);
  else
    unscale ? update<false, true, Batch>(g, f, alpha) : update<false, false, Batch>(g, f, alpha);
}

}  // namespace

void rk_update(const Geometry& g, const FlowFields& f, Real alpha, bool first, bool unscale) {
  if (f.time_coef_b.extent(0) > 0 || f.active.extent(0) > 0)
    rk_update_batch<true>(g, f, alpha, first, unscale);
  else
    rk_update_batch<false>(g, f, alpha, first, unscale);
}

}  // namespace osprey
