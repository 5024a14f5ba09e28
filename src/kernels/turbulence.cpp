// Spalart-Allmaras kernels (see turbulence.hpp): boundary conditions, eddy
// viscosity, cell gradients, face fluxes, residual with the implicit
// operator, and the line-implicit update.
#include "kernels/turbulence.hpp"

#include <cmath>

#include "kernels/halo.hpp"
#include "kernels/parallel.hpp"
#include "kernels/reductions.hpp"

namespace osprey {
namespace {

// Green-Gauss gradients of u, v, nu~ and rho of the interior cells, with face
// values the mean of the two cells (ghosts carry the boundary values).
struct CellGradients {
  Field4 q, w, si, sj, grad;
  Field3 vol;
  CellGradients(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                const TurbulenceFields& t)
      : q(v.q), w(f.w), si(g.si), sj(g.sj), grad(t.grad), vol(g.vol) {}
  // Gradient k of the cell from component v of field a.
  KOKKOS_INLINE_FUNCTION void gradient(const Field4& a, int v, int k, Real iv, int b, int j,
                                       int i) const {
    const Real c = a(b, v, j, i);
    const Real fw = 0.5 * (c + a(b, v, j, i - 1)), fe = 0.5 * (c + a(b, v, j, i + 1));
    const Real fs = 0.5 * (c + a(b, v, j - 1, i)), fn = 0.5 * (c + a(b, v, j + 1, i));
    for (int d = 0; d < 2; ++d)
      grad(b, 2 * k + d, j, i) = iv * (fe * si(b, d, j, i + 1) - fw * si(b, d, j, i) +
                                       fn * sj(b, d, j + 1, i) - fs * sj(b, d, j, i));
  }
  // u, v, nu~ (q's components 0, 1, 3) and rho: one call each, so that no
  // load sits under a condition (the row vectorises).
  KOKKOS_INLINE_FUNCTION void operator()(int b, int j, int i) const {
    const Real iv = 1.0 / vol(b, j, i);
    gradient(q, 0, 0, iv, b, j, i);
    gradient(q, 1, 1, iv, b, j, i);
    gradient(q, 3, 2, iv, b, j, i);
    gradient(w, 0, 3, iv, b, j, i);
  }
};

// Flux of rho nu~ through a face (upwind convection with the continuity mass
// flux, auxiliary-cell diffusion) and its derivatives by the two cells' rho nu~.
template <bool IDir>  // i-faces, else j-faces (constant neighbour offsets)
struct FaceFlux {
  Field4 q, qn, xv, s, fc, fd, w, nt, out;
  Field3 mu_l;
  SaConstants c;
  static constexpr bool idir = IDir;
  FaceFlux(const Geometry& g, const FlowFields& f, const ViscousFields& v,
           const TurbulenceFields& t, const SaParams& sp)
      : q(v.q),
        qn(v.qn),
        xv(v.xv),
        s(IDir ? g.si : g.sj),
        fc(IDir ? f.fi : f.fj),
        fd(IDir ? f.di : f.dj),
        w(f.w),
        nt(t.nt),
        out(IDir ? t.fi : t.fj),
        mu_l(v.mu_l),
        c(sp.c) {}
  KOKKOS_INLINE_FUNCTION void operator()(int b, int j, int i) const {
    const AuxCell a = aux_cell(xv, s, idir, b, j, i);
    const Real m = fc(b, 0, j, i) - fd(b, 0, j, i);
    const Real rl = w(b, 0, a.jl, a.il), rr = w(b, 0, a.jr, a.ir);
    const Real ml = kmath::fmax(m, 0.0), mr = kmath::fmin(m, 0.0);
    const Real conv = ml * q(b, 3, a.jl, a.il) + mr * q(b, 3, a.jr, a.ir);
    const Grad2 gn = aux_gradient(a, q, qn, b, 3);
    const Real sx = s(b, 0, j, i), sy = s(b, 1, j, i);
    const Real mu = 0.5 * (mu_l(b, a.jl, a.il) + mu_l(b, a.jr, a.ir));
    const Real rnt = 0.5 * (nt(b, 0, a.jl, a.il) + nt(b, 0, a.jr, a.ir));
    const Real kd = sa_diffusivity(c, mu, rnt) / c.sigma;
    // Normal part of the diffusion for the Jacobian: |S|^2 / (d1 . S).
    const Real dn = kd * (sx * sx + sy * sy) / kmath::fabs(a.d1x * sx + a.d1y * sy);
    out(b, 0, j, i) = conv - kd * (gn.x * sx + gn.y * sy);
    out(b, 1, j, i) = (ml + dn) / rl;
    out(b, 2, j, i) = (mr - dn) / rr;
  }
};

struct Residual {
  Field4 q, w, nt, grad, fi, fj, dist, res, lhs, tsrc;
  Field3 vol, mu_l;
  SaConstants c;
  Real tc;
  bool pdiag;
  Residual(const Geometry& g, const FlowFields& f, const ViscousFields& v,
           const TurbulenceFields& t, const SaParams& sp)
      : q(v.q),
        w(f.w),
        nt(t.nt),
        grad(t.grad),
        fi(t.fi),
        fj(t.fj),
        dist(t.dist),
        res(t.res),
        lhs(t.lhs),
        tsrc(t.tsrc),
        vol(g.vol),
        mu_l(v.mu_l),
        c(sp.c),
        tc(f.time_coef),
        pdiag(sp.production_in_diagonal) {}
  KOKKOS_INLINE_FUNCTION void operator()(int b, int j, int i) const {
    const Real rho = w(b, 0, j, i), rnt = nt(b, 0, j, i), nut = q(b, 3, j, i);
    const Real nu = mu_l(b, j, i) / rho;
    const Real uy = grad(b, 1, j, i), vx = grad(b, 2, j, i);
    const Real nx = grad(b, 4, j, i), ny = grad(b, 5, j, i);
    const Real rx = grad(b, 6, j, i), ry = grad(b, 7, j, i);
    const Real omega = kmath::fabs(vx - uy);
    const SaSource src = sa_source(c, rho, nut, nu, omega, dist(b, 0, j, i));
    // Non-conservative diffusion terms of the conservative form (ICCFD7-1902).
    const Real diff = c.cb2 / c.sigma * rho * (nx * nx + ny * ny) -
                      sa_diffusivity(c, rho * nu, rnt) / (rho * c.sigma) * (rx * nx + ry * ny);
    const Real vo = vol(b, j, i);
    Real r = fi(b, 0, j, i + 1) - fi(b, 0, j, i) + fj(b, 0, j + 1, i) - fj(b, 0, j, i) -
             vo * (src.s + diff);
    Real diag =
        fi(b, 1, j, i + 1) - fi(b, 2, j, i) + fj(b, 1, j + 1, i) - fj(b, 2, j, i) + vo * src.jac;
    if (pdiag) diag += vo * src.prod;
    // BDF2 (or backward-Euler) real-time term, linear in rho nu~: exact in the
    // implicit operator, so the dual-time update needs no point-implicit factor.
    if (tc > 0.0) {
      r += tc * vo * rnt + tsrc(b, 0, j, i);
      diag += tc * vo;
    }
    res(b, 0, j, i) = r;
    lhs(b, 0, j, i) = -fj(b, 1, j, i);
    lhs(b, 1, j, i) = diag;
    lhs(b, 2, j, i) = fj(b, 2, j + 1, i);
    lhs(b, 3, j, i) = -fi(b, 1, j, i);  // i - 1 neighbour (the ADI i-line pass)
    lhs(b, 4, j, i) = fi(b, 2, j, i + 1);
  }
};

}  // namespace

TurbulenceFields make_turbulence_fields(const Geometry& g) {
  TurbulenceFields t;
  const PackExtents& e = g.ext;
  t.nt = make_field4("sa_rho_nut", e, 1);
  t.dist = make_field4("sa_wall_distance", e, 1);
  t.gamma = make_field4("sa_intermittency", e, 1);
  t.grad = make_field4("sa_gradients", e, 8);
  t.fi = make_field4("sa_flux_i", e, 3);
  t.fj = make_field4("sa_flux_j", e, 3);
  t.lhs = make_field4("sa_lhs", e, 5);
  t.res = make_field4("sa_residual", e, 1);
  t.tmp = make_field4("sa_scratch", e, 3);
  t.tsrc = make_field4("sa_time_source", e, 1);
  Kokkos::deep_copy(t.gamma.view(), 1.0);
  return t;
}

void sa_boundary_conditions(const Geometry& g, const FlowFields& f, const TurbulenceFields& t,
                            const SaParams& sp) {
  const Field4 nt = t.nt;
  {
    const HostUntrackedViews untracked;
    const Field4 w = f.w;
    const Field3 vgi = f.vgi, vgj = f.vgj;
    const IntView1 ni = g.ext.ni, nj = g.ext.nj;
    const FaceGeometry geo = g.faces();
    const Real nut_inf = sp.nut_inf;
    // kind: 0 wall (antisymmetric), 1 symmetry (mirror), 2 outflow, 3 far field.
    auto fill = [&](const FaceList& fl, int kind) {
      if (fl.n == 0) return;
      const IntView1 fb = fl.block, fs = fl.side, ft = fl.t;
      for_each_face_layer(
          "sa_bc", fl.n, KOKKOS_LAMBDA(int k, int l) {
            const int b = fb(k), sd = fs(k), tt = ft(k);
            int gj, gi, cj, ci, c0j, c0i;
            ghost_cell(sd, tt, l, ni(b), nj(b), gj, gi);
            interior_cell(sd, tt, l, ni(b), nj(b), cj, ci);
            interior_cell(sd, tt, 0, ni(b), nj(b), c0j, c0i);
            if (kind == 0) {
              nt(b, 0, gj, gi) = -nt(b, 0, cj, ci);
            } else if (kind == 1) {
              nt(b, 0, gj, gi) = nt(b, 0, cj, ci);
            } else {
              bool inflow = false;
              if (kind == 3) {
                // Inflow where the mass flux relative to the (moving) face enters.
                Real nx, ny, fx, fy;
                face_frame(geo, b, sd, tt, ni(b), nj(b), nx, ny, fx, fy);
                const Real vg = boundary_grid_speed(geo, vgi, vgj, b, sd, tt, ni(b), nj(b));
                inflow = w(b, 1, gj, gi) * nx + w(b, 2, gj, gi) * ny - w(b, 0, gj, gi) * vg < 0.0;
              }
              const Real nut = inflow ? nut_inf : nt(b, 0, c0j, c0i) / w(b, 0, c0j, c0i);
              nt(b, 0, gj, gi) = w(b, 0, gj, gi) * nut;
            }
          });
    };
    fill(g.bc.wall, 0);
    fill(g.bc.symmetry, 1);
    fill(g.bc.outflow, 2);
    fill(g.bc.farfield, 3);
    apply_connections(g, nt, 1);
    fill_corner_ghosts(g, nt, 1);
  }
  halo_exchange(g, nt, 1);  // decomposed levels: cuts and connections across pieces
}

void sa_eddy_viscosity(const Geometry& g, const ViscousFields& v, const TurbulenceFields& t,
                       const SaParams& sp) {
  const Field4 nt = t.nt, gam = t.gamma, mt = v.mu_t;
  const Field3 mu = v.mu_l;
  const SaConstants c = sp.c;
  for_each_cell_vec(
      "sa_eddy_viscosity", g.ext, Region::CellsGhosts, KOKKOS_LAMBDA(int b, int j, int i) {
        mt(b, 0, j, i) = gam(b, 0, j, i) * sa_eddy_viscosity(c, nt(b, 0, j, i), mu(b, j, i));
      });
}

void sa_residual(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                 const TurbulenceFields& t, const SaParams& sp) {
  for_each_cell_vec("sa_cell_gradients", g.ext, Region::Cells, CellGradients(g, f, v, t));
  for_each_cell_vec("sa_flux_i", g.ext, Region::IFaces, FaceFlux<true>(g, f, v, t, sp));
  for_each_cell_vec("sa_flux_j", g.ext, Region::JFaces, FaceFlux<false>(g, f, v, t, sp));
  for_each_cell_vec("sa_residual", g.ext, Region::Cells, Residual(g, f, v, t, sp));
}

namespace {

// Symmetric Gauss-Seidel over the j-lines (SaParams::sgs): the lines are
// visited in increasing and then decreasing order of their column (a column
// joined through the wake cut with its partner as one line, at the smaller
// index), and the i-neighbours' terms of the operator take the increments of
// the lines already solved in the sweep:
//     forward:  (D + J_j) x* = -R - L_i x*,   backward: x = x* - (D + J_j)^-1 U_i x,
// L_i (U_i) the couplings to columns visited before (after), and the
// increment scaled by `relax` (SaParams::sgs_relaxation) before the clip.
// Made for the large SA pseudo steps of the line-implicit smoother in dual
// time: on the CT5 case the sweeps alone moved the SA orders per step by at
// most 0.06 against the Jacobi treatment of i (the j-lines update), with the
// relaxation 0.7 on top 63 of 300 steps reached 2 orders against 4, with
// one fine-level smoothing step per cycle (all 300 with the case file's
// four; docs/lusgs.md, "Line-implicit"). One work item per block (the sweeps
// are sequential in i).
struct SaLineSgs {
  Field4 nt, res, lhs, tmp;
  Field3 dt, vol;
  IntView1 ni, nj;
  Kokkos::View<int**, Layout, MemSpace> pb, pc;
  Real ratio;
  bool neg;
  Real cut;
  Real relax;

