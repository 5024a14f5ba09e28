// The steady (pseudo-time) flow solver: the grid-level hierarchy, one
// Runge-Kutta smoothing step, and the FAS multigrid cycle (SPEC §6).
//
// FAS (Jameson 1983; Brandt 1977). With I the volume-weighted state
// restriction, Q the summed residual restriction and R_h the residual of level
// h, the coarse level solves
//     R_H(W_H) + P_H = 0,   P_H = Q [R_h(W_h) + P_h] - R_H(I W_h)   (P_0 = 0)
// and the fine level is corrected by W_h += prolong(W_H - I W_h).
// Dual time stepping (SPEC §7) fits without restructuring: its BDF2 source is
// part of R on every level (FlowFields::time_coef, tsrc), so it is restricted
// through Q like any residual and the cycle stays as written.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "driver/viscous_model.hpp"
#include "kernels/lusgs.hpp"
#include "kernels/reductions.hpp"
#include "kernels/transfer.hpp"
#include "mesh/grid.hpp"

namespace osprey {
struct Decomposition;  // kernels/halo.hpp
}

namespace osprey::driver {

class FreeTransition;  // driver/free_transition.hpp

struct RkScheme {
  std::vector<Real> alpha{0.25, 0.1667, 0.375, 0.5, 1.0};  // seed table 2.1, central
  std::vector<Real> beta{1.0, 0.0, 0.56, 0.0, 0.44};
};

struct MultigridOptions {
  int levels = 1;           // 1 = single grid
  int gamma = 2;            // 1 = V cycle, 2 = W cycle
  int pre_smooth = 1;       // RK steps before restriction on every level
  int post_smooth = 1;      // RK steps after prolongation (0: sawtooth)
  int coarsest_smooth = 4;  // RK steps on the coarsest level per visit
  Real coarse_cfl = -1;     // < 0: same as the fine CFL
  bool smooth_corrections = true;
  Real correction_eps = 0.5;  // implicit smoothing of prolonged corrections
  int fmg_cycles = 0;         // > 0: full-multigrid start with this many cycles per level
};

// Pseudo-time smoother of every level: the explicit hybrid Runge-Kutta step
// (SPEC §6) or LU-SGS (kernels/lusgs.hpp; Euler, laminar and RANS-SA), whose CFL number grows
// geometrically from cfl_start to cfl over `ramp` cycles.
struct LusgsOptions {
  bool enabled = false;
  Real cfl = 1.0e3;
  Real cfl_start = 5.0;
  int ramp = 50;
  // CFL number of the SA pseudo step under LU-SGS (the SA update then takes
  // turbulence.cfl_ratio times it, as with RK): capped separately because
  // the SA source linearisation, unlike the mean-flow operator, does not stay
  // valid for arbitrarily large steps (docs/lusgs.md).
  Real sa_cfl = 4.0;
  // The same in the inner iterations of dual time stepping (the finest
  // level's BDF coefficient is non-zero). Large: with the line-implicit
  // smoother the CT5 case's SA residual then drops 1.3-2.1 orders per real
  // step (median 1.8; 2 in every step with the case file's four fine-level
  // smoothing steps per cycle), where 4 gave 0.4-0.6; the steady TMR case
  // froze at 5 orders with 1000 (docs/lusgs.md).
  Real sa_cfl_unsteady = 1.0e3;
  // SaParams::max_decrease under LU-SGS (RK keeps 1, the plain clip).
  Real sa_max_decrease = 0.5;
  LusgsParams params;
  Real cfl_at(long iteration) const;
};

struct SolverOptions {
  Gas gas;
  Real cfl = 6.0;
  RkScheme rk;
  LusgsOptions lusgs;
  DissipationParams diss;
  SmoothingParams smoothing;
  BoundaryParams bc;
  MultigridOptions mg;
  Real xref = 0.25, yref = 0.0;  // moment reference point
  Real chord = 1.0;
  ViscousOptions viscous;  // laminar / RANS-SA (viscous_model.hpp); Euler by default
};

// Where the state became non-physical (NaN, density or pressure <= 0), in
// the cells of the undivided finest grid: block, and the cells [i0, i1) x
// [j0, j1) that one cell of grid level `level` covers (one cell on level 0).
struct StateFault {
  bool found = false;
  int level = 0;
  int block = -1, i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  Real rho = 0, p = 0;
  long cells = 0, level_cells = 0;  // non-physical cells of the level, and all its cells
  std::string phase;                // the step of the cycle that produced it (diagnose_cycle)
  std::string describe() const;
};

struct Coefficients {
  Real cl = 0, cd = 0, cm = 0, cd_pressure = 0;
  Real cd_friction = 0;  // viscous flow: cd = cd_pressure + cd_friction (cl, cm include friction)
};

// Coarse-level dissipation coefficient for multigrid.coarse_eps2 = auto (< 0;
// docs/multigrid.md): 0.03 halves the cycles of Euler cases with the W(1,1)
// cycle; viscous cases keep 1/16, with which the RANS RAE 2822 case 9
// converges to a steady state (docs/viscous.md).
Real auto_coarse_eps2(bool viscous);

// K copies of `grid` as one grid: case c has the blocks [c nb, (c + 1) nb),
// its connections (the wake cut) among its own blocks (driver/batch_run.hpp).
mesh::Grid replicate_grid(const mesh::Grid& grid, int cases);

// InputError where a batch of several cases cannot run these options (the
// FlowSolver of a batch checks it; PartitionedBatch also where its solvers
// hold one case each, so that --batch accepts the same cases everywhere).
void check_batch_options(const SolverOptions& opt);

class FlowSolver {
 public:
  // `cases` > 1: a batch of that many independent cases of `grid` packed
  // along the block index (replicate_grid), on one rank, Euler flow with the
  // explicit smoother only (driver/batch_run.hpp says why).
  FlowSolver(const mesh::Grid& grid, const SolverOptions& opt, int cases = 1);

