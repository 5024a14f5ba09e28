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

// The inputs of a case (its file and every file option) and the outputs of
// `osprey run` in its folder, for refuse_overwriting_inputs.
std::vector<std::string> case_inputs(const Schema& schema, const Config& cfg,
                                     const std::string& case_file) {
  std::vector<std::string> in{case_file};
  for (const OptionSpec& o : schema.options())
    if (o.type == OptType::File && cfg.has(o.key) && o.key != "run.restart" &&
        o.key != "unsteady.restart")  // continuing in place replaces the checkpoint read
      in.push_back(cfg.file(o.key));
  return in;
}
const std::vector<std::string> kRunOutputs = {
    "case.toml",       "summary.json",  "history.csv", "surface.csv",   "flow.h5",
    "flow.xdmf",       "checkpoint.h5", "diverged.h5", "diverged.xdmf", "cp.png",
    "convergence.png", "response.csv",  "steps.csv",   "peaks.csv",     "checkpoint.bin",
    "transition.csv",  "transition.png"};

int run_case(const RunArgs& a) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  Schema schema;
  declare_case_options(schema);
  const Config cfg = Config::load(schema, a.case_file, a.sets);
  const RunControl rc = run_control(cfg);
  std::string name = rc.name.empty() ? std::filesystem::path(a.case_file).stem().string() : rc.name;
  std::string out = a.out_dir;
  if (out.empty()) out = cfg.string("output.directory");
  if (out.empty()) out = "out/" + name;
  refuse_overwriting_inputs(out, kRunOutputs, case_inputs(schema, cfg, a.case_file));
  par::root_only([&] {
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw IoError(out + ": cannot create the output folder: " + ec.message());
    remove_stale_temporaries(out);
  });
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

  long it0 = 0;
  double r0 = 0;  // density residual of the first iteration (the reference of the drop)
  std::ostringstream hist;
  hist.precision(10);
  const std::string hist_header = std::string("iteration,work_units,wall_s,res_rho,res_rhou,") +
                                  "res_rhov,res_rhoE,drop,cl,cd,cm" +
                                  (solver.turbulent() ? ",res_nut" : "") + "\n";
  if (!rc.restart_file.empty()) {
    const SteadyRestart rs = restart_steady(solver, rc.restart_file);
    it0 = rs.iteration;
    r0 = rs.residual_reference;
    // The history continues the checkpoint's, so history.csv covers the whole run.
    hist << (rs.history.compare(0, hist_header.size(), hist_header) == 0 ? rs.history
                                                                         : hist_header);
    say("restarted from " + rc.restart_file + " at iteration " + std::to_string(it0) +
        (rs.verified ? "" : " (the file has no checksum: written by an older osprey)"));
    if (!rs.note.empty()) say("note: " + rs.note);
  } else {
    hist << hist_header;
    solver.full_multigrid_start();
  }
  const std::string ckpt = out + "/checkpoint.h5";
  const bool decomposed = solver.decomposition() != nullptr;

  SteadyIterator iter(solver, it0, r0);
  long it = it0;
  double drop = 0;
  Coefficients co;
  auto last_print = clock::now();
  const double t_loop0 = std::chrono::duration<double>(clock::now() - t0).count();
  auto write_history = [&] {
    par::root_only([&] { write_file_atomic(out + "/history.csv", hist.str()); });
  };
  // Free transition: one row per update (transition.csv), written with the
  // history (the checkpoint holds the same text).
  auto write_transition = [&] {
    if (const FreeTransition* ft = solver.free_transition())
      par::root_only([&] { write_file_atomic(out + "/transition.csv", ft->csv()); });
  };
  auto write_checkpoint = [&] {
    write_steady_checkpoint(solver, ckpt, it, iter.reference(), hist.str());
    write_history();  // a kill loses no more of history.csv than of the run
    write_transition();
  };
  // summary.json; `status`: completed, interrupted (signal) or diverged.
  auto write_summary = [&](const std::string& status, const std::string& why) {
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    const long iters = it - it0;
    nlohmann::json j;
    j["case"] = name;
    j["status"] = status;
    if (!why.empty()) j["stopped_by"] = why;
    j["cells"] = solver.cells();
    j["iterations"] = it;
    j["cycles"] = iters;
    j["first_iteration"] = it0;
    j["multigrid_levels"] = solver.levels();
    j["work_units"] = solver.work_units();
    j["residual_drop"] = drop;
    j["rate_per_cycle"] = iters > 0 ? std::pow(10.0, -drop / static_cast<double>(iters)) : 1.0;
    j["converged"] = drop >= rc.target_drop && solver.transition_settled();
    j["cl"] = co.cl;
    j["cd"] = co.cd;
    j["cm"] = co.cm;
    j["cd_pressure"] = co.cd_pressure;
    j["cd_friction"] = co.cd_friction;
    if (solver.viscous()) {
      j["flow_model"] = cfg.string("flow.model");
      j["reynolds"] = opt.viscous.reynolds;
      // NASA TMR flat plate: C_f at x = 0.97 (TMR reports x = 0.97008).
      if (cfg.string("grid.source") == "flatplate")
        if (auto cf = skin_friction_at(solver, 0.97)) j["cf_x097"] = *cf;
    }
    add_transition_summary(solver, j, wall);
    j["mach"] = opt.bc.far.fs.mach;
    j["alpha_deg"] = cfg.real("flow.alpha_deg");
    j["wall_seconds"] = wall;
    j["ranks"] = Environment::size();
    j["threads"] = compat::concurrency<ExecSpace>();
    par::root_only([&] { write_file_atomic(out + "/summary.json", j.dump(2) + "\n"); });
  };
  // After every cycle: the history row, progress, the stop signal, checkpoints.
  auto each = [&](const SteadyIterator::Step& st, SteadyIterator& si) {
    it = st.iteration;
    drop = st.drop;
    const ResidualNorms& n = st.norms;
    const bool done =
        (drop >= rc.target_drop && solver.transition_settled()) || it == it0 + rc.max_iterations;
    const bool hist_row = (it - it0) % rc.history_interval == 0 || done;
    const auto now = clock::now();
    const bool print = tty ? std::chrono::duration<double>(now - last_print).count() > 0.25
                           : ((it - it0) % 100 == 0);
    if (hist_row || print) co = si.coefficients();
    const double wall = std::chrono::duration<double>(now - t0).count();
    if (hist_row) {
      hist << it << "," << solver.work_units() << "," << wall << "," << n.rms[0] << "," << n.rms[1]
           << "," << n.rms[2] << "," << n.rms[3] << "," << drop << "," << co.cl << "," << co.cd
           << "," << co.cm;
      if (solver.turbulent()) hist << "," << solver.turbulence_residual();
      hist << "\n";
    }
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
      write_summary("interrupted", signal_name(sig));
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
    write_summary("diverged", e.what());
    throw DivergenceError(m.str());
  }
  if (tty && root) std::cout << "\n";
  co = solver.coefficients();
  write_checkpoint();
  if (cfg.boolean("output.flow_file"))
    write_flow_file(solver, out + "/flow.h5", flow_file_data(solver, true), true);
  write_surface_csv(solver, out + "/surface.csv");  // every rank (decomposed: gathered)
  write_summary("completed", "");
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  bool plots = false;
  if (root && cfg.boolean("output.plots")) {
    plots =
        run_plot_script("plot_case.py", {out + "/surface.csv", out + "/history.csv", out}, a.quiet);
    if (solver.free_transition())
      run_plot_script("plot_transition.py",
                      {out + "/surface.csv", out + "/summary.json", out + "/transition.csv", out},
                      a.quiet);
  }
  if (const FreeTransition* ft = solver.free_transition()) say(ft->describe());
  // The same counts as summary.json: iterations (of the whole run), cycles (of this process).
  say("done: " + std::to_string(it) + " iterations" +
      (it0 > 0 ? " (" + std::to_string(it - it0) + " in this run, restarted at " +
                     std::to_string(it0) + ")"
               : "") +
      ", residual drop " + fmt(drop, 3) + " orders, cl " + fmt(co.cl, 6) + ", cd " + fmt(co.cd, 6) +
      ", cm " + fmt(co.cm, 6) + ", " + fmt(wall, 3) + " s");
  say("outputs in " + out + ": summary.json history.csv surface.csv" +
      std::string(cfg.boolean("output.flow_file") ? " flow.h5 flow.xdmf" : "") +
      (plots ? " cp.png convergence.png" : ""));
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
