// Rigid grid motion and the BDF source of dual time stepping (grid_motion.hpp).
#include "kernels/grid_motion.hpp"

namespace osprey {
namespace {

// Every (b, j, i) entry of an allocated field, unused padding included: the
// transform maps zero vectors to zero, so the whole span can be transformed.
Policy3D<> whole(const Field4& v) {
  return box_policy(static_cast<int>(v.begin(0)), static_cast<int>(v.begin(2)),
                    static_cast<int>(v.begin(3)), static_cast<int>(v.end(0)),
                    static_cast<int>(v.end(2)), static_cast<int>(v.end(3)));
}

Field4 copy4(const Field4& v) {
  Field4 c(v.label() + "_ref", {v.begin(0), v.end(0) - 1}, {v.begin(1), v.end(1) - 1},
           {v.begin(2), v.end(2) - 1}, {v.begin(3), v.end(3) - 1});
  Kokkos::deep_copy(c.view(), v.view());
  return c;
}

// Rotation by (c, s) = (cos theta, sin theta).
KOKKOS_INLINE_FUNCTION void rotate(Real c, Real s, Real x, Real y, Real& xo, Real& yo) {
  xo = c * x - s * y;
  yo = s * x + c * y;
}

// Image of a reference point: R (x0 - p) + p + d.
KOKKOS_INLINE_FUNCTION void place(const RigidMotion& m, Real c, Real s, Real x0, Real y0, Real& x,
                                  Real& y) {
  rotate(c, s, x0 - m.px, y0 - m.py, x, y);
  x += m.px + m.dx;
  y += m.py + m.dy;
}

// (e_z x (x_f - p)) . S: the face's rotational grid flux per unit theta'.
KOKKOS_INLINE_FUNCTION Real face_moment(Real fx, Real fy, Real px, Real py, Real sx, Real sy) {
  return (fx - px) * sy - (fy - py) * sx;
}

// The motion of block b with its (cos theta, sin theta): one for every block
// (a single run) or the block's case's (a batch). Both give place() and
// rotate() the same operands, so a case moves to the same bits either way.
struct OneMotion {
  RigidMotion m;
  Real c, s;
  KOKKOS_INLINE_FUNCTION const RigidMotion& motion(int) const { return m; }
  KOKKOS_INLINE_FUNCTION Real cos_of(int) const { return c; }
  KOKKOS_INLINE_FUNCTION Real sin_of(int) const { return s; }
};
struct BlockMotions {
  Kokkos::View<RigidMotion*, Layout, MemSpace> m;
  RealView1 c, s;
  KOKKOS_INLINE_FUNCTION const RigidMotion& motion(int b) const { return m(b); }
  KOKKOS_INLINE_FUNCTION Real cos_of(int b) const { return c(b); }
  KOKKOS_INLINE_FUNCTION Real sin_of(int b) const { return s(b); }
};

template <class M>
void transform_points(const Field4& out, const Field4& ref, const M& mo) {
  Kokkos::parallel_for(
      "grid_motion_points", whole(ref), KOKKOS_LAMBDA(int b, int j, int i) {
        place(mo.motion(b), mo.cos_of(b), mo.sin_of(b), ref(b, 0, j, i), ref(b, 1, j, i),
              out(b, 0, j, i), out(b, 1, j, i));
      });
}

template <class M>
void rotate_vectors(const Field4& out, const Field4& ref, const M& mo) {
  Kokkos::parallel_for(
      "grid_motion_vectors", whole(ref), KOKKOS_LAMBDA(int b, int j, int i) {
        rotate(mo.cos_of(b), mo.sin_of(b), ref(b, 0, j, i), ref(b, 1, j, i), out(b, 0, j, i),
               out(b, 1, j, i));
      });
}

// vg = d' . S + theta' m on every face of one direction.
template <class M>
void face_speeds(const Field3& vg, const Field4& S, const Field3& mom, const M& mo) {
  Kokkos::parallel_for(
      "grid_motion_face_speed", whole(S), KOKKOS_LAMBDA(int b, int j, int i) {
        const RigidMotion& m = mo.motion(b);
        vg(b, j, i) = m.vx * S(b, 0, j, i) + m.vy * S(b, 1, j, i) + m.theta_dot * mom(b, j, i);
      });
}

template <class M>
void move_level(const Geometry& g, FlowFields& f, const ReferenceGeometry& ref, const M& mo) {
  f.moving = true;  // the fused residual reads the grid speeds from now on
  if (ref.xn.data()) transform_points(g.xn, ref.xn, mo);
  transform_points(g.fci, ref.fci, mo);
  transform_points(g.fcj, ref.fcj, mo);
  transform_points(g.xc, ref.xc, mo);
  rotate_vectors(g.si, ref.si, mo);
  rotate_vectors(g.sj, ref.sj, mo);
  rotate_vectors(g.sic, ref.sic, mo);
  rotate_vectors(g.sjc, ref.sjc, mo);
  face_speeds(f.vgi, g.si, ref.mi, mo);
  face_speeds(f.vgj, g.sj, ref.mj, mo);
  // Cell grid velocity at the centroid (spectral radii, wall mirror states).
  const Field4 xc = g.xc, ug = f.ug;
  Kokkos::parallel_for(
      "grid_motion_cell_velocity", whole(xc), KOKKOS_LAMBDA(int b, int j, int i) {
        const RigidMotion& m = mo.motion(b);
        const Real rx = xc(b, 0, j, i) - (m.px + m.dx), ry = xc(b, 1, j, i) - (m.py + m.dy);
        ug(b, 0, j, i) = m.vx - m.theta_dot * ry;
        ug(b, 1, j, i) = m.vy + m.theta_dot * rx;
      });
  Kokkos::fence();
}

}  // namespace

ReferenceGeometry capture_reference(const Geometry& g, Real px, Real py, const Geometry* finer,
                                    const ReferenceGeometry* finer_ref) {
  ReferenceGeometry r;
  r.px = px;
  r.py = py;
  if (g.xn.data()) r.xn = copy4(g.xn);
  r.si = copy4(g.si);
  r.sj = copy4(g.sj);
  r.fci = copy4(g.fci);
  r.fcj = copy4(g.fcj);
  r.sic = copy4(g.sic);
  r.sjc = copy4(g.sjc);
  r.xc = copy4(g.xc);
  r.mi = make_field3("face_moment_i", g.ext);
  r.mj = make_field3("face_moment_j", g.ext);
  const Field3 mi = r.mi, mj = r.mj;
  if (!finer) {
    const Field4 si = r.si, sj = r.sj, fci = r.fci, fcj = r.fcj;
    for_each_cell(
        "face_moment_i", g.ext, Region::IFaces, KOKKOS_LAMBDA(int b, int j, int i) {
          mi(b, j, i) =
              face_moment(fci(b, 0, j, i), fci(b, 1, j, i), px, py, si(b, 0, j, i), si(b, 1, j, i));
        });
    for_each_cell(
        "face_moment_j", g.ext, Region::JFaces, KOKKOS_LAMBDA(int b, int j, int i) {
          mj(b, j, i) =
              face_moment(fcj(b, 0, j, i), fcj(b, 1, j, i), px, py, sj(b, 0, j, i), sj(b, 1, j, i));
        });
  } else {
    // Coarse face = its two fine children (coarsen_geometry's agglomeration).
    const Field3 fmi = finer_ref->mi, fmj = finer_ref->mj;
    for_each_cell(
        "face_moment_i_coarse", g.ext, Region::IFaces, KOKKOS_LAMBDA(int b, int j, int i) {
          mi(b, j, i) = fmi(b, 2 * j, 2 * i) + fmi(b, 2 * j + 1, 2 * i);
        });
    for_each_cell(
        "face_moment_j_coarse", g.ext, Region::JFaces, KOKKOS_LAMBDA(int b, int j, int i) {
          mj(b, j, i) = fmj(b, 2 * j, 2 * i) + fmj(b, 2 * j, 2 * i + 1);
        });
  }
  Kokkos::fence();
  return r;
}

void apply_rigid_motion(const Geometry& g, FlowFields& f, const ReferenceGeometry& ref,
                        const RigidMotion& motion) {
  RigidMotion m = motion;
  m.px = ref.px;
  m.py = ref.py;
  move_level(g, f, ref, OneMotion{m, kmath::cos(m.theta), kmath::sin(m.theta)});
}

void apply_rigid_motions(const Geometry& g, FlowFields& f, const ReferenceGeometry& ref,
                         const std::vector<RigidMotion>& per_block) {
  const int nb = static_cast<int>(per_block.size());
  BlockMotions mo{Kokkos::View<RigidMotion*, Layout, MemSpace>("block_motion", nb),
                  RealView1("block_motion_cos", nb), RealView1("block_motion_sin", nb)};
  auto hm = Kokkos::create_mirror_view(mo.m);
  auto hc = Kokkos::create_mirror_view(mo.c);
  auto hs = Kokkos::create_mirror_view(mo.s);
  for (int b = 0; b < nb; ++b) {
    hm(b) = per_block[b];
    hm(b).px = ref.px;
    hm(b).py = ref.py;
    // On the host, as apply_rigid_motion takes them.
    hc(b) = kmath::cos(hm(b).theta);
    hs(b) = kmath::sin(hm(b).theta);
  }
  Kokkos::deep_copy(mo.m, hm);
  Kokkos::deep_copy(mo.c, hc);
  Kokkos::deep_copy(mo.s, hs);
  move_level(g, f, ref, mo);
}

void move_points(const Field4& out, const Field4& ref_points, const ReferenceGeometry& ref,
                 const RigidMotion& motion) {
  RigidMotion m = motion;
  m.px = ref.px;
  m.py = ref.py;
  transform_points(out, ref_points, OneMotion{m, kmath::cos(m.theta), kmath::sin(m.theta)});
  Kokkos::fence();
}

Field4 copy_points(const Field4& points) {
  return copy4(points);
}

void bdf_source(const Geometry& g, const Field4& tsrc, const Field4& wn, const Field4& wnm1,
                Real dt, bool bdf2, int nvar) {
  const Field3 vol = g.vol;
  const Real a = bdf2 ? -2.0 / dt : -1.0 / dt, b2 = bdf2 ? 0.5 / dt : 0.0;
  for_each_cell(
      "bdf_source", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        for (int v = 0; v < nvar; ++v)
          tsrc(b, v, j, i) = vol(b, j, i) * (a * wn(b, v, j, i) + b2 * wnm1(b, v, j, i));
      });
}

void bdf_source(const Geometry& g, const Field4& tsrc, const Field4& wn, const Field4& wnm1,
                const std::vector<Real>& dt_per_block, bool bdf2, int nvar) {
  const Field3 vol = g.vol;
  const int nb = static_cast<int>(dt_per_block.size());
  RealView1 ca("bdf_a", nb), cb("bdf_b", nb);
  auto ha = Kokkos::create_mirror_view(ca);
  auto hb = Kokkos::create_mirror_view(cb);
  for (int b = 0; b < nb; ++b) {  // the coefficients of the one-step bdf_source, per block
    const Real dt = dt_per_block[b];
    ha(b) = bdf2 ? -2.0 / dt : -1.0 / dt;
    hb(b) = bdf2 ? 0.5 / dt : 0.0;
  }
  Kokkos::deep_copy(ca, ha);
  Kokkos::deep_copy(cb, hb);
  for_each_cell(
      "bdf_source_batch", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const Real a = ca(b), b2 = cb(b);
        for (int v = 0; v < nvar; ++v)
          tsrc(b, v, j, i) = vol(b, j, i) * (a * wn(b, v, j, i) + b2 * wnm1(b, v, j, i));
      });
}

}  // namespace osprey