  void set_freestream();
  // One multigrid cycle (one RK step on a single grid). Returns the finest-level
  // residual norms of the state the cycle started from.
  ResidualNorms iterate();
  // Full-multigrid start: converge the coarse levels first and interpolate up.
  void full_multigrid_start();

  // Updates p on the finest level (boundary conditions applied) for outputs and forces.
  void update_auxiliary();
  Coefficients coefficients();
  // The first non-physical cell of the finest level's state (collective).
  StateFault check_state() const;
  // After a cycle left a non-physical state (check_state) or a non-finite
  // residual: restores the state the cycle started from, reruns the cycle
  // with a check after every update on every level and returns the first
  // fault (on multigrid the coarse corrections spread one fault over the whole
  // grid within the cycle). The state the cycle started from is restored again
  // afterwards: the last good state, for the diverged-field dump.
  StateFault diagnose_cycle();

  int levels() const { return static_cast<int>(levels_.size()); }

  // --- batched ensembles (driver/batch_run.hpp) ---
  int cases() const { return cases_; }
  int blocks_per_case() const { return levels_[0]->g.ext.nb / cases_; }
  // Finest-level residual norms of each case from the last iterate() (a batch):
  // taken where iterate() takes the whole level's, over the case's blocks.
  const std::vector<ResidualNorms>& case_norms() const { return case_norms_; }
  // Which cases the cycles update (the others keep their state): FlowFields::active.
  void set_active_cases(const std::vector<char>& on);
  const std::vector<char>& active_cases() const { return active_; }
  // Force and moment coefficients about (xref, yref) of every case c with
  // which[c] != 0 (the others: zero), as coefficients() gives them in that
  // case's own run, with one update of the boundaries and pressure for all.
  std::vector<Coefficients> case_coefficients(const std::vector<char>& which, Real xref, Real yref);
  // The same about a reference point of each case's own, (xref[c], yref[c]).
  std::vector<Coefficients> case_coefficients(const std::vector<char>& which,
                                              const std::vector<Real>& xref,
                                              const std::vector<Real>& yref);
  // Cases that differ in their free stream (Mach number, angle of attack; a
  // steady sweep, driver/steady_batch.hpp): the far-field parameters of each
  // case, its blocks set to its free stream. Without it every case has
  // options().bc.far.
  void set_case_freestreams(const std::vector<FarFieldParams>& far);
  const FarFieldParams& case_far(int c) const {
    return case_far_.empty() ? opt_.bc.far : case_far_[c];
  }
  // The far-field point vortex of each case from its lift, Gamma = 0.5 |u_inf| c C_l
  // (set_circulation_from_lift of its own run); cases with on[c] == 0 keep theirs.
  void set_case_circulations_from_lift(const std::vector<Real>& cl, const std::vector<char>& on);
  // Null on one rank; else how the grid is cut over the ranks.
  const Decomposition* decomposition() const { return decomp_.get(); }
  long cells() const;
  double work_units() const { return work_units_; }
  void set_work_units(double w) { work_units_ = w; }  // a restart continues the count
  const Geometry& geometry(int l = 0) const { return levels_[l]->g; }
  const FlowFields& fields(int l = 0) const { return levels_[l]->f; }
  FlowFields& fields(int l = 0) { return levels_[l]->f; }
  const SolverOptions& options() const { return opt_; }
  SolverOptions& options() { return opt_; }
  void set_circulation(Real gamma) { opt_.bc.far.circulation = gamma; }
  // The point vortex of a lift coefficient: Gamma = 0.5 |u_inf| c C_l.
  void set_circulation_from_lift(Real cl) {
    set_circulation(0.5 * opt_.bc.far.fs.mach * opt_.chord * cl);
  }

