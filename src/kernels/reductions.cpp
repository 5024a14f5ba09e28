#include "kernels/reductions.hpp"

#include <cmath>
#include <stdexcept>

#include "kernels/halo.hpp"
#include "kernels/parallel.hpp"

namespace osprey {
namespace {}

ResidualNorms residual_norms(const Geometry& g, const Field4& res) {
  return residual_norms(g, res, 0, g.ext.nb);
}

ResidualNorms residual_norms(const Geometry& g, const Field4& res, int b0, int b1) {
  const Field3 vol = g.vol;
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  Sum4 s;
  // The whole pack is pack_cells_policy's box; a case of a batch, the same
  // box over its blocks (so the same tiles and order of the sum: its norms
  // equal its own run's to the bit).
  Kokkos::parallel_reduce(
      "residual_norms", box_policy(b0, 0, 0, b1, g.ext.nj_max, g.ext.ni_max),
      KOKKOS_LAMBDA(int b, int j, int i, Sum4& acc) {
        if (i >= ni(b) || j >= nj(b)) return;
        const Real iv = 1.0 / vol(b, j, i);
        for (int v = 0; v < NVAR; ++v) {
          const Real r = res(b, v, j, i) * iv;
          acc.v[v] += r * r;
        }
      },
      s);
  ResidualNorms n;
  for (int b = b0; b < b1; ++b) n.cells += static_cast<long>(g.ext.ni_h(b)) * g.ext.nj_h(b);
  if (g.halo) {  // decomposed: over all ranks
    for (int v = 0; v < NVAR; ++v) s.v[v] = par::sum(s.v[v]);
    n.cells = par::sum(n.cells);
  }
  for (int v = 0; v < NVAR; ++v) n.rms[v] = std::sqrt(s.v[v] / static_cast<Real>(n.cells));
  return n;
}

namespace {

// The first flagged cell (lowest block, j, i) as a BadCell with its state; a
// decomposed level answers collectively (found everywhere, located on the
// rank that has it).
template <class Flag>
BadCell first_flagged(const Geometry& g, const FlowFields& f, const Gas& gas, const char* name,
                      const Flag& flag) {
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  const int nim = g.ext.ni_max, njm = g.ext.nj_max;
  long first = 0;
  Kokkos::parallel_reduce(
      name, box_policy(0, 0, 0, g.ext.nb, njm, nim),
      KOKKOS_LAMBDA(int b, int j, int i, long& m) {
        if (i >= ni(b) || j >= nj(b)) return;
        if (flag(b, j, i)) {
          const long k = (static_cast<long>(b) * njm + j) * nim + i;
          if (k < m) m = k;
        }
      },
      Kokkos::Min<long>(first));
  BadCell bc;
  const bool here = first != Kokkos::reduction_identity<long>::min();
  // How many are flagged (one first cell may be one of thousands: the
  // report then says that the level broke as a whole; only on the fault path).
  if (here)
    Kokkos::parallel_reduce(
        "count_flagged", box_policy(0, 0, 0, g.ext.nb, njm, nim),
        KOKKOS_LAMBDA(int b, int j, int i, long& n) {
          if (i < ni(b) && j < nj(b) && flag(b, j, i)) ++n;
        },
        bc.count);
  for (int b = 0; b < g.ext.nb; ++b) bc.cells += static_cast<long>(g.ext.ni_h(b)) * g.ext.nj_h(b);
  if (g.halo && par::max(here ? 1.0 : 0.0) > 0.0 && !here) {
    bc.found = true;  // on another rank (which reports the cell)
    return bc;
  }
  if (!here) return bc;
  bc.found = true;
  bc.i = static_cast<int>(first % nim);
  bc.j = static_cast<int>((first / nim) % njm);
  bc.block = static_cast<int>(first / (static_cast<long>(nim) * njm));
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), f.w.view());
  const Cons c{h(bc.block, 0, bc.j + NG, bc.i + NG), h(bc.block, 1, bc.j + NG, bc.i + NG),
               h(bc.block, 2, bc.j + NG, bc.i + NG), h(bc.block, 3, bc.j + NG, bc.i + NG)};
  bc.rho = c.r;
  bc.p = gas.pressure(c);
  return bc;
}

}  // namespace

BadCell find_bad_cell(const Geometry& g, const FlowFields& f, const Gas& gas) {
  const Field4 w = f.w;
  return first_flagged(
      g, f, gas, "find_bad_cell", KOKKOS_LAMBDA(int b, int j, int i) {
        const Cons c = load(w, b, j, i);
        const Real p = gas.pressure(c);
        return !(c.r > 0.0) || !(p > 0.0) || !kmath::isfinite(c.ru) || !kmath::isfinite(c.rv) ||
               !kmath::isfinite(c.rE);
      });
}

BadCell find_nonfinite_residual(const Geometry& g, const FlowFields& f, const Gas& gas) {
  const Field4 res = f.res;
  return first_flagged(
      g, f, gas, "find_nonfinite_residual", KOKKOS_LAMBDA(int b, int j, int i) {
        bool bad = false;
        for (int v = 0; v < NVAR; ++v) bad = bad || !kmath::isfinite(res(b, v, j, i));
        return bad;
      });
}

