#include "driver/steady_case.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/environment.hpp"
#include "driver/free_transition.hpp"
#include "driver/parallel_outputs.hpp"
#include "driver/plotting.hpp"
#include "driver/run_outputs.hpp"
#include "driver/viscous_outputs.hpp"
#include "kernels/parallel.hpp"

namespace osprey::driver {
namespace {

std::string fmt(double v, int prec = 6) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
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

}  // namespace

const Schema& run_schema() {
  static const Schema schema = [] {
    Schema s;
    declare_case_options(s);
    return s;
  }();
  return schema;
}

SteadyCase open_case(const std::string& case_file, const std::string& out_dir,
                     const std::vector<std::string>& sets, bool quiet) {
  SteadyCase s;
  s.cfg = Config::load(run_schema(), case_file, sets);
  s.case_file = case_file;
  s.out = out_dir;
  s.quiet = quiet;
  s.t0 = std::chrono::steady_clock::now();
  s.rc = run_control(s.cfg);
  s.name = s.rc.name.empty() ? std::filesystem::path(case_file).stem().string() : s.rc.name;
  if (s.out.empty()) s.out = s.cfg.string("output.directory");
  if (s.out.empty()) s.out = "out/" + s.name;
  refuse_overwriting_inputs(s.out, kRunOutputs, case_inputs(run_schema(), s.cfg, case_file));
  par::root_only([&] {
    std::error_code ec;
    std::filesystem::create_directories(s.out, ec);
    if (ec) throw IoError(s.out + ": cannot create the output folder: " + ec.message());
    remove_stale_temporaries(s.out);
  });
  return s;
}

std::string history_header(bool turbulent) {
  return std::string("iteration,work_units,wall_s,res_rho,res_rhou,") +
         "res_rhov,res_rhoE,drop,cl," + "cd,cm" + (turbulent ? ",res_nut" : "") + "\n";
}

void append_history_row(SteadyCase& s, const FlowSolver& solver, double wall,
                        const ResidualNorms& n) {
  std::ostringstream h;
  h.precision(10);
  h << s.it << "," << solver.work_units() << "," << wall << "," << n.rms[0] << "," << n.rms[1]
    << "," << n.rms[2] << "," << n.rms[3] << "," << s.drop << "," << s.co.cl << "," << s.co.cd
    << "," << s.co.cm;
  if (solver.turbulent()) h << "," << solver.turbulence_residual();
  h << "\n";
  s.hist += h.str();
}

nlohmann::json steady_summary(const SteadyCase& s, FlowSolver& solver, const std::string& status,
                              const std::string& why) {
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - s.t0).count();
  const long iters = s.it - s.it0;
  const Coefficients& co = s.co;
  nlohmann::json j;
  j["case"] = s.name;
  j["status"] = status;
  if (!why.empty()) j["stopped_by"] = why;
  j["cells"] = solver.cells();
  j["iterations"] = s.it;
  j["cycles"] = iters;
  j["first_iteration"] = s.it0;
  j["multigrid_levels"] = solver.levels();
  j["work_units"] = solver.work_units();
  j["residual_drop"] = s.drop;
  j["rate_per_cycle"] = iters > 0 ? std::pow(10.0, -s.drop / static_cast<double>(iters)) : 1.0;
  j["converged"] = s.drop >= s.rc.target_drop && solver.transition_settled();
  j["cl"] = co.cl;
  j["cd"] = co.cd;
  j["cm"] = co.cm;
  j["cd_pressure"] = co.cd_pressure;
  j["cd_friction"] = co.cd_friction;
  if (solver.viscous()) {
    j["flow_model"] = s.cfg.string("flow.model");
    j["reynolds"] = solver.options().viscous.reynolds;
    // NASA TMR flat plate: C_f at x = 0.97 (TMR reports x = 0.97008).
    if (s.cfg.string("grid.source") == "flatplate")
      if (auto cf = skin_friction_at(solver, 0.97)) j["cf_x097"] = *cf;
  }
  add_transition_summary(solver, j, wall);
  j["mach"] = solver.options().bc.far.fs.mach;
  j["alpha_deg"] = s.cfg.real("flow.alpha_deg");
  j["wall_seconds"] = wall;
  j["ranks"] = Environment::size();
  j["threads"] = compat::concurrency<ExecSpace>();
  return j;
}

void write_steady_summary(const SteadyCase& s, FlowSolver& solver, const std::string& status,
                          const std::string& why) {
  const nlohmann::json j = steady_summary(s, solver, status, why);
  par::root_only([&] { write_file_atomic(s.out + "/summary.json", j.dump(2) + "\n"); });
}

void finish_steady_case(SteadyCase& s, FlowSolver& solver, double r0) {
  const bool root = Environment::root();
  auto say = [&](const std::string& m) {
    if (root && !s.quiet) std::cout << m << std::endl;
  };
  s.co = solver.coefficients();
  write_steady_checkpoint(solver, s.out + "/checkpoint.h5", s.it, r0, s.hist);
  par::root_only([&] { write_file_atomic(s.out + "/history.csv", s.hist); });
  if (const FreeTransition* ft = solver.free_transition())
    par::root_only([&] { write_file_atomic(s.out + "/transition.csv", ft->csv()); });
  if (s.cfg.boolean("output.flow_file"))
    write_flow_file(solver, s.out + "/flow.h5", flow_file_data(solver, true), true);
  write_surface_csv(solver, s.out + "/surface.csv");  // every rank (decomposed: gathered)
  write_steady_summary(s, solver, "completed", "");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - s.t0).count();
  bool plots = false;
  if (root && s.cfg.boolean("output.plots")) {
    plots = run_plot_script("plot_case.py", {s.out + "/surface.csv", s.out + "/history.csv", s.out},
                            s.quiet);
    if (solver.free_transition())
      run_plot_script(
          "plot_transition.py",
          {s.out + "/surface.csv", s.out + "/summary.json", s.out + "/transition.csv", s.out},
          s.quiet);
  }
  if (const FreeTransition* ft = solver.free_transition()) say(ft->describe());
  // The same counts as summary.json: iterations (of the whole run), cycles (of this process).
  say("done: " + std::to_string(s.it) + " iterations" +
      (s.it0 > 0 ? " (" + std::to_string(s.it - s.it0) + " in this run, restarted at " +
                       std::to_string(s.it0) + ")"
                 : "") +
      ", residual drop " + fmt(s.drop, 3) + " orders, cl " + fmt(s.co.cl, 6) + ", cd " +
      fmt(s.co.cd, 6) + ", cm " + fmt(s.co.cm, 6) + ", " + fmt(wall, 3) + " s");
  say("outputs in " + s.out + ": summary.json history.csv surface.csv" +
      std::string(s.cfg.boolean("output.flow_file") ? " flow.h5 flow.xdmf" : "") +
      (plots ? " cp.png convergence.png" : ""));
}

}  // namespace osprey::driver
