// `osprey run` for case.type = forced | aeroelastic (unsteady_run.hpp): the
// steady start (or a restart), the real-time loop with progress, checkpoints
// every unsteady.checkpoint_interval steps, and the outputs: response.csv
// (tau,h_over_b,alpha_deg,eta1,eta2,cl,cm,cd; cm about the elastic axis),
// steps.csv (inner cycles, residual drop and convergence of every real step),
// summary.json (the structure library's analysis: growth_rate,
// frequency_ratio, ...; forced runs: the periodicity of the last cycles),
// checkpoint.bin, surface.csv of the final state and plots.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/environment.hpp"
#include "driver/free_transition.hpp"
#include "driver/interrupt.hpp"
#include "driver/plotting.hpp"
#include "driver/response_json.hpp"
#include "driver/run_outputs.hpp"
#include "driver/unsteady_run.hpp"
#include "kernels/parallel.hpp"
#include "mesh/grid_options.hpp"
#include "structure/structure_options.hpp"

namespace osprey::driver {
namespace {

using nlohmann::json;
namespace st = osprey::structure;

// Largest difference of C_l and C_m between the last two periods of a forced
// run (0 when fewer than two periods were run): how periodic the loops are.
void periodicity(const st::ResponseSeries& r, long steps_per_period, double& dcl, double& dcm) {
  dcl = dcm = std::numeric_limits<double>::quiet_NaN();
  const long n = static_cast<long>(r.size());
  if (!r.has_loads || n < 2 * steps_per_period + 1) return;
  dcl = dcm = 0;
  for (long k = n - steps_per_period; k < n; ++k) {
    dcl = std::max(dcl, std::abs(r.cl[k] - r.cl[k - steps_per_period]));
    dcm = std::max(dcm, std::abs(r.cm[k] - r.cm[k - steps_per_period]));
  }
}

}  // namespace

int run_unsteady_case(const Config& cfg, const std::string& case_file, const std::string& out,
                      bool quiet) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const bool root = Environment::root();
  const bool tty = !quiet && isatty(fileno(stdout));
  auto say = [&](const std::string& m) {
    if (root && !quiet) std::cout << m << std::endl;
  };
  const std::string type = cfg.string("case.type");
  const UnsteadySettings u = unsteady_settings(cfg);
  const RunControl rc = run_control(cfg);
  const st::TypicalSection section(st::section_from_config(cfg));
  const st::MotionSpec motion = st::motion_from_config(cfg);
  const mesh::Grid grid = mesh::build_grid(cfg);
  FlowSolver solver(grid, solver_options(cfg));
  UnsteadyRun run(solver, section, motion, st::start_from_config(cfg), u);
  say("osprey run " + case_file + " (" + type + "): " + std::to_string(solver.cells()) +
      " cells, " + std::to_string(solver.levels()) + " level(s), M " +
      std::to_string(solver.options().bc.far.fs.mach) + ", dtau " + std::to_string(run.dtau()) +
      " (" + std::to_string(run.total_steps()) + " real steps), reference omega/omega_alpha " +
      std::to_string(run.reference_omega()));
  par::root_only([&] { write_file_atomic(out + "/case.toml", cfg.dump()); });

