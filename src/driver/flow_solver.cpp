#include "driver/flow_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <chrono>

#include "core/error.hpp"
#include "driver/free_transition.hpp"
#include "driver/parallel_outputs.hpp"
#include "kernels/halo.hpp"
#include "kernels/parallel.hpp"
#include "kernels/phase_timer.hpp"

namespace osprey::driver {

Real auto_coarse_eps2(bool viscous) {
  return viscous ? 0.0625 : 0.03;
}

mesh::Grid replicate_grid(const mesh::Grid& grid, int cases) {
  mesh::Grid r;
  const int nb = static_cast<int>(grid.blocks.size());
  for (int c = 0; c < cases; ++c)
    for (const mesh::Block& b : grid.blocks) {
      mesh::Block k = b;
      for (mesh::BoundarySegment& seg : k.segments)
        if (seg.type == mesh::BcType::Connection) seg.donor_block += c * nb;
      r.blocks.push_back(std::move(k));
    }
  return r;
}

void check_batch_options(const SolverOptions& opt) {
  // What a case of a batch cannot have (driver/batch_run.hpp): state shared
  // across its blocks that the batch would share across cases, or a
  // per-case parameter that the kernels take as one value.
  if (par::size() > 1)
    throw InputError("--batch: a batch runs on one rank (use groups of one rank: --group-size 1)");
  if (opt.viscous.viscous()) throw InputError("--batch: Euler flow only (flow.model = \"euler\")");
  if (opt.lusgs.enabled)
    throw InputError("--batch: the explicit Runge-Kutta smoother only (numerics.smoother)");
}

FlowSolver::FlowSolver(const mesh::Grid& grid_in, const SolverOptions& opt, int cases)
    : cases_(std::max(cases, 1)), batch_(cases > 1), opt_(opt) {
  if (batch_) check_batch_options(opt_);
  const mesh::Grid replicated = cases_ > 1 ? replicate_grid(grid_in, cases_) : mesh::Grid();
  const mesh::Grid& grid = cases_ > 1 ? replicated : grid_in;
  if (opt_.diss.coarse_eps2 < 0) opt_.diss.coarse_eps2 = auto_coarse_eps2(opt_.viscous.viscous());
  if (opt_.rk.alpha.empty() || opt_.rk.alpha.size() != opt_.rk.beta.size())
    throw InputError("numerics: rk_alpha and rk_beta must have the same, non-zero length");
  if (opt_.rk.beta[0] != 1.0)
    throw InputError(
        "numerics.rk_beta: the first stage must evaluate the dissipation (beta_1 = 1)");
  // LU-SGS's large SA pseudo steps (docs/lusgs.md): the production rate in
  // the SA diagonal, and the optional limit of the decrease per update.
  if (opt_.lusgs.enabled) {
    opt_.viscous.sa.max_decrease = opt_.lusgs.sa_max_decrease;
    opt_.viscous.sa.production_in_diagonal = true;
  }
  auto fine = std::make_unique<Level>();
  if (par::size() > 1) {
    // Domain decomposition: cuts at multiples of 2^(levels-1), so each piece
    // coarsens like the grid it comes from.
    const int multiple = 1 << (std::max(opt_.mg.levels, 1) - 1);
    decomp_ = std::make_shared<const Decomposition>(grid, par::size(), par::rank(), multiple);
    fine->g = build_geometry(decomp_->local);
    attach_halo(fine->g, decomp_, 0);
  } else {
    fine->g = build_geometry(grid);
  }
  levels_.push_back(std::move(fine));
  for (int l = 1; l < opt_.mg.levels; ++l) {
    std::string why;
    if (!can_coarsen(levels_.back()->g, &why))
      throw InputError("multigrid.levels = " + std::to_string(opt_.mg.levels) + ": level " +
                       std::to_string(l) + " cannot be built: " + why);
    auto c = std::make_unique<Level>();
    c->g = coarsen_geometry(levels_.back()->g);
    if (decomp_) attach_halo(c->g, decomp_, l);
    levels_.push_back(std::move(c));
  }
  for (int l = 0; l < levels(); ++l) {
    Level& L = *levels_[l];
    L.f = make_flow_fields(L.g);
    if (opt_.lusgs.enabled && opt_.lusgs.params.lines)
      L.f.lines = Kokkos::View<Real****, Layout, MemSpace>(
          "lusgs_lines", L.g.ext.nb, L.g.ext.nj_max, L.g.ext.ni_max, LINE_VALUES);
    L.diss = opt_.diss;
    L.diss.coarse = l > 0;
    L.cfl = (l > 0 && opt_.mg.coarse_cfl > 0) ? opt_.mg.coarse_cfl : opt_.cfl;
    if (l > 0) {
      L.w_restricted = make_field4("w_restricted", L.g.ext, NVAR);
      L.rsum = make_field4("rsum", L.g.ext, NVAR);
    }
    if (l + 1 < levels()) L.weights = prolongation_weights(L.g, levels_[l + 1]->g);
  }
  if (batch_) {
    for (auto& L : levels_) {
      L->f.time_coef_b = RealView1("time_coef_b", L->g.ext.nb);
      L->f.active = IntView1("active", L->g.ext.nb);
      Kokkos::deep_copy(L->f.active, 1);
    }
    active_.assign(cases_, 1);
    case_norms_.resize(cases_);
    // The wall list runs block by block, so each case's faces are one range.
    const FaceList& wl = levels_[0]->g.bc.wall;
    auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), wl.block);
    const int nbc = levels_[0]->g.ext.nb / cases_;
    for (int k = 1; k < wl.n; ++k)
      if (hb(k) < hb(k - 1)) throw std::logic_error("batch: the wall faces are not in block order");
    case_wall_begin_.assign(cases_ + 1, wl.n);
    for (int c = cases_; c >= 0; --c) {
      int k = c < cases_ ? case_wall_begin_[c + 1] : wl.n;
      while (k > 0 && hb(k - 1) >= c * nbc) --k;
      case_wall_begin_[c] = k;
    }
  }
  fine_cells_ = static_cast<double>(local_cells());
  global_cells_ = decomp_ ? static_cast<long>(grid.cells()) : local_cells();
  frame_.chord = opt_.chord;
  setup_viscous();
  set_freestream();
}

