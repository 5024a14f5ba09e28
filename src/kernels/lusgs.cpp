// LU-SGS sweeps (lusgs.hpp): forward and backward hyperplane sweeps, then a
// per-cell change limiter and the update.
#include "kernels/lusgs.hpp"

namespace osprey {

namespace {

// 0.5 (F(W_nb + dW_nb) . S - F(W_nb) . S - omega lam_nb dW_nb): the
// off-diagonal term dR_c/dW_nb dW_nb of the Rusanov linearisation, matrix-free.
// f0 = F(W_nb) . S, which does not depend on the sweep's unknowns.
KOKKOS_INLINE_FUNCTION Cons off_diagonal(const Gas& gas, const Cons& f0, const Cons& wnb,
                                         const Cons& dwnb, Real sx, Real sy, Real vg,
                                         Real omega_lam) {
  const Cons w1{wnb.r + dwnb.r, wnb.ru + dwnb.ru, wnb.rv + dwnb.rv, wnb.rE + dwnb.rE};
  const Cons f1 = convective_flux(gas, w1, sx, sy, vg);
  return {0.5 * (f1.r - f0.r - omega_lam * dwnb.r), 0.5 * (f1.ru - f0.ru - omega_lam * dwnb.ru),
          0.5 * (f1.rv - f0.rv - omega_lam * dwnb.rv), 0.5 * (f1.rE - f0.rE - omega_lam * dwnb.rE)};
}

struct Sweep {
  Gas gas;
  Real omega, cfl, tc;
  bool matrix, martinelli;
  Real sigma;
  IntView1 ni, nj;
  Field4 w, dw, res, si, sj;
  Field3 vol, li, lj, vgi, vgj;
  // Viscous radii (LusgsViscous): zero for Euler, which then runs the same
  // arithmetic as before bit for bit (x + 0 = x).
  bool visc;
  Transport tr;
  Real c_visc;
  Field3 mu;
  Field4 mt, sic, sjc;
  // (b, 0..2, j, i): 1 / D and the i and j split scalars (coefficients()); (3..10): the
  // row being swept (lower_row, upper_row).
  Field4 lu;

  // Viscous radius nu |S|^2 / V of the cell's direction vector S (Geometry::sic
  // or sjc), nu_c the cell's diffusivity.
  KOKKOS_INLINE_FUNCTION Real lv(Real nu_c, const Field4& sc, int b, int j, int i) const {
    const Real sx = sc(b, 0, j, i), sy = sc(b, 1, j, i);
    return nu_c * (sx * sx + sy * sy) / vol(b, j, i);
  }

  // Coefficient of the split Jacobians in i (j): the dissipation's own
  // scaling of that direction, so that the implicit operator dominates the
  // residual's dissipation at every frequency (with the sum scaling the i
  // dissipation of a thin cell carries lam_j); matrix dissipation is bounded
  // by the direction's spectral radius.
  template <bool Matrix>
  KOKKOS_INLINE_FUNCTION Real coef_i(int b, int j, int i) const {
    return Matrix ? li(b, j, i) : diss_scale(martinelli, sigma, li(b, j, i), lj(b, j, i));
  }
  template <bool Matrix>
  KOKKOS_INLINE_FUNCTION Real coef_j(int b, int j, int i) const {
    return Matrix ? lj(b, j, i) : diss_scale(martinelli, sigma, lj(b, j, i), li(b, j, i));
  }

  // The cell's 1 / D and split scalars into lu (0, 1, 2), once per step
  // (both sweeps and both neighbours read them):
  // D = V/dt with dt = cfl V / (lam_i + lam_j [+ c_visc lv]), plus the BDF
  // coefficient, the Jacobian's diagonal 0.5 omega sum_faces c and the
  // viscous diagonal sum_faces lv = 2 (lv_i + lv_j); the off-diagonal scalar
  // of a neighbour in i (j) is 0.5 (omega c + 2 lv) dW, the Rusanov part and
  // the viscous -lv_nb dW_nb in the form of off_diagonal. Visc and Matrix
  // (the flags visc and matrix) as template parameters: no load under a
  // runtime condition in the row loop.
  template <bool Visc, bool Matrix>
  KOKKOS_INLINE_FUNCTION void coefficients(int b, int j, int i) const {
    const Real ci = coef_i<Matrix>(b, j, i), cj = coef_j<Matrix>(b, j, i);
    const Real lam = li(b, j, i) + lj(b, j, i);
    if (!Visc) {
      lu(b, 0, j, i) = 1.0 / (lam / cfl + tc * vol(b, j, i) + omega * (ci + cj));
      lu(b, 1, j, i) = omega * ci;
      lu(b, 2, j, i) = omega * cj;
      return;
    }
    const Real nu_c = viscous_diffusivity(tr, w(b, 0, j, i), mu(b, j, i), mt(b, 0, j, i));
    const Real lvi = lv(nu_c, sic, b, j, i), lvj = lv(nu_c, sjc, b, j, i);
    const Real lvs = lvi + lvj;
    lu(b, 0, j, i) =
        1.0 / ((lam + c_visc * lvs) / cfl + tc * vol(b, j, i) + omega * (ci + cj) + 2.0 * lvs);
    lu(b, 1, j, i) = omega * ci + 2.0 * lvi;
    lu(b, 2, j, i) = omega * cj + 2.0 * lvj;
  }

