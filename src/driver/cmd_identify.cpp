// `osprey identify CASE.toml [-o DIR] [--set k=v ...]`: reduced-order
// aerodynamics of a case from the CFD (issue 26, docs/rom.md). From the
// converged steady state at flow.mach the section is moved by the designed
// small excitation of [rom] (identification run), by a different one
// (validation run) and, with rom.linearity_check, by the identification signal
// at another amplitude; OKID/ERA gives the model, which is written with its
// errors, and the section of [structure] with it is analysed over
// rom.vf_min-rom.vf_max. Writes DIR/rom.json, DIR/identification.csv,
// DIR/validation.csv (record and model), DIR/modes.csv (every root against
// V_F), DIR/summary.json (errors, flutter points), DIR/rom_fit.png,
// DIR/vg.png and DIR/root_locus.png, and each run's folder.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/commands.hpp"
#include "driver/plotting.hpp"
#include "driver/response_json.hpp"
#include "driver/rom_driver.hpp"
#include "kernels/parallel.hpp"
#include "structure/structure_options.hpp"

namespace osprey::driver {
namespace {

namespace st = osprey::structure;
namespace fs = std::filesystem;
using nlohmann::json;

struct IdentifyCliOptions {
  std::string file, out;
  std::vector<std::string> sets;
  std::string from;  // identify from the records of an earlier output, no CFD
  bool plots = true;
};

json points_json(const std::vector<st::FlutterPoint>& pts) {
  json a = json::array();
  for (const auto& p : pts)
    a.push_back({{"vf", json_number(p.vf)},
                 {"frequency_ratio", json_number(p.frequency_ratio)},
                 {"kappa", json_number(p.kappa)},
                 {"kind", p.onset ? "onset" : "recovery"}});
  return a;
}

void run_identify(const IdentifyCliOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Config cfg = Config::load(identify_schema(), o.file, o.sets);
  if (!cfg.has("flow.mach")) throw InputError(o.file + ": key 'flow.mach': required");
  const st::RomOptions ro = st::rom_options_from_config(cfg);
  const double mach = cfg.real("flow.mach");
  const std::string out = o.out.empty() ? "out/" + fs::path(o.file).stem().string() : o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw IoError(out + ": cannot create the output folder: " + ec.message());
  const bool root = par::root();
  if (root)
    std::cout << "osprey identify " << o.file << ": M " << mach << ", step ds " << ro.ds()
              << " semichords, k_max " << ro.k_max << std::endl;
  st::RomIdentification r;
  if (o.from.empty()) {
    r = identify_cfd(o.file, o.sets, mach, ro, out, false);
  } else {
    // The records of an earlier identification (another order or criterion
    // without the CFD): its rom.json gives the steady loads.
    const st::StateSpaceRom old = read_rom_json(o.from + "/rom.json");
    st::IdentificationRecord id = read_record_csv(o.from + "/identification.csv");
    if (std::abs(id.ds - ro.ds()) > 1e-6 * ro.ds())
      throw InputError(o.from + "/identification.csv: step " + std::to_string(id.ds) +
                       " differs from the design's ds = " + std::to_string(ro.ds()) +
                       " (rom.kmax, rom.steps_per_period)");
    id.ds = ro.ds();
    st::IdentificationRecord val = read_record_csv(o.from + "/validation.csv");
    val.ds = ro.ds();
    r = st::identify_and_validate(std::move(id), std::move(val), {}, ro, mach, old.cl0, old.cm0);
  }

  // The section of the case with the model over the V-g range.
  st::SectionParams sp = st::section_from_config(cfg);
  std::vector<double> vfs(ro.n_sweep);
  for (int i = 0; i < ro.n_sweep; ++i)
    vfs[i] = ro.vf_min + (ro.vf_max - ro.vf_min) * i / (ro.n_sweep - 1);
  const st::TypicalSection section(sp);
  const auto modes = st::trace_rom_modes(section, r.id.rom, vfs, ro.band_factor);
  st::RomAeroModel model(sp, {r.id.rom}, ro.band_factor);
  st::FlutterSearchOptions so;
  so.vf_min = ro.vf_min, so.vf_max = ro.vf_max, so.n_sweep = ro.n_sweep;
  so.vf_tolerance = 1e-8;
  so.mu = sp.mu;
  const st::FlutterSearchResult fr = st::find_flutter_points(model, mach, so);

  json j;
  j["case"] = o.file;
  j["mach"] = mach;
  j["order"] = r.id.rom.order();
  j["ds"] = r.id.rom.ds;
  j["fit_error"] = {json_number(r.id.fit_error(0)), json_number(r.id.fit_error(1))};
  j["validation_error"] = {json_number(r.validation_error(0)), json_number(r.validation_error(1))};
  const bool valid = st::validation_within(r.validation_error, ro.max_validation_error);
  j["valid"] = valid;
  j["linearity_difference"] = {json_number(r.linearity_difference(0)),
                               json_number(r.linearity_difference(1))};
  j["flutter_points"] = points_json(fr.points);
  json jc = json::array();  // every traced branch's sign changes (modes.csv)
  for (const auto& c : st::rom_mode_crossings(modes))
    jc.push_back({{"branch", c.branch},
                  {"label", c.label},
                  {"vf", c.vf},
                  {"vf_lo", c.vf_lo},
                  {"vf_hi", c.vf_hi},
                  {"frequency_ratio", c.frequency_ratio},
                  {"kind", c.onset ? "onset" : "recovery"}});
  j["mode_crossings"] = jc;
  j["vf_range"] = {ro.vf_min, ro.vf_max};
  j["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["status"] = "completed";
  if (root) {
    write_rom_json(out + "/rom.json", r, ro, "cfd:" + o.file);
    write_record_csv(out + "/identification.csv", r.identification, r.identification_model);
    write_record_csv(out + "/validation.csv", r.validation, r.validation_model);
    write_file_atomic(out + "/modes.csv", modes_csv(modes, mach));
    write_file_atomic(out + "/summary.json", j.dump(2) + "\n");
    std::cout << "model of order " << r.id.rom.order() << ": fit error C_l " << r.id.fit_error(0)
              << ", C_m " << r.id.fit_error(1) << "; validation C_l " << r.validation_error(0)
              << ", C_m " << r.validation_error(1);
    if (std::isfinite(r.linearity_difference(0)))
      std::cout << "; linearity (x" << ro.linearity_factor << ") C_l " << r.linearity_difference(0)
                << ", C_m " << r.linearity_difference(1);
    std::cout << "\n";
    if (!valid)
      std::cout << "  not a valid model: validation error above rom.max_validation_error = "
                << ro.max_validation_error << " (its flutter points below mean nothing)\n";
    for (const auto& p : fr.points)
      std::cout << "  " << (p.onset ? "onset   " : "recovery") << " V_F = " << p.vf
                << "  omega/omega_alpha = " << p.frequency_ratio << "\n";
    std::cout << "wrote " << out << "/rom.json" << std::endl;
    if (o.plots) {
      run_plot_script("plot_rom_fit.py",
                      {out + "/identification.csv", out + "/validation.csv", out + "/rom_fit.png"});
      run_plot_script("plot_vg.py", {out + "/modes.csv", out + "/vg.png", out + "/root_locus.png"});
    }
  }
}

}  // namespace

void add_identify_command(CLI::App& app, CommandResult& result) {
  auto o = std::make_shared<IdentifyCliOptions>();
  auto* cmd = app.add_subcommand(
      "identify",
      "Reduced-order aerodynamics from the CFD: designed small excitations from the steady "
      "state, OKID/ERA, validation, the V-g analysis (docs/rom.md)");
  cmd->add_option("case", o->file, "CASE.toml (an `osprey run` case file, and [rom])")->required();
  cmd->add_option("-o,--output", o->out, "output folder (default out/<case stem>)");
  cmd->add_option("--set", o->sets, "override an option: section.key=value (repeatable)");
  cmd->add_flag("!--no-plots", o->plots, "skip the PNG plots");
  cmd->add_option("--from", o->from,
                  "identify from DIR/identification.csv and DIR/validation.csv of an earlier "
                  "output (its rom.json for the steady loads) instead of running the CFD");
  cmd->callback([o, &result]() {
    run_identify(*o);
    result.exit_code = 0;
  });
}

}  // namespace osprey::driver