long FlowSolver::cells() const {
  return global_cells_ > 0 ? global_cells_ : local_cells();
}

long FlowSolver::local_cells() const {
  long n = 0;
  const auto& e = levels_[0]->g.ext;
  for (int b = 0; b < e.nb; ++b) n += static_cast<long>(e.ni_h(b)) * e.nj_h(b);
  return n;
}

void FlowSolver::set_freestream() {
  aux_current_ = false;
  if (!case_far_.empty()) {
    const int nbc = blocks_per_case();
    for (int k = 0; k < cases_; ++k) {
      const Cons c = opt_.gas.cons(case_far_[k].fs.prim());
      for (auto& L : levels_) set_uniform(L->g, L->f.w, c, k * nbc, (k + 1) * nbc);
    }
  } else {
    const Cons c = opt_.gas.cons(opt_.bc.far.fs.prim());
    for (auto& L : levels_) set_uniform(L->g, L->f.w, c);
  }
  if (turbulent())
    for (auto& L : levels_) set_turbulence_freestream(L->g, L->visc, opt_.viscous);
  Kokkos::fence();
}

void FlowSolver::fill_bcs(int l) {
  apply_boundary_conditions(levels_[l]->g, levels_[l]->f, opt_.bc);
  if (turbulent())
    turbulence_boundaries(levels_[l]->g, levels_[l]->f, levels_[l]->visc, opt_.viscous);
}

void FlowSolver::count_work(int l, int evaluations) {
  const auto& e = levels_[l]->g.ext;
  double n = 0;
  for (int b = 0; b < e.nb; ++b) n += static_cast<double>(e.ni_h(b)) * e.nj_h(b);
  work_units_ += evaluations * n / fine_cells_;
}

void FlowSolver::residual(int l, const StageSpec& st, bool ghosts_current) {
  Level& L = *levels_[l];
  if (!ghosts_current) {
    prof::Scope t("boundaries", l);
    fill_bcs(l);
  }
  prof::Scope t("fluxes", l);
  if (viscous()) {
    // Separate kernels through stored face fluxes: the viscous fluxes add to
    // the dissipative ones, and the SA model reads the face mass fluxes.
    compute_cell_aux(L.g, L.f, opt_.gas);
    if (st.time_step) viscous_step_start(l);
    if (st.dissipation) dissipation_fluxes(L.g, L.f, L.diss, opt_.gas);
    convective_fluxes(L.g, L.f, opt_.gas);
    wall_fluxes(L.g, L.f, opt_.bc);
    // Viscous fluxes are physical dissipation: evaluated with it (SPEC §6).
    // The cell states are those viscous_step_start just set (same W).
    if (st.dissipation) viscous_fluxes(l, st.time_step);
    assemble_residual(L.g, L.f, st.dissipation, st.beta);
    stage_residual(L.g, L.f);
    if (st.scale) scale_residual(L.g, L.f, true);
    return;
  }
  // Pressure, spectral radii (and the time step): for the dissipation and
  // the time step, and at every stage for the variable smoothing and LU-SGS,
  // which read them.
  if (st.dissipation || st.time_step || opt_.smoothing.mode == Smoothing::Variable ||
      opt_.lusgs.enabled)
    compute_cell_aux(L.g, L.f, opt_.gas, st.time_step ? L.cfl * cfl_scale_ : 0.0);
  fused_residual(L.g, L.f, L.diss, opt_.bc, opt_.gas, {st.dissipation, st.beta, st.scale});
}