  // --- viscous flow (viscous_model.hpp) ---
  bool viscous() const { return opt_.viscous.viscous(); }
  bool turbulent() const { return opt_.viscous.turbulent(); }
  const ViscousLevel& viscous_level(int l = 0) const { return levels_[l]->visc; }
  // Cell and node states and mu_T of the finest level for outputs (after update_auxiliary).
  void update_viscous_auxiliary();
  // Forced transition: recomputes gamma_tr from the current wall pressure
  // (`geometric`: from the geometry alone); returns a description. Free
  // transition, `geometric`: gamma_tr of the initial x_tr (the start).
  std::string update_transition(bool geometric = false);
  // Free transition (transition.mode = "free"; driver/free_transition.hpp):
  // null in the other modes.
  const FreeTransition* free_transition() const { return free_.get(); }
  FreeTransition* free_transition() { return free_.get(); }
  // One free-transition update from the current flow with relaxation omega,
  // then gamma_tr on every level (mu_T follows at the next step). A steady
  // run makes it from iterate() every transition.update_interval cycles
  // from cycle transition.first_update on (not in the full-multigrid start);
  // an unsteady run once per real step (`step`, `tau` label the record).
  // Collective (the wall faces are gathered). Returns whether it succeeded.
  bool update_free_transition(double omega, long step, double tau);
  // Steady convergence of the transition locations: true without free
  // transition, else x_tr moved less than transition.xtr_tolerance over the
  // last 10 updates (FreeTransition::settled).
  bool transition_settled() const;
  // Whether iterate() makes the steady free-transition updates (unsteady
  // runs switch them off and update once per real step).
  void set_transition_on_cycles(bool on) { transition_cycles_ = on; }
  // Body frame of the airfoil (x/c of the transition locations); a moving
  // grid sets it with every motion. Default: leading edge at the origin,
  // chord options().chord, no rotation.
  void set_body_frame(const transition::BodyFrame& f) { frame_ = f; }
  const transition::BodyFrame& body_frame() const { return frame_; }
  // Wall faces of the finest level in the order and indexing of the
  // undivided grid (gather_wall_faces on several ranks; collective there),
  // after update_auxiliary.
  WallFaceData wall_faces();
  // RMS of the SA residual of the last fine-level step (0 without SA).
  Real turbulence_residual() const { return sa_residual_; }

  // --- restart (unsteady checkpoints) ---
  // Cycles run so far: they time the forced-transition updates, so a restart
  // continues the count.
  long iterations() const { return iterations_; }
  void set_iterations(long n) { iterations_ = n; }
  // Multiplies the pseudo-time CFL number of every level and smoother (RK,
  // LU-SGS and its SA step) by `s`: a real step redone after its inner
  // iterations broke (UnsteadyRun::step, unsteady.cfl_retries). 1 by default.
  void set_cfl_scale(Real s) { cfl_scale_ = s; }
  // After gamma_tr of the finest level was set from outside (a checkpoint):
  // the coarse levels' copies, as update_transition makes them.
  void restrict_intermittency_levels();

