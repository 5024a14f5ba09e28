// Boundary-condition kernels: each fills the NG ghost layers of the faces of
// one boundary type (SPEC §3, seed 2.2.5.1). Walls and symmetry planes mirror
// the interior state (normal relative velocity reversed; at no-slip walls of
// viscous flow the whole relative velocity); the far field sets the ghosts to
// the characteristic boundary state from Riemann invariants of the velocity
// relative to the (moving) face; outflow faces extrapolate (with the
// free-stream back pressure where the outflow is subsonic); connections copy
// the donor's interior cells; corners are extrapolated.
#include <algorithm>

#include "kernels/flow_fields.hpp"
#include "kernels/halo.hpp"

namespace osprey {
namespace {

// Mirror images across slip walls and symmetry planes: density, pressure and
// tangential relative velocity kept, normal relative velocity reversed.
void mirror_state(const Geometry& g, const FaceList& f, const Field4& w, const Field4& ug) {
  if (f.n == 0) return;
  const FaceGeometry geo = g.faces();
  const IntView1 fb = f.block, fs = f.side, ft = f.t, ni = g.ext.ni, nj = g.ext.nj;
  for_each_face_layer(
      "bc_wall_mirror", f.n, KOKKOS_LAMBDA(int k, int l) {
        const int b = fb(k), sd = fs(k), t = ft(k);
        int gj, gi, cj, ci;
        ghost_cell(sd, t, l, ni(b), nj(b), gj, gi);
        interior_cell(sd, t, l, ni(b), nj(b), cj, ci);
        Real nx, ny, fx, fy;
        face_frame(geo, b, sd, t, ni(b), nj(b), nx, ny, fx, fy);
        const Real r = w(b, 0, cj, ci);
        const Real u = w(b, 1, cj, ci) / r, v = w(b, 2, cj, ci) / r;
        // Wall velocity: the grid velocity of the first interior cell (rigid motion).
        const Real uw = ug(b, 0, cj, ci), vw = ug(b, 1, cj, ci);
        const Real vn = (u - uw) * nx + (v - vw) * ny;
        const Real ug_ = u - 2.0 * vn * nx, vg_ = v - 2.0 * vn * ny;
        w(b, 0, gj, gi) = r;
        w(b, 1, gj, gi) = r * ug_;
        w(b, 2, gj, gi) = r * vg_;
        // Same pressure and density: kinetic energy changes with the velocity.
        w(b, 3, gj, gi) = w(b, 3, cj, ci) + 0.5 * r * ((ug_ * ug_ + vg_ * vg_) - (u * u + v * v));
      });
}

// Adiabatic no-slip walls (viscous flow): the ghost velocity mirrors the
// interior velocity about the wall velocity, u_g = 2 u_w - u, so the face
// value is u_w; density and pressure are kept, so the temperature is too
// (zero normal temperature gradient).
void no_slip_state(const Geometry& g, const FaceList& f, const Field4& w, const Field4& ug) {
  if (f.n == 0) return;
  const IntView1 fb = f.block, fs = f.side, ft = f.t, ni = g.ext.ni, nj = g.ext.nj;
  for_each_face_layer(
      "bc_wall_no_slip", f.n, KOKKOS_LAMBDA(int k, int l) {
        const int b = fb(k), sd = fs(k), t = ft(k);
        int gj, gi, cj, ci, c0j, c0i;
        ghost_cell(sd, t, l, ni(b), nj(b), gj, gi);
        interior_cell(sd, t, l, ni(b), nj(b), cj, ci);
        interior_cell(sd, t, 0, ni(b), nj(b), c0j, c0i);
        const Real r = w(b, 0, cj, ci);
        const Real u = w(b, 1, cj, ci) / r, v = w(b, 2, cj, ci) / r;
        // Wall velocity: the grid velocity of the first interior cell (rigid motion).
        const Real ugx = 2.0 * ug(b, 0, c0j, c0i) - u, ugy = 2.0 * ug(b, 1, c0j, c0i) - v;
        w(b, 0, gj, gi) = r;
        w(b, 1, gj, gi) = r * ugx;
        w(b, 2, gj, gi) = r * ugy;
        w(b, 3, gj, gi) = w(b, 3, cj, ci) + 0.5 * r * ((ugx * ugx + ugy * ugy) - (u * u + v * v));
      });
}

// Outflow: zero-gradient extrapolation, except that where the outflow is
// subsonic the pressure is the free-stream (back) pressure, so that a
// boundary layer may leave the domain without setting the pressure level
// itself (the TMR flat plate's back-pressure outflow).
void outflow_state(const Geometry& g, const FaceList& f, const Field4& w,
                   const BoundaryParams& bp) {
  if (f.n == 0) return;
  const FaceGeometry geo = g.faces();
  const IntView1 fb = f.block, fs = f.side, ft = f.t, ni = g.ext.ni, nj = g.ext.nj;
  const Gas gas = bp.gas;
  const Real pb0 = bp.far.fs.p;
  const auto far_block = bp.far_block;
  const bool per_block = far_block.extent(0) > 0;
  for_each_face_layer(
      "bc_outflow", f.n, KOKKOS_LAMBDA(int k, int l) {
        const int b = fb(k);
        const Real pb = per_block ? far_block(b).fs.p : pb0;
        int gj, gi, cj, ci;
        ghost_cell(fs(k), ft(k), l, ni(b), nj(b), gj, gi);
        interior_cell(fs(k), ft(k), 0, ni(b), nj(b), cj, ci);
        Real nx, ny, fx, fy;
        face_frame(geo, b, fs(k), ft(k), ni(b), nj(b), nx, ny, fx, fy);
        Prim q = gas.prim(load(w, b, cj, ci));
        if (q.u * nx + q.v * ny < gas.sound_speed(q)) q.p = pb;
        store(w, b, gj, gi, gas.cons(q));
      });
}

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
void farfield_state(const Geometry& g, const FaceList& f, const FlowFields& ff,
                    const BoundaryParams& bp) {
  if (f.n == 0) return;
  const Field4 w = ff.w;
  const Field3 vgi = ff.vgi, vgj = ff.vgj;
  const FaceGeometry geo = g.faces();
  const IntView1 fb = f.block, fs = f.side, ft = f.t, ni = g.ext.ni, nj = g.ext.nj;
  const Gas gas = bp.gas;
  const FarFieldParams fp0 = bp.far;
  const auto far_block = bp.far_block;
  const bool per_block = far_block.extent(0) > 0;
  for_each_index(
      "bc_farfield", f.n, KOKKOS_LAMBDA(int k) {
        const int b = fb(k), sd = fs(k), t = ft(k);
        const FarFieldParams fp = per_block ? far_block(b) : fp0;
        Real nx, ny, fx, fy;
        face_frame(geo, b, sd, t, ni(b), nj(b), nx, ny, fx, fy);
        int cj, ci;
        interior_cell(sd, t, 0, ni(b), nj(b), cj, ci);
        const Prim qi = gas.prim(load(w, b, cj, ci));
        Real ue, ve, ae2;
        far_velocity(fp, gas.gamma, fx, fy, ue, ve, ae2);
        const Real g = gas.gamma, gm1 = gas.gm1();
        const Real ae = kmath::sqrt(ae2);
        // Far state: isentropic from the free stream with the local sound speed.
        const Real se = fp.fs.p / kmath::pow(fp.fs.rho, g);
        const Real rhoe = kmath::pow(ae2 / (g * se), 1.0 / gm1);
        const Real ai = gas.sound_speed(qi);
        const Real vg = boundary_grid_speed(geo, vgi, vgj, b, sd, t, ni(b), nj(b));
        const Real uni = qi.u * nx + qi.v * ny, une = ue * nx + ve * ny;  // absolute
        const Real vni = uni - vg, vne = une - vg;                        // relative
        Prim qb;
        if (vni <= -ai) {  // supersonic inflow: everything from outside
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
            sb = se;
            ut = ue - une * nx;
            vt = ve - une * ny;
          }
          const Real rb = kmath::pow(ab * ab / (g * sb), 1.0 / gm1);
          qb = {rb, ut + (vnb + vg) * nx, vt + (vnb + vg) * ny, rb * ab * ab / g};
        }
        const Cons wb = gas.cons(qb);
        for (int l = 0; l < NG; ++l) {
          int gj, gi;
          ghost_cell(sd, t, l, ni(b), nj(b), gj, gi);
          store(w, b, gj, gi, wb);
        }
      });
}

}  // namespace