void FlowSolver::evaluate_residual(int l, bool ghosts_current) {
  residual(l, StageSpec{}, ghosts_current);
  count_work(l, 1);
}

Real LusgsOptions::cfl_at(long iteration) const {
  if (ramp <= 0 || iteration >= ramp || cfl_start >= cfl) return cfl;
  return cfl_start * std::pow(cfl / cfl_start, static_cast<Real>(iteration) / ramp);
}

void FlowSolver::lusgs_step(int l, ResidualNorms* norms, bool ghosts_current) {
  Level& L = *levels_[l];
  prof::Scope step("lusgs_step", l);
  const Real cfl = opt_.lusgs.cfl_at(iterations_ - 1) * cfl_scale_;
  // Viscous flow: the residual's first pass also sets the cell viscosities
  // and mu_T the operator reads, and f.dt = cfl_sa V / (lam + c_visc lam_v)
  // with cfl_sa = min(cfl, lusgs_sa_cfl): the SA pseudo step, which the SA
  // update scales by its cfl_ratio (the mean-flow diagonal uses cfl itself).
  StageSpec st;
  st.time_step = viscous();
  if (viscous())
    L.cfl_step = std::min(
        cfl, levels_[0]->f.time_coef > 0.0 ? opt_.lusgs.sa_cfl_unsteady : opt_.lusgs.sa_cfl);
  residual(l, st, ghosts_current);
  if (norms) *norms = residual_norms(L.g, L.f.res);
  // SA on the finest level, once per step as in rk_step: backward Euler with
  // its production/destruction Jacobians (sa_implicit_update), from the
  // fluxes of the state at the start of the step.
  if (l == 0 && turbulent()) sa_residual_ = turbulence_step(L.g, L.f, L.visc, opt_.viscous);
  LusgsViscous lv;
  if (viscous()) {
    lv.on = true;
    lv.tr = opt_.viscous.transport;
    lv.c_visc = opt_.viscous.c_visc;
    lv.mu_l = L.visc.v.mu_l;
    lv.mu_t = L.visc.v.mu_t;
  }
  LusgsParams lp = opt_.lusgs.params;
  lp.linear_wall_pressure = opt_.bc.linear_wall_pressure;
  osprey::lusgs_step(L.g, L.f, opt_.gas, lp, L.diss, cfl, lv);
  if (probe_) probe(l, "LU-SGS step");
  count_work(l, 1);
}

void FlowSolver::rk_step(int l, ResidualNorms* norms, bool ghosts_current) {
  if (opt_.lusgs.enabled) {
    lusgs_step(l, norms, ghosts_current);
    return;
  }
  Level& L = *levels_[l];
  const auto& rk = opt_.rk;
  prof::Scope step("rk_step", l);
  const bool scaled =
      opt_.smoothing.mode != Smoothing::Off && opt_.smoothing.time_step_scaled && !viscous();
  for (size_t m = 0; m < rk.alpha.size(); ++m) {
    StageSpec st;
    st.dissipation = rk.beta[m] > 0.0;
    st.beta = rk.beta[m];
    st.time_step = m == 0;
    // The smoothing's dt / vol scaling in the residual pass, except where the
    // residual itself is read first (norms, fault probes).
    st.scale = scaled && !(m == 0 && norms) && !probe_;
    residual(l, st, m == 0 && ghosts_current);
    // SA on the finest level of the hierarchy only, once per step, from the
    // first stage's fluxes (the state at the start of the step).
    if (m == 0 && l == 0 && turbulent())
      sa_residual_ = turbulence_step(L.g, L.f, L.visc, opt_.viscous);
    if (m == 0 && norms) {
      prof::Scope t("residual_norms", l);
      if (batch_) {
        // Each case's own reduction (its run's box over its blocks); a
        // stopped case keeps its last norms.
        const int nbc = blocks_per_case();
        for (int c = 0; c < cases_; ++c)
          if (active_[c]) case_norms_[c] = residual_norms(L.g, L.f.res, c * nbc, (c + 1) * nbc);
        *norms = case_norms_[0];
      } else {
        *norms = residual_norms(L.g, L.f.res);
      }
    }
    // Before the implicit smoothing, which spreads one non-finite value along
    // both grid lines through the cell.
    if (probe_) probe(l, "residual of Runge-Kutta stage " + std::to_string(m + 1), true);
    {
      prof::Scope t("smoothing", l);
      if (st.scale)
        smooth_residual_lines(L.g, L.f, opt_.smoothing);
      else
        smooth_residual(L.g, L.f, opt_.smoothing);
    }
    prof::Scope t("update", l);
    // The first stage copies W^0 = W in the update's pass.
    rk_update(L.g, L.f, rk.alpha[m], m == 0, st.scale);
    if (probe_) probe(l, "Runge-Kutta stage " + std::to_string(m + 1));
  }
  count_work(l, static_cast<int>(rk.alpha.size()));
}

