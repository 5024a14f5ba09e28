// The fused residual of an inviscid Runge-Kutta stage (SPEC §5-6): one pass
// over the cells that computes the convective and the (scalar JST or matrix)
// dissipative fluxes of the cell's four faces, the slip-wall faces among
// them, the blended R_d of the hybrid scheme and the stage residual
//     res = R_c - R_d + P (+ time_coef vol W + tsrc),
// optionally the local time step and the time-step scaling of the smoothing.
//
// Why one pass: the separate kernels (convective fluxes, dissipative fluxes,
// wall fluxes, assembly, stage residual, scaling) wrote every face flux to
// memory and read it back; the stage is memory bound, and each face flux costs
// fewer flops to compute twice (once for each of its two cells) than the 16
// bytes per variable it costs to store and reload. The cell auxiliaries p,
// lam_i and lam_j stay stored (compute_cell_aux): each is used by nine and
// five cells of the stencil, and recomputing them would multiply the divides
// and square roots of the pass by five.
//
// The arithmetic of every face flux and of the sums is that of the separate
// kernels (the same point functions, the same order), so results agree with
// them bit for bit (tests/unit/test_fused.cpp).
#include "kernels/flow_fields.hpp"

namespace osprey {
namespace {

// Compile-time variant of the pass (the vectorised loop must not load under
// a condition, so what a variant reads is fixed by its parameters): Diss,
// the dissipation is evaluated; Matrix, matrix (else scalar) dissipation;
// Coarse, a coarse multigrid level (constant eps2 without fourth
// differences, and the FAS forcing, which the finest level does not have);
// Time, kSteady, or a moving grid or dual time stepping (reads the grid
// speeds and the BDF source, which are zero or unused in steady runs on fixed
// grids) with one dual-time coefficient (kUniform) or one per block of a batch
// (kPerBlock: a separate variant, because a load of time_coef_b under a
// condition kept GCC from vectorising the row); Aniso, Martinelli's
// anisotropic scaling (a pow per face cell).
enum TimeMode { kSteady, kUniform, kPerBlock };

template <bool Diss, bool Matrix, bool Coarse, int Time, bool Aniso>
struct FusedResidual {
  static constexpr bool Unsteady = Time != kSteady;
  Field4 w, si, sj, rd, P, res, ts, sic, sjc;
  Field3 p, li, lj, vol, dt, vgi, vgj;
  Kokkos::View<const unsigned char***, Layout, MemSpace> slip;
  IntView1 ni, nj;
  Gas gas;
  JstCoefficients jst;
  Real coarse_eps2, sigma, vn, vl;
  bool linear_wall;
  // Runtime options of the vectorised loop as 0/1 reals: a bool member is
  // loaded in every iteration, which GCC's vectoriser refuses (enthalpy is a
  // factor, 1 p or 0 p, which rounds exactly; scale_on selects).
  Real enthalpy, scale_on;
  ResidualStage st;
  Real tc;        // dual-time coefficient (0: steady)
  RealView1 tcb;  // per block in a batch (FlowFields::time_coef_b; kPerBlock)

  FusedResidual(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                const BoundaryParams& bp, const Gas& ga, const ResidualStage& s)
      : w(f.w),
        si(g.si),
        sj(g.sj),
        rd(f.rd),
        P(f.forcing),
        res(f.res),
        ts(f.tsrc),
        sic(g.sic),
        sjc(g.sjc),
        p(f.p),
        li(f.lam_i),
        lj(f.lam_j),
        vol(g.vol),
        dt(f.dt),
        vgi(f.vgi),
        vgj(f.vgj),
        slip(f.slip_face),
        ni(g.ext.ni),
        nj(g.ext.nj),
        gas(ga),
        jst(dp.jst),
        coarse_eps2(dp.coarse_eps2),
        sigma(dp.sigma),
        vn(dp.vn),
        vl(dp.vl),
        linear_wall(bp.linear_wall_pressure),
        enthalpy(dp.enthalpy ? 1.0 : 0.0),
        scale_on(s.scale ? 1.0 : 0.0),
        st(s),
        tc(f.time_coef),
        tcb(f.time_coef_b) {}

  // Spectral-radius factor of the scalar dissipation of a cell in direction
  // I (i, else j), and the anisotropy factor of the matrix dissipation.
  template <bool I>
  KOKKOS_FORCEINLINE_FUNCTION Real scale(int b, int j, int i) const {
    const Real lam = I ? li(b, j, i) : lj(b, j, i), oth = I ? lj(b, j, i) : li(b, j, i);
    return Aniso ? diss_scale(true, sigma, lam, oth) : lam + oth;
  }
  template <bool I>
  KOKKOS_FORCEINLINE_FUNCTION Real aniso(int b, int j, int i) const {
    if (!Aniso) return 1.0;
    const Real lam = I ? li(b, j, i) : lj(b, j, i), oth = I ? lj(b, j, i) : li(b, j, i);
    return anisotropy_factor(true, sigma, lam, oth);
  }
  // Face area vector and grid speed of the I-face (j, i).
  template <bool I>
  KOKKOS_FORCEINLINE_FUNCTION void face(int b, int j, int i, Real& sx, Real& sy, Real& vg) const {
    sx = I ? si(b, 0, j, i) : sj(b, 0, j, i);
    sy = I ? si(b, 1, j, i) : sj(b, 1, j, i);
    vg = Unsteady ? (I ? vgi(b, j, i) : vgj(b, j, i)) : 0.0;
  }

