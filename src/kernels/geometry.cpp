#include "kernels/geometry.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "mesh/partition.hpp"

namespace osprey {
namespace {

using HostInt = Kokkos::View<int*, Layout, HostSpace>;

KOKKOS_INLINE_FUNCTION Real len(Real x, Real y) {
  return kmath::sqrt(x * x + y * y);
}

IntView1 to_device(const std::string& label, const std::vector<int>& v) {
  IntView1 d(label, v.size());
  HostInt h(const_cast<int*>(v.data()), v.size());
  Kokkos::deep_copy(d, h);
  return d;
}

PackExtents make_extents(const std::vector<int>& ni, const std::vector<int>& nj) {
  PackExtents e;
  e.nb = static_cast<int>(ni.size());
  for (int b = 0; b < e.nb; ++b) {
    e.ni_max = std::max(e.ni_max, ni[b]);
    e.nj_max = std::max(e.nj_max, nj[b]);
  }
  e.ni = to_device("ni", ni);
  e.nj = to_device("nj", nj);
  e.ni_h = HostInt("ni_h", e.nb);
  e.nj_h = HostInt("nj_h", e.nb);
  for (int b = 0; b < e.nb; ++b) e.ni_h(b) = ni[b], e.nj_h(b) = nj[b];
  return e;
}

// Boundary face lists from the segments of every block.
Boundaries make_boundaries(const std::vector<std::vector<mesh::BoundarySegment>>& segs) {
  struct Host {
    std::vector<int> block, side, t, seg, dblock, dside, dt;
  };
  Host h[5];
  for (size_t b = 0; b < segs.size(); ++b) {
    for (size_t s = 0; s < segs[b].size(); ++s) {
      const auto& g = segs[b][s];
      if (g.name == mesh::halo_segment_name()) continue;  // filled by the halo exchange
      Host& l = h[static_cast<int>(g.type)];
      const int n = g.end - g.begin;
      for (int k = 0; k < n; ++k) {
        l.block.push_back(static_cast<int>(b));
        l.side.push_back(static_cast<int>(g.side));
        l.t.push_back(g.begin + k);
        l.seg.push_back(static_cast<int>(s));
        l.dblock.push_back(g.donor_block);
        l.dside.push_back(static_cast<int>(g.donor_side));
        l.dt.push_back(g.reversed ? g.donor_begin + n - 1 - k : g.donor_begin + k);
      }
    }
  }
  Boundaries bc;
  bc.segments = segs;
  // Partner columns of j-lines across JMin <-> JMin connections.
  int nimax = 0;
  for (auto& b : segs)
    for (auto& g : b) nimax = std::max(nimax, g.end);
  bc.jline_block = Kokkos::View<int**, Layout, MemSpace>("jline_block", segs.size(), nimax + 1);
  bc.jline_col = Kokkos::View<int**, Layout, MemSpace>("jline_col", segs.size(), nimax + 1);
  {
    auto hb = Kokkos::create_mirror_view(bc.jline_block);
    auto hc = Kokkos::create_mirror_view(bc.jline_col);
    Kokkos::deep_copy(hb, -1);
    Kokkos::deep_copy(hc, -1);
    for (size_t b = 0; b < segs.size(); ++b)
      for (auto& g : segs[b]) {
        if (g.type != mesh::BcType::Connection || g.side != mesh::Side::JMin ||
            g.donor_side != mesh::Side::JMin)
          continue;
        const int n = g.end - g.begin;
        for (int k = 0; k < n; ++k) {
          hb(b, g.begin + k) = g.donor_block;
          bc.jline_other_block = bc.jline_other_block || g.donor_block != static_cast<int>(b);
          hc(b, g.begin + k) = g.reversed ? g.donor_begin + n - 1 - k : g.donor_begin + k;
        }
      }
    Kokkos::deep_copy(bc.jline_block, hb);
    Kokkos::deep_copy(bc.jline_col, hc);
  }
  FaceList* lists[5] = {&bc.wall, &bc.farfield, &bc.symmetry, &bc.outflow, &bc.connection};
  for (int k = 0; k < 5; ++k) {
    FaceList& f = *lists[k];
    f.n = static_cast<int>(h[k].block.size());
    f.block = to_device("bc_block", h[k].block);
    f.side = to_device("bc_side", h[k].side);
    f.t = to_device("bc_t", h[k].t);
    f.seg = to_device("bc_seg", h[k].seg);
    f.dblock = to_device("bc_dblock", h[k].dblock);
    f.dside = to_device("bc_dside", h[k].dside);
    f.dt = to_device("bc_dt", h[k].dt);
  }
  // The by-block face table, within a block ordered by the row of the face's
  // cells (JMin faces row 0, IMin/IMax faces their j, JMax faces last): the
  // host threads share the table in contiguous parts as they share a block's
  // rows, so that each fills the ghosts next to the rows it updates.
  struct Entry {
    int b, row, list, face;
  };
  std::vector<Entry> all;
  for (int k = 0; k < 5; ++k)
    for (size_t q = 0; q < h[k].block.size(); ++q) {
      const auto side = static_cast<mesh::Side>(h[k].side[q]);
      const int row = side == mesh::Side::JMin   ? 0
                      : side == mesh::Side::JMax ? std::numeric_limits<int>::max()
                                                 : h[k].t[q];
      all.push_back({h[k].block[q], row, k, static_cast<int>(q)});
    }
  std::stable_sort(all.begin(), all.end(), [](const Entry& a, const Entry& c) {
    return a.b != c.b ? a.b < c.b : a.row < c.row;
  });
  std::vector<int> all_list, all_face;
  for (const Entry& e : all) {
    all_list.push_back(e.list);
    all_face.push_back(e.face);
  }
  bc.n_all = static_cast<int>(all_list.size());
  bc.all_list = to_device("bc_all_list", all_list);
  bc.all_face = to_device("bc_all_face", all_face);
  return bc;
}

void allocate(Geometry& g) {
  const PackExtents& e = g.ext;
  g.vol = make_field3("vol", e);
  g.si = make_field4("si", e, 2);
  g.sj = make_field4("sj", e, 2);
  g.fci = make_field4("fci", e, 2);
  g.fcj = make_field4("fcj", e, 2);
  g.sic = make_field4("sic", e, 2);
  g.sjc = make_field4("sjc", e, 2);
  g.xc = make_field4("xc", e, 2);
}

// Smallest interior volume and where it is (host check after the metric kernels).
void check_volumes(const Geometry& g) {
  const Field3 vol = g.vol;
  const PackExtents& e = g.ext;
  const int ni = e.ni_max, nj = e.nj_max;
  const IntView1 nib = e.ni, njb = e.nj;
  using MinLoc = Kokkos::MinLoc<Real, long>;
  typename MinLoc::value_type r;
  Kokkos::parallel_reduce(
      "check_volumes", box_policy(0, 0, 0, e.nb, nj, ni),
      KOKKOS_LAMBDA(int b, int j, int i, typename MinLoc::value_type& v) {
        if (i >= nib(b) || j >= njb(b)) return;
        const Real x = vol(b, j, i);
        if (x < v.val) {
          v.val = x;
          v.loc = (static_cast<long>(b) * nj + j) * ni + i;
        }
      },
      MinLoc(r));
  if (!(r.val > 0.0)) {
    const long i = r.loc % ni, j = (r.loc / ni) % nj, b = r.loc / (static_cast<long>(ni) * nj);
    std::ostringstream os;
    os << "block " << b;
    if (b < static_cast<long>(g.block_names.size())) os << " ('" << g.block_names[b] << "')";
    os << ", cell (i=" << i << ", j=" << j << "): non-positive volume " << r.val
       << " (the grid is folded or left-handed there)";
    throw InputError(os.str());
  }
}

// Ghost geometry across physical boundaries: mirror image of interior layer l.
void mirror_ghosts(const Geometry& g, const FaceList& f) {
  if (f.n == 0) return;
  const Field3 vol = g.vol;
  const Field4 sic = g.sic, sjc = g.sjc, xc = g.xc, si = g.si, sj = g.sj, fci = g.fci, fcj = g.fcj;
  const IntView1 fb = f.block, fs = f.side, ft = f.t, ni = g.ext.ni, nj = g.ext.nj;
  for_each_face_layer(
      "ghost_geometry_mirror", f.n, KOKKOS_LAMBDA(int k, int l) {
        const int b = fb(k), sd = fs(k), t = ft(k);
        int gj, gi, cj, ci, fj, fi;
        ghost_cell(sd, t, l, ni(b), nj(b), gj, gi);
        interior_cell(sd, t, l, ni(b), nj(b), cj, ci);
        boundary_face(sd, t, ni(b), nj(b), fj, fi);
        const bool iside = is_i_side(sd);
        const Real sx = iside ? si(b, 0, fj, fi) : sj(b, 0, fj, fi);
        const Real sy = iside ? si(b, 1, fj, fi) : sj(b, 1, fj, fi);
        const Real fx = iside ? fci(b, 0, fj, fi) : fcj(b, 0, fj, fi);
        const Real fy = iside ? fci(b, 1, fj, fi) : fcj(b, 1, fj, fi);
        const Real len = kmath::sqrt(sx * sx + sy * sy);
        const Real nx = sx / len, ny = sy / len;
        vol(b, gj, gi) = vol(b, cj, ci);
        const Real dn = (xc(b, 0, cj, ci) - fx) * nx + (xc(b, 1, cj, ci) - fy) * ny;
        xc(b, 0, gj, gi) = xc(b, 0, cj, ci) - 2.0 * dn * nx;
        xc(b, 1, gj, gi) = xc(b, 1, cj, ci) - 2.0 * dn * ny;
        for (int d = 0; d < 2; ++d) {
          const Field4& v = d == 0 ? sic : sjc;
          const Real vn = v(b, 0, cj, ci) * nx + v(b, 1, cj, ci) * ny;
          v(b, 0, gj, gi) = v(b, 0, cj, ci) - 2.0 * vn * nx;
          v(b, 1, gj, gi) = v(b, 1, cj, ci) - 2.0 * vn * ny;
        }
      });
}

// Ghost geometry across connections: the donor cell, with the direction vectors
// swapped when an I side meets a J side.
void donor_ghosts(const Geometry& g, const FaceList& f) {
  if (f.n == 0) return;
  const Field3 vol = g.vol;
  const Field4 sic = g.sic, sjc = g.sjc, xc = g.xc;
  const IntView1 fb = f.block, fs = f.side, ft = f.t, db = f.dblock, ds = f.dside, dt = f.dt;
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  for_each_face_layer(
      "ghost_geometry_donor", f.n, KOKKOS_LAMBDA(int k, int l) {
        const int b = fb(k), d = db(k);
        int gj, gi, cj, ci;
        ghost_cell(fs(k), ft(k), l, ni(b), nj(b), gj, gi);
        interior_cell(ds(k), dt(k), l, ni(d), nj(d), cj, ci);
        const bool swap = is_i_side(fs(k)) != is_i_side(ds(k));
        vol(b, gj, gi) = vol(d, cj, ci);
        for (int c = 0; c < 2; ++c) {
          xc(b, c, gj, gi) = xc(d, c, cj, ci);
          sic(b, c, gj, gi) = swap ? sjc(d, c, cj, ci) : sic(d, c, cj, ci);
          sjc(b, c, gj, gi) = swap ? sic(d, c, cj, ci) : sjc(d, c, cj, ci);
        }
      });
}

}  // namespace

const FaceList& Boundaries::of(mesh::BcType t) const {
  switch (t) {
    case mesh::BcType::Wall:
      return wall;
    case mesh::BcType::FarField:
      return farfield;
    case mesh::BcType::Symmetry:
      return symmetry;
    case mesh::BcType::Outflow:
      return outflow;
    case mesh::BcType::Connection:
      return connection;
  }
  return wall;
}

void fill_ghost_geometry(Geometry& g) {
  mirror_ghosts(g, g.bc.wall);
  mirror_ghosts(g, g.bc.farfield);
  mirror_ghosts(g, g.bc.symmetry);
  mirror_ghosts(g, g.bc.outflow);
  donor_ghosts(g, g.bc.connection);
  // Corner ghosts last: they extrapolate from the side ghosts just filled.
  const Field3 vol = g.vol;
  const Field4 sic = g.sic, sjc = g.sjc, xc = g.xc;
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  for_each_cell(
      "ghost_geometry_corners", g.ext, Region::CellsGhosts, KOKKOS_LAMBDA(int b, int j, int i) {
        const bool io = i < 0 || i >= ni(b), jo = j < 0 || j >= nj(b);
        if (!(io && jo)) return;
        const int ic = i < 0 ? 0 : ni(b) - 1, jc = j < 0 ? 0 : nj(b) - 1;
        vol(b, j, i) = vol(b, jc, i);
        for (int c = 0; c < 2; ++c) {
          xc(b, c, j, i) = xc(b, c, jc, i) + xc(b, c, j, ic) - xc(b, c, jc, ic);
          sic(b, c, j, i) = sic(b, c, jc, i);
          sjc(b, c, j, i) = sjc(b, c, jc, i);
        }
      });
  Kokkos::fence();
}

Geometry build_geometry(const mesh::Grid& grid) {
  mesh::validate_topology(grid);
  Geometry g;
  std::vector<int> ni, nj;
  std::vector<std::vector<mesh::BoundarySegment>> segs;
  for (auto& b : grid.blocks) {
    ni.push_back(b.ni);
    nj.push_back(b.nj);
    segs.push_back(b.segments);
    g.block_names.push_back(b.name);
  }
  g.ext = make_extents(ni, nj);
  allocate(g);
  g.xn = make_field4("xn", g.ext, 2);
  auto xn_h = Kokkos::create_mirror_view(g.xn.view());
  for (int b = 0; b < g.ext.nb; ++b) {
    const auto& blk = grid.blocks[b];
    for (int j = 0; j <= blk.nj; ++j)
      for (int i = 0; i <= blk.ni; ++i) {
        xn_h(b, 0, j + NG, i + NG) = blk.X(i, j);
        xn_h(b, 1, j + NG, i + NG) = blk.Y(i, j);
      }
  }
  Kokkos::deep_copy(g.xn.view(), xn_h);

  const Field4 xn = g.xn, si = g.si, sj = g.sj, fci = g.fci, fcj = g.fcj, sic = g.sic, sjc = g.sjc,
               xc = g.xc;
  const Field3 vol = g.vol;
  // Face vectors: the edge from node a to node b turned clockwise, so i-faces
  // point to +i and j-faces to +j on a right-handed block.
  for_each_cell(
      "metrics_ifaces", g.ext, Region::IFaces, KOKKOS_LAMBDA(int b, int j, int i) {
        const Real dx = xn(b, 0, j + 1, i) - xn(b, 0, j, i);
        const Real dy = xn(b, 1, j + 1, i) - xn(b, 1, j, i);
        si(b, 0, j, i) = dy;
        si(b, 1, j, i) = -dx;
        fci(b, 0, j, i) = 0.5 * (xn(b, 0, j + 1, i) + xn(b, 0, j, i));
        fci(b, 1, j, i) = 0.5 * (xn(b, 1, j + 1, i) + xn(b, 1, j, i));
      });
  for_each_cell(
      "metrics_jfaces", g.ext, Region::JFaces, KOKKOS_LAMBDA(int b, int j, int i) {
        const Real dx = xn(b, 0, j, i + 1) - xn(b, 0, j, i);
        const Real dy = xn(b, 1, j, i + 1) - xn(b, 1, j, i);
        sj(b, 0, j, i) = -dy;
        sj(b, 1, j, i) = dx;
        fcj(b, 0, j, i) = 0.5 * (xn(b, 0, j, i + 1) + xn(b, 0, j, i));
        fcj(b, 1, j, i) = 0.5 * (xn(b, 1, j, i + 1) + xn(b, 1, j, i));
      });
  for_each_cell(
      "metrics_cells", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        // Corners 1..4 counter-clockwise; area from the cross product of the diagonals,
        // centroid as the area-weighted mean of triangles (1,2,3) and (1,3,4).
        const Real x1 = xn(b, 0, j, i), y1 = xn(b, 1, j, i);
        const Real x2 = xn(b, 0, j, i + 1), y2 = xn(b, 1, j, i + 1);
        const Real x3 = xn(b, 0, j + 1, i + 1), y3 = xn(b, 1, j + 1, i + 1);
        const Real x4 = xn(b, 0, j + 1, i), y4 = xn(b, 1, j + 1, i);
        const Real area = 0.5 * ((x3 - x1) * (y4 - y2) - (x4 - x2) * (y3 - y1));
        const Real a1 = 0.5 * ((x2 - x1) * (y3 - y1) - (x3 - x1) * (y2 - y1));
        const Real a2 = area - a1;
        vol(b, j, i) = area;
        xc(b, 0, j, i) = (a1 * (x1 + x2 + x3) + a2 * (x1 + x3 + x4)) / (3.0 * area);
        xc(b, 1, j, i) = (a1 * (y1 + y2 + y3) + a2 * (y1 + y3 + y4)) / (3.0 * area);
      });
  Kokkos::fence();
  check_volumes(g);
  for_each_cell(
      "metrics_directions", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        for (int c = 0; c < 2; ++c) {
          sic(b, c, j, i) = 0.5 * (si(b, c, j, i) + si(b, c, j, i + 1));
          sjc(b, c, j, i) = 0.5 * (sj(b, c, j, i) + sj(b, c, j + 1, i));
        }
      });
  g.bc = make_boundaries(segs);
  fill_ghost_geometry(g);
  return g;
}

