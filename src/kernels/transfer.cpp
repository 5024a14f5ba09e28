#include "kernels/transfer.hpp"

namespace osprey {
namespace {

// Offsets of the four coarse cells that interpolate fine cell (j, i): the parent
// (J, I) = (j/2, i/2), then (J, I+di), (J+dj, I), (J+dj, I+di) with di, dj
// pointing from the parent's centre towards the fine cell.
KOKKOS_INLINE_FUNCTION void stencil(int j, int i, int& J, int& I, int& dj, int& di) {
  J = j >> 1;
  I = i >> 1;
  di = (i & 1) ? 1 : -1;
  dj = (j & 1) ? 1 : -1;
}

}  // namespace

void restrict_volume_weighted(const Geometry& fine, const Field4& wf, const Geometry& coarse,
                              const Field4& wc, int nvar) {
  const Field3 vf = fine.vol, vc = coarse.vol;
  for_each_cell_vec(
      "mg_restrict_state", coarse.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const int fj = 2 * j, fi = 2 * i;
        for (int v = 0; v < nvar; ++v) {
          Real s = 0;
          for (int dj = 0; dj < 2; ++dj)
            for (int di = 0; di < 2; ++di)
              s += vf(b, fj + dj, fi + di) * wf(b, v, fj + dj, fi + di);
          wc(b, v, j, i) = s / vc(b, j, i);
        }
      });
}

void restrict_sum(const Geometry& coarse, const Field4& rf, const Field4& rc, int nvar) {
  for_each_cell_vec(
      "mg_restrict_residual", coarse.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const int fj = 2 * j, fi = 2 * i;
        for (int v = 0; v < nvar; ++v)
          rc(b, v, j, i) = rf(b, v, fj, fi) + rf(b, v, fj, fi + 1) + rf(b, v, fj + 1, fi) +
                           rf(b, v, fj + 1, fi + 1);
      });
}

void forcing_function(const Geometry& coarse, const Field4& rsum, const Field4& res_coarse,
                      const Field4& forcing) {
  for_each_cell_vec(
      "mg_forcing_function", coarse.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        for (int v = 0; v < NVAR; ++v)
          forcing(b, v, j, i) = rsum(b, v, j, i) - res_coarse(b, v, j, i);
      });
}

Field4 prolongation_weights(const Geometry& fine, const Geometry& coarse, Real max_ar) {
  Field4 wts = make_field4("mg_prolongation_weights", fine.ext, 4);
  const Field4 xf = fine.xc, xc = coarse.xc;
  for_each_cell_vec(
      "mg_prolongation_weights", fine.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        int J, I, dj, di;
        stencil(j, i, J, I, dj, di);
        // Corners of the bilinear map x(s, t): 0 parent, 1 i-neighbour,
        // 2 j-neighbour, 3 diagonal.
        const Real x0 = xc(b, 0, J, I), y0 = xc(b, 1, J, I);
        const Real x1 = xc(b, 0, J, I + di), y1 = xc(b, 1, J, I + di);
        const Real x2 = xc(b, 0, J + dj, I), y2 = xc(b, 1, J + dj, I);
        const Real x3 = xc(b, 0, J + dj, I + di), y3 = xc(b, 1, J + dj, I + di);
        const Real px = xf(b, 0, j, i), py = xf(b, 1, j, i);
        Real s = 0.25, t = 0.25;  // index-space weights (9, 3, 3, 1) / 16
        // The inverse map is used only where the centroid quadrilateral is
        // well shaped: in cells of high aspect ratio along a curved wall the
        // wall curvature across one cell moves the centroids more than the
        // cell height, and the physical map is then meaningless.
        const Real a2 = (x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0);
        const Real c2 = (x2 - x0) * (x2 - x0) + (y2 - y0) * (y2 - y0);
        const Real ar2 = a2 > c2 ? a2 / c2 : c2 / a2;
        if (ar2 <= max_ar * max_ar) {
          Real ss = s, tt = t;
          bool ok = false;
          for (int it = 0; it < 20; ++it) {
            const Real n0 = (1 - ss) * (1 - tt), n1 = ss * (1 - tt), n2 = (1 - ss) * tt,
                       n3 = ss * tt;
            const Real rx = n0 * x0 + n1 * x1 + n2 * x2 + n3 * x3 - px;
            const Real ry = n0 * y0 + n1 * y1 + n2 * y2 + n3 * y3 - py;
            const Real xs = (1 - tt) * (x1 - x0) + tt * (x3 - x2);
            const Real ys = (1 - tt) * (y1 - y0) + tt * (y3 - y2);
            const Real xt = (1 - ss) * (x2 - x0) + ss * (x3 - x1);
            const Real yt = (1 - ss) * (y2 - y0) + ss * (y3 - y1);
            const Real det = xs * yt - xt * ys;
            if (!(kmath::fabs(det) > 0.0)) break;
            ss -= (rx * yt - ry * xt) / det;
            tt -= (ry * xs - rx * ys) / det;
            const Real scale =
                kmath::fabs(xs) + kmath::fabs(ys) + kmath::fabs(xt) + kmath::fabs(yt);
            if (kmath::fabs(rx) + kmath::fabs(ry) <= 1e-14 * scale) {
              ok = true;
              break;
            }
          }
          // Inside the quadrilateral only: no extrapolating weights, which
          // would amplify corrections.
          if (ok && ss >= 0.0 && ss <= 1.0 && tt >= 0.0 && tt <= 1.0) s = ss, t = tt;
        }
        wts(b, 0, j, i) = (1 - s) * (1 - t);
        wts(b, 1, j, i) = s * (1 - t);
        wts(b, 2, j, i) = (1 - s) * t;
        wts(b, 3, j, i) = s * t;
      });
  return wts;
}