 private:
  struct Level {
    Geometry g;
    FlowFields f;
    Field4 w_restricted;  // I W_h at the start of the coarse visit
    Field4 rsum;          // Q [R_h + P_h]
    Field4 weights;       // prolongation weights from the next coarser level to this one
    DissipationParams diss;
    Real cfl = 0;
    Real cfl_step = 0;  // LU-SGS: the ramped CFL number of the current step
    ViscousLevel visc;  // viscous and SA fields (empty for Euler)
  };
  // Residual R(W) + P (+ time source) of level l into f.res, dissipation fully
  // re-evaluated. Counts one residual evaluation.
  // `ghosts_current`: the ghosts already hold the boundary values of the
  // present state (a coarse level entered right after its residual was taken),
  // so the first boundary fill and halo exchange are skipped.
  void evaluate_residual(int l, bool ghosts_current = false);
  // The one residual sequence of every smoother and of the restriction:
  // boundary fill (unless `ghosts_current`), then the fused inviscid pass
  // (kernels/flow_fields.hpp, fused_residual) or, for viscous flow, the
  // separate kernels through stored face fluxes; `st` says which stage.
  struct StageSpec {
    bool dissipation = true;  // beta > 0: the dissipative fluxes are evaluated
    Real beta = 1.0;          // R_d = beta D + (1 - beta) R_d
    bool time_step = false;   // first stage of a step: the local time step
    bool scale = false;       // res scaled by dt / vol (time-step scaled smoothing)
  };
  void residual(int l, const StageSpec& st, bool ghosts_current);
  // One hybrid multistage step on level l; the first stage's residual
  // norms are returned when `norms` is set.
  void rk_step(int l, ResidualNorms* norms, bool ghosts_current = false);
  // The LU-SGS alternative of rk_step (options().lusgs.enabled).
  void lusgs_step(int l, ResidualNorms* norms, bool ghosts_current);
  void cycle(int l, ResidualNorms* norms, bool ghosts_current = false);
  void fill_bcs(int l);
  void count_work(int l, int evaluations);
  // Viscous hooks (no-ops for Euler).
  void setup_viscous();
  void viscous_step_start(int l);
  void viscous_fluxes(int l, bool state_current);

  // Fault location (diagnose_cycle): the state at the start of the latest
  // cycle, and during the rerun the probe that checks every update.
  void keep_cycle_start();
  void restore_cycle_start();
  // `residual`: checks f.res for non-finite values instead of the state.
  void probe(int l, const std::string& phase, bool residual = false);
  StateFault locate(int l, const BadCell& b) const;
  Field4 start_w_, start_nt_;
  std::shared_ptr<FreeTransition> start_free_;
  long start_iterations_ = 0;
  double start_work_ = 0;
  Real start_sa_residual_ = 0;
  StateFault* probe_ = nullptr;
  bool start_valid_ = false, in_fmg_ = false;

  long iterations_ = 0;
  Real cfl_scale_ = 1.0;
  Real sa_residual_ = 0;
  std::shared_ptr<FreeTransition> free_;
  bool transition_cycles_ = true;
  transition::BodyFrame frame_;
  // More than one rank: this rank's pieces of the grid (kernels/halo.hpp).
  std::shared_ptr<const Decomposition> decomp_;
  long global_cells_ = 0;
  // Decomposed runs: update_auxiliary is collective (halo exchange), so a
  // repeated call on an unchanged state (root-only outputs) must not exchange.
  bool aux_current_ = false;
  long local_cells() const;

  int cases_ = 1;
  bool batch_ = false;  // cases_ > 1
  std::vector<ResidualNorms> case_norms_;
  std::vector<char> active_;
  std::vector<int> case_wall_begin_;      // wall faces [begin[c], begin[c + 1]) of case c
  std::vector<FarFieldParams> case_far_;  // set_case_freestreams (empty: opt_.bc.far)
  void upload_case_far();
  // Case c's coefficients from the current pressure (after update_auxiliary).
  Coefficients case_wall_coefficients(int c, Real xref, Real yref) const;
  Coefficients to_coefficients(const WallForces& wf, const FreeStream& fs) const;

  SolverOptions opt_;
  std::vector<std::unique_ptr<Level>> levels_;
  double work_units_ = 0;
  double fine_cells_ = 1;
};

}  // namespace osprey::driver
