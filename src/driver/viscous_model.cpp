// Viscous-model steps of the flow solver (see viscous_model.hpp) and the
// forced-transition intermittency (host side, transition library).
#include "driver/viscous_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "driver/parallel_outputs.hpp"
#include "kernels/halo.hpp"
#include "kernels/transfer.hpp"
#include "kernels/wall_distance.hpp"
#include "mesh/grid.hpp"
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
                              const ViscousOptions& o, bool state_current) {
  if (!state_current) viscous_cell_state(g, f, L.v, o.transport, L.t.nt);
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

void set_face_intermittency(const Geometry& g, const WallFaceData& wd, const ViscousLevel& L,
                            const Decomposition* d, const std::vector<double>& face_gamma,
                            const char* what) {
  // gamma of each wall column (global block, i); segments on the same block
  // multiply, as column_intermittency's products did.
  std::map<std::pair<int, int>, double> column;
  for (std::size_t k = 0; k < wd.x.size(); ++k) {
    if (wd.side[k] != static_cast<int>(mesh::Side::JMin))
      throw InputError(std::string(what) + ": wall segment " + std::to_string(wd.seg[k]) +
                       " of block " + std::to_string(wd.block[k]) +
                       " is not on a JMin side (the intermittency maps wall faces to the grid "
                       "columns above a JMin wall)");
    auto it = column.emplace(std::make_pair(wd.block[k], wd.t[k]), 1.0).first;
    it->second *= face_gamma[k];
  }
  // (block of the undivided grid, its first i) of each local block: the
  // identity on one rank. gamma_tr is constant along a column, so a piece cut
  // off the wall in j takes the value of its column's wall face all the same.
  std::vector<std::pair<int, int>> pieces;
  for (int b = 0; b < g.ext.nb; ++b) pieces.emplace_back(b, 0);
  if (d)
    for (const auto& pc : d->part.pieces)
      if (pc.rank == d->rank) pieces[static_cast<std::size_t>(pc.local)] = {pc.block, pc.i0};
  // Only the column values cross to the device (nb x ni_max doubles); the
  // field is written there (no copy of the whole field either way).
  Kokkos::View<Real**, Layout, MemSpace> col("gamma_columns", g.ext.nb, g.ext.ni_max);
  auto col_h = Kokkos::create_mirror_view(col);
  Kokkos::deep_copy(col_h, 1.0);
  for (int b = 0; b < g.ext.nb; ++b) {
    const auto [gb, i0] = pieces[static_cast<std::size_t>(b)];
    for (int i = 0; i < g.ext.ni_h(b); ++i) {
      const auto it = column.find({gb, i0 + i});
      if (it != column.end()) col_h(b, i) = it->second;
    }
  }
  Kokkos::deep_copy(col, col_h);
  Kokkos::deep_copy(L.t.gamma.view(), 1.0);
  const Field4 gamma = L.t.gamma;
  for_each_cell(
      "gamma_columns", g.ext, Region::Cells,
      KOKKOS_LAMBDA(int b, int j, int i) { gamma(b, 0, j, i) = col(b, i); });
  fill_scalar_ghosts(g, L.t.gamma);
  Kokkos::fence();
}

std::string update_intermittency(const Geometry& g, const WallFaceData& wd, const ViscousLevel& L,
                                 const ViscousOptions& o, const BoundaryParams& bp,
                                 const Decomposition* d, std::optional<double> xtr_upper,
                                 std::optional<double> xtr_lower, const tr::BodyFrame& frame,
                                 bool geometric) {
  tr::FreeStream fs;
  fs.mach = bp.far.fs.mach;
  fs.reynolds = o.reynolds;
  fs.gamma = bp.gas.gamma;
  fs.t_inf = o.t_inf;
  fs.p_inf = bp.far.fs.p;
  fs.rho_inf = bp.far.fs.rho;
  std::ostringstream os;
  const std::size_t n = wd.x.size();
  std::vector<double> face_gamma(n, 1.0);
  for (std::size_t k0 = 0; k0 < n;) {
    // One wall segment: consecutive faces of the same block and segment.
    std::size_t k1 = k0;
    while (k1 < n && wd.block[k1] == wd.block[k0] && wd.seg[k1] == wd.seg[k0]) ++k1;
    if (wd.side[k0] != static_cast<int>(mesh::Side::JMin))
      throw InputError("forced transition: wall segment " + std::to_string(wd.seg[k0]) +
                       " of block " + std::to_string(wd.block[k0]) +
                       " is not on a JMin side (the intermittency maps wall faces to the grid "
                       "columns above a JMin wall)");
    tr::WallSurface ws;
    for (std::size_t k = k0; k < k1; ++k) {
      ws.x.push_back(wd.x[k]);
      ws.y.push_back(wd.y[k]);
      ws.p_w.push_back(wd.pw[k]);
    }
    ws.free_stream = fs;
    ws.frame = frame;
    const int m = static_cast<int>(k1 - k0);
    std::vector<double> x_c(ws.x.size());
    for (std::size_t k = 0; k < x_c.size(); ++k) x_c[k] = tr::body_x_c(frame, ws.x[k], ws.y[k]);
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
      // Leading edge = the face of smallest body-frame x/c; U_e = U_inf; arc length from it.
      const int le = static_cast<int>(std::min_element(x_c.begin(), x_c.end()) - x_c.begin());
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
    surface_intermittency(up, xi_up, ue_up, x_c, xtr_upper, fs, gamma, os, "upper");
    surface_intermittency(lo, xi_lo, ue_lo, x_c, xtr_lower, fs, gamma, os, "lower");
    // Faces at the stagnation point itself stay laminar (gamma 0 from the init above).
    for (int k = 0; k < m; ++k) face_gamma[k0 + static_cast<std::size_t>(k)] = gamma[k];
    os << ";";
    k0 = k1;
  }
  set_face_intermittency(g, wd, L, d, face_gamma, "forced transition");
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