void apply_connections(const Geometry& g, const Field4& w, int nvar) {
  const FaceList& f = g.bc.connection;
  if (f.n == 0) return;
  const IntView1 fb = f.block, fs = f.side, ft = f.t, db = f.dblock, ds = f.dside, dt = f.dt;
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  for_each_face_layer(
      "bc_connection", f.n, KOKKOS_LAMBDA(int k, int l) {
        const int b = fb(k), d = db(k);
        int gj, gi, cj, ci;
        ghost_cell(fs(k), ft(k), l, ni(b), nj(b), gj, gi);
        interior_cell(ds(k), dt(k), l, ni(d), nj(d), cj, ci);
        for (int v = 0; v < nvar; ++v) w(b, v, gj, gi) = w(d, v, cj, ci);
      });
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
  if (bp.no_slip_walls)
    no_slip_state(g, g.bc.wall, f.w, f.ug);
  else
    mirror_state(g, g.bc.wall, f.w, f.ug);
  mirror_state(g, g.bc.symmetry, f.w, f.ug);
  farfield_state(g, g.bc.farfield, f, bp);
  outflow_state(g, g.bc.outflow, f.w, bp);
  apply_connections(g, f.w, NVAR);
  fill_corner_ghosts(g, f.w, NVAR);
  halo_exchange(g, f.w, NVAR);  // decomposed levels: cuts and connections across pieces
}

