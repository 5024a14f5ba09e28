// Viscous kernels (see viscous.hpp): cell and node states, face and wall
// fluxes, the viscous time step, scalar ghost cells and the wall shear.
#include "kernels/viscous.hpp"

#include "kernels/halo.hpp"

namespace osprey {
namespace {

// Velocity and temperature gradients on the auxiliary cell of a face.
KOKKOS_INLINE_FUNCTION FaceGradient face_gradient(const AuxCell& a, const Field4& q,
                                                  const Field4& qn, int b) {
  const Grad2 gu = aux_gradient(a, q, qn, b, 0);
  const Grad2 gv = aux_gradient(a, q, qn, b, 1);
  const Grad2 gt = aux_gradient(a, q, qn, b, 2);
  return {gu.x, gu.y, gv.x, gv.y, gt.x, gt.y};
}

// Viscous flux of one face: `wall` drops the eddy viscosity (zero at the wall)
// and the heat flux (adiabatic wall). IDir: i-faces, else j-faces (a template
// parameter: constant neighbour offsets, unit-stride rows).
template <bool IDir>
struct FaceFlux {
  Field4 q, qn, xv, s, mu_t, d;
  Field3 mu_l;
  Transport tr;
  static constexpr bool idir = IDir;
  FaceFlux(const Geometry& g, const FlowFields& f, const ViscousFields& v, const Transport& t)
      : q(v.q),
        qn(v.qn),
        xv(v.xv),
        s(IDir ? g.si : g.sj),
        mu_t(v.mu_t),
        d(IDir ? f.di : f.dj),
        mu_l(v.mu_l),
        tr(t) {}
  KOKKOS_INLINE_FUNCTION Cons flux(int b, int j, int i, bool wall) const {
    const AuxCell a = aux_cell(xv, s, idir, b, j, i);
    const FaceGradient gr = face_gradient(a, q, qn, b);
    const Real u = 0.5 * (q(b, 0, a.jl, a.il) + q(b, 0, a.jr, a.ir));
    const Real v = 0.5 * (q(b, 1, a.jl, a.il) + q(b, 1, a.jr, a.ir));
    const Real ml = 0.5 * (mu_l(b, a.jl, a.il) + mu_l(b, a.jr, a.ir));
    const Real mt = wall ? 0.0 : 0.5 * (mu_t(b, 0, a.jl, a.il) + mu_t(b, 0, a.jr, a.ir));
    const Real k = wall ? 0.0 : tr.conductivity(ml, mt);
    return viscous_flux(gr, u, v, ml + mt, k, s(b, 0, j, i), s(b, 1, j, i));
  }
  KOKKOS_INLINE_FUNCTION void operator()(int b, int j, int i) const {
    const Cons F = flux(b, j, i, false);
    d(b, 1, j, i) += F.ru;
    d(b, 2, j, i) += F.rv;
    d(b, 3, j, i) += F.rE;
  }
};

}  // namespace

ViscousFields make_viscous_fields(const Geometry& g, bool turbulence) {
  ViscousFields v;
  v.nq = turbulence ? 4 : 3;
  v.q = make_field4("visc_q", g.ext, 4);
  v.qn = make_field4("visc_qn", g.ext, 4);
  v.xv = make_field4("visc_xv", g.ext, 2);
  v.mu_l = make_field3("visc_mu_l", g.ext);
  v.mu_t = make_field4("visc_mu_t", g.ext, 1);
  Kokkos::deep_copy(v.xv.view(), g.xc.view());
  const FaceList& f = g.bc.connection;
  if (f.n > 0) {
    const Field4 xv = v.xv, xc = g.xc;
    const FaceGeometry geo = g.faces();
    const IntView1 fb = f.block, fs = f.side, ft = f.t, db = f.dblock, ds = f.dside, dt = f.dt;
    const IntView1 ni = g.ext.ni, nj = g.ext.nj;
    for_each_face_layer(
        "visc_connection_centroids", f.n, KOKKOS_LAMBDA(int k, int l) {
          const int b = fb(k), d = db(k);
          int gj, gi, cj, ci;
          ghost_cell(fs(k), ft(k), l, ni(b), nj(b), gj, gi);
          interior_cell(ds(k), dt(k), l, ni(d), nj(d), cj, ci);
          Real nx, ny, fx, fy, dnx, dny, dfx, dfy;
          face_frame(geo, b, fs(k), ft(k), ni(b), nj(b), nx, ny, fx, fy);
          face_frame(geo, d, ds(k), dt(k), ni(d), nj(d), dnx, dny, dfx, dfy);
          xv(b, 0, gj, gi) = xc(d, 0, cj, ci) + (fx - dfx);
          xv(b, 1, gj, gi) = xc(d, 1, cj, ci) + (fy - dfy);
        });
  }
  Kokkos::fence();
  return v;
}

namespace {
// Turb (a turbulence model's nu~ among the states) a template parameter: no
// load under a runtime condition, so that the row loop vectorises.
// Suth (Sutherland's law, else a constant viscosity) a template parameter: a
// branch on Transport::sutherland in the row kept it from vectorising.
template <bool Turb, bool Suth>
void cell_state(const Geometry& g, const FlowFields& f, const ViscousFields& v, const Transport& tr,
                const Field4& rho_nut) {
  const Field4 w = f.w, q = v.q, nt = rho_nut;
  const Field3 mu = v.mu_l;
  const Gas gas{tr.gamma};
  for_each_cell_vec(
      "visc_cell_state", g.ext, Region::CellsGhosts, KOKKOS_LAMBDA(int b, int j, int i) {
        const Prim p = gas.prim(load(w, b, j, i));
        const Real t = tr.temperature(p);
        q(b, 0, j, i) = p.u;
        q(b, 1, j, i) = p.v;
        q(b, 2, j, i) = t;
        q(b, 3, j, i) = Turb ? nt(b, 0, j, i) / p.rho : 0.0;
        mu(b, j, i) = Suth ? tr.mu_sutherland(t) : tr.mu_inf;
      });
}
}  // namespace

void viscous_cell_state(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                        const Transport& tr, const Field4& rho_nut) {
  if (v.nq > 3)
    tr.sutherland ? cell_state<true, true>(g, f, v, tr, rho_nut)
                  : cell_state<true, false>(g, f, v, tr, rho_nut);
  else
    tr.sutherland ? cell_state<false, true>(g, f, v, tr, rho_nut)
                  : cell_state<false, false>(g, f, v, tr, rho_nut);
}

namespace {
// NQ (3, or 4 with the SA variable) a template parameter: the unrolled loop
// over the variables leaves one loop per row.
template <int NQ>
void node_values(const Geometry& g, const ViscousFields& v) {
  const Field4 q = v.q, qn = v.qn;
  // Nodes (j, i) in [0, nj] x [0, ni]: cells (j-1 | j, i-1 | i), ghosts included.
  for_each_cell_vec(
      "visc_node_values", g.ext, Region::Nodes, KOKKOS_LAMBDA(int b, int j, int i) {
        OSPREY_UNROLL_VARS
        for (int k = 0; k < NQ; ++k)
          qn(b, k, j, i) = 0.25 * (q(b, k, j - 1, i - 1) + q(b, k, j - 1, i) + q(b, k, j, i - 1) +
                                   q(b, k, j, i));
      });
}
}  // namespace

void viscous_node_values(const Geometry& g, const ViscousFields& v) {
  if (v.nq > 3)
    node_values<4>(g, v);
  else
    node_values<3>(g, v);
}

void add_viscous_fluxes(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                        const Transport& tr) {
  for_each_cell_vec("viscous_flux_i", g.ext, Region::IFaces, FaceFlux<true>(g, f, v, tr));
  for_each_cell_vec("viscous_flux_j", g.ext, Region::JFaces, FaceFlux<false>(g, f, v, tr));
}

void viscous_wall_fluxes(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                         const Transport& tr) {
  const FaceList& fl = g.bc.wall;
  if (fl.n == 0) return;
  const FaceFlux<true> fi(g, f, v, tr);
  const FaceFlux<false> fj(g, f, v, tr);
  const IntView1 fb = fl.block, fs = fl.side, ft = fl.t, ni = g.ext.ni, nj = g.ext.nj;
  for_each_index(
      "viscous_wall_flux", fl.n, KOKKOS_LAMBDA(int k) {
        const int b = fb(k), sd = fs(k);
        int j, i;
        boundary_face(sd, ft(k), ni(b), nj(b), j, i);
        const bool is = is_i_side(sd);
        const Cons F = is ? fi.flux(b, j, i, true) : fj.flux(b, j, i, true);
        const Field4& d = is ? fi.d : fj.d;
        d(b, 0, j, i) = 0.0;
        d(b, 1, j, i) = F.ru;
        d(b, 2, j, i) = F.rv;
        d(b, 3, j, i) = F.rE;
      });
}

void viscous_local_time_step(const Geometry& g, const FlowFields& f, const ViscousFields& v,
                             const Transport& tr, Real cfl, Real c_visc) {
  const Field3 vol = g.vol, li = f.lam_i, lj = f.lam_j, dt = f.dt, mu = v.mu_l;
  const Field4 w = f.w, sic = g.sic, sjc = g.sjc, mt = v.mu_t;
  for_each_cell_vec(
      "viscous_local_time_step", g.ext, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        const Real vo = vol(b, j, i);
        const Real nu = viscous_diffusivity(tr, w(b, 0, j, i), mu(b, j, i), mt(b, 0, j, i));
        const Real s2i = sic(b, 0, j, i) * sic(b, 0, j, i) + sic(b, 1, j, i) * sic(b, 1, j, i);
        const Real s2j = sjc(b, 0, j, i) * sjc(b, 0, j, i) + sjc(b, 1, j, i) * sjc(b, 1, j, i);
        const Real lv = c_visc * nu * (s2i + s2j) / vo;
        dt(b, j, i) = cfl * vo / (li(b, j, i) + lj(b, j, i) + lv);
      });
}