void FlowSolver::cycle(int l, ResidualNorms* norms, bool ghosts_current) {
  const int last = levels() - 1;
  if (l == last) {
    for (int k = 0; k < opt_.mg.coarsest_smooth; ++k)
      rk_step(l, k == 0 ? norms : nullptr, k == 0 && ghosts_current);
    return;
  }
  Level& F = *levels_[l];
  Level& C = *levels_[l + 1];
  for (int k = 0; k < opt_.mg.pre_smooth; ++k)
    rk_step(l, k == 0 ? norms : nullptr, k == 0 && ghosts_current);
  // Restrict: W_H = I W_h, and the fine residual of the smoothed state.
  prof::Scope restrict_scope("restrict", l);
  evaluate_residual(l, ghosts_current && opt_.mg.pre_smooth == 0);
  restrict_volume_weighted(F.g, F.f.w, C.g, C.f.w, NVAR);
  if (turbulent()) restrict_eddy_viscosity(F.g, F.visc, C.g, C.visc);  // frozen mu_T
  restrict_sum(C.g, F.f.res, C.rsum, NVAR);
  // Forcing: P_H = Q R_h - R_H(I W_h); the coarse residual is taken without P.
  Kokkos::deep_copy(C.f.forcing.view(), 0.0);
  evaluate_residual(l + 1);
  forcing_function(C.g, C.rsum, C.f.res, C.f.forcing);
  Kokkos::deep_copy(C.w_restricted.view(), C.f.w.view());
  restrict_scope.stop();
  // Recurse: gamma visits of the coarser level (1 = V cycle, 2 = W cycle).
  // The first visit starts from the state whose residual was just taken: its
  // ghosts are filled.
  for (int k = 0; k < opt_.mg.gamma; ++k) cycle(l + 1, nullptr, k == 0);
  // Prolong the correction W_H - I W_h (ghosts by the correction boundary rule).
  prof::Scope prolong_scope("prolong", l);
  const Field4 dw = C.f.tmp;
  difference(C.g, C.f.w, C.w_restricted, dw, NVAR);
  apply_correction_boundaries(C.g, dw, opt_.bc.no_slip_walls);
  // The prolonged correction, optionally smoothed implicitly with the same
  // tridiagonal operator as the residual smoothing, then added with a positivity
  // safeguard (add_correction).
  Kokkos::deep_copy(F.f.res.view(), 0.0);
  prolong_add(F.g, F.weights, dw, F.f.res, NVAR);
  if (opt_.mg.smooth_corrections) {
    SmoothingParams sp;
    sp.mode = Smoothing::Constant;
    sp.eps = opt_.mg.correction_eps;
    sp.time_step_scaled = false;  // a correction is already a state change
    smooth_residual(F.g, F.f, sp);
  }
  add_correction(F.g, F.f.res, F.f.w, opt_.gas, 0.5, F.f.active);
  if (probe_) probe(l, "correction from level " + std::to_string(l + 1));
  prolong_scope.stop();
  for (int k = 0; k < opt_.mg.post_smooth; ++k) rk_step(l, nullptr);
}

ResidualNorms FlowSolver::iterate() {
  keep_cycle_start();
  const TransitionForcing& tf = opt_.viscous.transition;
  if (turbulent() && tf.free()) {
    // The coarse hierarchies of the full-multigrid start keep the initial x_tr.
    if (transition_cycles_ && !in_fmg_ && iterations_ >= tf.first_update &&
        (iterations_ - tf.first_update) % tf.interval == 0)
      update_free_transition(tf.coupling.relaxation, 0, std::nan(""));
  } else if (turbulent() && tf.active() && iterations_ > 0 && iterations_ % tf.interval == 0) {
    update_transition();
  }
  ++iterations_;
  aux_current_ = false;
  prof::Scope t("cycle");
  ResidualNorms n;
  if (levels() == 1)
    rk_step(0, &n);
  else
    cycle(0, &n);
  return n;
}

