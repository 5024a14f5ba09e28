// Viscous-model steps of the flow solver (see viscous_model.hpp) and the
// forced-transition intermittency (host side, transition library).
#include "driver/viscous_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "driver/parallel_outputs.hpp"
#include "kernels/halo.hpp"
#include "kernels/transfer.hpp"
#include "kernels/wall_distance.hpp"
#include "transition/edge_state.hpp"
#include "transition/intermittency.hpp"
#include "transition/surface.hpp"

namespace osprey::driver {
namespace tr = osprey::transition;

ViscousLevel make_viscous_level(const Geometry& g, const ViscousOptions& o) {
  ViscousLevel L;
  L.v = make_viscous_fields(g, o.turbulent());
  if (o.turbulent()) L.t = make_turbulence_fields(g);
  return L;
}

void set_turbulence_freestream(const Geometry&, const ViscousLevel& L, const ViscousOptions& o) {
  if (!o.turbulent()) return;
  // rho_inf = 1 in the solver's units.
  Kokkos::deep_copy(L.t.nt.view(), o.sa.nut_inf);
  Kokkos::deep_copy(L.v.mu_t.view(), 0.0);
}

void turbulence_boundaries(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                           const ViscousOptions& o) {
  if (o.turbulent()) sa_boundary_conditions(g, f, L.t, o.sa);
}

void viscous_state(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                   const ViscousOptions& o) {
  viscous_cell_state(g, f, L.v, o.transport, L.t.nt);
}

void update_eddy_viscosity(const Geometry& g, const ViscousLevel& L, const ViscousOptions& o) {
  if (o.turbulent()) sa_eddy_viscosity(g, L.v, L.t, o.sa);
}

void add_physical_dissipation(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                              const ViscousOptions& o) {
  viscous_cell_state(g, f, L.v, o.transport, L.t.nt);
  viscous_node_values(g, L.v);
  add_viscous_fluxes(g, f, L.v, o.transport);
  viscous_wall_fluxes(g, f, L.v, o.transport);
}

void viscous_time_step(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                       const ViscousOptions& o, Real cfl) {
  viscous_local_time_step(g, f, L.v, o.transport, cfl, o.c_visc);
}

Real turbulence_step(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                     const ViscousOptions& o) {
  sa_residual(g, f, L.v, L.t, o.sa);
  const Real r = sa_residual_norm(g, L.t);
  sa_implicit_update(g, f, L.t, o.sa);
  return r;
}

void restrict_eddy_viscosity(const Geometry& fine, const ViscousLevel& lf, const Geometry& coarse,
                             const ViscousLevel& lc) {
  restrict_volume_weighted(fine, lf.v.mu_t, coarse, lc.v.mu_t, 1);
  fill_scalar_ghosts(coarse, lc.v.mu_t);
}

void set_wall_distance(const Geometry& g, const ViscousLevel& L, const Geometry* fine,
                       const ViscousLevel* lf) {
  if (fine && lf)
    restrict_volume_weighted(*fine, lf->t.dist, g, L.t.dist, 1);
  else
    wall_distance(g, L.t.dist);
  Kokkos::fence();
}

void restrict_intermittency(const Geometry& fine, const ViscousLevel& lf, const Geometry& coarse,
                            const ViscousLevel& lc) {
  restrict_volume_weighted(fine, lf.t.gamma, coarse, lc.t.gamma, 1);
  fill_scalar_ghosts(coarse, lc.t.gamma);
}

namespace {

// Cebeci's intermittency on the faces of one surface (ordered from the
// stagnation point), transition at body-frame x/c = xtr; 1 without xtr.
void surface_intermittency(const std::vector<int>& faces, const std::vector<double>& xi,
                           const std::vector<double>& ue, const std::vector<double>& x_c,
                           std::optional<double> xtr, const tr::FreeStream& fs,
                           std::vector<double>& gamma, std::ostringstream& os, const char* name) {
  if (faces.empty()) return;
  if (!xtr) {
    for (int f : faces) gamma[f] = 1.0;
    os << " " << name << " turbulent";
    return;
  }
  for (int f : faces) gamma[f] = 0.0;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    if (x_c[faces[k]] < *xtr) continue;
    double xi_tr = xi[k], ue_tr = ue[k];
    if (k > 0) {
      const double w = (*xtr - x_c[faces[k - 1]]) / (x_c[faces[k]] - x_c[faces[k - 1]]);
      xi_tr = xi[k - 1] + w * (xi[k] - xi[k - 1]);
      ue_tr = ue[k - 1] + w * (ue[k] - ue[k - 1]);
    }
    const double nu_tr =
        tr::kinematic_viscosity(tr::edge_state(ue_tr, fs, tr::ViscosityLaw::Sutherland), fs);
    const std::vector<double> g = tr::cebeci_intermittency(xi, ue, xi_tr, ue_tr, nu_tr);
    for (std::size_t m = 0; m < faces.size(); ++m) gamma[faces[m]] = g[m];
    os << " " << name << " x_tr/c " << *xtr << " (xi " << xi_tr << ", Re_xtr "
       << ue_tr * xi_tr / nu_tr << ")";
    return;
  }
  os << " " << name << " laminar (x_tr/c " << *xtr << " not reached)";
}

}  // namespace

