// Residual kernels of the JST scheme (SPEC §5): cell pressure and spectral
// radii, convective and dissipative face fluxes, the wall-face flux, and the
// assembly of R_c and the blended R_d of the hybrid Runge-Kutta scheme (SPEC §6).
#include "kernels/flow_fields.hpp"

namespace osprey {
namespace {

// Pressure and spectral radii of a cell (and its local time step when
// TimeStep; written in the ghost cells too, where no kernel reads it).
// Vectorised (for_each_cell_vec): the variant is a template parameter.
template <bool TimeStep>
void cell_aux(const Geometry& g, const FlowFields& f, const Gas& gas, Real cfl) {
  const Field4 w = f.w, sic = g.sic, sjc = g.sjc, ug = f.ug;
  const Field3 p = f.p, li = f.lam_i, lj = f.lam_j, dt = f.dt, vol = g.vol;
  for_each_cell_vec(
      "cell_pressure_spectral_radii", g.ext, Region::CellsGhosts,
      KOKKOS_LAMBDA(int b, int j, int i) {
        const Prim q = gas.prim(load(w, b, j, i));
        const Real a = gas.sound_speed(q);
        const Real ux = ug(b, 0, j, i), uy = ug(b, 1, j, i);
        const Real six = sic(b, 0, j, i), siy = sic(b, 1, j, i);
        const Real sjx = sjc(b, 0, j, i), sjy = sjc(b, 1, j, i);
        p(b, j, i) = q.p;
        const Real lam_i = spectral_radius(q, a, six, siy, ux * six + uy * siy);
        const Real lam_j = spectral_radius(q, a, sjx, sjy, ux * sjx + uy * sjy);
        li(b, j, i) = lam_i;
        lj(b, j, i) = lam_j;
        if (TimeStep) dt(b, j, i) = cfl * vol(b, j, i) / (lam_i + lam_j);
      });
}

}  // namespace

void compute_cell_aux(const Geometry& g, const FlowFields& f, const Gas& gas, Real cfl) {
  if (cfl > 0.0)
    cell_aux<true>(g, f, gas, cfl);
  else
    cell_aux<false>(g, f, gas, cfl);
}

void convective_fluxes(const Geometry& g, const FlowFields& f, const Gas& gas) {
  const Field4 w = f.w, si = g.si, sj = g.sj, fi = f.fi, fj = f.fj;
  const Field3 vgi = f.vgi, vgj = f.vgj;
  for_each_cell_vec(
      "convective_flux_i", g.ext, Region::IFaces, KOKKOS_LAMBDA(int b, int j, int i) {
        const Cons F = central_flux(gas, load(w, b, j, i - 1), load(w, b, j, i), si(b, 0, j, i),
                                    si(b, 1, j, i), vgi(b, j, i));
        store(fi, b, j, i, F);
      });
  for_each_cell_vec(
      "convective_flux_j", g.ext, Region::JFaces, KOKKOS_LAMBDA(int b, int j, int i) {
        const Cons F = central_flux(gas, load(w, b, j - 1, i), load(w, b, j, i), sj(b, 0, j, i),
                                    sj(b, 1, j, i), vgj(b, j, i));
        store(fj, b, j, i, F);
      });
}

namespace {
// Scalar JST dissipative fluxes of the I-faces (else J-faces), with the
// coarse-level and Martinelli options as template parameters and the
// enthalpy option as a 0/1 factor of p (exact), so that no branch on a
// member sits in the row loop (GCC does not vectorise it then).
template <bool IDir, bool Coarse, bool Martinelli>
struct ScalarDissipation {
  Field4 w, d;
  Field3 p, lam, other;  // spectral radii along and across the face normal index
  JstCoefficients jst;
  Real sigma, coarse_eps2, enthalpy;
  ScalarDissipation(const FlowFields& f, const DissipationParams& dp)
      : w(f.w),
        d(IDir ? f.di : f.dj),
        p(f.p),
        lam(IDir ? f.lam_i : f.lam_j),
        other(IDir ? f.lam_j : f.lam_i),
        jst(dp.jst),
        sigma(dp.sigma),
        coarse_eps2(dp.coarse_eps2),
        enthalpy(dp.enthalpy ? 1.0 : 0.0) {}
  KOKKOS_INLINE_FUNCTION void operator()(int b, int j, int i) const {
    // Face (j, i) between cells m1 = (j, i) - e and c0 = (j, i); m2, p1 beyond.
    constexpr int di = IDir ? 1 : 0, dj = IDir ? 0 : 1;
    const int j0 = j - dj, i0 = i - di;
    const Real l = 0.5 * (diss_scale(Martinelli, sigma, lam(b, j0, i0), other(b, j0, i0)) +
                          diss_scale(Martinelli, sigma, lam(b, j, i), other(b, j, i)));
    Real e2 = coarse_eps2, e4 = 0.0;
    if (!Coarse) {
      const Real g0 = pressure_switch(p(b, j0 - dj, i0 - di), p(b, j0, i0), p(b, j, i));
      const Real g1 = pressure_switch(p(b, j0, i0), p(b, j, i), p(b, j + dj, i + di));
      jst.eps(g0, g1, e2, e4);
    }
    const auto dv = [&](int jj, int ii) {
      return diss_state(load(w, b, jj, ii), enthalpy * p(b, jj, ii), true);
    };
    store(d, b, j, i,
          scalar_dissipation(l, e2, e4, dv(j0 - dj, i0 - di), dv(j0, i0), dv(j, i),
                             dv(j + dj, i + di)));
  }
};

template <bool Coarse, bool Martinelli>
void scalar_fluxes(const FlowFields& f, const Geometry& g, const DissipationParams& dp) {
  for_each_cell_vec("dissipation_flux_i", g.ext, Region::IFaces,
                    ScalarDissipation<true, Coarse, Martinelli>(f, dp));
  for_each_cell_vec("dissipation_flux_j", g.ext, Region::JFaces,
                    ScalarDissipation<false, Coarse, Martinelli>(f, dp));
}
}  // namespace

void dissipation_fluxes(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                        const Gas& gas) {
  if (dp.matrix && (!dp.coarse || dp.matrix_coarse))
    return matrix_dissipation_fluxes(g, f, dp, gas);
  if (dp.coarse)
    dp.martinelli ? scalar_fluxes<true, true>(f, g, dp) : scalar_fluxes<true, false>(f, g, dp);
  else
    dp.martinelli ? scalar_fluxes<false, true>(f, g, dp) : scalar_fluxes<false, false>(f, g, dp);
}

void wall_fluxes(const Geometry& g, const FlowFields& f, const BoundaryParams& bp) {
  // Slip walls and symmetry planes carry no mass: the face flux is the wall
  // pressure alone (momentum p_w S, energy p_w u_g . S), and no dissipation.
  const Field4 si = g.si, sj = g.sj, fi = f.fi, fj = f.fj, di = f.di, dj = f.dj;
  const Field3 p = f.p, vgi = f.vgi, vgj = f.vgj;
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  const bool linear = bp.linear_wall_pressure;
  for (const FaceList* fl : {&g.bc.wall, &g.bc.symmetry}) {
    if (fl->n == 0) continue;
    const IntView1 fb = fl->block, fs = fl->side, ft = fl->t;
    for_each_index(
        "wall_flux", fl->n, KOKKOS_LAMBDA(int k) {
          const int b = fb(k), sd = fs(k), t = ft(k);
          int c0j, c0i, c1j, c1i, fj_, fi_;
          interior_cell(sd, t, 0, ni(b), nj(b), c0j, c0i);
          interior_cell(sd, t, 1, ni(b), nj(b), c1j, c1i);
          boundary_face(sd, t, ni(b), nj(b), fj_, fi_);
          const Real pw = slip_wall_pressure(linear, p(b, c0j, c0i), p(b, c1j, c1i));
          const bool is = is_i_side(sd);
          const Field4& F = is ? fi : fj;
          const Field4& D = is ? di : dj;
          const Real sx = is ? si(b, 0, fj_, fi_) : sj(b, 0, fj_, fi_);
          const Real sy = is ? si(b, 1, fj_, fi_) : sj(b, 1, fj_, fi_);
          const Real vg = is ? vgi(b, fj_, fi_) : vgj(b, fj_, fi_);
          store(F, b, fj_, fi_, slip_wall_flux(pw, sx, sy, vg));
          store(D, b, fj_, fi_, Cons{0.0, 0.0, 0.0, 0.0});
        });
  }
}

namespace {
// WithDiss a template parameter: no load under a runtime condition, so that
// the row loop vectorises.
template <bool WithDiss>
void assemble(const Geometry& g, const FlowFields& f, Real beta) {
  const Field4 fi = f.fi, fj = f.fj, di = f.di, dj = f.dj, rc = f.rc, rd = f.rd;
  for_each_cell_vec(
      "assemble_residual", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        OSPREY_UNROLL_VARS
        for (int v = 0; v < NVAR; ++v) {
          rc(b, v, j, i) =
              fi(b, v, j, i + 1) - fi(b, v, j, i) + fj(b, v, j + 1, i) - fj(b, v, j, i);
          if (WithDiss) {
            const Real d =
                di(b, v, j, i + 1) - di(b, v, j, i) + dj(b, v, j + 1, i) - dj(b, v, j, i);
            rd(b, v, j, i) = beta * d + (1.0 - beta) * rd(b, v, j, i);
          }
        }
      });
}
}  // namespace

void assemble_residual(const Geometry& g, const FlowFields& f, bool with_dissipation, Real beta) {
  if (with_dissipation)
    assemble<true>(g, f, beta);
  else
    assemble<false>(g, f, beta);
}

}  // namespace osprey