void FlowSolver::full_multigrid_start() {
  if (opt_.mg.fmg_cycles <= 0 || levels() == 1) return;
  // Solve each coarse level as the finest of a shorter hierarchy, from the
  // coarsest up; interpolate the solution to the next finer level.
  const int last = levels() - 1;
  in_fmg_ = true;
  auto saved = std::move(levels_);
  for (int top = last; top >= 1; --top) {
    levels_.clear();
    for (int l = top; l <= last; ++l) levels_.push_back(std::move(saved[l]));
    const double fc = fine_cells_;
    fine_cells_ = static_cast<double>(local_cells());
    for (int c = 0; c < opt_.mg.fmg_cycles; ++c) {
      iterate();
      const BadCell b = find_bad_cell(levels_[0]->g, levels_[0]->f, opt_.gas);
      if (b.found) {
        const StateFault f = locate(top, b);
        for (int l = top; l <= last; ++l) saved[l] = std::move(levels_[l - top]);
        levels_ = std::move(saved);  // the whole hierarchy again
        fine_cells_ = fc;
        in_fmg_ = false;
        throw DivergenceError("full-multigrid start, cycle " + std::to_string(c + 1) +
                              " of level " + std::to_string(top) + ": " + f.describe());
      }
    }
    work_units_ = work_units_ * fine_cells_ / fc;  // keep work units in finest-grid terms
    fine_cells_ = fc;
    for (int l = top; l <= last; ++l) saved[l] = std::move(levels_[l - top]);
    Level& F = *saved[top - 1];
    Level& C = *saved[top];
    apply_boundary_conditions(C.g, C.f, opt_.bc);
    prolong_copy(F.g, F.weights, C.f.w, F.f.w, NVAR);
    if (turbulent()) {
      turbulence_boundaries(C.g, C.f, C.visc, opt_.viscous);
      prolong_copy(F.g, F.weights, C.visc.t.nt, F.visc.t.nt, 1);
    }
  }
  levels_ = std::move(saved);
  in_fmg_ = false;
  aux_current_ = false;
  for (int l = 1; l < levels(); ++l) Kokkos::deep_copy(levels_[l]->f.forcing.view(), 0.0);
}

void FlowSolver::update_auxiliary() {
  if (decomp_ && aux_current_) return;
  fill_bcs(0);
  compute_cell_aux(levels_[0]->g, levels_[0]->f, opt_.gas);
  Kokkos::fence();
  aux_current_ = true;
}

void FlowSolver::set_active_cases(const std::vector<char>& on) {
  if (!batch_ || on == active_) return;
  active_ = on;
  const int nbc = blocks_per_case();
  auto h = Kokkos::create_mirror_view(levels_[0]->f.active);
  for (int b = 0; b < h.extent_int(0); ++b) h(b) = active_[b / nbc] ? 1 : 0;
  for (auto& L : levels_) Kokkos::deep_copy(L->f.active, h);
}

std::vector<Coefficients> FlowSolver::case_coefficients(const std::vector<char>& which, Real xref,
                                                        Real yref) {
  return case_coefficients(which, std::vector<Real>(cases_, xref), std::vector<Real>(cases_, yref));
}

std::vector<Coefficients> FlowSolver::case_coefficients(const std::vector<char>& which,
                                                        const std::vector<Real>& xref,
                                                        const std::vector<Real>& yref) {
  prof::Scope t("coefficients");
  update_auxiliary();  // one boundary fill and pressure update for all the cases
  std::vector<Coefficients> out(cases_);
  for (int c = 0; c < cases_; ++c)
    if (which[c]) out[c] = case_wall_coefficients(c, xref[c], yref[c]);
  return out;
}

Coefficients FlowSolver::case_wall_coefficients(int c, Real xref, Real yref) const {
  BoundaryParams bp = opt_.bc;
  bp.far = case_far(c);  // p_inf of the wall forces
  const WallForces wf = wall_pressure_forces(levels_[0]->g, levels_[0]->f, bp, xref, yref,
                                             case_wall_begin_[c], case_wall_begin_[c + 1]);
  return to_coefficients(wf, bp.far.fs);
}

