// Boundary-condition kernels: each fills the NG ghost layers of the faces of
// one boundary type (SPEC §3, seed 2.2.5.1). Walls and symmetry planes mirror
// the interior state (normal relative velocity reversed; at no-slip walls of
// viscous flow the whole relative velocity); the far field sets the ghosts to
// the characteristic boundary state from Riemann invariants of the velocity
// relative to the (moving) face; outflow faces extrapolate (with the
// free-stream back pressure where the outflow is subsonic); connections copy
// the donor's interior cells; corners are extrapolated.
#include <algorithm>
#include <type_traits>

#include "kernels/flow_fields.hpp"
#include "kernels/halo.hpp"

namespace osprey {
namespace {

// Each boundary type is a point functor over its faces: (k, l) fills ghost
// layer l of face k of the type's face list (the far field all layers of face
// k at once: one characteristic state per face). The types write disjoint
// ghost cells and read interior cells only, so one launch fills them all
// (fill_faces): a fork-join per type would cost more than its work on the
// coarse levels and in batches (perf/README.md, "Launch thresholds").
// Ghost layer l of face k and the interior cell `in` layers inside it.
struct FaceCell {
  int b, sd, t, ni, nj, gj, gi, cj, ci;
};

struct FaceIndex {
  IntView1 fb, fs, ft, ni, nj;
  FaceIndex(const Geometry& g, const FaceList& f)
      : fb(f.block), fs(f.side), ft(f.t), ni(g.ext.ni), nj(g.ext.nj) {}
  KOKKOS_INLINE_FUNCTION FaceCell cell(int k, int l, int in) const {
    FaceCell c;
    c.b = fb(k), c.sd = fs(k), c.t = ft(k), c.ni = ni(c.b), c.nj = nj(c.b);
    ghost_cell(c.sd, c.t, l, c.ni, c.nj, c.gj, c.gi);
    interior_cell(c.sd, c.t, in, c.ni, c.nj, c.cj, c.ci);
    return c;
  }
};

// The ghost state of density r and velocity (ux, uy) with the pressure of
// the interior cell (density r, velocity (u, v)): the kinetic energy changes
// with the velocity.
KOKKOS_INLINE_FUNCTION void store_same_pressure(const Field4& w, const FaceCell& c, Real r, Real u,
                                                Real v, Real ux, Real uy) {
  const int b = c.b;
  w(b, 0, c.gj, c.gi) = r;
  w(b, 1, c.gj, c.gi) = r * ux;
  w(b, 2, c.gj, c.gi) = r * uy;
  w(b, 3, c.gj, c.gi) = w(b, 3, c.cj, c.ci) + 0.5 * r * ((ux * ux + uy * uy) - (u * u + v * v));
}

// Mirror images across slip walls and symmetry planes: density, pressure and
// tangential relative velocity kept, normal relative velocity reversed.
struct MirrorBc {
  FaceIndex x;
  FaceGeometry geo;
  Field4 w, ug;
  KOKKOS_INLINE_FUNCTION void operator()(int k, int l) const {
    const FaceCell c = x.cell(k, l, l);
    const int b = c.b, cj = c.cj, ci = c.ci;
    Real nx, ny, fx, fy;
    face_frame(geo, b, c.sd, c.t, c.ni, c.nj, nx, ny, fx, fy);
    const Real r = w(b, 0, cj, ci);
    const Real u = w(b, 1, cj, ci) / r, v = w(b, 2, cj, ci) / r;
    // Wall velocity: the grid velocity of the first interior cell (rigid motion).
    const Real uw = ug(b, 0, cj, ci), vw = ug(b, 1, cj, ci);
    const Real vn = (u - uw) * nx + (v - vw) * ny;
    store_same_pressure(w, c, r, u, v, u - 2.0 * vn * nx, v - 2.0 * vn * ny);
  }
};

// Adiabatic no-slip walls (viscous flow): the ghost velocity mirrors the
// interior velocity about the wall velocity, u_g = 2 u_w - u, so the face
// value is u_w; density and pressure are kept, so the temperature is too
// (zero normal temperature gradient).
struct NoSlipBc {
  FaceIndex x;
  Field4 w, ug;
  KOKKOS_INLINE_FUNCTION void operator()(int k, int l) const {
    const FaceCell c = x.cell(k, l, l);
    const int b = c.b;
    int c0j, c0i;
    interior_cell(c.sd, c.t, 0, c.ni, c.nj, c0j, c0i);
    const Real r = w(b, 0, c.cj, c.ci);
    const Real u = w(b, 1, c.cj, c.ci) / r, v = w(b, 2, c.cj, c.ci) / r;
    // Wall velocity: the grid velocity of the first interior cell (rigid motion).
    store_same_pressure(w, c, r, u, v, 2.0 * ug(b, 0, c0j, c0i) - u, 2.0 * ug(b, 1, c0j, c0i) - v);
  }
};

// Outflow: zero-gradient extrapolation, except that where the outflow is
// subsonic the pressure is the free-stream (back) pressure, so that a
// boundary layer may leave the domain without setting the pressure level
// itself (the TMR flat plate's back-pressure outflow).
struct OutflowBc {
  FaceIndex x;
  FaceGeometry geo;
  Field4 w;
  Gas gas;
  Real pb0 = 0.0;
  Kokkos::View<FarFieldParams*, Layout, MemSpace> far_block;
  KOKKOS_INLINE_FUNCTION void operator()(int k, int l) const {
    const FaceCell c = x.cell(k, l, 0);
    const int b = c.b;
    const Real pb = far_block.extent(0) > 0 ? far_block(b).fs.p : pb0;
    Real nx, ny, fx, fy;
    face_frame(geo, b, c.sd, c.t, c.ni, c.nj, nx, ny, fx, fy);
    Prim q = gas.prim(load(w, b, c.cj, c.ci));
    if (q.u * nx + q.v * ny < gas.sound_speed(q)) q.p = pb;
    store(w, b, c.gj, c.gi, gas.cons(q));
  }
};

// Free-stream velocity at a far-field point, with the compressible point-vortex
// correction of Usab & Murman (AIAA 83-1946) / Thomas & Salas (AIAA J. 24, 1986)
// when enabled: q = Gamma beta / (2 pi r (1 - M^2 sin^2(theta - alpha))).
KOKKOS_INLINE_FUNCTION void far_velocity(const FarFieldParams& fp, Real gamma, Real x, Real y,
                                         Real& u, Real& v, Real& a2) {
  u = fp.fs.u();
  v = fp.fs.v();
  const Real ainf2 = gamma * fp.fs.p / fp.fs.rho;
  a2 = ainf2;
  if (!fp.vortex) return;
  const Real dx = x - fp.xv, dy = y - fp.yv;
  const Real r = kmath::sqrt(dx * dx + dy * dy);
  const Real th = kmath::atan2(dy, dx);
  const Real m = fp.fs.mach, beta = kmath::sqrt(1.0 - m * m);
  const Real s = kmath::sin(th - fp.fs.alpha);
  const Real q = fp.circulation * beta / (2.0 * 3.14159265358979323846 * r * (1.0 - m * m * s * s));
  u += q * kmath::sin(th);
  v -= q * kmath::cos(th);
  // Constant total enthalpy fixes the local sound speed.
  a2 = ainf2 + 0.5 * (gamma - 1.0) * (m * m - (u * u + v * v));
}

// Characteristic far field (Riemann invariants normal to the face; entropy and
// tangential velocity from the upwind side; supersonic in/outflow handled), in
// the frame of the moving face (SPEC §4): the characteristic speeds are
// V_r and V_r +- a with V_r = (u - u_g) . n, so the in/outflow decisions and
// the invariants V_r +- 2 a / (gamma - 1) use the relative normal velocity,
// and u_g . n is added back to the boundary state's normal velocity (the
// state stays absolute). Galilean invariance: a uniform grid velocity U with
// the free stream and the interior shifted by U gives the ghosts shifted by U.
// A static grid has u_g . n = 0: the absolute form, bit for bit.
struct FarfieldBc {
  FaceIndex x;
  FaceGeometry geo;
  Field4 w;
  Field3 vgi, vgj;
  Gas gas;
  FarFieldParams fp0;
  Kokkos::View<FarFieldParams*, Layout, MemSpace> far_block;
  KOKKOS_INLINE_FUNCTION void operator()(int k) const {
    const int b = x.fb(k), sd = x.fs(k), t = x.ft(k);
    const int ni = x.ni(b), nj = x.nj(b);
    const FarFieldParams fp = far_block.extent(0) > 0 ? far_block(b) : fp0;
    Real nx, ny, fx, fy;
    face_frame(geo, b, sd, t, ni, nj, nx, ny, fx, fy);
    int cj, ci;
    interior_cell(sd, t, 0, ni, nj, cj, ci);
    const Prim qi = gas.prim(load(w, b, cj, ci));
    Real ue, ve, ae2;
    far_velocity(fp, gas.gamma, fx, fy, ue, ve, ae2);
    const Real g = gas.gamma, gm1 = gas.gm1();
    const Real ae = kmath::sqrt(ae2);
    const Real ai = gas.sound_speed(qi);
    const Real vg = boundary_grid_speed(geo, vgi, vgj, b, sd, t, ni, nj);
    const Real uni = qi.u * nx + qi.v * ny, une = ue * nx + ve * ny;  // absolute
    const Real vni = uni - vg, vne = une - vg;                        // relative
    // Far state: isentropic from the free stream (entropy se) with the local
    // sound speed; se and the far density only in the branches that use
    // them (the pows are most of a face's cost).
    Prim qb;
    if (vni <= -ai) {  // supersonic inflow: everything from outside
      const Real se = fp.fs.p / kmath::pow(fp.fs.rho, g);
      const Real rhoe = kmath::pow(ae2 / (g * se), 1.0 / gm1);
      qb = {rhoe, ue, ve, rhoe * ae2 / g};
    } else if (vni >= ai) {  // supersonic outflow: everything from inside
      qb = qi;
    } else {
      const Real rp = vni + 2.0 * ai / gm1;  // leaves the domain
      const Real rm = vne - 2.0 * ae / gm1;  // enters the domain
      const Real vnb = 0.5 * (rp + rm);      // relative to the face
      const Real ab = 0.25 * gm1 * (rp - rm);
      Real sb, ut, vt;
      if (vnb > 0.0) {  // outflow: entropy and tangential velocity from inside
        sb = qi.p / kmath::pow(qi.rho, g);
        ut = qi.u - uni * nx;
        vt = qi.v - uni * ny;
      } else {
        sb = fp.fs.p / kmath::pow(fp.fs.rho, g);  // se
        ut = ue - une * nx;
        vt = ve - une * ny;
      }
      const Real rb = kmath::pow(ab * ab / (g * sb), 1.0 / gm1);
      qb = {rb, ut + (vnb + vg) * nx, vt + (vnb + vg) * ny, rb * ab * ab / g};
    }
    const Cons wb = gas.cons(qb);
    for (int l = 0; l < NG; ++l) {
      int gj, gi;
      ghost_cell(sd, t, l, ni, nj, gj, gi);
      store(w, b, gj, gi, wb);
    }
  }
};

// Connections: ghost layer l of face k is the donor's interior cell l.
struct ConnectionBc {
  FaceIndex x;
  IntView1 db, ds, dt;
  Field4 w;
  int nvar = NVAR;
  ConnectionBc(const Geometry& g, const Field4& w_, int nvar_)
      : x(g, g.bc.connection),
        db(g.bc.connection.dblock),
        ds(g.bc.connection.dside),
        dt(g.bc.connection.dt),
        w(w_),
        nvar(nvar_) {}
  KOKKOS_INLINE_FUNCTION void operator()(int k, int l) const {
    const int b = x.fb(k), d = db(k);
    int gj, gi, cj, ci;
    ghost_cell(x.fs(k), x.ft(k), l, x.ni(b), x.nj(b), gj, gi);
    interior_cell(ds(k), dt(k), l, x.ni(d), x.nj(d), cj, ci);
    for (int v = 0; v < nvar; ++v) w(b, v, gj, gi) = w(d, v, cj, ci);
  }
};

// Face k of one list, every ghost layer: f(k, l) for l in [0, NG), or f(k)
// where the functor fills all layers itself (the far field).
template <class F>
KOKKOS_INLINE_FUNCTION void fill_face(const F& f, int k) {
  if constexpr (std::is_invocable_v<const F&, int, int>) {
    for (int l = 0; l < NG; ++l) f(k, l);
  } else {
    f(k);
  }
}

// The ghosts of the five face lists in one launch over Boundaries' by-block
// face table (list order: wall, far field, symmetry, outflow, connection).
// The lists write disjoint ghosts and read interior cells only; ordered by
// block and row, a thread fills the ghosts next to the cells it updates (on
// two threads a batch lost 4 % when the lists were concatenated instead).
template <class Wall, class Far, class Sym, class Out, class Conn>
void fill_faces(const std::string& name, const Geometry& g, const Wall& wall, const Far& far,
                const Sym& sym, const Out& out, const Conn& conn) {
  const int n = g.bc.n_all;
  if (n == 0) return;
  const IntView1 list = g.bc.all_list, face = g.bc.all_face;
  launch(
      name, static_cast<long>(n) * NG,
      [&](auto space) { return IndexPolicy<decltype(space)>(0, n); },
      KOKKOS_LAMBDA(int q) {
        const int k = face(q);
        switch (list(q)) {
          case 0:
            fill_face(wall, k);
            break;
          case 1:
            fill_face(far, k);
            break;
          case 2:
            fill_face(sym, k);
            break;
          case 3:
            fill_face(out, k);
            break;
          default:
            fill_face(conn, k);
            break;
        }
      },
      LaunchKind::Faces);
}

}  // namespace

void apply_connections(const Geometry& g, const Field4& w, int nvar) {
  if (g.bc.connection.n == 0) return;
  const ConnectionBc conn(g, w, nvar);
  for_each_face_layer(
      "bc_connection", g.bc.connection.n, KOKKOS_LAMBDA(int k, int l) { conn(k, l); });
}

void fill_corner_ghosts(const Geometry& g, const Field4& w, int nvar) {
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  // Linear extrapolation along i within each side-ghost row (seed 2.2.5.1), over
  // the NG x NG ghosts of the four corners of every block only.
  constexpr int per_block = 4 * NG * NG;
  for_each_index(
      "bc_corners", g.ext.nb * per_block, KOKKOS_LAMBDA(int k) {
        const int b = k / per_block, c = k % per_block;
        const int corner = c / (NG * NG), li = (c / NG) % NG, lj = c % NG;
        const int i = (corner & 1) ? ni(b) + li : -1 - li;
        const int j = (corner & 2) ? nj(b) + lj : -1 - lj;
        const int i0 = i < 0 ? 0 : ni(b) - 1;
        const int i1 = i < 0 ? 1 : ni(b) - 2;
        const Real r = i < 0 ? Real(-i) : Real(i - i0);
        bool ok = true;
        Real out[8];
        for (int v = 0; v < nvar && v < 8; ++v) {
          out[v] = w(b, v, j, i0) + r * (w(b, v, j, i0) - w(b, v, j, i1));
        }
        if (nvar >= 1 && !(out[0] > 0.0)) ok = false;
        for (int v = 0; v < nvar && v < 8; ++v) w(b, v, j, i) = ok ? out[v] : w(b, v, j, i0);
      });
}

void apply_boundary_conditions(const Geometry& g, const FlowFields& f, const BoundaryParams& bp) {
  {
    const HostUntrackedViews untracked;
    const FaceGeometry geo = g.faces();
    const Gas gas = bp.gas;
    const Boundaries& bc = g.bc;
    const ConnectionBc conn(g, f.w, NVAR);
    const MirrorBc sym{FaceIndex(g, bc.symmetry), geo, f.w, f.ug};
    const FarfieldBc far{
        FaceIndex(g, bc.farfield), geo, f.w, f.vgi, f.vgj, gas, bp.far, bp.far_block};
    const OutflowBc out{FaceIndex(g, bc.outflow), geo, f.w, gas, bp.far.fs.p, bp.far_block};
    if (bp.no_slip_walls)
      fill_faces("bc_faces", g, NoSlipBc{FaceIndex(g, bc.wall), f.w, f.ug}, far, sym, out, conn);
    else
      fill_faces("bc_faces", g, MirrorBc{FaceIndex(g, bc.wall), geo, f.w, f.ug}, far, sym, out,
                 conn);
    fill_corner_ghosts(g, f.w, NVAR);  // reads the side ghosts just filled
  }
  halo_exchange(g, f.w, NVAR);  // decomposed levels: cuts and connections across pieces
}

namespace {

// The multigrid correction's physical boundaries: the correction of the
// ghost equals that of its mirror cell (normal momentum reversed at slip walls
// and symmetry planes, the whole momentum at no-slip walls, unchanged
// elsewhere), so the prolonged correction is smooth up to the boundary.
struct CorrectionMirror {
  FaceIndex x;
  FaceGeometry geo;
  Field4 dw;
  bool reflect = false, reverse = false;
  KOKKOS_INLINE_FUNCTION void operator()(int k, int l) const {
    const FaceCell c = x.cell(k, l, l);
    const int b = c.b, gj = c.gj, gi = c.gi, cj = c.cj, ci = c.ci;
    Real mx = dw(b, 1, cj, ci), my = dw(b, 2, cj, ci);
    if (reverse) {
      mx = -mx;
      my = -my;
    } else if (reflect) {
      Real nx, ny, fx, fy;
      face_frame(geo, b, c.sd, c.t, c.ni, c.nj, nx, ny, fx, fy);
      const Real mn = mx * nx + my * ny;
      mx -= 2.0 * mn * nx;
      my -= 2.0 * mn * ny;
    }
    dw(b, 0, gj, gi) = dw(b, 0, cj, ci);
    dw(b, 1, gj, gi) = mx;
    dw(b, 2, gj, gi) = my;
    dw(b, 3, gj, gi) = dw(b, 3, cj, ci);
  }
};

}  // namespace

void apply_correction_boundaries(const Geometry& g, const Field4& dw, bool no_slip) {
  {
    const HostUntrackedViews untracked;
    const FaceGeometry geo = g.faces();
    const Boundaries& bc = g.bc;
    auto mirror = [&](const FaceList& f, bool reflect, bool reverse) {
      return CorrectionMirror{FaceIndex(g, f), geo, dw, reflect, reverse};
    };
    fill_faces("mg_correction_bc", g, mirror(bc.wall, true, no_slip),
               mirror(bc.farfield, false, false), mirror(bc.symmetry, true, false),
               mirror(bc.outflow, false, false), ConnectionBc(g, dw, NVAR));
    fill_corner_ghosts(g, dw, NVAR);
  }
  halo_exchange(g, dw, NVAR);
}

FlowFields make_flow_fields(const Geometry& g) {
  FlowFields f;
  const PackExtents& e = g.ext;
  f.w = make_field4("w", e, NVAR);
  f.w0 = make_field4("w0", e, NVAR);
  f.rc = make_field4("rc", e, NVAR);
  f.rd = make_field4("rd", e, NVAR);
  f.res = make_field4("res", e, NVAR);
  f.fi = make_field4("fi", e, NVAR);
  f.fj = make_field4("fj", e, NVAR);
  f.di = make_field4("di", e, NVAR);
  f.dj = make_field4("dj", e, NVAR);
  f.forcing = make_field4("forcing", e, NVAR);
  f.tmp = make_field4("tmp", e, NVAR);
  f.tsrc = make_field4("tsrc", e, NVAR);
  f.p = make_field3("p", e);
  f.lam_i = make_field3("lam_i", e);
  f.lam_j = make_field3("lam_j", e);
  f.dt = make_field3("dt", e);
  f.scratch = make_field3("scratch", e);
  f.lu = make_field4("lu", e, 11);
  f.ug = make_field4("ug", e, 2);
  f.vgi = make_field3("vgi", e);
  f.vgj = make_field3("vgj", e);
  f.slip_face = Kokkos::View<unsigned char***, Layout, MemSpace>(
      "slip_face", e.nb, 4, std::max(std::max(e.ni_max, e.nj_max), 1));
  // Lines run along i, along j, or along two j-columns joined through a cut.
  f.smooth_coef = Kokkos::View<Real**, Layout, MemSpace>("smooth_coef", 2,
                                                         std::max(e.ni_max, 2 * e.nj_max) + 1);
  const auto slip = f.slip_face;
  // 2 on walls, 1 on symmetry planes (the implicit wall terms of the
  // line-implicit smoother tell them apart; the residual reads any non-zero).
  for (const FaceList* fl : {&g.bc.wall, &g.bc.symmetry}) {
    if (fl->n == 0) continue;
    const IntView1 fb = fl->block, fs = fl->side, ft = fl->t;
    const unsigned char flag = fl == &g.bc.wall ? 2 : 1;
    for_each_index(
        "slip_face_flags", fl->n, KOKKOS_LAMBDA(int k) { slip(fb(k), fs(k), ft(k)) = flag; });
  }
  Kokkos::fence();
  return f;
}

}  // namespace osprey