void apply_correction_boundaries(const Geometry& g, const Field4& dw, bool no_slip) {
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  const FaceGeometry geo = g.faces();
  // Physical boundaries: the correction of the ghost equals that of its mirror cell
  // (normal momentum reversed at walls and symmetry planes, unchanged elsewhere),
  // so the prolonged correction is smooth up to the boundary.
  auto mirror = [&](const FaceList& f, bool reflect, bool reverse = false) {
    if (f.n == 0) return;
    const IntView1 fb = f.block, fs = f.side, ft = f.t;
    for_each_face_layer(
        "mg_correction_bc", f.n, KOKKOS_LAMBDA(int k, int l) {
          const int b = fb(k), sd = fs(k), t = ft(k);
          int gj, gi, cj, ci;
          ghost_cell(sd, t, l, ni(b), nj(b), gj, gi);
          interior_cell(sd, t, l, ni(b), nj(b), cj, ci);
          Real mx = dw(b, 1, cj, ci), my = dw(b, 2, cj, ci);
          if (reverse) {
            mx = -mx;
            my = -my;
          } else if (reflect) {
            Real nx, ny, fx, fy;
            face_frame(geo, b, sd, t, ni(b), nj(b), nx, ny, fx, fy);
            const Real mn = mx * nx + my * ny;
            mx -= 2.0 * mn * nx;
            my -= 2.0 * mn * ny;
          }
          dw(b, 0, gj, gi) = dw(b, 0, cj, ci);
          dw(b, 1, gj, gi) = mx;
          dw(b, 2, gj, gi) = my;
          dw(b, 3, gj, gi) = dw(b, 3, cj, ci);
        });
  };
  mirror(g.bc.wall, true, no_slip);
  mirror(g.bc.symmetry, true);
  mirror(g.bc.farfield, false);
  mirror(g.bc.outflow, false);
  apply_connections(g, dw, NVAR);
  fill_corner_ghosts(g, dw, NVAR);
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
  f.ug = make_field4("ug", e, 2);
  f.vgi = make_field3("vgi", e);
  f.vgj = make_field3("vgj", e);
  f.slip_face = Kokkos::View<unsigned char***, Layout, MemSpace>(
      "slip_face", e.nb, 4, std::max(std::max(e.ni_max, e.nj_max), 1));
  // Lines run along i, along j, or along two j-columns joined through a cut.
  f.smooth_coef = Kokkos::View<Real**, Layout, MemSpace>("smooth_coef", 2,
                                                         std::max(e.ni_max, 2 * e.nj_max) + 1);
  const auto slip = f.slip_face;
  for (const FaceList* fl : {&g.bc.wall, &g.bc.symmetry}) {
    if (fl->n == 0) continue;
    const IntView1 fb = fl->block, fs = fl->side, ft = fl->t;
    for_each_index(
        "slip_face_flags", fl->n, KOKKOS_LAMBDA(int k) { slip(fb(k), fs(k), ft(k)) = 1; });
  }
  Kokkos::fence();
  return f;
}

}  // namespace osprey