void FlowSolver::set_case_freestreams(const std::vector<FarFieldParams>& far) {
  if (!batch_ || static_cast<int>(far.size()) != cases_)
    throw std::logic_error("set_case_freestreams: one far field per case of a batch");
  case_far_ = far;
  upload_case_far();
  set_freestream();
}

void FlowSolver::set_case_circulations_from_lift(const std::vector<Real>& cl,
                                                 const std::vector<char>& on) {
  if (case_far_.empty())
    throw std::logic_error("set_case_circulations_from_lift: no case far fields");
  for (int c = 0; c < cases_; ++c)
    if (on[c]) case_far_[c].circulation = 0.5 * case_far_[c].fs.mach * opt_.chord * cl[c];
  upload_case_far();
}

void FlowSolver::upload_case_far() {
  auto& v = opt_.bc.far_block;
  const int nb = levels_[0]->g.ext.nb, nbc = blocks_per_case();
  if (v.extent_int(0) != nb) v = Kokkos::View<FarFieldParams*, MemSpace>("far_block", nb);
  auto h = Kokkos::create_mirror_view(v);
  for (int b = 0; b < nb; ++b) h(b) = case_far_[b / nbc];
  Kokkos::deep_copy(v, h);
  aux_current_ = false;
}

Coefficients FlowSolver::to_coefficients(const WallForces& wf, const FreeStream& fs) const {
  const Real q = fs.q() * opt_.chord;
  const Real ca = std::cos(fs.alpha), sa = std::sin(fs.alpha);
  Coefficients c;
  c.cl = (wf.fy * ca - wf.fx * sa) / q;
  c.cd = (wf.fx * ca + wf.fy * sa) / q;
  c.cd_pressure = c.cd;
  // Nose-up positive: a clockwise moment in the x-y plane.
  c.cm = -wf.mz / (q * opt_.chord);
  return c;
}

Coefficients FlowSolver::coefficients() {
  prof::Scope t("coefficients");
  update_auxiliary();
  const WallForces wf =
      wall_pressure_forces(levels_[0]->g, levels_[0]->f, opt_.bc, opt_.xref, opt_.yref);
  Coefficients c = to_coefficients(wf, opt_.bc.far.fs);
  const FreeStream& fs = opt_.bc.far.fs;
  const Real q = fs.q() * opt_.chord;
  const Real ca = std::cos(fs.alpha), sa = std::sin(fs.alpha);
  if (viscous()) {
    const WallForces vf = wall_friction_forces(levels_[0]->g, levels_[0]->f, levels_[0]->visc,
                                               opt_.viscous, opt_.xref, opt_.yref);
    c.cd_friction = (vf.fx * ca + vf.fy * sa) / q;
    c.cd += c.cd_friction;
    c.cl += (vf.fy * ca - vf.fx * sa) / q;
    c.cm -= vf.mz / (q * opt_.chord);
  }
  return c;
}

// --- fault location ---------------------------------------------------------

namespace {
// Thrown by the probe to leave the rerun cycle at the first fault.
struct FaultFound {};
}  // namespace

std::string StateFault::describe() const {
  std::ostringstream m;
  m << "non-physical state";
  if (!phase.empty()) m << " after the " << phase;
  if (level > 0) m << " on grid level " << level;
  m << " in block " << block;
  if (i1 - i0 == 1 && j1 - j0 == 1)
    m << " cell (i=" << i0 << ", j=" << j0 << ")";
  else
    m << " cells i " << i0 << "-" << i1 - 1 << ", j " << j0 << "-" << j1 - 1
      << " (one cell of level " << level << ")";
  m << ": density " << rho << ", pressure " << p;
  // The cell named is the first in (block, j, i) order, not where the fault
  // began when many are flagged at once.
  if (cells > 1)
    m << " (the first in block, j, i order of " << cells << " such cells of the level's "
      << level_cells << ")";
  return m.str();
}