bool can_coarsen(const Geometry& g, std::string* why) {
  for (int b = 0; b < g.ext.nb; ++b) {
    const int ni = g.ext.ni_h(b), nj = g.ext.nj_h(b);
    auto bad = [&](const std::string& w) {
      if (why) *why = "block " + std::to_string(b) + ": " + w;
      return false;
    };
    if (ni % 2 || nj % 2 || ni < 4 || nj < 4)
      return bad(std::to_string(ni) + " x " + std::to_string(nj) +
                 " cells do not halve into at least 2 x 2");
    for (auto& s : g.bc.segments[b])
      if (s.begin % 2 || s.end % 2 || (s.type == mesh::BcType::Connection && s.donor_begin % 2))
        return bad(std::string("segment '") + s.name + "' on " + mesh::side_name(s.side) + " [" +
                   std::to_string(s.begin) + ", " + std::to_string(s.end) +
                   ") does not start and end on even cells");
  }
  return true;
}

Geometry coarsen_geometry(const Geometry& f) {
  std::string why;
  if (!can_coarsen(f, &why))
    throw InputError("multigrid level " + std::to_string(f.level + 1) + ": " + why);
  Geometry g;
  g.level = f.level + 1;
  g.block_names = f.block_names;
  std::vector<int> ni, nj;
  auto segs = f.bc.segments;
  for (int b = 0; b < f.ext.nb; ++b) {
    ni.push_back(f.ext.ni_h(b) / 2);
    nj.push_back(f.ext.nj_h(b) / 2);
    for (auto& s : segs[b]) s.begin /= 2, s.end /= 2, s.donor_begin /= 2;
  }
  g.ext = make_extents(ni, nj);
  allocate(g);
  const Field4 fsi = f.si, fsj = f.sj, ffci = f.fci, ffcj = f.fcj, fxc = f.xc;
  const Field3 fvol = f.vol;
  const Field4 si = g.si, sj = g.sj, fci = g.fci, fcj = g.fcj, xc = g.xc, sic = g.sic, sjc = g.sjc;
  const Field3 vol = g.vol;
  for_each_cell(
      "coarsen_ifaces", g.ext, Region::IFaces, KOKKOS_LAMBDA(int b, int j, int i) {
        const int fi = 2 * i, fj = 2 * j;
        const Real l0 = len(fsi(b, 0, fj, fi), fsi(b, 1, fj, fi));
        const Real l1 = len(fsi(b, 0, fj + 1, fi), fsi(b, 1, fj + 1, fi));
        for (int c = 0; c < 2; ++c) {
          si(b, c, j, i) = fsi(b, c, fj, fi) + fsi(b, c, fj + 1, fi);
          fci(b, c, j, i) = (l0 * ffci(b, c, fj, fi) + l1 * ffci(b, c, fj + 1, fi)) / (l0 + l1);
        }
      });
  for_each_cell(
      "coarsen_jfaces", g.ext, Region::JFaces, KOKKOS_LAMBDA(int b, int j, int i) {
        const int fi = 2 * i, fj = 2 * j;
        const Real l0 = len(fsj(b, 0, fj, fi), fsj(b, 1, fj, fi));
        const Real l1 = len(fsj(b, 0, fj, fi + 1), fsj(b, 1, fj, fi + 1));
        for (int c = 0; c < 2; ++c) {
          sj(b, c, j, i) = fsj(b, c, fj, fi) + fsj(b, c, fj, fi + 1);
          fcj(b, c, j, i) = (l0 * ffcj(b, c, fj, fi) + l1 * ffcj(b, c, fj, fi + 1)) / (l0 + l1);
        }
      });
  for_each_cell(
      "coarsen_cells", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const int fi = 2 * i, fj = 2 * j;
        Real v = 0, mx = 0, my = 0;
        for (int dj = 0; dj < 2; ++dj)
          for (int di = 0; di < 2; ++di) {
            const Real w = fvol(b, fj + dj, fi + di);
            v += w;
            mx += w * fxc(b, 0, fj + dj, fi + di);
            my += w * fxc(b, 1, fj + dj, fi + di);
          }
        vol(b, j, i) = v;
        xc(b, 0, j, i) = mx / v;
        xc(b, 1, j, i) = my / v;
      });
  for_each_cell(
      "coarsen_directions", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        for (int c = 0; c < 2; ++c) {
          sic(b, c, j, i) = 0.5 * (si(b, c, j, i) + si(b, c, j, i + 1));
          sjc(b, c, j, i) = 0.5 * (sj(b, c, j, i) + sj(b, c, j + 1, i));
        }
      });
  g.bc = make_boundaries(segs);
  fill_ghost_geometry(g);
  return g;
}

}  // namespace osprey
