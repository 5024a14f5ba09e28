#include "driver/unsteady_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/free_transition.hpp"
#include "driver/parallel_outputs.hpp"
#include "io/record_file.hpp"
#include "kernels/parallel.hpp"
#include "structure/state_io.hpp"

namespace osprey::driver {
namespace st = osprey::structure;

namespace {

Field4 like(const Field4& v, const std::string& label) {
  return Field4(label, {v.begin(0), v.end(0) - 1}, {v.begin(1), v.end(1) - 1},
                {v.begin(2), v.end(2) - 1}, {v.begin(3), v.end(3) - 1});
}

RigidMotion to_kernel(const st::RigidGridMotion& m) {
  RigidMotion k;
  k.px = m.pivot_x;
  k.py = m.pivot_y;
  k.theta = m.theta;
  k.theta_dot = m.theta_dot;
  k.dx = m.dx;
  k.dy = m.dy;
  k.vx = m.vx;
  k.vy = m.vy;
  return k;
}

std::string hexf(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

}  // namespace

// --- DualTimeFlow -----------------------------------------------------------

DualTimeFlow::DualTimeFlow(FlowSolver& s, double pivot_x, double pivot_y) : s_(s) {
  for (int l = 0; l < s.levels(); ++l) {
    const Geometry* finer = l > 0 ? &s.geometry(l - 1) : nullptr;
    const ReferenceGeometry* fref = l > 0 ? &ref_[l - 1] : nullptr;
    ref_.push_back(capture_reference(s.geometry(l), pivot_x, pivot_y, finer, fref));
    if (s.viscous()) xv_ref_.push_back(copy_points(s.viscous_level(l).v.xv));
  }
  wn_ = like(s.fields(0).w, "w_n");
  wnm1_ = like(s.fields(0).w, "w_nm1");
  if (s.turbulent()) {
    san_ = like(s.viscous_level(0).t.nt, "sa_n");
    sanm1_ = like(s.viscous_level(0).t.nt, "sa_nm1");
  }
  motion_.pivot_x = pivot_x;
  motion_.pivot_y = pivot_y;
}

void DualTimeFlow::move(const st::RigidGridMotion& m) {
  motion_ = m;
  for (int l = 0; l < s_.levels(); ++l) {
    apply_rigid_motion(s_.geometry(l), s_.fields(l), ref_[l], to_kernel(m));
    if (s_.viscous()) move_points(s_.viscous_level(l).v.xv, xv_ref_[l], ref_[l], to_kernel(m));
  }
}

void DualTimeFlow::reset_history() {
  Kokkos::deep_copy(wn_.view(), s_.fields(0).w.view());
  Kokkos::deep_copy(wnm1_.view(), s_.fields(0).w.view());
  if (s_.turbulent()) {
    Kokkos::deep_copy(san_.view(), s_.viscous_level(0).t.nt.view());
    Kokkos::deep_copy(sanm1_.view(), s_.viscous_level(0).t.nt.view());
  }
}

void DualTimeFlow::begin_step(double dt, bool bdf2) {
  const Real tc = bdf2 ? 1.5 / dt : 1.0 / dt;
  for (int l = 0; l < s_.levels(); ++l) s_.fields(l).time_coef = tc;
  // Coarse levels keep tsrc = 0: the source reaches them through the FAS forcing.
  bdf_source(s_.geometry(0), s_.fields(0).tsrc, wn_, wnm1_, dt, bdf2);
  // SA is solved on the finest level only (viscous_model.hpp): its source lives
  // there, with the same weights, and time_coef of that level (set above).
  if (s_.turbulent())
    bdf_source(s_.geometry(0), s_.viscous_level(0).t.tsrc, san_, sanm1_, dt, bdf2, 1);
  Kokkos::fence();
}

void DualTimeFlow::move_cases(const std::vector<st::RigidGridMotion>& motions) {
  const int nbc = s_.blocks_per_case();
  std::vector<RigidMotion> per_block;
  for (const st::RigidGridMotion& m : motions)
    for (int b = 0; b < nbc; ++b) per_block.push_back(to_kernel(m));
  for (int l = 0; l < s_.levels(); ++l)
    apply_rigid_motions(s_.geometry(l), s_.fields(l), ref_[l], per_block);
}

void DualTimeFlow::begin_step_cases(const std::vector<double>& dt, bool bdf2) {
  const int nbc = s_.blocks_per_case();
  std::vector<Real> dt_b;
  for (double d : dt)
    for (int b = 0; b < nbc; ++b) dt_b.push_back(d);
  // The weights of begin_step, per block; time_coef (their maximum) selects
  // the unsteady kernels, which read time_coef_b.
  auto h = Kokkos::create_mirror_view(s_.fields(0).time_coef_b);
  Real tmax = 0.0;
  for (std::size_t b = 0; b < dt_b.size(); ++b) {
    h(b) = bdf2 ? 1.5 / dt_b[b] : 1.0 / dt_b[b];
    tmax = std::max(tmax, h(b));
  }
  for (int l = 0; l < s_.levels(); ++l) {
    Kokkos::deep_copy(s_.fields(l).time_coef_b, h);
    s_.fields(l).time_coef = tmax;
  }
  bdf_source(s_.geometry(0), s_.fields(0).tsrc, wn_, wnm1_, dt_b, bdf2);
  Kokkos::fence();
}

void DualTimeFlow::end_step() {
  Kokkos::deep_copy(wnm1_.view(), wn_.view());
  Kokkos::deep_copy(wn_.view(), s_.fields(0).w.view());
  if (s_.turbulent()) {
    Kokkos::deep_copy(sanm1_.view(), san_.view());
    Kokkos::deep_copy(san_.view(), s_.viscous_level(0).t.nt.view());
  }
}

void DualTimeFlow::restore_step_start() {
  Kokkos::deep_copy(s_.fields(0).w.view(), wn_.view());
  if (s_.turbulent()) Kokkos::deep_copy(s_.viscous_level(0).t.nt.view(), san_.view());
}

void DualTimeFlow::stop() {
  for (int l = 0; l < s_.levels(); ++l) {
    s_.fields(l).time_coef = 0.0;
    if (s_.fields(l).time_coef_b.extent(0) > 0) Kokkos::deep_copy(s_.fields(l).time_coef_b, 0.0);
  }
}

RunTiming unsteady_timing(const st::TypicalSection& section, const st::MotionSpec& motion,
                          const UnsteadySettings& u) {
  RunTiming t;
  const double vf = section.params().vf;
  switch (motion.kind) {
    case st::MotionKind::Sinusoidal:
      t.omega_ref = motion.sinusoid.reduced_frequency * section.ustar(vf);
      break;
    case st::MotionKind::Release:
      t.omega_ref = motion.release.frequency > 0
                        ? motion.release.frequency
                        : section.omega()(std::clamp(motion.release.mode, 1, 2) - 1);
      break;
    case st::MotionKind::Free:
      t.omega_ref = section.omega()(0);
      break;
    case st::MotionKind::Excitation:
      // The highest excited reduced frequency: steps_per_period resolves it.
      t.omega_ref = motion.excitation.k_max * section.ustar(vf);
      break;
  }
  const double period = 2.0 * M_PI / t.omega_ref;
  t.dtau = u.dtau > 0 ? u.dtau : period / u.steps_per_period;
  t.total_steps = static_cast<long>(std::ceil(u.periods * period / t.dtau - 1e-9));
  if (motion.kind == st::MotionKind::Excitation)  // the record's length, not unsteady.periods
    t.total_steps = static_cast<long>(
        std::ceil(motion.excitation.length / (section.ustar(vf) * t.dtau) - 1e-9));
  t.lco_interval = std::max(1L, std::lround(0.5 * period / t.dtau));
  return t;
}

// --- UnsteadyRun ------------------------------------------------------------

UnsteadyRun::UnsteadyRun(FlowSolver& s, const st::TypicalSection& section,
                         const st::MotionSpec& motion, st::StartMethod start,
                         const UnsteadySettings& u)
    : s_(s),
      section_(section),
      motion_spec_(motion),
      u_(u),
      geo_{s.options().chord, u.x_le, u.y_le, section.params().a},
      units_{s.options().bc.far.fs.mach, section.params().vf, section.params().mu},
      flow_(s, geo_.x_ea(), geo_.y_ea()) {
  const RunTiming t = unsteady_timing(section, motion, u);
  omega_ref_ = t.omega_ref;
  dtau_ = t.dtau;
  total_steps_ = t.total_steps;
  lco_interval_ = t.lco_interval;
  const double vf = section.params().vf;
  dt_flow_ = units_.tflow_from_tau(dtau_);
  model_ = st::make_structural_model(section, vf, motion, dtau_, start);
  sa_column_ = s.turbulent();
  xtr_columns_ = s.free_transition() != nullptr;
  steps_csv_ = std::string("step,tau,t_flow,cycles,drop,") + (sa_column_ ? "drop_sa," : "") +
               "res_rho,converged,h_over_b,alpha_deg,cl,cm_ea,cd" +
               (xtr_columns_ ? ",xtr_upper,xtr_lower" : "") + "\n";
}

void UnsteadyRun::set_frame(const st::RigidGridMotion& m) {
  transition::BodyFrame f;
  const auto le = m.position(geo_.x_le, geo_.y_le);
  f.x_le = le[0];
  f.y_le = le[1];
  f.chord = geo_.chord;
  f.angle = m.theta;
  s_.set_body_frame(f);
}

void UnsteadyRun::update_transition() {
  const FreeTransition* ft = s_.free_transition();
  if (!ft) return;
  set_frame(flow_.motion());
  s_.update_free_transition(s_.options().viscous.transition.unsteady_relaxation, step_,
                            model_->tau());
  xtr_upper_.push_back(ft->xtr_upper());
  xtr_lower_.push_back(ft->xtr_lower());
}

std::string UnsteadyRun::response_csv() const {
  const std::string base = st::response_csv_text(response_);
  if (!s_.free_transition()) return base;
  // One more pair of columns on every line (the series and x_tr have one
  // sample per step, the steady start included).
  std::string out;
  out.reserve(base.size() + response_.size() * 40);
  std::size_t at = 0, row = 0;
  char buf[64];
  while (at < base.size()) {
    const std::size_t end = base.find('\n', at);
    out.append(base, at, end - at);
    if (row == 0) {
      out += ",xtr_upper,xtr_lower";
    } else {
      const std::size_t k = row - 1;
      const double u = k < xtr_upper_.size() ? xtr_upper_[k] : std::nan("");
      const double l = k < xtr_lower_.size() ? xtr_lower_[k] : std::nan("");
      std::snprintf(buf, sizeof buf, ",%.12g,%.12g", u, l);
      out += buf;
    }
    out += '\n';
    at = end + 1;
    ++row;
  }
  return out;
}

std::string UnsteadyRun::progress() const {
  return "step " + std::to_string(step_) + " / " + std::to_string(total_steps_) + ", " +
         std::to_string(total_cycles_) + " inner cycles, " + std::to_string(unconverged_) +
         " steps unconverged" +
         (retried_steps_ > 0 ? ", " + std::to_string(retried_steps_) + " redone at a smaller CFL"
                             : std::string());
}

std::string UnsteadyRun::retry_note(const StepReport& r) const {
  if (r.retries == 0) return "";
  char f[32];
  std::snprintf(f, sizeof f, "%g", std::pow(0.25, r.retries));
  return "real step " + std::to_string(r.step) + " redone at " + f + " of the CFL number (" +
         std::to_string(r.retries) + " tr" + (r.retries > 1 ? "ies" : "y") +
         " broke; the last: " + last_retry_ + ")";
}

double UnsteadyRun::free_from() const {
  return st::free_response_start(section_, motion_spec_);
}

st::RigidGridMotion UnsteadyRun::rigid(const st::SectionMotion& m) const {
  return st::rigid_grid_motion(m, geo_, units_);
}

st::AeroLoads UnsteadyRun::current_loads() {
  // Moments about the current (translated) elastic axis.
  const st::RigidGridMotion& g = flow_.motion();
  s_.options().xref = g.pivot_x + g.dx;
  s_.options().yref = g.pivot_y + g.dy;
  const Coefficients c = s_.coefficients();
  return {c.cl, c.cm, c.cd};
}

SteadyResult UnsteadyRun::start(long max_iterations, double target_drop) {
  st::SectionMotion m0 = model_->motion();
  st::RigidGridMotion g = rigid(m0);
  g.theta_dot = g.vx = g.vy = 0.0;  // the steady state is at rest in the initial position
  flow_.move(g);
  flow_.stop();
  set_frame(g);
  // Free transition: steady updates during the start, one per real step after it.
  s_.set_transition_on_cycles(true);
  SteadyResult r = converge(s_, max_iterations, target_drop, true);
  s_.set_transition_on_cycles(false);
  flow_.reset_history();
  loads_ = current_loads();
  response_.clear();
  response_.append(m0, loads_);
  xtr_upper_.clear();
  xtr_lower_.clear();
  if (const FreeTransition* ft = s_.free_transition()) {
    xtr_upper_.push_back(ft->xtr_upper());
    xtr_lower_.push_back(ft->xtr_lower());
  }
  step_ = 0;
  return r;
}

// A try that breaks leaves nothing behind: the structure's accepted state,
// W^n and rho nu~^n (what the step started from: end_step and reset_history
// leave W = W^n) and the cycle count are put back, and the redo at a smaller
// pseudo step is the step a run at that CFL number would take. Nothing of the
// back-off outlives the step, so checkpoints and restarts are unaffected.
StepReport UnsteadyRun::step() {
  const std::string accepted = u_.cfl_retries > 0 ? model_->checkpoint() : std::string();
  const long cycles = s_.iterations();
  for (int retry = 0;; ++retry) {
    s_.set_cfl_scale(std::pow(0.25, retry));
    try {
      StepReport r = advance(retry < u_.cfl_retries);
      r.retries = retry;
      if (retry > 0) ++retried_steps_;
      s_.set_cfl_scale(1.0);
      return r;
    } catch (const DivergenceError& e) {
      if (retry >= u_.cfl_retries) {
        s_.set_cfl_scale(1.0);
        if (retry == 0) throw;
        char f[32];
        std::snprintf(f, sizeof f, "%g", std::pow(0.25, retry));
        throw DivergenceError(std::string(e.what()) + " (the step's try " +
                              std::to_string(retry + 1) + ", at " + f + " of the CFL number)");
      }
      last_retry_ = e.what();
      model_->restore(accepted);
      flow_.restore_step_start();
      s_.set_iterations(cycles);
    }
  }
}

StepReport UnsteadyRun::advance(bool may_retry) {
  StepReport r;
  r.step = step_ + 1;
  st::SectionMotion m = model_->begin_step();
  const bool bdf2 = step_ > 0 || u_.first_step_bdf2;
  flow_.begin_step(dt_flow_, bdf2);
  flow_.move(rigid(m));
  set_frame(rigid(m));  // x/c of the transition locations in the moved body frame
  const bool coupled = model_->responds_to_loads();
  // With RANS-SA the inner stop also needs the SA residual: a step stopped on
  // the mean flow alone would leave nu~ (and so mu_T) lagging the motion.
  const bool sa = s_.turbulent();
  double r0 = 0, s0 = 0;
  for (int k = 1; k <= u_.inner_max; ++k) {
    const ResidualNorms n = s_.iterate();
    r.cycles = k;
    // Every cycle: on multigrid one broken cell spreads over the grid within a cycle or two.
    const StateFault bad = s_.check_state();
    if (bad.found || !std::isfinite(n.rms[0])) {
      fault_ = s_.diagnose_cycle();
      throw DivergenceError("real step " + std::to_string(r.step) + ", cycle " + std::to_string(k) +
                            ": " +
                            (fault_.found ? fault_.describe() : "the residual is not finite"));
    }
    if (k == 1) r0 = n.rms[0];
    r.residual = n.rms[0];
    r.drop = r0 > 0 && n.rms[0] > 0 ? std::log10(r0 / n.rms[0]) : 0.0;
    if (sa) {
      const double rs = s_.turbulence_residual();
      if (k == 1) s0 = rs;
      r.drop_sa = s0 > 0 && rs > 0 ? std::log10(s0 / rs) : 0.0;
    }
    if (coupled && k % u_.structure_interval == 0) {
      m = model_->update(current_loads());
      flow_.move(rigid(m));
      set_frame(rigid(m));
    }
    if (k >= u_.inner_min && r.drop >= u_.inner_drop && (!sa || r.drop_sa >= u_.inner_drop)) {
      r.converged = true;
      break;
    }
  }
  // Inner iterations that end above where they began diverge, finite or not,
  // and such a step taken hands the next one a state it breaks on
  // (docs/viscous_flutter.md). The bounds from some 10^4 steps of the viscous
  // flutter runs at CFL 50 and 1000: no healthy step ended with the density
  // residual less than 0.08 orders below its first cycle's, nor the SA
  // residual more than 0.73 orders above. The last try is taken.
  if (may_retry && !r.converged && (r.drop < 0.0 || (sa && r.drop_sa < -1.0))) {
    const bool mean = r.drop < 0.0;
    char d[32];
    std::snprintf(d, sizeof d, "%.3g", mean ? -r.drop : -r.drop_sa);
    throw DivergenceError("real step " + std::to_string(r.step) +
                          ": the inner iterations diverge (the " + (mean ? "density" : "SA") +
                          " residual " + d + " orders above the step's first cycle after " +
                          std::to_string(r.cycles) + " cycles)");
  }
  loads_ = current_loads();
  model_->update(loads_);
  model_->accept();
  flow_.end_step();
  ++step_;
  total_cycles_ += r.cycles;
  if (!r.converged) ++unconverged_;
  if (s_.options().bc.far.vortex)  // far-field circulation follows the lift, once per step
    s_.set_circulation_from_lift(loads_.cl);
  r.tau = model_->tau();
  response_.append(model_->motion(), loads_);
  update_transition();
  record(r);
  check_limit_cycle();
  return r;
}

void UnsteadyRun::check_limit_cycle() {
  if (!u_.stop_at_lco || !model_->responds_to_loads() || step_ % lco_interval_ != 0) return;
  lco_reached_ = st::limit_cycle_reached(response_, analysis_options());
}

std::string steps_csv_line(const StepReport& r, const st::FlowUnits& units,
                           const st::SectionMotion& m, const st::AeroLoads& loads,
                           const double* drop_sa) {
  std::ostringstream o;
  o.precision(10);
  o << r.step << "," << r.tau << "," << units.tflow_from_tau(r.tau) << "," << r.cycles << ","
    << r.drop << ",";
  if (drop_sa) o << *drop_sa << ",";
  o << r.residual << "," << (r.converged ? 1 : 0) << "," << m.h_over_b << ","
    << m.alpha * 180.0 / M_PI << "," << loads.cl << "," << loads.cm_ea << "," << loads.cd;
  return o.str();
}

void UnsteadyRun::record(const StepReport& r) {
  const st::SectionMotion m = model_->motion();
  std::ostringstream o;
  o.precision(10);
  o << steps_csv_line(r, units_, m, loads_, sa_column_ ? &r.drop_sa : nullptr);
  if (xtr_columns_) {
    const FreeTransition* ft = s_.free_transition();
    o << "," << (ft ? ft->xtr_upper() : std::nan("")) << ","
      << (ft ? ft->xtr_lower() : std::nan(""));
  }
  o << "\n";
  steps_csv_ += o.str();
}

st::ResponseAnalysisOptions UnsteadyRun::analysis_options() const {
  st::ResponseAnalysisOptions a;
  a.tau0 = u_.fit_tau0;
  a.h0 = u_.fit_h0;
  a.free_from = std::isfinite(free_from()) ? free_from() : 0.0;
  a.skip_cycles = u_.skip_cycles;
  a.vf = section_.params().vf;
  a.mu = section_.params().mu;
  return a;
}

st::ResponseSummary UnsteadyRun::analyze() const {
  return st::analyze_response(response_, analysis_options());
}

// --- checkpoints ----------------------------------------------------------
// A record file (io/record_file.hpp) with the magic "OSPREY-UNSTEADY-CHECKPOINT-".
// Scalars, the structure, the response and the step log are exact hex-float
// text. Format 3 (this one) holds the flow fields as the interior cells of the
// undivided grid (parallel_outputs.hpp: gather_field), so any rank count
// restarts from it, and ends with a CRC-32 of the whole file; rank 0 writes it
// from the gathered fields. Formats 1 and 2 (raw bytes of one process's views,
// ghosts included, no checksum; 2 with the solver record and the SA state) are
// still read on one rank: a file that a run on several ranks wrote in those
// formats held rank 0's part only, so it is not read under mpiexec.

namespace {

const std::string kMagicPrefix = "OSPREY-UNSTEADY-CHECKPOINT-";
constexpr int kFormat = 3;

std::string model_name(FlowModel m) {
  return m == FlowModel::RansSa ? "rans-sa" : (m == FlowModel::Laminar ? "laminar" : "euler");
}

std::string doubles_bytes(const std::vector<double>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

std::vector<double> bytes_doubles(const std::string& b, const std::string& what) {
  if (b.size() % sizeof(double) != 0)
    throw IoError(what + ": damaged (a field of " + std::to_string(b.size()) + " bytes)");
  std::vector<double> v(b.size() / sizeof(double));
  std::memcpy(v.data(), b.data(), b.size());
  return v;
}

// Formats 1-2: the raw bytes of this process's whole view.
void set_raw_field(const Field4& f, const std::string& bytes, const std::string& what) {
  auto h = Kokkos::create_mirror_view(f.view());
  if (bytes.size() != h.span() * sizeof(Real))
    throw InputError(what + ": its flow fields do not match this grid (" +
                     std::to_string(bytes.size() / sizeof(Real)) + " values, expected " +
                     std::to_string(h.span()) + ")");
  std::memcpy(h.data(), bytes.data(), bytes.size());
  Kokkos::deep_copy(f.view(), h);
}

}  // namespace

void UnsteadyRun::write_checkpoint(const std::string& path) const {
  st::StateWriter meta;
  meta.put("step", static_cast<long long>(step_));
  meta.put("total_cycles", static_cast<long long>(total_cycles_));
  meta.put("unconverged", static_cast<long long>(unconverged_));
  meta.put("dtau", dtau_);
  meta.put("circulation", s_.options().bc.far.circulation);
  meta.put("loads.cl", loads_.cl);
  meta.put("loads.cm_ea", loads_.cm_ea);
  meta.put("loads.cd", loads_.cd);
  const st::RigidGridMotion& g = flow_.motion();
  for (double v : {g.theta, g.theta_dot, g.dx, g.dy, g.vx, g.vy}) meta.put("grid", v);
  st::StateWriter resp;
  st::write_response_state(resp, response_);
  st::StateWriter solver;
  solver.put("model", model_name(s_.options().viscous.model));
  solver.put("iterations", static_cast<long long>(s_.iterations()));
  solver.put("retried_steps", static_cast<long long>(retried_steps_));
  // Every rank takes part in the gathers; rank 0 writes.
  std::vector<std::pair<std::string, std::string>> rec = {
      {"meta", meta.str()},
      {"solver", solver.str()},
      {"structure", model_->checkpoint()},
      {"response", resp.str()},
      {"steps_csv", steps_csv_},
      {"w", doubles_bytes(gather_field(s_, s_.fields(0).w))},
      {"w_n", doubles_bytes(gather_field(s_, flow_.wn()))},
      {"w_nm1", doubles_bytes(gather_field(s_, flow_.wnm1()))}};
  if (const FreeTransition* ft = s_.free_transition()) {
    // Free transition: the coupling state, its record and x_tr per sample.
    rec.push_back({"transition_state", ft->state_text()});
    rec.push_back({"transition_csv", ft->csv()});
    std::vector<double> series(xtr_upper_);
    series.insert(series.end(), xtr_lower_.begin(), xtr_lower_.end());
    rec.push_back({"transition_series", doubles_bytes(series)});
  }
  if (s_.turbulent()) {
    const TurbulenceFields& t = s_.viscous_level(0).t;
    rec.push_back({"sa_nt", doubles_bytes(gather_field(s_, t.nt))});
    rec.push_back({"sa_nt_n", doubles_bytes(gather_field(s_, flow_.sa_n()))});
    rec.push_back({"sa_nt_nm1", doubles_bytes(gather_field(s_, flow_.sa_nm1()))});
    rec.push_back({"sa_gamma", doubles_bytes(gather_field(s_, t.gamma))});
  }
  par::root_only([&] { write_file_atomic(path, io::pack_records(kMagicPrefix, kFormat, rec)); });
}

void UnsteadyRun::read_checkpoint(const std::string& path) {
  // Rank 0 reads and checks the file; every rank parses the same bytes.
  std::string all;
  par::root_only([&] { all = read_file_bytes(path); });
  par::broadcast(all);
  io::RecordFile file;
  par::every_rank([&] { file = io::parse_records(all, path, kMagicPrefix, kFormat); });
  all.clear();
  std::map<std::string, std::string>& rec = file.records;
  const int format = file.format;
  const bool decomposed = s_.decomposition() != nullptr;
  if (format < 3 && decomposed)
    throw InputError(path + ": format " + std::to_string(format) +
                     " checkpoint (one process's fields; a run on several ranks wrote only rank "
                     "0's part in it) cannot restart a run on " +
                     std::to_string(par::size()) + " ranks; restart it on one rank");
  for (const char* k : {"meta", "structure", "response", "steps_csv", "w", "w_n", "w_nm1"})
    if (!rec.count(k)) throw InputError(path + ": checkpoint lacks the record '" + k + "'");
  // The flow model must be the case's: a RANS-SA restart needs rho nu~ and its history.
  const std::string model = model_name(s_.options().viscous.model);
  long iterations = 0, retried = 0;
  if (format == 1) {
    if (s_.turbulent())
      throw InputError(path +
                       ": format 1 checkpoint (written before the SA state was part of "
                       "checkpoints) cannot restart a flow.model = \"rans-sa\" case: it holds "
                       "no nu~ and no nu~ history");
  } else {
    if (!rec.count("solver")) throw InputError(path + ": checkpoint lacks the record 'solver'");
    st::StateReader sv(rec["solver"], path);
    const std::string written = sv.word("model");
    if (written != model)
      throw InputError(path + ": written by a flow.model = \"" + written +
                       "\" run, this case has flow.model = \"" + model + "\"");
    iterations = static_cast<long>(sv.integer("iterations"));
    // Written since unsteady.cfl_retries (December 2026); none before.
    if (sv.remaining() > 0) retried = static_cast<long>(sv.integer("retried_steps"));
    if (s_.turbulent())
      for (const char* k : {"sa_nt", "sa_nt_n", "sa_nt_nm1", "sa_gamma"})
        if (!rec.count(k)) throw InputError(path + ": checkpoint lacks the record '" + k + "'");
  }
  // Free transition: its records are there exactly when the case has it.
  FreeTransition* ft = s_.free_transition();
  const bool has_tr = rec.count("transition_state") > 0;
  if (ft && !has_tr)
    throw InputError(path +
                     ": checkpoint lacks the free-transition records (written by a run "
                     "without transition.mode = \"free\"); this case has free transition");
  if (!ft && has_tr)
    throw InputError(path +
                     ": written by a transition.mode = \"free\" run; this case has "
                     "another transition mode");
  std::vector<double> series;
  if (ft) {
    for (const char* k : {"transition_csv", "transition_series"})
      if (!rec.count(k)) throw InputError(path + ": checkpoint lacks the record '" + k + "'");
    series = bytes_doubles(rec["transition_series"], path);
  }
  st::StateReader meta(rec["meta"], path);
  const long step = static_cast<long>(meta.integer("step"));
  const long total_cycles = static_cast<long>(meta.integer("total_cycles"));
  const long unconverged = static_cast<long>(meta.integer("unconverged"));
  if (step < 0 || total_cycles < 0 || unconverged < 0 || unconverged > step || retried < 0 ||
      retried > step)
    throw InputError(path + ": inconsistent step counts (step " + std::to_string(step) + ")");
  const double dt = meta.real("dtau");
  if (dt != dtau_)
    throw InputError(path + ": written with dtau " + hexf(dt) + ", this case has " + hexf(dtau_) +
                     " (unsteady.dtau / steps_per_period must match)");
  // Everything is parsed and checked before the run's state changes.
  auto set = [&](const Field4& f, const std::string& name) {
    if (format >= 3)
      scatter_field(s_, f, bytes_doubles(rec[name], path), path + ": record '" + name + "'");
    else
      set_raw_field(f, rec[name], path);
  };
  st::StateReader resp(rec["response"], path);
  st::ResponseSeries response = st::read_response_state(resp);
  if (static_cast<long>(response.size()) != step + 1)
    throw InputError(path + ": the response holds " + std::to_string(response.size()) +
                     " samples for step " + std::to_string(step));
  if (ft && series.size() != 2 * response.size())
    throw InputError(path + ": the x_tr series holds " + std::to_string(series.size()) +
                     " values for " + std::to_string(response.size()) + " samples");
  std::optional<FreeTransition> restored_tr;
  if (ft) {
    restored_tr = *ft;
    restored_tr->restore(rec["transition_state"], rec["transition_csv"], path);
  }
  step_ = step;
  total_cycles_ = total_cycles;
  unconverged_ = unconverged;
  retried_steps_ = retried;
  s_.set_circulation(meta.real("circulation"));
  loads_.cl = meta.real("loads.cl");
  loads_.cm_ea = meta.real("loads.cm_ea");
  loads_.cd = meta.real("loads.cd");
  st::RigidGridMotion g = flow_.motion();
  g.theta = meta.real("grid");
  g.theta_dot = meta.real("grid");
  g.dx = meta.real("grid");
  g.dy = meta.real("grid");
  g.vx = meta.real("grid");
  g.vy = meta.real("grid");
  flow_.move(g);
  set_frame(g);
  model_->restore(rec["structure"]);
  response_ = std::move(response);
  steps_csv_ = rec["steps_csv"];
  // The drop_sa column follows the restored header: a checkpoint written
  // before the column existed continues its steps.csv without it.
  sa_column_ = steps_csv_.substr(0, steps_csv_.find('\n')).find(",drop_sa,") != std::string::npos;
  xtr_columns_ =
      steps_csv_.substr(0, steps_csv_.find('\n')).find(",xtr_upper,") != std::string::npos;
  if (ft) {
    *ft = *restored_tr;
    const std::size_t n = series.size() / 2;
    xtr_upper_.assign(series.begin(), series.begin() + static_cast<long>(n));
    xtr_lower_.assign(series.begin() + static_cast<long>(n), series.end());
    s_.set_transition_on_cycles(false);
  }
  set(s_.fields(0).w, "w");
  set(flow_.wn(), "w_n");
  set(flow_.wnm1(), "w_nm1");
  s_.set_iterations(iterations);
  if (s_.turbulent()) {
    const TurbulenceFields& t = s_.viscous_level(0).t;
    set(t.nt, "sa_nt");
    set(flow_.sa_n(), "sa_nt_n");
    set(flow_.sa_nm1(), "sa_nt_nm1");
    set(t.gamma, "sa_gamma");
    Kokkos::fence();
    // The record holds interior cells; the ghosts as the intermittency
    // update leaves them (mu_T of the boundary ghosts enters the face fluxes).
    fill_scalar_ghosts(s_.geometry(), t.gamma);
    s_.restrict_intermittency_levels();
  }
  Kokkos::fence();
  lco_reached_ = false;
  check_limit_cycle();  // a run that stopped at its limit cycle is done after a restart too
}

}  // namespace osprey::driver