  // What a row's recursion needs that reads only finished rows or the state,
  // evaluated for the whole row first in a loop without dependencies (the
  // recursion's chain of divisions no longer waits on it; marked for the
  // vectoriser, which GCC 12 does not yet take up here): the
  // off-diagonal product of the neighbour across the cell's j-face (j-1
  // forward, j+1 backward) into lu (3..6), and F(W_nb) . S of the i-neighbour
  // (i-1 forward, i+1 backward) into lu (7..10). The recursion then combines
  // them in the order of the plain cell update (the same result bit for bit).
  KOKKOS_INLINE_FUNCTION void lower_row(int b, int j, int i) const {
    Cons o{0, 0, 0, 0}, f0{0, 0, 0, 0};
    if (j > 0) {
      const Cons wn = load(w, b, j - 1, i);
      const Real sx = -sj(b, 0, j, i), sy = -sj(b, 1, j, i), vg = -vgj(b, j, i);
      o = off_diagonal(gas, convective_flux(gas, wn, sx, sy, vg), wn, load(dw, b, j - 1, i), sx, sy,
                       vg, lu(b, 2, j - 1, i));
    }
    if (i > 0)
      f0 = convective_flux(gas, load(w, b, j, i - 1), -si(b, 0, j, i), -si(b, 1, j, i),
                           -vgi(b, j, i));
    store_row(b, j, i, o, f0);
  }
  KOKKOS_INLINE_FUNCTION void upper_row(int b, int j, int i) const {
    Cons o{0, 0, 0, 0}, f0{0, 0, 0, 0};
    if (j + 1 < nj(b)) {
      const Cons wn = load(w, b, j + 1, i);
      const Real sx = sj(b, 0, j + 1, i), sy = sj(b, 1, j + 1, i), vg = vgj(b, j + 1, i);
      o = off_diagonal(gas, convective_flux(gas, wn, sx, sy, vg), wn, load(dw, b, j + 1, i), sx, sy,
                       vg, lu(b, 2, j + 1, i));
    }
    if (i + 1 < ni(b))
      f0 = convective_flux(gas, load(w, b, j, i + 1), si(b, 0, j, i + 1), si(b, 1, j, i + 1),
                           vgi(b, j, i + 1));
    store_row(b, j, i, o, f0);
  }
  KOKKOS_INLINE_FUNCTION void store_row(int b, int j, int i, const Cons& o, const Cons& f0) const {
    lu(b, 3, j, i) = o.r;
    lu(b, 4, j, i) = o.ru;
    lu(b, 5, j, i) = o.rv;
    lu(b, 6, j, i) = o.rE;
    lu(b, 7, j, i) = f0.r;
    lu(b, 8, j, i) = f0.ru;
    lu(b, 9, j, i) = f0.rv;
    lu(b, 10, j, i) = f0.rE;
  }
  KOKKOS_INLINE_FUNCTION Cons row_f0(int b, int j, int i) const {
    return {lu(b, 7, j, i), lu(b, 8, j, i), lu(b, 9, j, i), lu(b, 10, j, i)};
  }

  // Lower neighbours (i-1, j), (i, j-1): the faces of the cell at (j, i), whose
  // vectors point from the neighbour to the cell, so S_c->nb = -S. The
  // (j-1) product and F(W_{i-1}) . S come from lower_row.
  KOKKOS_INLINE_FUNCTION void forward(int b, int j, int i) const {
    Cons acc{-res(b, 0, j, i), -res(b, 1, j, i), -res(b, 2, j, i), -res(b, 3, j, i)};
    if (i > 0) {
      const Cons o =
          off_diagonal(gas, row_f0(b, j, i), load(w, b, j, i - 1), load(dw, b, j, i - 1),
                       -si(b, 0, j, i), -si(b, 1, j, i), -vgi(b, j, i), lu(b, 1, j, i - 1));
      acc = {acc.r - o.r, acc.ru - o.ru, acc.rv - o.rv, acc.rE - o.rE};
    }
    if (j > 0)
      acc = {acc.r - lu(b, 3, j, i), acc.ru - lu(b, 4, j, i), acc.rv - lu(b, 5, j, i),
             acc.rE - lu(b, 6, j, i)};
    const Real d = lu(b, 0, j, i);
    store(dw, b, j, i, Cons{acc.r * d, acc.ru * d, acc.rv * d, acc.rE * d});
  }

