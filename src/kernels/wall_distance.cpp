// Exact wall distance (see wall_distance.hpp).
#include "kernels/wall_distance.hpp"

#include "kernels/parallel.hpp"

namespace osprey {

void wall_distance(const Geometry& g, const Field4& dist, Real far) {
  const FaceList& fl = g.bc.wall;
  const Field4 xc = g.xc, d = dist;
  // End points of every wall face: centre -/+ half the edge A -> B, which is
  // the face vector turned counter-clockwise (geometry.cpp).
  Kokkos::View<Real**, Layout, MemSpace> seg("wall_segments", fl.n, 4);
  if (fl.n > 0) {
    const FaceGeometry geo = g.faces();
    const IntView1 fb = fl.block, fs = fl.side, ft = fl.t, ni = g.ext.ni, nj = g.ext.nj;
    for_each_index(
        "wall_segments", fl.n, KOKKOS_LAMBDA(int k) {
          const int b = fb(k), sd = fs(k);
          int j, i;
          boundary_face(sd, ft(k), ni(b), nj(b), j, i);
          const bool is = is_i_side(sd);
          const Real sx = is ? geo.si(b, 0, j, i) : geo.sj(b, 0, j, i);
          const Real sy = is ? geo.si(b, 1, j, i) : geo.sj(b, 1, j, i);
          const Real cx = is ? geo.fci(b, 0, j, i) : geo.fcj(b, 0, j, i);
          const Real cy = is ? geo.fci(b, 1, j, i) : geo.fcj(b, 1, j, i);
          const Real ex = is ? -sy : sy, ey = is ? sx : -sx;
          seg(k, 0) = cx - 0.5 * ex;
          seg(k, 1) = cy - 0.5 * ey;
          seg(k, 2) = cx + 0.5 * ex;
          seg(k, 3) = cy + 0.5 * ey;
        });
  }
  if (g.halo) {
    // Decomposed: the walls of every rank (the nearest wall may lie on
    // another rank's pieces). The minimum is exact whatever the order, so
    // the distances equal the undivided grid's.
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), seg);
    std::vector<double> mine(h.data(), h.data() + 4 * static_cast<size_t>(fl.n));
    const std::vector<double> all = par::all_gather(mine);
    const int na = static_cast<int>(all.size() / 4);
    seg = Kokkos::View<Real**, Layout, MemSpace>("wall_segments_all", na, 4);
    auto ha = Kokkos::create_mirror_view(seg);
    for (int k = 0; k < na; ++k)
      for (int c = 0; c < 4; ++c) ha(k, c) = all[4 * static_cast<size_t>(k) + c];
    Kokkos::deep_copy(seg, ha);
  }
  const int n = static_cast<int>(seg.extent(0));
  if (n == 0) {
    for_each_cell(
        "wall_distance_none", g.ext, Region::Cells,
        KOKKOS_LAMBDA(int b, int j, int i) { d(b, 0, j, i) = far; });
    return;
  }
  for_each_cell(
      "wall_distance", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const Real px = xc(b, 0, j, i), py = xc(b, 1, j, i);
        Real m = far;
        for (int k = 0; k < n; ++k)
          m = kmath::fmin(
              m, point_segment_distance(px, py, seg(k, 0), seg(k, 1), seg(k, 2), seg(k, 3)));
        d(b, 0, j, i) = m;
      });
  Kokkos::fence();
}

}  // namespace osprey