  // Pressure switch of cell (j, i) in direction I.
  template <bool I>
  KOKKOS_FORCEINLINE_FUNCTION Real switch_of(int b, int j, int i) const {
    constexpr int dj = I ? 0 : 1, di = I ? 1 : 0;
    return pressure_switch(p(b, j - dj, i - di), p(b, j, i), p(b, j + dj, i + di));
  }
  // Spectral-radius factor (scalar) or anisotropy factor (matrix) of a cell.
  template <bool I>
  KOKKOS_FORCEINLINE_FUNCTION Real factor(int b, int j, int i) const {
    return Matrix ? aniso<I>(b, j, i) : scale<I>(b, j, i);
  }

  // Dissipative flux of the I-face between cells (jl, il) and the next one,
  // from the two cells' switches g0, g1 and factors f0, f1 (each cell's are
  // computed once for its two faces in a direction).
  template <bool I>
  KOKKOS_FORCEINLINE_FUNCTION Cons dissipation(int b, int jl, int il, Real g0, Real g1, Real f0,
                                               Real f1) const {
    constexpr int dj = I ? 0 : 1, di = I ? 1 : 0;
    const int jr = jl + dj, ir = il + di;
    Real e2 = coarse_eps2, e4 = 0.0;
    if (!Coarse) jst.eps(g0, g1, e2, e4);
    if (Matrix) {
      Real sx, sy, vg;
      face<I>(b, jr, ir, sx, sy, vg);
      return matrix_dissipation(gas, e2, e4, vn, vl, load(w, b, jl - dj, il - di),
                                load(w, b, jl, il), load(w, b, jr, ir),
                                load(w, b, jr + dj, ir + di), sx, sy, vg, f0, f1);
    }
    const Real lam = 0.5 * (f0 + f1);
    // rho H = rho E + p, or rho E + 0 p.
    const auto dv = [&](int jj, int ii) {
      return diss_state(load(w, b, jj, ii), enthalpy * p(b, jj, ii), true);
    };
    return scalar_dissipation(lam, e2, e4, dv(jl - dj, il - di), dv(jl, il), dv(jr, ir),
                              dv(jr + dj, ir + di));
  }

  // Convective flux of the I-face (j, i), or the slip-wall flux when `wall`
  // (pressure from the cells (j0, i0), (j1, i1) off the wall).
  template <bool I>
  KOKKOS_FORCEINLINE_FUNCTION Cons convection(int b, int j, int i, bool wall, int j0, int i0,
                                              int j1, int i1) const {
    constexpr int dj = I ? 0 : 1, di = I ? 1 : 0;
    Real sx, sy, vg;
    face<I>(b, j, i, sx, sy, vg);
    if (wall) {
      const Real pw = slip_wall_pressure(linear_wall, gas.prim(load(w, b, j0, i0)).p,
                                         gas.prim(load(w, b, j1, i1)).p);
      return slip_wall_flux(pw, sx, sy, vg);
    }
    return central_flux(gas, load(w, b, j - dj, i - di), load(w, b, j, i), sx, sy, vg);
  }

  // Any cell: the slip walls among its four faces (sides IMin, IMax, JMin,
  // JMax) carry the wall flux.
  KOKKOS_FORCEINLINE_FUNCTION void operator()(int b, int j, int i) const {
    const bool w_w = i == 0 && slip(b, 0, j);
    const bool w_e = i == ni(b) - 1 && slip(b, 1, j);
    const bool w_s = j == 0 && slip(b, 2, i);
    const bool w_n = j == nj(b) - 1 && slip(b, 3, i);
    cell(b, j, i, w_w, w_e, w_s, w_n);
  }
  // A cell off the block sides (for_each_cell_split): no wall faces.
  KOKKOS_FORCEINLINE_FUNCTION void interior(int b, int j, int i) const {
    cell(b, j, i, false, false, false, false);
  }

