#include "driver/run_outputs.hpp"

#include <signal.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/environment.hpp"
#include "driver/free_transition.hpp"
#include "driver/parallel_outputs.hpp"
#include "driver/viscous_outputs.hpp"
#include "kernels/halo.hpp"
#include "kernels/parallel.hpp"

namespace osprey::driver {

io::FileData flow_file_data(FlowSolver& s, bool with_nodes) {
  s.update_auxiliary();
  const Geometry& g = s.geometry();
  auto w = Kokkos::create_mirror_view_and_copy(HostSpace(), s.fields().w.view());
  io::FileData d;
  const Gas gas = s.options().gas;
  const FreeStream fs = s.options().bc.far.fs;
  Kokkos::View<Real****, Layout, HostSpace> xn;
  if (with_nodes) xn = Kokkos::create_mirror_view_and_copy(HostSpace(), g.xn.view());
  for (int b = 0; b < g.ext.nb; ++b) {
    io::BlockData k;
    k.name = b < static_cast<int>(g.block_names.size()) ? g.block_names[b] : "";
    k.ni = g.ext.ni_h(b);
    k.nj = g.ext.nj_h(b);
    const size_t n = static_cast<size_t>(k.ni) * k.nj;
    std::vector<double> rho(n), u(n), v(n), p(n), mach(n), cp(n), c0(n), c1(n), c2(n), c3(n);
    for (int j = 0; j < k.nj; ++j)
      for (int i = 0; i < k.ni; ++i) {
        const size_t idx = static_cast<size_t>(j) * k.ni + i;
        const Cons c{w(b, 0, j + NG, i + NG), w(b, 1, j + NG, i + NG), w(b, 2, j + NG, i + NG),
                     w(b, 3, j + NG, i + NG)};
        const Prim q = gas.prim(c);
        rho[idx] = q.rho;
        u[idx] = q.u;
        v[idx] = q.v;
        p[idx] = q.p;
        mach[idx] = std::sqrt((q.u * q.u + q.v * q.v) / (gas.gamma * q.p / q.rho));
        cp[idx] = (q.p - fs.p) / fs.q();
        c0[idx] = c.r, c1[idx] = c.ru, c2[idx] = c.rv, c3[idx] = c.rE;
      }
    k.cell_fields = {{"density", rho}, {"velocity_x", u}, {"velocity_y", v}, {"pressure", p},
                     {"mach", mach},   {"cp", cp},        {"rho", c0},       {"rhou", c1},
                     {"rhov", c2},     {"rhoE", c3}};
    // Viscous runs: viscosity, eddy viscosity, nu~ and the SA restart variable.
    for (auto& fv : viscous_cell_fields(s, b)) k.cell_fields.push_back(std::move(fv));
    if (with_nodes) {
      k.x.resize(static_cast<size_t>(k.ni + 1) * (k.nj + 1));
      k.y.resize(k.x.size());
      for (int j = 0; j <= k.nj; ++j)
        for (int i = 0; i <= k.ni; ++i) {
          k.x[static_cast<size_t>(j) * (k.ni + 1) + i] = xn(b, 0, j + NG, i + NG);
          k.y[static_cast<size_t>(j) * (k.ni + 1) + i] = xn(b, 1, j + NG, i + NG);
        }
    }
    d.blocks.push_back(std::move(k));
  }
  d.attributes["mach"] = fs.mach;
  d.attributes["alpha_deg"] = fs.alpha * 180.0 / M_PI;
  d.attributes["gamma"] = gas.gamma;
  return d;
}

void load_state(FlowSolver& s, const std::string& file) {
  load_state(s, read_field_file(file), file);
}

void load_state(FlowSolver& s, const io::FileData& d, const std::string& file) {
  if (s.decomposition()) {  // pieces of the whole grid
    load_state_decomposed(s, d, file);
    load_viscous_state(s, d);
    return;
  }
  const Geometry& g = s.geometry();
  if (static_cast<int>(d.blocks.size()) != g.ext.nb)
    throw InputError(file + ": " + std::to_string(d.blocks.size()) + " blocks, the grid has " +
                     std::to_string(g.ext.nb));
  auto w = Kokkos::create_mirror_view_and_copy(HostSpace(), s.fields().w.view());
  for (int b = 0; b < g.ext.nb; ++b) {
    const io::BlockData& k = d.blocks[b];
    if (k.ni != g.ext.ni_h(b) || k.nj != g.ext.nj_h(b))
      throw InputError(file + ": block " + std::to_string(b) + " has " + std::to_string(k.ni) +
                       " x " + std::to_string(k.nj) + " cells, the grid " +
                       std::to_string(g.ext.ni_h(b)) + " x " + std::to_string(g.ext.nj_h(b)));
    const char* names[4] = {"rho", "rhou", "rhov", "rhoE"};
    for (int v = 0; v < NVAR; ++v) {
      const std::vector<double>* f = nullptr;
      for (auto& [n, vals] : k.cell_fields)
        if (n == names[v]) f = &vals;
      if (!f)
        throw InputError(file + ": block " + std::to_string(b) + " has no field '" + names[v] +
                         "'");
      for (int j = 0; j < k.nj; ++j)
        for (int i = 0; i < k.ni; ++i)
          w(b, v, j + NG, i + NG) = (*f)[static_cast<size_t>(j) * k.ni + i];
    }
  }
  Kokkos::deep_copy(s.fields().w.view(), w);
  load_viscous_state(s, d);
}

void write_steady_checkpoint(FlowSolver& s, const std::string& path, long iteration,
                             double residual_reference, const std::string& history) {
  io::FileData d = flow_file_data(s, false);
  if (!history.empty()) d.texts["history_csv"] = history;
  d.attributes["iteration"] = static_cast<double>(iteration);
  d.attributes["residual_reference"] = residual_reference;
  // The solver's own count includes the full-multigrid start's coarse cycles.
  d.attributes["solver_cycles"] = static_cast<double>(s.iterations());
  d.attributes["work_units"] = s.work_units();
  if (const FreeTransition* ft = s.free_transition()) {
    // The coupling state (exact) and its record: a restart continues the
    // x_tr relaxation where it stopped; gamma_tr is the intermittency field.
    d.texts["transition_state"] = ft->state_text();
    d.texts["transition_csv"] = ft->csv();
  }
  write_flow_file(s, path, d, false);
}

SteadyRestart restart_steady(FlowSolver& s, const std::string& file) {
  SteadyRestart r;
  const io::FileData d = read_field_file(file, &r.verified);
  load_state(s, d, file);
  if (d.texts.count("history_csv")) r.history = d.texts.at("history_csv");
  if (d.attributes.count("iteration"))
    r.iteration = static_cast<long>(d.attributes.at("iteration"));
  if (d.attributes.count("residual_reference"))
    r.residual_reference = d.attributes.at("residual_reference");
  // The cycle count times the forced-transition updates and the LU-SGS CFL
  // ramp; the circulation is the one set after the checkpointed cycle.
  s.set_iterations(d.attributes.count("solver_cycles")
                       ? static_cast<long>(d.attributes.at("solver_cycles"))
                       : r.iteration);
  if (d.attributes.count("work_units")) s.set_work_units(d.attributes.at("work_units"));
  if (FreeTransition* ft = s.free_transition()) {
    if (d.texts.count("transition_state") && d.texts.count("transition_csv")) {
      ft->restore(d.texts.at("transition_state"), d.texts.at("transition_csv"), file);
    } else {
      // A checkpoint of a fully turbulent or forced run: its flow is the
      // start, x_tr starts at transition.xtr_initial as in a fresh run.
      s.update_transition(true);
      r.note = file +
               " holds no free-transition state (a run without transition.mode = "
               "\"free\" wrote it): x_tr starts at transition.xtr_initial";
    }
  }
  if (s.options().bc.far.vortex) s.set_circulation_from_lift(s.coefficients().cl);
  return r;
}

void write_surface_csv(FlowSolver& s, const std::string& path) {
  s.update_auxiliary();
  WallFaceData wd = wall_face_data(s.geometry(), s.fields(), s.options().bc);
  // Decomposed: every rank's faces, in the serial order; rank 0 writes.
  if (s.decomposition()) wd = gather_wall_faces(s, wd);
  // Free transition: the IBL of the final flow at the applied x_tr (no update).
  std::vector<transition::FaceResult> ibl_faces;
  if (const FreeTransition* ft = s.free_transition()) {
    const transition::CouplingUpdate u = ft->probe(wd, s.body_frame());
    if (u.ok && u.result.faces.size() == wd.x.size()) ibl_faces = u.result.faces;
  }
  // Viscous runs add skin friction, y+ and the boundary-layer integrals
  // (collective; on rank 0 when decomposed).
  const ViscousSurface vs = viscous_surface(s);
  // Rank 0 writes; a failure reaches every rank (no rank waits for it later).
  par::root_only([&] {
    const FreeStream fs = s.options().bc.far.fs;
    std::ostringstream os;
    os.precision(10);
    const bool visc = !vs.cf.empty();
    const bool ibl = !ibl_faces.empty();
    os << "block,segment,index,x,y,s,cp" << (visc ? ",cf,cf_edge,yplus,dstar,theta,ue" : "")
       << (ibl ? ",x_c,ibl_n,ibl_h,ibl_theta,ibl_dstar,ibl_cf,gamma_tr,ibl_upper" : "") << "\n";
    double arc = 0;
    for (size_t k = 0; k < wd.x.size(); ++k) {
      const bool same = k > 0 && wd.block[k] == wd.block[k - 1] && wd.seg[k] == wd.seg[k - 1];
      const double len = std::hypot(wd.sx[k], wd.sy[k]);
      arc = same ? arc + 0.5 * len : 0.5 * len;
      os << wd.block[k] << "," << wd.seg[k] << "," << wd.t[k] << "," << wd.x[k] << "," << wd.y[k]
         << "," << arc << "," << (wd.pw[k] - fs.p) / fs.q();
      if (visc)
        os << "," << vs.cf[k] << "," << vs.cf_edge[k] << "," << vs.yplus[k] << "," << vs.dstar[k]
           << "," << vs.theta[k] << "," << vs.ue[k];
      if (ibl) {
        const transition::FaceResult& f = ibl_faces[k];
        os << "," << f.x_c << "," << f.n << "," << f.h << "," << f.theta << "," << f.dstar << ","
           << f.cf_inf << "," << f.gamma << "," << (f.side == transition::Side::Upper ? 1 : 0);
      }
      os << "\n";
      arc += 0.5 * len;
    }
    write_file_atomic(path, os.str());
  });
}

void write_diverged_state(FlowSolver& s, const std::string& h5path, const StateFault& f) {
  io::FileData d = flow_file_data(s, true);
  const Decomposition* dc = s.decomposition();
  for (size_t b = 0; b < d.blocks.size(); ++b) {
    io::BlockData& k = d.blocks[b];
    int gb = static_cast<int>(b), i0 = 0, j0 = 0;  // where the local block lies
    if (dc)
      for (const auto& pc : dc->part.pieces)
        if (pc.rank == dc->rank && pc.local == static_cast<int>(b))
          gb = pc.block, i0 = pc.i0, j0 = pc.j0;
    std::vector<double> mark(static_cast<size_t>(k.ni) * k.nj, 0.0);
    if (f.found && gb == f.block)
      for (int j = 0; j < k.nj; ++j)
        for (int i = 0; i < k.ni; ++i)
          if (i + i0 >= f.i0 && i + i0 < f.i1 && j + j0 >= f.j0 && j + j0 < f.j1)
            mark[static_cast<size_t>(j) * k.ni + i] = 1.0;
    k.cell_fields.emplace_back("diverged", std::move(mark));
  }
  write_flow_file(s, h5path, d, true);
}

void remove_stale_temporaries(const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 >= name.size()) continue;
    const std::string pid = name.substr(at + 5);
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

void refuse_overwriting_inputs(const std::string& out, const std::vector<std::string>& outputs,
                               const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  for (const std::string& name : outputs) {
    const fs::path target = fs::path(out) / name;
    std::error_code ec;
    if (!fs::exists(target, ec)) continue;
    for (const std::string& in : inputs) {
      if (in.empty() || !fs::equivalent(target, in, ec)) continue;
      throw InputError("-o " + out + ": the run writes " + target.string() +
                       ", which is its input " + in +
                       "; choose another output folder (osprey never overwrites its inputs)");
    }
  }
}

}  // namespace osprey::driver