  KOKKOS_INLINE_FUNCTION int partner(int b, int i) const { return pb(b, i) == b ? pc(b, i) : -1; }
  KOKKOS_INLINE_FUNCTION int unit(int b, int i) const {
    const int p = partner(b, i);
    return p >= 0 && p < i ? p : i;
  }
  KOKKOS_INLINE_FUNCTION Real dia(int b, int j, int i) const {
    return vol(b, j, i) / (ratio * dt(b, j, i)) + lhs(b, 1, j, i);
  }
  // The i-neighbours' terms sum_nb lhs_nb x_nb of the neighbours in earlier
  // (later) units, x in tmp(2).
  KOKKOS_INLINE_FUNCTION Real i_terms(int b, int j, int i, bool earlier) const {
    const int u = unit(b, i);
    Real s = 0.0;
    if (i > 0 && (earlier ? unit(b, i - 1) < u : unit(b, i - 1) > u))
      s += lhs(b, 3, j, i) * tmp(b, 2, j, i - 1);
    if (i + 1 < ni(b) && (earlier ? unit(b, i + 1) < u : unit(b, i + 1) > u))
      s += lhs(b, 4, j, i) * tmp(b, 2, j, i + 1);
    return s;
  }
  // Thomas along the unit's line (down the partner column to the cut, then
  // up column c), right-hand side r(j, i), solution to out(j, i, x).
  template <class Rhs, class Out>
  KOKKOS_INLINE_FUNCTION void solve_unit(int b, int c, const Rhs& r, const Out& out) const {
    const int n = nj(b), pt = partner(b, c), len = pt >= 0 ? 2 * n : n;
    Real cp = 0.0, dp = 0.0;
    for (int k = 0; k < len; ++k) {
      const bool down = pt >= 0 && k < n;
      const int ii = down ? pt : c, jj = down ? n - 1 - k : (pt >= 0 ? k - n : k);
      // Previous and next cell along the line: j + 1 and j - 1 going down.
      const Real lo = lhs(b, 0, jj, ii), hi = lhs(b, 2, jj, ii);
      const Real a = k > 0 ? (down ? hi : lo) : 0.0, cc = k + 1 < len ? (down ? lo : hi) : 0.0;
      const Real m = dia(b, jj, ii) - a * cp;
      cp = cc / m;
      dp = (r(jj, ii) - a * dp) / m;
      tmp(b, 0, jj, ii) = cp;
      tmp(b, 1, jj, ii) = dp;
    }
    Real x = 0.0;
    for (int k = len - 1; k >= 0; --k) {
      const bool down = pt >= 0 && k < n;
      const int ii = down ? pt : c, jj = down ? n - 1 - k : (pt >= 0 ? k - n : k);
      x = tmp(b, 1, jj, ii) - tmp(b, 0, jj, ii) * x;
      out(jj, ii, x);
    }
  }
  KOKKOS_INLINE_FUNCTION void operator()(int b) const {
    for (int c = 0; c < ni(b); ++c)
      if (unit(b, c) == c)
        solve_unit(
            b, c, [&](int j, int i) { return -res(b, 0, j, i) - i_terms(b, j, i, true); },
            [&](int j, int i, Real x) { tmp(b, 2, j, i) = x; });
    for (int c = ni(b) - 1; c >= 0; --c)
      if (unit(b, c) == c)
        solve_unit(
            b, c, [&](int j, int i) { return i_terms(b, j, i, false); },
            [&](int j, int i, Real z) { tmp(b, 2, j, i) -= z; });
    for (int j = 0; j < nj(b); ++j)
      for (int i = 0; i < ni(b); ++i)
        nt(b, 0, j, i) = sa_apply_update(nt(b, 0, j, i), relax * tmp(b, 2, j, i), neg, cut);
  }
};

}  // namespace

void sa_implicit_update(const Geometry& g, const FlowFields& f, const TurbulenceFields& t,
                        const SaParams& sp) {
  const Field4 nt = t.nt, res = t.res, lhs = t.lhs, tmp = t.tmp;
  const Field3 dt = f.dt, vol = g.vol;
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  const Real ratio = sp.cfl_ratio;
  const bool neg = sp.negative, adi = sp.adi;
  const Real cut = sp.max_decrease;
  // Thomas algorithm on a_k x_{k-1} + d_k x_k + c_k x_{k+1} = r_k along one
  // grid line, ghost neighbours lagged (x = 0 there); tmp holds c'_k and d'_k.
  // j lines: (D + J_j) y = -R, with D = vol / (ratio dt) + the full diagonal.
  // With adi, i lines then: (D + J_i) dx = D y, the approximate factorisation
  // (D + J_j) D^-1 (D + J_i) dx = -R, which couples the cells along i in one
  // update (without it the i neighbours are lagged: a Jacobi sweep in i).
  auto dia = [=] KOKKOS_FUNCTION(int b, int j, int i) {
    return vol(b, j, i) / (ratio * dt(b, j, i)) + lhs(b, 1, j, i);
  };
  auto apply = [=] KOKKOS_FUNCTION(int b, int j, int i, Real x) {
    nt(b, 0, j, i) = sa_apply_update(nt(b, 0, j, i), x, neg, cut);
  };
  // A column whose j = 0 face is a JMin-JMin connection (the C-grid wake cut)
  // is solved with its partner column as one line through the cut, like the
  // residual smoothing: the wake cells on either side of the cut are coupled
  // mostly to each other (thin cells, normal diffusion), and lagging that
  // neighbour turns their update into a Jacobi iteration with a factor near 1
  // (the SA residual then stalls there). A decomposed level solves the same
  // lines through its cuts (halo.hpp).
  if (g.halo) {
    halo_sa_line_update(g, nt, res, lhs, tmp, dt, ratio, neg, adi, cut);
    return;
  }
  const auto pb = g.bc.jline_block, pc = g.bc.jline_col;
  // SaLineSgs joins only partners in the same block.
  if (sp.sgs && !g.bc.jline_other_block) {
    for_each_index(
        "sa_line_sgs", g.ext.nb,
        SaLineSgs{nt, res, lhs, tmp, dt, vol, ni, nj, pb, pc, ratio, neg, cut, sp.sgs_relaxation});
    return;
  }
  for_each_line(
      "sa_line_implicit_j", g.ext.nb, g.ext.ni_max, KOKKOS_LAMBDA(int b, int i) {
        if (i >= ni(b)) return;
        const int bd = pb(b, i), id = pc(b, i);
        if (bd >= 0 && !(b < bd || (b == bd && i < id))) return;  // the partner solves it
        const int njd = bd >= 0 ? nj(bd) : 0, n = njd + nj(b);
        // Line position k: down the partner column (j = njd-1 .. 0), then up (b, i).
        auto cell = [&](int k, int& bb, int& jj, int& ii) {
          if (k < njd)
            bb = bd, jj = njd - 1 - k, ii = id;
          else
            bb = b, jj = k - njd, ii = i;
        };
        // Coefficients of the previous and next cell along the line.
        auto coef = [&](int k, Real& a, Real& c) {
          int bb, jj, ii;
          cell(k, bb, jj, ii);
          const Real lo = lhs(bb, 0, jj, ii), hi = lhs(bb, 2, jj, ii);
          if (k < njd) {
            a = k > 0 ? hi : 0.0;
            c = lo;  // j - 1, or across the cut at j = 0
          } else {
            a = (jj > 0 || njd > 0) ? lo : 0.0;
            c = k < n - 1 ? hi : 0.0;
          }
        };
        Real cp = 0.0, dp = 0.0;
        for (int k = 0; k < n; ++k) {
          int bb, jj, ii;
          cell(k, bb, jj, ii);
          Real a, c;
          coef(k, a, c);
          const Real m = dia(bb, jj, ii) - a * cp;
          cp = c / m;
          dp = (-res(bb, 0, jj, ii) - a * dp) / m;
          tmp(bb, 0, jj, ii) = cp;
          tmp(bb, 1, jj, ii) = dp;
        }
        Real x = 0.0;
        for (int k = n - 1; k >= 0; --k) {
          int bb, jj, ii;
          cell(k, bb, jj, ii);
          x = tmp(bb, 1, jj, ii) - tmp(bb, 0, jj, ii) * x;
          if (adi)
            tmp(bb, 2, jj, ii) = x;
          else
            apply(bb, jj, ii, x);
        }
      });
  if (!adi) return;
  for_each_line(
      "sa_line_implicit_i", g.ext.nb, g.ext.nj_max, KOKKOS_LAMBDA(int b, int j) {
        if (j >= nj(b)) return;
        const int n = ni(b);
        Real cp = 0.0, dp = 0.0;
        for (int i = 0; i < n; ++i) {
          const Real a = i > 0 ? lhs(b, 3, j, i) : 0.0;
          const Real c = i < n - 1 ? lhs(b, 4, j, i) : 0.0;
          const Real d = dia(b, j, i);
          const Real m = d - a * cp;
          cp = c / m;
          dp = (d * tmp(b, 2, j, i) - a * dp) / m;
          tmp(b, 0, j, i) = cp;
          tmp(b, 1, j, i) = dp;
        }
        Real x = 0.0;
        for (int i = n - 1; i >= 0; --i) {
          x = tmp(b, 1, j, i) - tmp(b, 0, j, i) * x;
          apply(b, j, i, x);
        }
      });
}

Real sa_residual_norm(const Geometry& g, const TurbulenceFields& t) {
  const Field4 res = t.res;
  const Field3 vol = g.vol;
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  Real s = 0;
  Kokkos::parallel_reduce(
      "sa_residual_norm", pack_cells_policy(g.ext),
      KOKKOS_LAMBDA(int b, int j, int i, Real& acc) {
        if (i >= ni(b) || j >= nj(b)) return;
        const Real r = res(b, 0, j, i) / vol(b, j, i);
        acc += r * r;
      },
      s);
  long n = 0;
  for (int b = 0; b < g.ext.nb; ++b) n += static_cast<long>(g.ext.ni_h(b)) * g.ext.nj_h(b);
  if (g.halo) {  // decomposed: over all ranks
    s = par::sum(s);
    n = par::sum(n);
  }
  return std::sqrt(s / static_cast<Real>(n));
}

}  // namespace osprey
