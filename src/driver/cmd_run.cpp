// `osprey run CASE.toml [-o DIR] [--set section.key=value ...] [--quiet]`:
// set-up, the steady iteration loop with monitoring, checkpoints and divergence
// stops, and the outputs (summary.json, history.csv, surface.csv, flow.h5/.xdmf, plots).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/commands.hpp"
#include "driver/environment.hpp"
#include "driver/free_transition.hpp"
#include "driver/interrupt.hpp"
#include "driver/parallel_outputs.hpp"
#include "driver/plotting.hpp"
#include "driver/run_outputs.hpp"
#include "driver/steady_case.hpp"
#include "driver/steady_run.hpp"
#include "driver/unsteady_run.hpp"
#include "driver/viscous_outputs.hpp"
#include "kernels/halo.hpp"
#include "kernels/parallel.hpp"
#include "mesh/grid_options.hpp"

namespace osprey::driver {
namespace {

struct RunArgs {
  std::string case_file;
  std::string out_dir;
  std::vector<std::string> sets;
  bool quiet = false;
};

std::string fmt(double v, int prec = 6) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  char b[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else
    std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  return b;
}

int run_case(const RunArgs& a) {
  using clock = std::chrono::steady_clock;
  SteadyCase sc = open_case(a.case_file, a.out_dir, a.sets, a.quiet);
  const Config& cfg = sc.cfg;
  const RunControl& rc = sc.rc;
  const std::string& out = sc.out;
  const auto t0 = sc.t0;
  const bool root = Environment::root();
  const bool tty = !a.quiet && isatty(fileno(stdout));
  auto say = [&](const std::string& m) {
    if (root && !a.quiet) std::cout << m << std::endl;
  };

  // Real-time cases (forced motion, aeroelastic) have their own loop (unsteady_run.hpp).
  if (cfg.string("case.type") != "steady") return run_unsteady_case(cfg, a.case_file, out, a.quiet);

  const mesh::Grid grid = mesh::build_grid(cfg);
  SolverOptions opt = solver_options(cfg);
  FlowSolver solver(grid, opt);
  say("osprey run " + a.case_file + ": " + std::to_string(solver.cells()) + " cells, " +
      std::to_string(solver.levels()) + " grid level(s), M " + fmt(opt.bc.far.fs.mach) +
      ", alpha " + fmt(cfg.real("flow.alpha_deg")) + " deg");
  if (const Decomposition* d = solver.decomposition()) say("decomposition: " + d->part.describe());
  par::root_only([&] { write_file_atomic(out + "/case.toml", cfg.dump()); });

  double r0 = 0;  // density residual of the first iteration (the reference of the drop)
  const std::string hist_header = history_header(solver.turbulent());
  if (!rc.restart_file.empty()) {
    const SteadyRestart rs = restart_steady(solver, rc.restart_file);
    sc.it0 = rs.iteration;
    r0 = rs.residual_reference;
    // The history continues the checkpoint's, so history.csv covers the whole run.
    sc.hist =
        rs.history.compare(0, hist_header.size(), hist_header) == 0 ? rs.history : hist_header;
    say("restarted from " + rc.restart_file + " at iteration " + std::to_string(sc.it0) +
        (rs.verified ? "" : " (the file has no checksum: written by an older osprey)"));
    if (!rs.note.empty()) say("note: " + rs.note);
  } else {
    sc.hist = hist_header;
    solver.full_multigrid_start();
  }
  const std::string ckpt = out + "/checkpoint.h5";
  const bool decomposed = solver.decomposition() != nullptr;

  SteadyIterator iter(solver, sc.it0, r0);
  sc.it = sc.it0;
  const long it0 = sc.it0;
  long& it = sc.it;
  double& drop = sc.drop;
  Coefficients& co = sc.co;
  auto last_print = clock::now();
  const double t_loop0 = std::chrono::duration<double>(clock::now() - t0).count();
  auto write_history = [&] {
    par::root_only([&] { write_file_atomic(out + "/history.csv", sc.hist); });
  };
  // Free transition: one row per update (transition.csv), written with the
  // history (the checkpoint holds the same text).
  auto write_transition = [&] {
    if (const FreeTransition* ft = solver.free_transition())
      par::root_only([&] { write_file_atomic(out + "/transition.csv", ft->csv()); });
  };
  auto write_checkpoint = [&] {
    write_steady_checkpoint(solver, ckpt, it, iter.reference(), sc.hist);
    write_history();  // a kill loses no more of history.csv than of the run
    write_transition();
  };
  // After every cycle: the history row, progress, the stop signal, checkpoints.
  auto each = [&](const SteadyIterator::Step& st, SteadyIterator& si) {
    it = st.iteration;
    drop = st.drop;
    const bool done =
        (drop >= rc.target_drop && solver.transition_settled()) || it == it0 + rc.max_iterations;
    const bool hist_row = (it - it0) % rc.history_interval == 0 || done;
    const auto now = clock::now();
    const bool print = tty ? std::chrono::duration<double>(now - last_print).count() > 0.25
                           : ((it - it0) % 100 == 0);
    if (hist_row || print) co = si.coefficients();
    const double wall = std::chrono::duration<double>(now - t0).count();
    if (hist_row) append_history_row(sc, solver, wall, st.norms);
    if (print && root && !a.quiet) {
      const double el = wall - t_loop0;
      const double ips = (it - it0) / std::max(el, 1e-9);
      const double rate = drop / std::max(el, 1e-9);  // orders per second
      const double left = std::min((it0 + rc.max_iterations - it) / ips,
                                   rate > 0 ? (rc.target_drop - drop) / rate : 1e30);
      std::ostringstream l;
      l << "it " << it << "  drop " << fmt(drop, 3) << "  cl " << fmt(co.cl, 6) << "  cd "
        << fmt(co.cd, 6) << "  " << fmt(ips, 3) << " it/s  left " << hms(left);
      if (tty)
        std::cout << "\r" << l.str() << "   " << std::flush;
      else
        std::cout << l.str() << std::endl;  // a log file shows progress as it happens
      last_print = now;
    }
    if (done) return SteadyAction::Stop;
    if (const int sig = stop_signal(decomposed)) {
      if (tty && root) std::cout << "\n";
      co = solver.coefficients();
      write_checkpoint();
      write_steady_summary(sc, solver, "interrupted", signal_name(sig));
      throw Interrupted(sig, signal_name(sig) + " at iteration " + std::to_string(it) + ": wrote " +
                                 ckpt +
                                 ", history.csv and summary.json; continue with "
                                 "--set run.restart=" +
                                 ckpt);
    }
    if (rc.checkpoint_interval > 0 && (it - it0) % rc.checkpoint_interval == 0) write_checkpoint();
    return SteadyAction::Continue;
  };
  try {
    converge(iter, rc.max_iterations, rc.target_drop, each);
  } catch (const DivergenceError& e) {
    it = iter.iteration();
    std::ostringstream m;
    m << e.what() << "; last good checkpoint: "
      << (std::filesystem::exists(ckpt) ? ckpt : std::string("none written"));
    // The state the failing cycle started from, its broken cells marked, for
    // a look in ParaView; the checkpoint stays untouched.
    write_diverged_state(solver, out + "/diverged.h5", iter.fault());
    m << "; state before the failing cycle: " << out << "/diverged.xdmf (cell field 'diverged')";
    write_history();
    write_transition();
    write_steady_summary(sc, solver, "diverged", e.what());
    throw DivergenceError(m.str());
  }
  if (tty && root) std::cout << "\n";
  finish_steady_case(sc, solver, iter.reference());
  return 0;
}

}  // namespace

int run_case_file(const std::string& case_file, const std::string& out_dir,
                  const std::vector<std::string>& sets, bool quiet) {
  return run_case(RunArgs{case_file, out_dir, sets, quiet});
}

void add_run_command(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run a case file");
  cmd->add_option("case", args->case_file, "Case file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->out_dir,
                  "Output folder (default: [output] directory or out/<case>)");
  cmd->add_option("--set", args->sets, "Override a case key: section.key=value (repeatable)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress output");
  cmd->callback([args, &result]() { result.exit_code = run_case(*args); });
}

}  // namespace osprey::driver