std::string update_intermittency(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                                 const ViscousOptions& o, const BoundaryParams& bp, bool geometric,
                                 const Decomposition* d) {
  const WallFaceData wd =
      d ? gather_wall_faces(g, *d, wall_face_data(g, f, bp)) : wall_face_data(g, f, bp);
  tr::FreeStream fs;
  fs.mach = bp.far.fs.mach;
  fs.reynolds = o.reynolds;
  fs.gamma = bp.gas.gamma;
  fs.t_inf = o.t_inf;
  fs.p_inf = bp.far.fs.p;
  fs.rho_inf = bp.far.fs.rho;
  auto gh = Kokkos::create_mirror_view(L.t.gamma.view());
  Kokkos::deep_copy(gh, 1.0);
  // The blocks the wall data indexes: this rank's, or the undivided grid's
  // (then each rank keeps the cells of its pieces).
  auto block_ni = [&](int b) { return d ? d->global.blocks[b].ni : g.ext.ni_h(b); };
  auto block_nj = [&](int b) { return d ? d->global.blocks[b].nj : g.ext.nj_h(b); };
  auto set_cells = [&](int b, const std::vector<double>& cells) {
    const int ni = block_ni(b);
    auto at = [&](int j, int i) {
      return cells[static_cast<std::size_t>(i) + static_cast<std::size_t>(ni) * j];
    };
    if (!d) {
      for (int j = 0; j < block_nj(b); ++j)
        for (int i = 0; i < ni; ++i) gh(b, 0, j + NG, i + NG) *= at(j, i);
      return;
    }
    for (const auto& pc : d->part.pieces) {
      if (pc.rank != d->rank || pc.block != b) continue;
      for (int j = pc.j0; j < pc.j1; ++j)
        for (int i = pc.i0; i < pc.i1; ++i)
          gh(pc.local, 0, j - pc.j0 + NG, i - pc.i0 + NG) *= at(j, i);
    }
  };
  std::ostringstream os;
  const std::size_t n = wd.x.size();
  for (std::size_t k0 = 0; k0 < n;) {
    // One wall segment: consecutive faces of the same block and segment.
    std::size_t k1 = k0;
    while (k1 < n && wd.block[k1] == wd.block[k0] && wd.seg[k1] == wd.seg[k0]) ++k1;
    const int b = wd.block[k0];
    if (wd.side[k0] != static_cast<int>(mesh::Side::JMin))
      throw InputError("forced transition: wall segment " + std::to_string(wd.seg[k0]) +
                       " of block " + std::to_string(b) +
                       " is not on a JMin side (the intermittency maps wall faces to the grid "
                       "columns above a JMin wall)");
    tr::WallSurface ws;
    for (std::size_t k = k0; k < k1; ++k) {
      ws.x.push_back(wd.x[k]);
      ws.y.push_back(wd.y[k]);
      ws.p_w.push_back(wd.pw[k]);
    }
    ws.free_stream = fs;
    const int m = static_cast<int>(k1 - k0);
    std::vector<double> xi_all(m, 0.0), x_c(ws.x);
    std::vector<int> up, lo;
    std::vector<double> xi_up, xi_lo, ue_up, ue_lo;
    bool split_ok = false;
    if (!geometric) {
      try {
        const tr::SurfaceSplit sp = tr::split_surface(ws);
        x_c = sp.x_c;
        up = sp.upper.faces, xi_up = sp.upper.xi, ue_up = sp.upper.ue;
        lo = sp.lower.faces, xi_lo = sp.lower.xi, ue_lo = sp.lower.ue;
        split_ok = true;
      } catch (const InputError&) {
        split_ok = false;  // no stagnation point yet (e.g. the free-stream start)
      }
    }
    if (!split_ok) {
      // Leading edge = the face of smallest x; U_e = U_inf; arc length from it.
      const int le = static_cast<int>(std::min_element(ws.x.begin(), ws.x.end()) - ws.x.begin());
      double s = 0;
      for (int k = le; k < m; ++k) {
        if (k > le) s += std::hypot(ws.x[k] - ws.x[k - 1], ws.y[k] - ws.y[k - 1]);
        up.push_back(k), xi_up.push_back(s + 1e-12), ue_up.push_back(1.0);
      }
      s = 0;
      for (int k = le - 1; k >= 0; --k) {
        s += std::hypot(ws.x[k] - ws.x[k + 1], ws.y[k] - ws.y[k + 1]);
        lo.push_back(k), xi_lo.push_back(s), ue_lo.push_back(1.0);
      }
    }
    std::vector<double> gamma(m, 0.0);
    os << "segment " << wd.seg[k0] << (split_ok ? "" : " (split at the leading edge)") << ":";
    surface_intermittency(up, xi_up, ue_up, x_c, o.transition.xtr_upper, fs, gamma, os, "upper");
    surface_intermittency(lo, xi_lo, ue_lo, x_c, o.transition.xtr_lower, fs, gamma, os, "lower");
    // Faces at the stagnation point itself stay laminar (gamma 0 from the init above).
    set_cells(b, tr::column_intermittency(gamma, wd.t[k0], block_ni(b), block_nj(b)));
    os << ";";
    k0 = k1;
  }
  Kokkos::deep_copy(L.t.gamma.view(), gh);
  fill_scalar_ghosts(g, L.t.gamma);
  Kokkos::fence();
  return os.str();
}