namespace {

// Pressure force (relative to p_inf) on the body through wall face k and its
// moment about (xref, yref): the one per-face term both sums below use.
struct PressureForceTerm {
  Field3 p;
  FaceGeometry fg;
  IntView1 fb, fs, ft, ni, nj;
  bool linear;
  Real pinf, xref, yref;
  KOKKOS_INLINE_FUNCTION void operator()(int k, Real& Fx, Real& Fy, Real& Mz) const {
    const int b = fb(k), sd = fs(k), t = ft(k);
    const Real pw = wall_pressure(p, linear, b, sd, t, ni(b), nj(b));
    int fj, fi;
    boundary_face(sd, t, ni(b), nj(b), fj, fi);
    const bool is = is_i_side(sd);
    // The stored face vector times outward_sign points out of the fluid,
    // into the body: the pressure force on the body acts along it.
    const Real sg = outward_sign(sd);
    const Real sx = sg * (is ? fg.si(b, 0, fj, fi) : fg.sj(b, 0, fj, fi));
    const Real sy = sg * (is ? fg.si(b, 1, fj, fi) : fg.sj(b, 1, fj, fi));
    const Real x = is ? fg.fci(b, 0, fj, fi) : fg.fcj(b, 0, fj, fi);
    const Real y = is ? fg.fci(b, 1, fj, fi) : fg.fcj(b, 1, fj, fi);
    Fx = (pw - pinf) * sx;
    Fy = (pw - pinf) * sy;
    Mz = (x - xref) * Fy - (y - yref) * Fx;
  }
};

}  // namespace

WallForces wall_pressure_forces(const Geometry& g, const FlowFields& f, const BoundaryParams& bp,
                                Real xref, Real yref, int k0, int k1) {
  const FaceList& fl = g.bc.wall;
  WallForces out;
  if (k1 < 0) k1 = fl.n;
  // A rank of a decomposed level may hold no wall, but joins the global sum.
  if (fl.n == 0 && !g.halo) return out;
  const PressureForceTerm term{f.p,         g.faces(), fl.block, fl.side,
                               fl.t,        g.ext.ni,  g.ext.nj, bp.linear_wall_pressure,
                               bp.far.fs.p, xref,      yref};
  if (g.halo) {
    if (k0 != 0 || k1 != fl.n)
      throw std::logic_error("wall_pressure_forces: a face range of a decomposed level");
    // Decomposed: the same per-face terms, summed in the serial face order.
    Kokkos::View<Real* [3], Layout, MemSpace> terms("wall_force_terms", fl.n);
    for_each_index(
        "wall_pressure_force_terms", fl.n,
        KOKKOS_LAMBDA(int k) { term(k, terms(k, 0), terms(k, 1), terms(k, 2)); });
    Real tot[3];
    halo_ordered_wall_sum(g, terms, tot);
    out.fx = tot[0];
    out.fy = tot[1];
    out.mz = tot[2];
    return out;
  }
  Sum4 s;
  Kokkos::parallel_reduce(
      "wall_pressure_forces", index_policy(k0, k1),
      KOKKOS_LAMBDA(int k, Sum4& acc) {
        Real Fx, Fy, Mz;
        term(k, Fx, Fy, Mz);
        acc.v[0] += Fx;
        acc.v[1] += Fy;
        acc.v[2] += Mz;
      },
      s);
  out.fx = s.v[0];
  out.fy = s.v[1];
  out.mz = s.v[2];
  return out;
}

WallFaceData wall_face_data(const Geometry& g, const FlowFields& f, const BoundaryParams& bp) {
  const FaceList& fl = g.bc.wall;
  WallFaceData d;
  if (fl.n == 0) return d;
  Kokkos::View<Real**, Layout, MemSpace> out("wall_faces", fl.n, 5);
  const Field3 p = f.p;
  const FaceGeometry fg = g.faces();
  const IntView1 fb = fl.block, fs = fl.side, ft = fl.t, ni = g.ext.ni, nj = g.ext.nj;
  const bool linear = bp.linear_wall_pressure;
  for_each_index(
      "wall_face_data", fl.n, KOKKOS_LAMBDA(int k) {
        const int b = fb(k), sd = fs(k), t = ft(k);
        int fj, fi;
        boundary_face(sd, t, ni(b), nj(b), fj, fi);
        const bool is = is_i_side(sd);
        const Real sg = outward_sign(sd);
        out(k, 0) = is ? fg.fci(b, 0, fj, fi) : fg.fcj(b, 0, fj, fi);
        out(k, 1) = is ? fg.fci(b, 1, fj, fi) : fg.fcj(b, 1, fj, fi);
        out(k, 2) = sg * (is ? fg.si(b, 0, fj, fi) : fg.sj(b, 0, fj, fi));
        out(k, 3) = sg * (is ? fg.si(b, 1, fj, fi) : fg.sj(b, 1, fj, fi));
        out(k, 4) = wall_pressure(p, linear, b, sd, t, ni(b), nj(b));
      });
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), out);
  auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), fl.block);
  auto hs = Kokkos::create_mirror_view_and_copy(HostSpace(), fl.seg);
  auto hd = Kokkos::create_mirror_view_and_copy(HostSpace(), fl.side);
  auto ht = Kokkos::create_mirror_view_and_copy(HostSpace(), fl.t);
  for (int k = 0; k < fl.n; ++k) {
    d.block.push_back(hb(k));
    d.seg.push_back(hs(k));
    d.side.push_back(hd(k));
    d.t.push_back(ht(k));
    d.x.push_back(h(k, 0));
    d.y.push_back(h(k, 1));
    d.sx.push_back(h(k, 2));
    d.sy.push_back(h(k, 3));
    d.pw.push_back(h(k, 4));
  }
  return d;
}

}  // namespace osprey
