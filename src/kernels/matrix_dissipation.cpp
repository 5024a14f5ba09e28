// Matrix artificial dissipation (SPEC §5 option): Swanson, R. C. and Turkel,
// E., "On Central-Difference and Upwind Schemes", J. Comput. Phys. 101, 1992,
// pp. 292-306. The face flux is
//     D = |A_n| |S| [eps2 dW - eps4 d3W],
// with the switch and coefficients of the scalar JST scheme (flux.hpp), dW and
// d3W the first and third differences of the conserved variables across the
// face, and |A_n| the absolute flux Jacobian in the face normal direction at
// the mean state of the two cells, applied as
//     |A| d = |l3| d + delta1 (1, u, v, H) + delta2 (0, nx, ny, V),
//     delta1 = (a - |l3|) dp / c^2 + b rho dV / c,   delta2 = (a - |l3|) rho dV + b dp / c,
//     a = (|l1| + |l2|) / 2,   b = (|l1| - |l2|) / 2,
//     dp = (gamma - 1) (q^2/2 d0 - u d1 - v d2 + d3),   rho dV = nx d1 + ny d2 - V d0,
// l1,2 = V_r +- c and l3 = V_r (V_r the normal velocity relative to the grid),
// which reproduces |l_k| on each right eigenvector. The eigenvalues are limited
// below, |l1,2| >= vn (|V_r| + c) and |l3| >= vl (|V_r| + c) (Swanson & Turkel:
// vn = 0.25, vl = 0.025), which keeps the scheme stable at stagnation and sonic
// points while the shear and entropy waves of a boundary layer get about vl
// of the scalar scheme's dissipation.
#include "kernels/flow_fields.hpp"

namespace osprey {
namespace {

// IDir: i-faces (the face normal index is i), else j-faces; Coarse: a coarse
// multigrid level (constant eps2, no 4th differences, SPEC §6); Martinelli:
// the anisotropy factor. Template parameters, so that the neighbour offsets
// are constants and no load sits under a member's condition (either keeps
// GCC from vectorising the row loop).
template <bool IDir, bool Coarse, bool Martinelli>
struct MatrixDissipation {
  Field4 w, s, d;
  Field3 p, vg, lam, other;  // spectral radii along and across the face normal index
  JstCoefficients jst;
  Gas gas;
  Real vn, vl;
  Real sigma;
  static constexpr bool idir = IDir;
  Real coarse_eps2;
  MatrixDissipation(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                    const Gas& ga)
      : w(f.w),
        s(IDir ? g.si : g.sj),
        d(IDir ? f.di : f.dj),
        p(f.p),
        vg(IDir ? f.vgi : f.vgj),
        lam(IDir ? f.lam_i : f.lam_j),
        other(IDir ? f.lam_j : f.lam_i),
        jst(dp.jst),
        gas(ga),
        vn(dp.vn),
        vl(dp.vl),
        sigma(dp.sigma),
        coarse_eps2(dp.coarse_eps2) {}
  KOKKOS_INLINE_FUNCTION void operator()(int b, int j, int i) const {
    // Cells m2 | m1 || c0 | p1 along the face normal index.
    const int di = idir ? 1 : 0, dj = idir ? 0 : 1;
    const int j0 = j - dj, i0 = i - di;  // left cell
    Real e2 = coarse_eps2, e4 = 0.0;
    if (!Coarse) {
      const Real g0 = pressure_switch(p(b, j0 - dj, i0 - di), p(b, j0, i0), p(b, j, i));
      const Real g1 = pressure_switch(p(b, j0, i0), p(b, j, i), p(b, j + dj, i + di));
      jst.eps(g0, g1, e2, e4);
    }
    const Real sx = s(b, 0, j, i), sy = s(b, 1, j, i);
    const Real af0 = anisotropy_factor(Martinelli, sigma, lam(b, j0, i0), other(b, j0, i0));
    const Real af1 = anisotropy_factor(Martinelli, sigma, lam(b, j, i), other(b, j, i));
    store(d, b, j, i,
          matrix_dissipation(gas, e2, e4, vn, vl, load(w, b, j0 - dj, i0 - di), load(w, b, j0, i0),
                             load(w, b, j, i), load(w, b, j + dj, i + di), sx, sy, vg(b, j, i), af0,
                             af1));
  }
};

}  // namespace

namespace {
template <bool Coarse, bool Martinelli>
void matrix_fluxes(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                   const Gas& gas) {
  for_each_cell_vec("matrix_dissipation_flux_i", g.ext, Region::IFaces,
                    MatrixDissipation<true, Coarse, Martinelli>(g, f, dp, gas));
  for_each_cell_vec("matrix_dissipation_flux_j", g.ext, Region::JFaces,
                    MatrixDissipation<false, Coarse, Martinelli>(g, f, dp, gas));
}
}  // namespace

void matrix_dissipation_fluxes(const Geometry& g, const FlowFields& f, const DissipationParams& dp,
                               const Gas& gas) {
  if (dp.coarse)
    dp.martinelli ? matrix_fluxes<true, true>(g, f, dp, gas)
                  : matrix_fluxes<true, false>(g, f, dp, gas);
  else
    dp.martinelli ? matrix_fluxes<false, true>(g, f, dp, gas)
                  : matrix_fluxes<false, false>(g, f, dp, gas);
}

}  // namespace osprey