void fill_scalar_ghosts(const Geometry& g, const Field4& s) {
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  for (const FaceList* fl : {&g.bc.wall, &g.bc.farfield, &g.bc.symmetry, &g.bc.outflow}) {
    if (fl->n == 0) continue;
    const IntView1 fb = fl->block, fs = fl->side, ft = fl->t;
    for_each_face_layer(
        "scalar_ghosts_mirror", fl->n, KOKKOS_LAMBDA(int k, int l) {
          const int b = fb(k);
          int gj, gi, cj, ci;
          ghost_cell(fs(k), ft(k), l, ni(b), nj(b), gj, gi);
          interior_cell(fs(k), ft(k), l, ni(b), nj(b), cj, ci);
          s(b, 0, gj, gi) = s(b, 0, cj, ci);
        });
  }
  apply_connections(g, s, 1);
  fill_scalar_corners(g, s);
  halo_exchange(g, s, 1, Corners::Copy);  // decomposed levels: cuts and connections
}

void fill_scalar_corners(const Geometry& g, const Field4& s) {
  const IntView1 ni = g.ext.ni, nj = g.ext.nj;
  for_each_cell(
      "scalar_ghosts_corners", g.ext, Region::CellsGhosts, KOKKOS_LAMBDA(int b, int j, int i) {
        const bool io = i < 0 || i >= ni(b), jo = j < 0 || j >= nj(b);
        if (!(io && jo)) return;
        s(b, 0, j, i) = s(b, 0, j, i < 0 ? 0 : ni(b) - 1);
      });
}