  // Upper neighbours (i+1, j), (i, j+1): faces i+1 and j+1, S_c->nb = +S; the
  // (j+1) product and F(W_{i+1}) . S from upper_row.
  KOKKOS_INLINE_FUNCTION void backward(int b, int j, int i) const {
    Cons acc{0, 0, 0, 0};
    if (i + 1 < ni(b)) {
      const Cons o = off_diagonal(gas, row_f0(b, j, i), load(w, b, j, i + 1), load(dw, b, j, i + 1),
                                  si(b, 0, j, i + 1), si(b, 1, j, i + 1), vgi(b, j, i + 1),
                                  lu(b, 1, j, i + 1));
      acc = {acc.r + o.r, acc.ru + o.ru, acc.rv + o.rv, acc.rE + o.rE};
    }
    if (j + 1 < nj(b))
      acc = {acc.r + lu(b, 3, j, i), acc.ru + lu(b, 4, j, i), acc.rv + lu(b, 5, j, i),
             acc.rE + lu(b, 6, j, i)};
    const Real d = lu(b, 0, j, i);
    const Cons x = load(dw, b, j, i);
    store(dw, b, j, i,
          Cons{x.r - acc.r * d, x.ru - acc.ru * d, x.rv - acc.rv * d, x.rE - acc.rE * d});
  }
};

template <bool Visc, bool Matrix>
void coefficients(const PackExtents& e, const Sweep& sw) {
  for_each_cell_vec(
      "lusgs_coefficients", e, Region::Cells,
      KOKKOS_LAMBDA(int b, int j, int i) { sw.coefficients<Visc, Matrix>(b, j, i); });
}

}  // namespace

void lusgs_step(const Geometry& g, const FlowFields& f, const Gas& gas, const LusgsParams& lp,
                const DissipationParams& dp, Real cfl, const LusgsViscous& visc) {
  const auto& e = g.ext;
  const bool matrix = dp.matrix && (!dp.coarse || dp.matrix_coarse);
  const Sweep sw{gas,         lp.omega,  cfl,       f.time_coef, matrix, dp.martinelli, dp.sigma,
                 e.ni,        e.nj,      f.w,       f.tmp,       f.res,  g.si,          g.sj,
                 g.vol,       f.lam_i,   f.lam_j,   f.vgi,       f.vgj,  visc.on,       visc.tr,
                 visc.c_visc, visc.mu_l, visc.mu_t, g.sic,       g.sjc,  f.lu};
  if (sw.visc)
    sw.matrix ? coefficients<true, true>(e, sw) : coefficients<true, false>(e, sw);
  else
    sw.matrix ? coefficients<false, true>(e, sw) : coefficients<false, false>(e, sw);
  const WavefrontTiles t = wavefront_tiles(e);
  for (int s = 0; s < t.planes(); ++s)
    for_each_wavefront_tile(
        "lusgs_forward", e, t, s, KOKKOS_LAMBDA(int b, int i0, int i1, int j0, int j1) {
          for (int j = j0; j < j1; ++j) {
            OSPREY_SIMD
            for (int i = i0; i < i1; ++i) sw.lower_row(b, j, i);
            for (int i = i0; i < i1; ++i) sw.forward(b, j, i);
          }
        });
  for (int s = t.planes() - 1; s >= 0; --s)
    for_each_wavefront_tile(
        "lusgs_backward", e, t, s, KOKKOS_LAMBDA(int b, int i0, int i1, int j0, int j1) {
          for (int j = j1 - 1; j >= j0; --j) {
            OSPREY_SIMD
            for (int i = i0; i < i1; ++i) sw.upper_row(b, j, i);
            for (int i = i1 - 1; i >= i0; --i) sw.backward(b, j, i);
          }
        });
  // Under-relaxation where the linearisation is far from valid (start-up,
  // shocks forming): the cell's dW is scaled so that density and pressure
  // change by at most max_change, and halved until the pressure stays positive.
  const Field4 w = f.w, dw = f.tmp;
  const Real cap = lp.max_change;
  for_each_cell_vec(
      "lusgs_update", e, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const Cons w0 = load(w, b, j, i);
        const Cons d = load(dw, b, j, i);
        const Real p0 = gas.pressure(w0);
        const Cons w1{w0.r + d.r, w0.ru + d.ru, w0.rv + d.rv, w0.rE + d.rE};
        const Real ch =
            kmath::fmax(kmath::fabs(d.r) / w0.r, kmath::fabs(gas.pressure(w1) - p0) / p0);
        Real s = ch > cap ? cap / ch : 1.0;
        for (int k = 0; k < 30; ++k) {
          const Cons ws{w0.r + s * d.r, w0.ru + s * d.ru, w0.rv + s * d.rv, w0.rE + s * d.rE};
          if (ws.r > 0.0 && gas.pressure(ws) > 0.0) break;
          s *= 0.5;
        }
        store(w, b, j, i,
              Cons{w0.r + s * d.r, w0.ru + s * d.ru, w0.rv + s * d.rv, w0.rE + s * d.rE});
      });
}

}  // namespace osprey
