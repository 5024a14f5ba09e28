// Viscous outputs (see viscous_outputs.hpp): wall-face skin friction, y+ and
// boundary-layer integrals, flow.h5 cell fields and the SA restart.
#include "driver/viscous_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "driver/parallel_outputs.hpp"
#include "kernels/halo.hpp"
#include "kernels/parallel.hpp"
#include "transition/edge_state.hpp"

namespace osprey::driver {
namespace tr = osprey::transition;

ViscousSurface viscous_surface(FlowSolver& s) {
  ViscousSurface out;
  if (!s.viscous()) return out;
  s.update_viscous_auxiliary();
  const Geometry& g = s.geometry();
  const FlowFields& f = s.fields();
  const SolverOptions& o = s.options();
  WallFaceData wd = wall_face_data(g, f, o.bc);
  WallShear ws = wall_shear(g, s.viscous_level().v, f, o.viscous.transport);
  // The state and centroids along the wall-normal grid lines. Decomposed:
  // the faces, their shear and the fields of the undivided grid, gathered
  // (the lines cross the cuts), and the profiles integrated on rank 0.
  std::function<double(int, int, int, int)> W, XC;
  std::function<int(int)> block_ni, block_nj;
  Kokkos::View<Real****, Layout, HostSpace> wh, xh;
  std::vector<double> wg, xg;
  std::vector<size_t> off;
  if (const Decomposition* dc = s.decomposition()) {
    wd = gather_wall_faces(s, wd);
    std::vector<double> mine;
    for (std::size_t k = 0; k < ws.fx.size(); ++k)
      for (double v : {ws.fx[k], ws.fy[k], ws.rho[k], ws.mu[k], ws.h[k]}) mine.push_back(v);
    const std::vector<double> all = gather_wall_values(g, mine, 5);
    const std::size_t n = all.size() / 5;
    ws.fx.resize(n), ws.fy.resize(n), ws.rho.resize(n), ws.mu.resize(n), ws.h.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      ws.fx[k] = all[5 * k], ws.fy[k] = all[5 * k + 1], ws.rho[k] = all[5 * k + 2];
      ws.mu[k] = all[5 * k + 3], ws.h[k] = all[5 * k + 4];
    }
    wg = gather_field(s, f.w);
    xg = gather_field(s, g.xc);
    if (!par::root()) return out;
    size_t at = 0;
    for (const auto& b : dc->global.blocks) {
      off.push_back(at);
      at += static_cast<size_t>(b.ni) * b.nj;
    }
    block_ni = [dc](int b) { return dc->global.blocks[b].ni; };
    block_nj = [dc](int b) { return dc->global.blocks[b].nj; };
    W = [&, dc](int b, int v, int j, int i) {
      const auto& B = dc->global.blocks[b];
      return wg[4 * off[b] + (static_cast<size_t>(v) * B.nj + j) * B.ni + i];
    };
    XC = [&, dc](int b, int v, int j, int i) {
      const auto& B = dc->global.blocks[b];
      return xg[2 * off[b] + (static_cast<size_t>(v) * B.nj + j) * B.ni + i];
    };
  } else {
    wh = Kokkos::create_mirror_view_and_copy(HostSpace(), f.w.view());
    xh = Kokkos::create_mirror_view_and_copy(HostSpace(), g.xc.view());
    block_ni = [&g](int b) { return g.ext.ni_h(b); };
    block_nj = [&g](int b) { return g.ext.nj_h(b); };
    W = [&](int b, int v, int j, int i) { return wh(b, v, j + NG, i + NG); };
    XC = [&](int b, int v, int j, int i) { return xh(b, v, j + NG, i + NG); };
  }
  const FreeStream& fs = o.bc.far.fs;
  tr::FreeStream tfs;
  tfs.mach = fs.mach;
  tfs.reynolds = o.viscous.reynolds;
  tfs.gamma = o.gas.gamma;
  tfs.t_inf = o.viscous.t_inf;
  tfs.p_inf = fs.p;
  tfs.rho_inf = fs.rho;
  const double q_inf = fs.q();
  for (std::size_t k = 0; k < wd.x.size(); ++k) {
    const int b = wd.block[k], sd = wd.side[k], t = wd.t[k];
    const int ni = block_ni(b), nj = block_nj(b);
    const double len = std::hypot(wd.sx[k], wd.sy[k]);
    const double nx = -wd.sx[k] / len, ny = -wd.sy[k] / len;  // into the fluid
    double tx = -ny, ty = nx;
    // Isentropic edge state of the wall pressure (U_inf = M, rho_inf = 1).
    const double ur = tr::edge_speed_from_pressure(wd.pw[k], tfs);
    const double ue = std::max(ur, 1e-6) * fs.mach;
    const double rhoe = tr::edge_state(std::max(ur, 1e-6), tfs, tr::ViscosityLaw::Sutherland).rho;
    // Profile along the grid line from the wall.
    const int nl = is_i_side(sd) ? ni : nj;
    std::vector<double> eta, u, rho;
    for (int l = 0; l < nl; ++l) {
      int j, i;
      interior_cell(sd, t, l, ni, nj, j, i);
      const double r = W(b, 0, j, i);
      eta.push_back((XC(b, 0, j, i) - wd.x[k]) * nx + (XC(b, 1, j, i) - wd.y[k]) * ny);
      u.push_back((W(b, 1, j, i) * tx + W(b, 2, j, i) * ty) / r);
      rho.push_back(r);
    }
    int edge = -1;
    for (int l = 0; l < nl * 3 / 4 && edge < 0; ++l)
      if (std::fabs(u[l]) >= 0.99 * ue) edge = l;
    if (edge < 0) {
      edge = 0;
      for (int l = 1; l < std::max(nl / 2, 1); ++l)
        if (std::fabs(u[l]) > std::fabs(u[edge])) edge = l;
    }
    // Orientation: the outer flow runs along +t.
    if (u[edge] < 0) {
      tx = -tx, ty = -ty;
      for (double& x : u) x = -x;
    }
    double dstar = 0, theta = 0, e0 = 0, fd0 = 1, ft0 = 0;  // wall point: U = 0
    for (int l = 0; l <= edge; ++l) {
      const double m = rho[l] * u[l] / (rhoe * ue);
      const double fd = 1.0 - m, ft = m * (1.0 - u[l] / ue);
      dstar += 0.5 * (fd + fd0) * (eta[l] - e0);
      theta += 0.5 * (ft + ft0) * (eta[l] - e0);
      e0 = eta[l], fd0 = fd, ft0 = ft;
    }
    const double tau = (ws.fx[k] * tx + ws.fy[k] * ty) / len;
    out.cf.push_back(tau / q_inf);
    out.cf_edge.push_back(tau / (0.5 * rhoe * ue * ue));
    out.yplus.push_back(std::sqrt(std::fabs(tau) * ws.rho[k]) * ws.h[k] / ws.mu[k]);
    out.dstar.push_back(dstar);
    out.theta.push_back(theta);
    out.ue.push_back(ue / fs.mach);
  }
  return out;
}