WallShear wall_shear(const Geometry& g, const ViscousFields& v, const FlowFields& f,
                     const Transport& tr) {
  const FaceList& fl = g.bc.wall;
  WallShear out;
  if (fl.n == 0) return out;
  Kokkos::View<Real**, Layout, MemSpace> d("wall_shear", fl.n, 7);
  const FaceFlux<true> fi(g, f, v, tr);
  const FaceFlux<false> fj(g, f, v, tr);
  const FaceGeometry geo = g.faces();
  const Field4 w = f.w;
  const Field3 mu = v.mu_l;
  const IntView1 fb = fl.block, fs = fl.side, ft = fl.t, ni = g.ext.ni, nj = g.ext.nj;
  for_each_index(
      "wall_shear", fl.n, KOKKOS_LAMBDA(int k) {
        const int b = fb(k), sd = fs(k), t = ft(k);
        int j, i, cj, ci;
        boundary_face(sd, t, ni(b), nj(b), j, i);
        interior_cell(sd, t, 0, ni(b), nj(b), cj, ci);
        const bool is = is_i_side(sd);
        const Cons F = is ? fi.flux(b, j, i, true) : fj.flux(b, j, i, true);
        // F . S is the stress on the fluid side with the stored face vector;
        // the force on the body is minus the stress times the outward vector.
        const Real sg = outward_sign(sd);
        d(k, 0) = -sg * F.ru;
        d(k, 1) = -sg * F.rv;
        d(k, 2) = w(b, 0, cj, ci);
        d(k, 3) = mu(b, cj, ci);
        // Opposite face of the first cell: one face further into the block.
        const int oj = (sd == 2) ? j + 1 : (sd == 3 ? j - 1 : j);
        const int oi = (sd == 0) ? i + 1 : (sd == 1 ? i - 1 : i);
        Real nx, ny, fx, fy;
        face_frame(geo, b, sd, t, ni(b), nj(b), nx, ny, fx, fy);
        const Real ox = is ? geo.fci(b, 0, oj, oi) : geo.fcj(b, 0, oj, oi);
        const Real oy = is ? geo.fci(b, 1, oj, oi) : geo.fcj(b, 1, oj, oi);
        d(k, 4) = kmath::fabs((ox - fx) * nx + (oy - fy) * ny);
        d(k, 5) = fx;
        d(k, 6) = fy;
      });
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), d);
  for (int k = 0; k < fl.n; ++k) {
    out.fx.push_back(h(k, 0));
    out.fy.push_back(h(k, 1));
    out.rho.push_back(h(k, 2));
    out.mu.push_back(h(k, 3));
    out.h.push_back(h(k, 4));
    out.x.push_back(h(k, 5));
    out.y.push_back(h(k, 6));
  }
  return out;
}

}  // namespace osprey