StateFault FlowSolver::locate(int l, const BadCell& b) const {
  StateFault f;
  if (!b.found) return f;
  f.found = true;
  f.level = l;
  const int span = 1 << l;
  // This rank's candidate in global fine-grid terms; the lowest (block, j, i) wins.
  double key = std::numeric_limits<double>::infinity();
  int gb = b.block, gi = b.i * span, gj = b.j * span;
  if (b.block >= 0) {
    if (decomp_) {
      for (const auto& pc : decomp_->part.pieces)
        if (pc.rank == decomp_->rank && pc.local == b.block) {
          gb = pc.block, gi += pc.i0, gj += pc.j0;
          break;
        }
    }
    key = (static_cast<double>(gb) * 1e6 + gj) * 1e6 + gi;
  }
  const double best = -par::max(-key);
  const bool mine = b.block >= 0 && key == best;
  f.block = static_cast<int>(par::sum(mine ? static_cast<double>(gb) : 0.0));
  f.i0 = static_cast<int>(par::sum(mine ? static_cast<double>(gi) : 0.0));
  f.j0 = static_cast<int>(par::sum(mine ? static_cast<double>(gj) : 0.0));
  f.rho = par::sum(mine ? b.rho : 0.0);
  f.cells = static_cast<long>(par::sum(static_cast<double>(b.count)));
  f.level_cells = static_cast<long>(par::sum(static_cast<double>(b.cells)));
  f.p = par::sum(mine ? b.p : 0.0);
  f.i1 = f.i0 + span, f.j1 = f.j0 + span;
  return f;
}

StateFault FlowSolver::check_state() const {
  prof::Scope t("check_state");
  return locate(0, find_bad_cell(levels_[0]->g, levels_[0]->f, opt_.gas));
}

void FlowSolver::keep_cycle_start() {
  start_valid_ = !in_fmg_;
  if (in_fmg_) return;  // levels_ is a truncated hierarchy there
  const Field4& w = levels_[0]->f.w;
  if (!start_w_.data())
    start_w_ = Field4("w_cycle_start", {w.begin(0), w.end(0) - 1}, {w.begin(1), w.end(1) - 1},
                      {w.begin(2), w.end(2) - 1}, {w.begin(3), w.end(3) - 1});
  Kokkos::deep_copy(start_w_.view(), w.view());
  if (turbulent()) {
    const Field4& nt = levels_[0]->visc.t.nt;
    if (!start_nt_.data())
      start_nt_ =
          Field4("nt_cycle_start", {nt.begin(0), nt.end(0) - 1}, {nt.begin(1), nt.end(1) - 1},
                 {nt.begin(2), nt.end(2) - 1}, {nt.begin(3), nt.end(3) - 1});
    Kokkos::deep_copy(start_nt_.view(), nt.view());
  }
  if (free_) {
    if (!start_free_) start_free_ = std::make_shared<FreeTransition>(*free_);
    *start_free_ = *free_;
  }
  start_iterations_ = iterations_;
  start_work_ = work_units_;
  start_sa_residual_ = sa_residual_;
}

void FlowSolver::restore_cycle_start() {
  Kokkos::deep_copy(levels_[0]->f.w.view(), start_w_.view());
  // The blended dissipation keeps (1 - beta) R_d of the previous stage, and
  // 0 * NaN is NaN: a failed cycle's R_d would poison the rerun's first stage
  // (beta_1 = 1, so a zero R_d gives that stage exactly).
  for (auto& L : levels_) Kokkos::deep_copy(L->f.rd.view(), 0.0);
  if (turbulent()) Kokkos::deep_copy(levels_[0]->visc.t.nt.view(), start_nt_.view());
  if (free_ && start_free_) *free_ = *start_free_;
  iterations_ = start_iterations_;
  work_units_ = start_work_;
  sa_residual_ = start_sa_residual_;
  aux_current_ = false;
  Kokkos::fence();
}

void FlowSolver::probe(int l, const std::string& phase, bool residual) {
  const Level& L = *levels_[l];
  const BadCell b =
      residual ? find_nonfinite_residual(L.g, L.f, opt_.gas) : find_bad_cell(L.g, L.f, opt_.gas);
  if (!b.found) return;
  *probe_ = locate(l, b);
  probe_->phase = phase;
  throw FaultFound{};
}

StateFault FlowSolver::diagnose_cycle() {
  if (!start_valid_) return check_state();
  const long it = iterations_;
  const double wu = work_units_;
  restore_cycle_start();
  StateFault f;
  probe_ = &f;
  try {
    iterate();
  } catch (const FaultFound&) {
  }
  probe_ = nullptr;
  // No fault in the rerun: the residual alone was not finite; the state it
  // left (if any) is checked as usual.
  if (!f.found) f = check_state();
  restore_cycle_start();
  // The cycle counts as run: the counters stay those after the failed cycle.
  iterations_ = it;
  work_units_ = wu;
  return f;
}

// --- viscous hooks -------------------------------------------------------