std::vector<std::pair<std::string, std::vector<double>>> viscous_cell_fields(FlowSolver& s, int b) {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  if (!s.viscous()) return out;
  s.update_viscous_auxiliary();
  const Geometry& g = s.geometry();
  const ViscousLevel& L = s.viscous_level();
  const Real mu_inf = s.options().viscous.transport.mu_inf;
  const int ni = g.ext.ni_h(b), nj = g.ext.nj_h(b);
  const std::size_t n = static_cast<std::size_t>(ni) * nj;
  auto cells = [&](auto h, int v, double scale) {
    std::vector<double> x(n);
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        x[static_cast<std::size_t>(j) * ni + i] = h(b, v, j + NG, i + NG) * scale;
    return x;
  };
  auto mul = Kokkos::create_mirror_view_and_copy(HostSpace(), L.v.mu_l.view());
  std::vector<double> m(n);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i)
      m[static_cast<std::size_t>(j) * ni + i] = mul(b, j + NG, i + NG) / mu_inf;
  out.emplace_back("viscosity", m);
  if (!s.turbulent()) return out;
  auto mut = Kokkos::create_mirror_view_and_copy(HostSpace(), L.v.mu_t.view());
  auto q = Kokkos::create_mirror_view_and_copy(HostSpace(), L.v.q.view());
  auto nt = Kokkos::create_mirror_view_and_copy(HostSpace(), L.t.nt.view());
  auto d = Kokkos::create_mirror_view_and_copy(HostSpace(), L.t.dist.view());
  auto ga = Kokkos::create_mirror_view_and_copy(HostSpace(), L.t.gamma.view());
  out.emplace_back("eddy_viscosity", cells(mut, 0, 1.0 / mu_inf));
  out.emplace_back("nu_tilde", cells(q, 3, 1.0 / mu_inf));  // nu_inf = mu_inf (rho_inf = 1)
  out.emplace_back("rho_nutilde", cells(nt, 0, 1.0));
  out.emplace_back("wall_distance", cells(d, 0, 1.0));
  out.emplace_back("intermittency", cells(ga, 0, 1.0));
  return out;
}