  KOKKOS_FORCEINLINE_FUNCTION void cell(int b, int j, int i, bool w_w, bool w_e, bool w_s,
                                        bool w_n) const {
    const Cons fw = convection<true>(b, j, i, w_w, j, i, j, i + 1);
    const Cons fe = convection<true>(b, j, i + 1, w_e, j, i, j, i - 1);
    const Cons fs = convection<false>(b, j, i, w_s, j, i, j + 1, i);
    const Cons fn = convection<false>(b, j + 1, i, w_n, j, i, j - 1, i);
    Real rc[4] = {fe.r - fw.r + fn.r - fs.r, fe.ru - fw.ru + fn.ru - fs.ru,
                  fe.rv - fw.rv + fn.rv - fs.rv, fe.rE - fw.rE + fn.rE - fs.rE};
    Real d[4];
    if (Diss) {
      const Cons zero{0.0, 0.0, 0.0, 0.0};
      // Switches and factors of the cell and its neighbours in i and j.
      Real gw = 0, gc_i = 0, ge = 0, gs = 0, gc_j = 0, gn = 0;
      if (!Coarse) {
        gw = switch_of<true>(b, j, i - 1), gc_i = switch_of<true>(b, j, i);
        ge = switch_of<true>(b, j, i + 1), gs = switch_of<false>(b, j - 1, i);
        gc_j = switch_of<false>(b, j, i), gn = switch_of<false>(b, j + 1, i);
      }
      const Real kw = factor<true>(b, j, i - 1), kc_i = factor<true>(b, j, i);
      const Real ke = factor<true>(b, j, i + 1), ks = factor<false>(b, j - 1, i);
      const Real kc_j = factor<false>(b, j, i), kn = factor<false>(b, j + 1, i);
      const Cons dw = w_w ? zero : dissipation<true>(b, j, i - 1, gw, gc_i, kw, kc_i);
      const Cons de = w_e ? zero : dissipation<true>(b, j, i, gc_i, ge, kc_i, ke);
      const Cons ds = w_s ? zero : dissipation<false>(b, j - 1, i, gs, gc_j, ks, kc_j);
      const Cons dn = w_n ? zero : dissipation<false>(b, j, i, gc_j, gn, kc_j, kn);
      const Real sum[4] = {de.r - dw.r + dn.r - ds.r, de.ru - dw.ru + dn.ru - ds.ru,
                           de.rv - dw.rv + dn.rv - ds.rv, de.rE - dw.rE + dn.rE - ds.rE};
      OSPREY_UNROLL_VARS
      for (int v = 0; v < NVAR; ++v) {
        // As assemble_residual: also beta = 1 blends (1 D + 0 R_d).
        d[v] = st.beta * sum[v] + (1.0 - st.beta) * rd(b, v, j, i);
        rd(b, v, j, i) = d[v];
      }
    } else {
      OSPREY_UNROLL_VARS
      for (int v = 0; v < NVAR; ++v) d[v] = rd(b, v, j, i);
    }
    // The smoothing's scaling by the time step (compute_cell_aux sets dt).
    const Real vo = vol(b, j, i);
    // dt / vol, or 1 (a select, not a blend: a stale dt must not reach res).
    const Real c = scale_on > 0.0 ? dt(b, j, i) / vo : 1.0;
    OSPREY_UNROLL_VARS
    for (int v = 0; v < NVAR; ++v) {
      Real r = rc[v] - d[v];
      if (Coarse) r += P(b, v, j, i);
      if (Unsteady) {
        const Real tcv = Time == kPerBlock ? tcb(b) : tc;
        const Real src = tcv * vo * w(b, v, j, i) + ts(b, v, j, i);
        r = tcv > 0.0 ? r + src : r;
      }
      res(b, v, j, i) = r * c;
    }
  }
};

template <bool Diss, bool Matrix, bool Coarse, int Time, bool Aniso>
void launch(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
            const BoundaryParams& bp, const Gas& gas, const ResidualStage& st) {
  // A batch's masked cases are skipped: their residuals are not used (their
  // state is not updated, their norms not taken), and stale ones stay finite.
  for_each_cell_split(Diss ? "fused_residual" : "fused_residual_convective", g.ext,
                      FusedResidual<Diss, Matrix, Coarse, Time, Aniso>(g, f, dp, bp, gas, st),
                      f.active);
}

template <int Time, bool Aniso>
void dispatch(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
              const BoundaryParams& bp, const Gas& gas, const ResidualStage& st) {
  const bool matrix = dp.matrix && (!dp.coarse || dp.matrix_coarse);
  if (matrix)
    return dp.coarse ? launch<true, true, true, Time, Aniso>(g, f, dp, bp, gas, st)
                     : launch<true, true, false, Time, Aniso>(g, f, dp, bp, gas, st);
  return dp.coarse ? launch<true, false, true, Time, Aniso>(g, f, dp, bp, gas, st)
                   : launch<true, false, false, Time, Aniso>(g, f, dp, bp, gas, st);
}

template <int Time>
void dispatch_time(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                   const BoundaryParams& bp, const Gas& gas, const ResidualStage& st) {
  if (!st.dissipation)  // the convective stages: no dissipation parameters
    return dp.coarse ? launch<false, false, true, Time, false>(g, f, dp, bp, gas, st)
                     : launch<false, false, false, Time, false>(g, f, dp, bp, gas, st);
  return dp.martinelli ? dispatch<Time, true>(g, f, dp, bp, gas, st)
                       : dispatch<Time, false>(g, f, dp, bp, gas, st);
}

}  // namespace

void fused_residual(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                    const BoundaryParams& bp, const Gas& gas, const ResidualStage& st) {
  if (!f.moving && f.time_coef <= 0.0) return dispatch_time<kSteady>(g, f, dp, bp, gas, st);
  if (f.time_coef_b.extent(0) > 0) return dispatch_time<kPerBlock>(g, f, dp, bp, gas, st);
  dispatch_time<kUniform>(g, f, dp, bp, gas, st);
}

}  // namespace osprey