void FlowSolver::setup_viscous() {
  if (!viscous()) return;
  opt_.bc.no_slip_walls = true;
  for (auto& L : levels_) L->visc = make_viscous_level(L->g, opt_.viscous);
  if (!turbulent()) return;
  // Exact wall distance once per grid on the finest level, restricted to the others.
  set_wall_distance(levels_[0]->g, levels_[0]->visc);
  for (int l = 1; l < levels(); ++l)
    set_wall_distance(levels_[l]->g, levels_[l]->visc, &levels_[l - 1]->g, &levels_[l - 1]->visc);
  const TransitionForcing& tf = opt_.viscous.transition;
  if (tf.free()) {
    transition::FreeStream fs;
    fs.mach = opt_.bc.far.fs.mach;
    fs.reynolds = opt_.viscous.reynolds;
    fs.gamma = opt_.gas.gamma;
    fs.t_inf = opt_.viscous.t_inf;
    fs.p_inf = opt_.bc.far.fs.p;
    fs.rho_inf = opt_.bc.far.fs.rho;
    free_ = std::make_shared<FreeTransition>(tf, fs);
    check_free_transition_wall(wall_faces());
  }
  if (tf.active()) update_transition(true);
}

WallFaceData FlowSolver::wall_faces() {
  const WallFaceData wd = wall_face_data(levels_[0]->g, levels_[0]->f, opt_.bc);
  return decomp_ ? gather_wall_faces(*this, wd) : wd;
}

std::string FlowSolver::update_transition(bool geometric) {
  const TransitionForcing& tf = opt_.viscous.transition;
  if (!turbulent() || !tf.active()) return "";
  // The gathered wall list indexes the finest grid's faces, so the coarse
  // "finest" level of a full-multigrid start keeps the gamma_tr restricted
  // from the geometric start, on one rank as on several (a serial-only
  // update there would make the start depend on the rank count).
  if (in_fmg_) return "";
  if (!geometric) update_auxiliary();
  const WallFaceData wd = wall_faces();
  std::optional<double> up = tf.xtr_upper, lo = tf.xtr_lower;
  if (tf.free()) {
    if (!geometric) return "";  // free transition updates through update_free_transition
    up = lo = tf.xtr_initial;
  }
  const std::string d = update_intermittency(levels_[0]->g, wd, levels_[0]->visc, opt_.viscous,
                                             opt_.bc, decomp_.get(), up, lo, frame_, geometric);
  restrict_intermittency_levels();
  return d;
}

bool FlowSolver::transition_settled() const {
  return !free_ || free_->settled(opt_.viscous.transition.xtr_tolerance);
}

bool FlowSolver::update_free_transition(double omega, long step, double tau) {
  if (!free_) return false;
  const auto t0 = std::chrono::steady_clock::now();
  prof::Scope t("free_transition");
  update_auxiliary();
  const WallFaceData wd = wall_faces();
  const transition::CouplingUpdate& u = free_->update(wd, frame_, omega, iterations_, step, tau);
  if (u.ok) {
    std::vector<double> fg(wd.x.size());
    for (std::size_t k = 0; k < fg.size(); ++k) fg[k] = u.result.faces[k].gamma;
    set_face_intermittency(levels_[0]->g, wd, levels_[0]->visc, decomp_.get(), fg,
                           "free transition");
    restrict_intermittency_levels();
  }
  free_->add_seconds(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return u.ok;
}

void FlowSolver::restrict_intermittency_levels() {
  if (!turbulent() || !opt_.viscous.transition.active()) return;
  for (int l = 1; l < levels(); ++l)
    restrict_intermittency(levels_[l - 1]->g, levels_[l - 1]->visc, levels_[l]->g,
                           levels_[l]->visc);
  Kokkos::fence();
}

void FlowSolver::viscous_step_start(int l) {
  Level& L = *levels_[l];
  viscous_state(L.g, L.f, L.visc, opt_.viscous);
  if (l == 0) update_eddy_viscosity(L.g, L.visc, opt_.viscous);
  viscous_time_step(L.g, L.f, L.visc, opt_.viscous,
                    opt_.lusgs.enabled ? L.cfl_step : L.cfl * cfl_scale_);
}

void FlowSolver::viscous_fluxes(int l, bool state_current) {
  add_physical_dissipation(levels_[l]->g, levels_[l]->f, levels_[l]->visc, opt_.viscous,
                           state_current);
}

void FlowSolver::update_viscous_auxiliary() {
  if (!viscous()) return;
  update_auxiliary();
  Level& L = *levels_[0];
  viscous_state(L.g, L.f, L.visc, opt_.viscous);
  viscous_node_values(L.g, L.visc.v);
  update_eddy_viscosity(L.g, L.visc, opt_.viscous);
  Kokkos::fence();
}

}  // namespace osprey::driver