void load_viscous_state(FlowSolver& s, const io::FileData& d) {
  if (!s.turbulent()) return;
  const Geometry& g = s.geometry();
  // Copies one scalar cell field of the file into `f` (component 0); false
  // when the file does not have it.
  auto load = [&](const char* field, const Field4& f) {
    if (s.decomposition()) {
      // The file holds the undivided grid: each rank takes its pieces' cells.
      std::vector<double> all;
      for (const io::BlockData& k : d.blocks) {
        bool found = false;
        for (auto& [name, vals] : k.cell_fields)
          if (name == field) all.insert(all.end(), vals.begin(), vals.end()), found = true;
        if (!found) return false;
      }
      scatter_field(s, f, all, std::string("field '") + field + "'");
      return true;
    }
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), f.view());
    bool any = false;
    for (int b = 0; b < g.ext.nb && b < static_cast<int>(d.blocks.size()); ++b) {
      const io::BlockData& k = d.blocks[b];
      for (auto& [name, vals] : k.cell_fields) {
        if (name != field) continue;
        for (int j = 0; j < k.nj; ++j)
          for (int i = 0; i < k.ni; ++i)
            h(b, 0, j + NG, i + NG) = vals[static_cast<std::size_t>(j) * k.ni + i];
        any = true;
      }
    }
    if (any) Kokkos::deep_copy(f.view(), h);
    return any;
  };
  load("rho_nutilde", s.viscous_level().t.nt);
  // The forced-transition intermittency was computed from the wall pressure of
  // an earlier cycle: restored as written, the restart continues the run
  // instead of starting again from the geometric estimate.
  const Field4 gamma = s.viscous_level().t.gamma;
  if (s.options().viscous.transition.active() && load("intermittency", gamma)) {
    fill_scalar_ghosts(g, gamma);  // as update_intermittency leaves them
    s.restrict_intermittency_levels();
  }
}

std::optional<double> skin_friction_at(FlowSolver& s, double x) {
  if (!s.viscous()) return std::nullopt;
  const ViscousSurface vs = viscous_surface(s);  // collective
  WallFaceData wd = wall_face_data(s.geometry(), s.fields(), s.options().bc);
  if (s.decomposition()) wd = gather_wall_faces(s, wd);
  if (vs.cf.size() != wd.x.size()) return std::nullopt;  // decomposed: rank 0 has the surface
  std::vector<std::pair<double, double>> pts;
  for (std::size_t k = 0; k < wd.x.size(); ++k)
    if (wd.block[k] == wd.block[0] && wd.seg[k] == wd.seg[0]) pts.emplace_back(wd.x[k], vs.cf[k]);
  std::sort(pts.begin(), pts.end());
  for (std::size_t k = 1; k < pts.size(); ++k)
    if (pts[k - 1].first <= x && x <= pts[k].first) {
      const double w = (x - pts[k - 1].first) / (pts[k].first - pts[k - 1].first);
      return pts[k - 1].second + w * (pts[k].second - pts[k - 1].second);
    }
  return std::nullopt;
}

}  // namespace osprey::driver
