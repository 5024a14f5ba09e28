// LU-SGS sweeps (lusgs.hpp): forward and backward hyperplane sweeps, then a
// per-cell change limiter and the update.
#include "kernels/lusgs.hpp"
#include "kernels/block4.hpp"

#include <stdexcept>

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
  // Line-implicit variant (LusgsParams::lines): per cell the j-line factors
  // of T (0..15: P^-1, the inverse pivot block; 16..31 and 32..47: the
  // couplings to j - 1 and j + 1, the one to the previous cell along the line
  // replaced by G = L P_prev^-1; 48..51: the forward elimination's y).
  Kokkos::View<Real****, Layout, MemSpace> ln;
  Kokkos::View<const unsigned char***, Layout, MemSpace> slip;
  bool linear_wall;
  Real vn, vl;                                   // the matrix dissipation's eigenvalue limits
  Kokkos::View<int**, Layout, MemSpace> jb, jc;  // Boundaries::jline_block, jline_col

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
  // --- Line-implicit variant -------------------------------------------------
  KOKKOS_INLINE_FUNCTION Block4 block(int b, int c0, int j, int i) const {
    Block4 m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m.a[r][c] = ln(b, j, i, c0 + 4 * r + c);
    return m;
  }
  KOKKOS_INLINE_FUNCTION void put(int b, int c0, int j, int i, const Block4& m) const {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) ln(b, j, i, c0 + 4 * r + c) = m.a[r][c];
  }
  // dR_c/dW_nb of the j-neighbour, the matrix form of off_diagonal:
  // 0.5 (A(W_nb) . S_c->nb - (omega c_nb + 2 lv_nb) I).
  // s: the neighbour's split scalar lu(2) (omega c_j + 2 lv_j).
  KOKKOS_INLINE_FUNCTION Block4 coupling(int b, int jn, int i, Real sx, Real sy, Real vg,
                                         Real s) const {
    Block4 m = flux_jacobian(gas, load(w, b, jn, i), sx, sy, vg);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) m.a[r][c] *= 0.5;
      m.a[r][r] -= 0.5 * s;
    }
    return m;
  }
  // A wall (or symmetry) face of the line's end cell c, outward area vector
  // (sx, sy) and grid speed vg, the cell next to it along the line cn. The
  // operator's Rusanov form assumes a neighbour with dW = 0 behind every face
  // (the sum of the A_c . S over the faces vanishes); the residual's wall face
  // carries instead the pressure flux (0, p_w S, p_w vg) with p_w =
  // 1.5 p_c - 0.5 p_cn (or p_c). Its exact derivative replaces the assumed
  // 0.5 A_c . S: in a thin wall cell this is the acoustic reflection at the
  // wall, as large as the line couplings. No-slip walls (viscous flow) also
  // double the wall shear's derivative (the ghost velocity is -u): + lv in
  // the momentum rows (the Rusanov form; the matrix form has the shear in
  // visc_face). The Rusanov form keeps its assumed dissipation of the wall
  // face (damping); the matrix form has none there, like the residual.
  KOKKOS_INLINE_FUNCTION void wall_terms(int b, int j, int jn, int i, Real sx, Real sy, Real vg,
                                         bool no_slip, Real lvw, Block4& p, Block4& pn) const {
    const Cons wc = load(w, b, j, i);
    const Block4 a = flux_jacobian(gas, wc, sx, sy, vg);
    const Real e[4] = {0.0, sx, sy, vg};
    const Real g1 = gas.gm1();
    const Real fc = linear_wall ? 1.5 : 1.0;
    const Prim qc = gas.prim(wc);
    const Real dpc[4] = {0.5 * g1 * (qc.u * qc.u + qc.v * qc.v), -g1 * qc.u, -g1 * qc.v, g1};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) p.a[r][c] += fc * e[r] * dpc[c] - 0.5 * a.a[r][c];
    if (linear_wall) {
      const Prim qn = gas.prim(load(w, b, jn, i));
      const Real dpn[4] = {0.5 * g1 * (qn.u * qn.u + qn.v * qn.v), -g1 * qn.u, -g1 * qn.v, g1};
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) pn.a[r][c] -= 0.5 * e[r] * dpn[c];
    }
    if (no_slip) {
      p.a[1][1] += lvw;
      p.a[2][2] += lvw;
    }
  }
  // The viscous radius of the cell's j direction (the operator's per-face
  // viscous coefficient there).
  KOKKOS_INLINE_FUNCTION Real lv_j(int b, int j, int i) const {
    if (!visc) return 0.0;
    return lv(viscous_diffusivity(tr, w(b, 0, j, i), mu(b, j, i), mt(b, 0, j, i)), sjc, b, j, i);
  }
  // Matrix dissipation (the finest level): the j-couplings take the
  // residual's own first-order dissipation, 0.5 omega |A_n| of the j-face
  // (j, i) with its eigenvalue limits (AbsJacobian), instead of the
  // spectral radius on every wave. The Rusanov form damps the shear and
  // entropy waves of the wall rows at the acoustic speed, 1 / vl = 40 times
  // their dissipation in the residual, and their error then decays by a few
  // per cent per cycle (docs/lusgs.md, "Line-implicit").
  KOKKOS_INLINE_FUNCTION Block4 face_abs(int b, int j, int i) const {
    const Cons wl = load(w, b, j - 1, i), wr = load(w, b, j, i);
    const Real m[4] = {0.5 * (wl.r + wr.r), 0.5 * (wl.ru + wr.ru), 0.5 * (wl.rv + wr.rv),
                       0.5 * (wl.rE + wr.rE)};
    const Real af0 = anisotropy_factor(martinelli, sigma, lj(b, j - 1, i), li(b, j - 1, i));
    const Real af1 = anisotropy_factor(martinelli, sigma, lj(b, j, i), li(b, j, i));
    Block4 r;
    AbsJacobian(gas, vn, vl, m, sj(b, 0, j, i), sj(b, 1, j, i), vgj(b, j, i), af0, af1)
        .matrix(0.5 * omega, r.a);
    return r;
  }
  // k mu_e and k gamma mu_h of a cell (k = |S_j|^2 / V of its j direction).
  KOKKOS_INLINE_FUNCTION void visc_coefs(int b, int j, int i, Real& kmu, Real& kh) const {
    const Real sx = sjc(b, 0, j, i), sy = sjc(b, 1, j, i);
    const Real k = (sx * sx + sy * sy) / vol(b, j, i);
    const Real ml = mu(b, j, i), mtt = mt(b, 0, j, i);
    kmu = k * (ml + mtt);
    kh = k * tr.gamma * (ml / tr.prandtl + mtt / tr.prandtl_t);
  }
  // The viscous blocks of the j-face (j, i) between cells j-1 and j: the
  // coefficients averaged over the two cells (a boundary face: the interior
  // cell's), the Jacobians at the states of both (vl: at W_(j-1), vr: at W_j).
  // A no-slip wall (wall 2) doubles the momentum part of the interior cell
  // (ghost velocity -u) and carries no heat flux; a symmetry plane (1) none.
  KOKKOS_INLINE_FUNCTION void visc_face(int b, int j, int i, int wall, int jc, Block4& vl,
                                        Block4& vr) const {
    Real kmu, kh;
    if (j == 0 || j == nj(b)) {
      visc_coefs(b, jc, i, kmu, kh);
    } else {
      Real k0, h0, k1, h1;
      visc_coefs(b, j - 1, i, k0, h0);
      visc_coefs(b, j, i, k1, h1);
      kmu = 0.5 * (k0 + k1);
      kh = 0.5 * (h0 + h1);
    }
    const Real sx = sj(b, 0, j, i), sy = sj(b, 1, j, i);
    const Real len = kmath::sqrt(sx * sx + sy * sy);
    const Real nx = sx / len, ny = sy / len;
    vl = scaled_identity(0.0);
    vr = scaled_identity(0.0);
    if (wall == 1) return;
    if (wall == 2) {
      Block4 m = thin_layer_viscous_jacobian(
          load(w, b, jc, i), nx, ny, 2.0 * mu(b, jc, i) * kmu / (mu(b, jc, i) + mt(b, 0, jc, i)),
          0.0);
      for (int c = 0; c < 4; ++c) m.a[3][c] = 0.0;
      (jc == j ? vr : vl) = m;
      return;
    }
    vl = thin_layer_viscous_jacobian(load(w, b, j - 1, i), nx, ny, kmu, kh);
    vr = thin_layer_viscous_jacobian(load(w, b, j, i), nx, ny, kmu, kh);
  }
  // The j-couplings of row j in matrix form, 0.5 A(W_nb) . S_c->nb - 0.5
  // omega |A_n|_face - V_face(W_nb).
  KOKKOS_INLINE_FUNCTION Block4 coupling_matrix(int b, int jn, int i, Real sx, Real sy, Real vg,
                                                const Block4& af, const Block4& vb) const {
    Block4 m = flux_jacobian(gas, load(w, b, jn, i), sx, sy, vg);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m.a[r][c] = 0.5 * m.a[r][c] - af.a[r][c] - vb.a[r][c];
    return m;
  }
  // The partner of column (b, i) through a JMin-JMin cut of the same block
  // (the C-grid wake cut), or -1 (none, or in another block: that cut stays
  // explicit, like the block connections).
  KOKKOS_INLINE_FUNCTION int partner(int b, int i) const { return jb(b, i) == b ? jc(b, i) : -1; }
  // The sweep unit of a column: the smaller index of a joined pair. The
  // sweeps visit the units in increasing (forward) and decreasing (backward)
  // order; a cell's i-neighbours in earlier units are the lower part L_i of
  // the operator, those in later units the upper part U_i.
  KOKKOS_INLINE_FUNCTION int unit(int b, int i) const {
    const int p = partner(b, i);
    return p >= 0 && p < i ? p : i;
  }
  // The rows of T for the cells of column i in their own j orientation:
  // the diagonal block (0..15), the coupling to j - 1 (16..31; at j = 0 of a
  // joined column: to the partner's j = 0 cell through the cut, whose state
  // the ghost holds) and to j + 1 (32..47).
  KOKKOS_INLINE_FUNCTION void rows_line(int b, int i) const {
    const int n = nj(b), pt = partner(b, i);
    const unsigned char ws = slip(b, 2, i), wn = slip(b, 3, i);
    // Matrix form: the |A| of the cell's south face (that of the row below's
    // north face); none on walls, whose flux has no dissipation. Viscous
    // flow: the south face's viscous blocks at the states below and here.
    Block4 a_s = scaled_identity(0.0), vs_l = a_s, vs_r = a_s;
    if (matrix && !ws) a_s = face_abs(b, 0, i);
    if (matrix && visc) visc_face(b, 0, i, ws, 0, vs_l, vs_r);
    for (int j = 0; j < n; ++j) {
      Block4 p, lo = scaled_identity(0.0), up = scaled_identity(0.0);
      const bool cut = j == 0 && pt >= 0;  // the j-1 coupling through the cut
      if (matrix) {
        Block4 a_n = scaled_identity(0.0), vn_l = a_n, vn_r = a_n;
        if (j + 1 < n || !wn) a_n = face_abs(b, j + 1, i);
        if (visc) visc_face(b, j + 1, i, j + 1 < n ? 0 : wn, j, vn_l, vn_r);
        // The scalar part of D without the j-direction's Rusanov and viscous
        // terms (lu(2) = omega lam_j + 2 lv_j), which the blocks replace.
        p = scaled_identity(1.0 / lu(b, 0, j, i) - (visc ? lu(b, 2, j, i) : omega * lj(b, j, i)));
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c)
            p.a[r][c] += a_s.a[r][c] + a_n.a[r][c] + vs_r.a[r][c] + vn_l.a[r][c];
        if (j > 0 || cut)
          lo = coupling_matrix(b, j - 1, i, -sj(b, 0, j, i), -sj(b, 1, j, i), -vgj(b, j, i), a_s,
                               vs_l);
        if (j + 1 < n)
          up = coupling_matrix(b, j + 1, i, sj(b, 0, j + 1, i), sj(b, 1, j + 1, i),
                               vgj(b, j + 1, i), a_n, vn_r);
        a_s = a_n;
        vs_l = vn_l;
        vs_r = vn_r;
      } else {
        p = scaled_identity(1.0 / lu(b, 0, j, i));
        if (j > 0 || cut)
          lo = coupling(b, j - 1, i, -sj(b, 0, j, i), -sj(b, 1, j, i), -vgj(b, j, i),
                        cut ? lu(b, 2, 0, pt) : lu(b, 2, j - 1, i));
        if (j + 1 < n)
          up = coupling(b, j + 1, i, sj(b, 0, j + 1, i), sj(b, 1, j + 1, i), vgj(b, j + 1, i),
                        lu(b, 2, j + 1, i));
      }
      // (The matrix form has the no-slip wall's shear in visc_face.)
      if (j == 0 && ws && n > 1)
        wall_terms(b, 0, 1, i, -sj(b, 0, 0, i), -sj(b, 1, 0, i), -vgj(b, 0, i),
                   ws == 2 && visc && !matrix, lv_j(b, 0, i), p, up);
      if (j == n - 1 && wn && n > 1)
        wall_terms(b, n - 1, n - 2, i, sj(b, 0, n, i), sj(b, 1, n, i), vgj(b, n, i),
                   wn == 2 && visc && !matrix, lv_j(b, n - 1, i), p, lo);
      put(b, 0, j, i, p);
      put(b, 16, j, i, lo);
      put(b, 32, j, i, up);
    }
  }
  // Cell k of the line of unit c (partner pt or -1, columns of n cells):
  // down the partner column from its far end to the cut, then up column c.
  // `down`: the cell's previous one along the line is its j + 1 neighbour,
  // so its couplings to the previous and next cells sit in slots 32 and 16
  // (else 16 and 32).
  KOKKOS_INLINE_FUNCTION void position(int n, int c, int pt, int k, int& ii, int& jj,
                                       bool& down) const {
    down = pt >= 0 && k < n;
    ii = down ? pt : c;
    jj = down ? n - 1 - k : (pt >= 0 ? k - n : k);
  }
  // Block LU (Thomas) factors of T along the unit's line:
  // P_0 = D_0, G_k = L_k P_(k-1)^-1 (in L_k's slot), P_k = D_k - G_k U_(k-1), P^-1 in slot 0.
  KOKKOS_INLINE_FUNCTION void factor_unit(int b, int c) const {
    const int n = nj(b), pt = partner(b, c), len = pt >= 0 ? 2 * n : n;
    int qi = 0, qj = 0;
    bool qd = false;
    for (int k = 0; k < len; ++k) {
      int ii, jj;
      bool down;
      position(n, c, pt, k, ii, jj, down);
      Block4 p = block(b, 0, jj, ii);
      if (k > 0) {
        const int sp = down ? 32 : 16, sn = qd ? 16 : 32;
        const Block4 g = multiply(block(b, sp, jj, ii), block(b, 0, qj, qi));
        const Block4 gu = multiply(g, block(b, sn, qj, qi));
        for (int r = 0; r < 4; ++r)
          for (int cc = 0; cc < 4; ++cc) p.a[r][cc] -= gu.a[r][cc];
        put(b, sp, jj, ii, g);
      }
      put(b, 0, jj, ii, inverse(p));
      qi = ii, qj = jj, qd = down;
    }
  }
  // Solves T x = r along the unit's line, r = rhs(j, i) of its cells, and
  // passes x to out(j, i, x); the forward elimination's y in ln (48..51).
  template <class Rhs, class Out>
  KOKKOS_INLINE_FUNCTION void solve_unit(int b, int c, const Rhs& rhs, const Out& out) const {
    const int n = nj(b), pt = partner(b, c), len = pt >= 0 ? 2 * n : n;
    Cons y{0, 0, 0, 0};
    for (int k = 0; k < len; ++k) {
      int ii, jj;
      bool down;
      position(n, c, pt, k, ii, jj, down);
      Cons r = rhs(jj, ii);
      if (k > 0) {
        const Cons gy = apply(block(b, down ? 32 : 16, jj, ii), y);
        r = {r.r - gy.r, r.ru - gy.ru, r.rv - gy.rv, r.rE - gy.rE};
      }
      y = r;
      ln(b, jj, ii, 48) = y.r;
      ln(b, jj, ii, 49) = y.ru;
      ln(b, jj, ii, 50) = y.rv;
      ln(b, jj, ii, 51) = y.rE;
    }
    Cons x{0, 0, 0, 0};
    for (int k = len - 1; k >= 0; --k) {
      int ii, jj;
      bool down;
      position(n, c, pt, k, ii, jj, down);
      Cons r{ln(b, jj, ii, 48), ln(b, jj, ii, 49), ln(b, jj, ii, 50), ln(b, jj, ii, 51)};
      if (k + 1 < len) {
        const Cons ux = apply(block(b, down ? 16 : 32, jj, ii), x);
        r = {r.r - ux.r, r.ru - ux.ru, r.rv - ux.rv, r.rE - ux.rE};
      }
      x = apply(block(b, 0, jj, ii), r);
      out(jj, ii, x);
    }
  }
  // The i-neighbours' products dR_c/dW_nb dW_nb (matrix-free, as in forward
  // / backward) of the neighbours in earlier (later) units.
  KOKKOS_INLINE_FUNCTION Cons i_products(int b, int j, int i, bool earlier) const {
    const int u = unit(b, i);
    Cons acc{0, 0, 0, 0};
    if (i > 0 && (earlier ? unit(b, i - 1) < u : unit(b, i - 1) > u)) {
      const Cons wn = load(w, b, j, i - 1);
      const Real sx = -si(b, 0, j, i), sy = -si(b, 1, j, i), vg = -vgi(b, j, i);
      const Cons o = off_diagonal(gas, convective_flux(gas, wn, sx, sy, vg), wn,
                                  load(dw, b, j, i - 1), sx, sy, vg, lu(b, 1, j, i - 1));
      acc = {acc.r + o.r, acc.ru + o.ru, acc.rv + o.rv, acc.rE + o.rE};
    }
    if (i + 1 < ni(b) && (earlier ? unit(b, i + 1) < u : unit(b, i + 1) > u)) {
      const Cons wn = load(w, b, j, i + 1);
      const Real sx = si(b, 0, j, i + 1), sy = si(b, 1, j, i + 1), vg = vgi(b, j, i + 1);
      const Cons o = off_diagonal(gas, convective_flux(gas, wn, sx, sy, vg), wn,
                                  load(dw, b, j, i + 1), sx, sy, vg, lu(b, 1, j, i + 1));
      acc = {acc.r + o.r, acc.ru + o.ru, acc.rv + o.rv, acc.rE + o.rE};
    }
    return acc;
  }
  // Forward sweep over the units: T dW* = -R - L_i dW*, into dw.
  KOKKOS_INLINE_FUNCTION void forward_lines(int b) const {
    for (int c = 0; c < ni(b); ++c) {
      if (unit(b, c) != c) continue;
      solve_unit(
          b, c,
          [&](int j, int i) {
            const Cons o = i_products(b, j, i, true);
            return Cons{-res(b, 0, j, i) - o.r, -res(b, 1, j, i) - o.ru, -res(b, 2, j, i) - o.rv,
                        -res(b, 3, j, i) - o.rE};
          },
          [&](int j, int i, const Cons& x) { store(dw, b, j, i, x); });
    }
  }
  // Backward sweep: dW = dW* - T^-1 U_i dW.
  KOKKOS_INLINE_FUNCTION void backward_lines(int b) const {
    for (int c = ni(b) - 1; c >= 0; --c) {
      if (unit(b, c) != c) continue;
      solve_unit(
          b, c, [&](int j, int i) { return i_products(b, j, i, false); },
          [&](int j, int i, const Cons& x) {
            const Cons d = load(dw, b, j, i);
            store(dw, b, j, i, Cons{d.r - x.r, d.ru - x.ru, d.rv - x.rv, d.rE - x.rE});
          });
    }
  }
};