WallForces wall_friction_forces(const Geometry& g, const FlowFields& f, const ViscousLevel& L,
                                const ViscousOptions& o, Real xref, Real yref) {
  viscous_cell_state(g, f, L.v, o.transport, L.t.nt);
  viscous_node_values(g, L.v);
  const WallShear ws = wall_shear(g, L.v, f, o.transport);
  WallForces out;
  if (g.halo) {
    // The serial sum, face after face in the undivided grid's order.
    const std::size_t n = ws.fx.size();
    Kokkos::View<Real* [3], Layout, MemSpace> terms("friction_terms", n);
    auto h = Kokkos::create_mirror_view(terms);
    for (std::size_t k = 0; k < n; ++k) {
      h(k, 0) = ws.fx[k];
      h(k, 1) = ws.fy[k];
      h(k, 2) = (ws.x[k] - xref) * ws.fy[k] - (ws.y[k] - yref) * ws.fx[k];
    }
    Kokkos::deep_copy(terms, h);
    Real tot[3];
    halo_ordered_wall_sum(g, terms, tot);
    out.fx = tot[0], out.fy = tot[1], out.mz = tot[2];
    return out;
  }
  for (std::size_t k = 0; k < ws.fx.size(); ++k) {
    out.fx += ws.fx[k];
    out.fy += ws.fy[k];
    out.mz += (ws.x[k] - xref) * ws.fy[k] - (ws.y[k] - yref) * ws.fx[k];
  }
  return out;
}

}  // namespace osprey::driver