void prolong_add(const Geometry& fine, const Field4& wts, const Field4& dwc, const Field4& wf,
                 int nvar) {
  for_each_cell_vec(
      "mg_prolong_correction", fine.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        int J, I, dj, di;
        stencil(j, i, J, I, dj, di);
        for (int v = 0; v < nvar; ++v)
          wf(b, v, j, i) +=
              wts(b, 0, j, i) * dwc(b, v, J, I) + wts(b, 1, j, i) * dwc(b, v, J, I + di) +
              wts(b, 2, j, i) * dwc(b, v, J + dj, I) + wts(b, 3, j, i) * dwc(b, v, J + dj, I + di);
      });
}

void prolong_copy(const Geometry& fine, const Field4& wts, const Field4& wc, const Field4& wf,
                  int nvar) {
  for_each_cell_vec(
      "mg_prolong_solution", fine.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        int J, I, dj, di;
        stencil(j, i, J, I, dj, di);
        for (int v = 0; v < nvar; ++v)
          wf(b, v, j, i) =
              wts(b, 0, j, i) * wc(b, v, J, I) + wts(b, 1, j, i) * wc(b, v, J, I + di) +
              wts(b, 2, j, i) * wc(b, v, J + dj, I) + wts(b, 3, j, i) * wc(b, v, J + dj, I + di);
      });
}

void difference(const Geometry& g, const Field4& a, const Field4& b, const Field4& d, int nvar) {
  for_each_cell_vec(
      "mg_correction", g.ext, Region::Cells, KOKKOS_LAMBDA(int k, int j, int i) {
        for (int v = 0; v < nvar; ++v) d(k, v, j, i) = a(k, v, j, i) - b(k, v, j, i);
      });
}

void add_correction(const Geometry& g, const Field4& d, const Field4& w, const Gas& gas, Real keep,
                    const IntView1& active) {
  const IntView1 act = active;
  const bool masked = act.extent(0) > 0;
  for_each_cell_vec(
      "mg_apply_correction", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        if (masked && act(b) == 0) return;  // a case of a batch that stopped its cycles
        const Cons c = load(w, b, j, i), dc = load(d, b, j, i);
        const Real p0 = gas.pressure(c);
        Real theta = 1.0;
        for (int k = 0; k <= 10; ++k, theta *= 0.5) {
          const Cons n{c.r + theta * dc.r, c.ru + theta * dc.ru, c.rv + theta * dc.rv,
                       c.rE + theta * dc.rE};
          if (n.r >= keep * c.r && gas.pressure(n) >= keep * p0) break;
        }
        if (theta < 0.5 / 1024) theta = 0.0;
        store(w, b, j, i,
              Cons{c.r + theta * dc.r, c.ru + theta * dc.ru, c.rv + theta * dc.rv,
                   c.rE + theta * dc.rE});
      });
}

void set_uniform(const Geometry& g, const Field4& w, const Cons& c) {
  for_each_cell_vec(
      "set_uniform_state", g.ext, Region::CellsGhosts,
      KOKKOS_LAMBDA(int b, int j, int i) { store(w, b, j, i, c); });
}

void set_uniform(const Geometry& g, const Field4& w, const Cons& c, int b0, int b1) {
  for_each_cell_vec(
      "set_uniform_state_blocks", g.ext, Region::CellsGhosts, KOKKOS_LAMBDA(int b, int j, int i) {
        if (b >= b0 && b < b1) store(w, b, j, i, c);
      });
}

}  // namespace osprey