template <bool Visc, bool Matrix>
void coefficients(const PackExtents& e, const Sweep& sw) {
  for_each_cell_vec(
      "lusgs_coefficients", e, Region::Cells,
      KOKKOS_LAMBDA(int b, int j, int i) { sw.coefficients<Visc, Matrix>(b, j, i); });
}

void sweeps(const PackExtents& e, const Sweep& sw) {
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
}

}  // namespace

void lusgs_step(const Geometry& g, const FlowFields& f, const Gas& gas, const LusgsParams& lp,
                const DissipationParams& dp, Real cfl, const LusgsViscous& visc) {
  const auto& e = g.ext;
  const bool matrix = dp.matrix && (!dp.coarse || dp.matrix_coarse);
  const Sweep sw{gas,           lp.omega,    cfl,
                 f.time_coef,   matrix,      dp.martinelli,
                 dp.sigma,      e.ni,        e.nj,
                 f.w,           f.tmp,       f.res,
                 g.si,          g.sj,        g.vol,
                 f.lam_i,       f.lam_j,     f.vgi,
                 f.vgj,         visc.on,     visc.tr,
                 visc.c_visc,   visc.mu_l,   visc.mu_t,
                 g.sic,         g.sjc,       f.lu,
                 f.lines,       f.slip_face, lp.linear_wall_pressure,
                 dp.vn,         dp.vl,       g.bc.jline_block,
                 g.bc.jline_col};
  if (sw.visc)
    sw.matrix ? coefficients<true, true>(e, sw) : coefficients<true, false>(e, sw);
  else
    sw.matrix ? coefficients<false, true>(e, sw) : coefficients<false, false>(e, sw);
  if (lp.lines) {
    // The lines' factors in parallel; the sweeps over i are sequential within
    // a block (each line needs its neighbour's finished solution): one work
    // item per block.
    if (f.lines.extent(3) < static_cast<size_t>(LINE_VALUES) || f.lines.extent(0) < size_t(e.nb))
      throw std::logic_error("lusgs_step: FlowFields::lines not allocated");
    for_each_line(
        "lusgs_line_rows", e.nb, e.ni_max,
        KOKKOS_LAMBDA(int b, int i) {
          if (i < sw.ni(b)) sw.rows_line(b, i);
        },
        static_cast<long>(e.nb) * e.ni_max * e.nj_max);
    for_each_line(
        "lusgs_line_factor", e.nb, e.ni_max,
        KOKKOS_LAMBDA(int b, int i) {
          if (i < sw.ni(b) && sw.unit(b, i) == i) sw.factor_unit(b, i);
        },
        static_cast<long>(e.nb) * e.ni_max * e.nj_max);
    for_each_index(
        "lusgs_line_forward", e.nb, KOKKOS_LAMBDA(int b) { sw.forward_lines(b); });
    for_each_index(
        "lusgs_line_backward", e.nb, KOKKOS_LAMBDA(int b) { sw.backward_lines(b); });
  } else {
    sweeps(e, sw);
  }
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