  json steady;
  if (!u.restart.empty()) {
    run.read_checkpoint(u.restart);
    say("restarted from " + u.restart + " at real step " + std::to_string(run.steps_done()));
  } else {
    solver.full_multigrid_start();
    SteadyResult sr;
    try {
      sr = run.start(rc.max_iterations, rc.target_drop);
    } catch (const Interrupted& e) {
      par::root_only([&] {
        write_file_atomic(out + "/summary.json",
                          json{{"status", "interrupted"},
                               {"stopped_by", signal_name(e.signal())},
                               {"note", "stopped in the steady start: no checkpoint"}}
                                  .dump(2) +
                              "\n");
      });
      throw Interrupted(e.signal(), std::string(e.what()) +
                                        ": no checkpoint (the real-time part had not started)");
    }
    steady = {{"iterations", sr.iterations}, {"residual_drop", sr.drop},
              {"converged", sr.converged},   {"cl", run.loads().cl},
              {"cm_ea", run.loads().cm_ea},  {"cd", run.loads().cd}};
    say("steady start: " + std::to_string(sr.iterations) + " cycles, drop " +
        std::to_string(sr.drop) + ", cl " + std::to_string(run.loads().cl));
  }
  const std::string ckpt = out + "/checkpoint.bin";
  const auto t_loop = clock::now();
  const long first = run.steps_done();
  const bool decomposed = solver.decomposition() != nullptr;
  auto last_print = clock::now();
  // The checkpoint and the records of the steps so far, together: a kill
  // loses no more of response.csv and steps.csv than of the run.
  auto write_checkpoint = [&] {
    run.write_checkpoint(ckpt);
    par::root_only([&] {
      write_file_atomic(out + "/response.csv", run.response_csv());
      write_file_atomic(out + "/steps.csv", run.steps_csv());
      if (const FreeTransition* ft = solver.free_transition())
        write_file_atomic(out + "/transition.csv", ft->csv());
    });
  };
  int stopped_by = 0;
  while (!run.done()) {
    StepReport r;
    try {
      r = run.step();
    } catch (const DivergenceError& e) {
      std::ostringstream m;
      m << e.what() << "; last good checkpoint: "
        << (std::filesystem::exists(ckpt) ? ckpt : std::string("none written"));
      write_diverged_state(solver, out + "/diverged.h5", run.fault());
      m << "; state before the failing cycle: " << out << "/diverged.xdmf (cell field 'diverged')";
      par::root_only([&] {
        write_file_atomic(out + "/response.csv", run.response_csv());
        write_file_atomic(out + "/steps.csv", run.steps_csv());
        write_file_atomic(out + "/summary.json",
                          json{{"status", "diverged"},
                               {"message", e.what()},
                               {"real_steps", run.steps_done()},
                               {"planned_steps", run.total_steps()},
                               {"retried_steps", run.retried_steps()},
                               {"checkpoint", std::filesystem::exists(ckpt) ? ckpt : ""}}
                                  .dump(2) +
                              "\n");
      });
      throw DivergenceError(m.str());
    }
    if (r.retries > 0 && root && !quiet)
      std::cout << (tty ? "\n" : "") << run.retry_note(r) << std::endl;
    if (u.checkpoint_interval > 0 && r.step % u.checkpoint_interval == 0) write_checkpoint();
    if (u.surface_interval > 0 && r.step % u.surface_interval == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "/surface_%06ld.csv", r.step);
      write_surface_csv(solver, out + name);  // the wall C_p of the moving section (collective)
    }
    const auto now = clock::now();
    const bool print =
        tty ? std::chrono::duration<double>(now - last_print).count() > 0.5 : (r.step % 50 == 0);
    if (print && root && !quiet) {
      const double el = std::chrono::duration<double>(now - t_loop).count();
      const double per = el / std::max<long>(1, r.step - first);
      std::ostringstream l;
      const auto& rs = run.response();
      l << "step " << r.step << "/" << run.total_steps() << "  tau " << r.tau << "  cycles "
        << r.cycles << "  drop " << r.drop << "  h/b " << rs.h_over_b.back() << "  alpha "
        << rs.alpha_deg.back() << "  cl " << rs.cl.back() << "  " << per << " s/step, left "
        << per * (run.total_steps() - r.step) << " s";
      if (tty)
        std::cout << "\r" << l.str() << "   " << std::flush;
      else
        std::cout << l.str() << std::endl;  // a log file shows progress as it happens
      last_print = now;
    }
    if (!run.done() && (stopped_by = stop_signal(decomposed)) != 0) break;
  }
  if (tty && root) std::cout << "\n";
  const double loop_s = std::chrono::duration<double>(clock::now() - t_loop).count();
  write_checkpoint();
  write_surface_csv(solver, out + "/surface.csv");  // collective (decomposed: gathered)
  if (stopped_by != 0) {
    par::root_only([&] {
      json j{{"status", "interrupted"},
             {"stopped_by", signal_name(stopped_by)},
             {"real_steps", run.steps_done()},
             {"planned_steps", run.total_steps()},
             {"checkpoint", ckpt}};
      write_file_atomic(out + "/summary.json", j.dump(2) + "\n");
    });
    throw Interrupted(stopped_by, signal_name(stopped_by) + " after real step " +
                                      std::to_string(run.steps_done()) + ": wrote " + ckpt +
                                      ", response.csv, steps.csv and summary.json; continue with "
                                      "--set unsteady.restart=" +
                                      ckpt);
  }
  // summary.json, peaks.csv and the plots on rank 0; its errors reach every rank.
  par::root_only([&] {
    json j;
    j["case"] = cfg.string("case.name").empty() ? std::filesystem::path(case_file).stem().string()
                                                : cfg.string("case.name");
    j["status"] = "completed";
    j["type"] = type;
    j["cells"] = solver.cells();
    j["multigrid_levels"] = solver.levels();
    j["mach"] = solver.options().bc.far.fs.mach;
    j["vf"] = section.params().vf;
    j["mu"] = section.params().mu;
    j["elastic_axis_a"] = section.params().a;
    j["dtau"] = run.dtau();
    j["dt_flow"] = run.dt_flow();
    j["real_steps"] = run.steps_done();
    j["planned_steps"] = run.total_steps();
    j["stopped_at_lco"] = run.stopped_at_lco();
    j["reference_omega"] = run.reference_omega();
    j["inner_cycles_total"] = run.total_cycles();
    j["inner_cycles_mean"] =
        run.steps_done() > 0 ? static_cast<double>(run.total_cycles()) / run.steps_done() : 0.0;
    j["unconverged_steps"] = run.unconverged_steps();
    j["retried_steps"] = run.retried_steps();  // redone at a smaller CFL (unsteady.cfl_retries)
    j["inner_drop_target"] = u.inner_drop;
    j["inner_max"] = u.inner_max;
    j["first_step"] = u.first_step_bdf2 ? "bdf2" : "backward_euler";
    if (!steady.is_null()) j["steady_start"] = steady;
    j["free_from"] = json_number(run.free_from());
    if (type == "aeroelastic") {
      st::ResponseSummary s;
      try {
        s = run.analyze();
      } catch (const InputError& e) {  // e.g. a record that ends before the release
        s.notes.push_back(e.what());
        s.classification = "undetermined";
      }
      add_response_summary(j, s);
      write_file_atomic(out + "/peaks.csv", response_peaks_csv(s));
    } else {
      double dcl, dcm;
      const long spp = std::lround(2.0 * M_PI / run.reference_omega() / run.dtau());
      periodicity(run.response(), spp, dcl, dcm);
      j["steps_per_period"] = spp;
      j["periodicity_dcl"] = json_number(dcl);
      j["periodicity_dcm"] = json_number(dcm);
      j["reduced_frequency"] = motion.sinusoid.reduced_frequency;
    }
    j["loop_seconds"] = loop_s;
    j["seconds_per_step"] = run.steps_done() > first ? loop_s / (run.steps_done() - first) : 0.0;
    j["wall_seconds"] = std::chrono::duration<double>(clock::now() - t0).count();
    j["threads"] = compat::concurrency<ExecSpace>();
    add_transition_summary(solver, j, std::chrono::duration<double>(clock::now() - t0).count());
    write_file_atomic(out + "/summary.json", j.dump(2) + "\n");
    if (cfg.boolean("output.plots")) {
      if (type == "aeroelastic")
        run_plot_script("plot_response.py",
                        {out + "/response.csv", out + "/summary.json", out + "/peaks.csv", out},
                        quiet);
      else
        run_plot_script("plot_loops.py", {out + "/response.csv", out}, quiet);
      if (solver.free_transition())  // x_tr(t) and its loops over alpha
        run_plot_script("plot_transition_loops.py", {out + "/response.csv", out}, quiet);
    }
    if (const FreeTransition* ft = solver.free_transition()) say(ft->describe());
    if (run.stopped_at_lco())
      say("stopped at the limit cycle (unsteady.stop_at_lco) after " +
          std::to_string(run.steps_done()) + " of " + std::to_string(run.total_steps()) + " steps");
    say("done: " + std::to_string(run.steps_done()) + " real steps, " +
        std::to_string(run.total_cycles()) + " cycles, " + std::to_string(loop_s) +
        " s; outputs in " + out);
  });
  return 0;
}

}  // namespace osprey::driver
