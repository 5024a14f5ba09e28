// `osprey analyze RESPONSE.csv [--tau0 T] [-o DIR]`: flutter analysis of a
// response time series (SPEC §9): the seed's exponential fit of the |h/b|
// peaks, frequency, matrix-pencil modes of the generalized coordinates,
// classification, LCO. Writes DIR/summary.json, DIR/peaks.csv, DIR/response.csv
// (the series in the fixed column layout) and the response and phase-plot PNGs.
// A response without 3 peaks for the fit is undetermined: the outputs are
// written ("stable": null) and the command exits 2 with the reason.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/commands.hpp"
#include "driver/environment.hpp"
#include "driver/plotting.hpp"
#include "driver/response_json.hpp"
#include "kernels/parallel.hpp"
#include "structure/response_analysis.hpp"

namespace osprey::driver {
namespace {

using nlohmann::json;
namespace st = osprey::structure;

json modes_json(const std::vector<st::PoleEstimate>& modes) {
  json a = json::array();
  for (auto& m : modes)
    a.push_back({{"growth_rate", json_number(m.growth_rate)},
                 {"frequency_ratio", json_number(m.frequency)},
                 {"damping_ratio", json_number(m.damping_ratio)},
                 {"amplitude", json_number(m.amplitude)}});
  return a;
}

struct AnalyzeOptions {
  std::string file, out;
  double tau0 = std::numeric_limits<double>::quiet_NaN();
  double h0 = std::numeric_limits<double>::quiet_NaN();
  double free_from = 0.0;
  int skip_cycles = 2;
  double vf = std::numeric_limits<double>::quiet_NaN();
  double mu = 60.0;
  bool no_plots = false;
};

void run_analyze(const AnalyzeOptions& o) {
  namespace fs = std::filesystem;
  st::ResponseSeries r = st::read_response_csv(o.file);
  st::ResponseAnalysisOptions a;
  a.tau0 = o.tau0;
  a.h0 = o.h0;
  a.free_from = o.free_from;
  a.skip_cycles = o.skip_cycles;
  a.vf = o.vf;
  a.mu = o.mu;
  if (std::isfinite(o.tau0) && (o.tau0 < r.tau.front() || o.tau0 >= r.tau.back()))
    throw InputError(o.file + ": --tau0 " + std::to_string(o.tau0) + " is outside the record [" +
                     std::to_string(r.tau.front()) + ", " + std::to_string(r.tau.back()) + "]");
  st::ResponseSummary s = st::analyze_response(r, a);

  std::string out = o.out.empty() ? "out/" + fs::path(o.file).stem().string() + "_analysis" : o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw IoError(out + ": cannot create the output folder: " + ec.message());

  json j;
  j["source"] = o.file;
  add_response_summary(j, s);
  j["equilibrium"] = s.new_equilibrium ? "new" : "original";
  j["mean_window_start"] = json_number(s.mean_window_start);
  j["reference_h_over_b"] = json_number(s.reference_h_over_b);
  j["free_from"] = json_number(a.free_from);
  j["vf"] = json_number(o.vf);
  j["mu"] = json_number(o.mu);
  j["modes"] = {{"eta1", modes_json(s.modes_eta1)}, {"eta2", modes_json(s.modes_eta2)}};
  write_file_atomic(out + "/summary.json", j.dump(2) + "\n");

  write_file_atomic(out + "/peaks.csv", response_peaks_csv(s));
  // The analysed series in the fixed response.csv columns (absent ones as nan).
  st::write_response_csv(out + "/response.csv", r);

  if (s.determined)
    std::cout << "growth rate " << s.growth_rate << " per unit tau (tau0 " << s.fit.tau0 << ", "
              << s.fit.n_peaks << " peaks, R^2 " << s.fit.r_squared << ", ln scatter "
              << s.fit.ln_scatter << "), omega/omega_alpha " << s.frequency_ratio << ", "
              << s.classification << (s.lco ? ", LCO" : "") << (s.saturated ? ", saturated" : "")
              << (s.irregular ? ", irregular" : "") << "\n";
  if (s.irregular)
    std::cout << "  irregular peaks: BDF2's error at dtau " << s.dtau << " not removed ("
              << s.steps_per_period << " steps per period)\n";
  if (std::isfinite(s.growth_rate_dt0))
    std::cout << "  with BDF2's error at dtau " << s.dtau << " removed: growth rate "
              << s.growth_rate_dt0 << ", omega/omega_alpha " << s.frequency_ratio_dt0 << " ("
              << s.steps_per_period << " steps per period)\n";
  std::cout << "wrote " << out << "/summary.json\n";
  if (!o.no_plots)
    run_plot_script("plot_response.py",
                    {out + "/response.csv", out + "/summary.json", out + "/peaks.csv", out});
  // The outputs show what there is; the exit status says that it is no answer.
  if (!s.determined)
    throw InputError(o.file + ": stability undetermined: " + s.undetermined_reason + " (" + out +
                     "/summary.json has \"stable\": null)");
}

}  // namespace

void add_analyze_command(CLI::App& app, CommandResult& result) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = app.add_subcommand(
      "analyze",
      "Flutter analysis of a response: growth rate (peak fit of |h/b|), frequency, matrix-pencil "
      "modes, classification, LCO");
  cmd->add_option("response", o->file,
                  "RESPONSE.csv with a header and columns tau,h_over_b,alpha_deg "
                  "[,eta1,eta2,cl,cm,cd]")
      ->required();
  cmd->add_option("--tau0", o->tau0,
                  "start of the growth fit (default: automatic, skip-cycles after free-from)");
  cmd->add_option("--h0", o->h0, "reference amplitude h0/b of the fit (default: |peak at tau0|)");
  cmd->add_option("--free-from", o->free_from,
                  "tau at which the free response starts (end of a forced excitation)");
  cmd->add_option("--skip-cycles", o->skip_cycles, "automatic tau0: transient cycles skipped")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--vf", o->vf, "speed index of the run (for kappa)");
  cmd->add_option("--mu", o->mu, "mass ratio (for kappa)")->check(CLI::PositiveNumber);
  cmd->add_option("-o,--output", o->out, "output folder (default out/<stem>_analysis)");
  cmd->add_flag("--no-plots", o->no_plots, "skip the PNGs");
  cmd->callback([o, &result]() {
    par::root_only([&] { run_analyze(*o); });  // its error on every rank
    result.exit_code = 0;
  });
}

}  // namespace osprey::driver
