// `osprey flutter-boundary BOUNDARY.toml [-o DIR] [--set k=v ...]`: the flutter
// speed index over Mach for the typical section with a pluggable aerodynamic
// model (SPEC §9). Writes DIR/sweep.csv (every evaluation), DIR/flutter_points.csv
// (mach, V_F, omega/omega_alpha, kappa of every flutter point), DIR/boundary.csv
// (the same rows and columns, then the class of the motion either side, and rows
// where the class changes: flutter_classes.hpp), DIR/summary.json, DIR/case.toml
// (the effective options) and DIR/flutter_sweep.png.
// For the analytic time-domain model the eigenvalue analysis of the same linear
// system is run alongside and reported as the reference.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/cfd_aero_model.hpp"
#include "driver/commands.hpp"
#include "driver/ensemble.hpp"
#include "driver/environment.hpp"
#include "driver/flutter_classes.hpp"
#include "driver/interrupt.hpp"
#include "driver/plotting.hpp"
#include "driver/response_json.hpp"
#include "driver/rom_driver.hpp"
#include "kernels/parallel.hpp"
#include "structure/rom_flutter.hpp"
#include "structure/structure_options.hpp"

namespace osprey::driver {
namespace {

using nlohmann::json;
namespace st = osprey::structure;
namespace fs = std::filesystem;

// Writes each time-domain response before handing the evaluation on (the
// root writes). Every rank wraps its model alike and the lists of points go
// on whole to the inner model's evaluate_all: the CFD model shares them out
// over the ranks' groups there, so a rank that evaluated them one by one
// instead (as the root once did here) waited for the others for ever.
class RecordingModel : public st::AeroModel {
 public:
  RecordingModel(st::AeroModel& inner, std::string dir) : inner_(inner), dir_(std::move(dir)) {}
  std::string name() const override { return inner_.name(); }
  st::StabilityEvaluation evaluate(double mach, double vf) override {
    return record(inner_.evaluate(mach, vf), 0.0);
  }
  bool sets_time_step() const override { return inner_.sets_time_step(); }
  st::StabilityEvaluation evaluate_at_step(double mach, double vf, double dtau) override {
    return record(inner_.evaluate_at_step(mach, vf, dtau), dtau);
  }
  std::vector<st::StabilityEvaluation> evaluate_all(
      const std::vector<st::MachVf>& points) override {
    std::vector<st::StabilityEvaluation> out = inner_.evaluate_all(points);
    for (std::size_t k = 0; k < out.size() && k < points.size(); ++k)
      out[k] = record(std::move(out[k]), points[k].dtau);
    return out;
  }

 private:
  st::StabilityEvaluation record(st::StabilityEvaluation e, double dtau) {
    if (e.has_response && par::root())
      st::write_response_csv(dir_ + "/" + recorded_response_name(e.mach, e.vf, dtau), e.response);
    return e;
  }

 private:
  st::AeroModel& inner_;
  std::string dir_;
};

// aero = cfd: the coupled runs take [motion] from flutter.case, so a [motion]
// key given in the boundary file with another value than the case's would go
// unused without a word (a release sign meant for the runs did so once).
void refuse_unused_motion(const Config& cfg, const CfdAeroModel& m, double mach) {
  auto motion = [](const std::string& dump) {  // key -> value text of the [motion] table
    std::map<std::string, std::string> r;
    std::istringstream in(dump);
    bool in_motion = false;
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] == '[') {
        in_motion = line == "[motion]";
      } else if (in_motion) {
        const auto eq = line.find(" = ");
        if (eq != std::string::npos) r[line.substr(0, eq)] = line.substr(eq + 3);
      }
    }
    return r;
  };
  const auto mine = motion(cfg.dump()), run = motion(m.run_config(mach, 1.0).dump());
  for (const auto& [k, v] : mine) {
    const auto it = run.find(k);
    if (cfg.has("motion." + k) && it != run.end() && it->second != v)
      throw InputError(cfg.source() + ": key 'motion." + k + "' (" + v +
                       "): flutter.aero = \"cfd\" runs take [motion] from flutter.case (" +
                       cfg.file("flutter.case") + ": " + it->second +
                       "); give it to the runs with flutter.case_set or --case-set");
  }
}

// The overrides of the case in the CFD runs, in the order they apply:
// flutter.periods, flutter.case_set, flutter.mach_case_set ("MACH: KEY=VALUE",
// at that Mach number only), then the command line's --case-set, which wins.
std::vector<CaseOverride> case_overrides(const Config& cfg,
                                         const std::vector<std::string>& cli_sets) {
  std::vector<CaseOverride> r;
  if (cfg.has("flutter.periods")) {
    char p[64];
    std::snprintf(p, sizeof p, "unsteady.periods=%.17g", cfg.real("flutter.periods"));
    r.push_back({p, std::nullopt});
  }
  auto bad = [&](const std::string& key, const std::string& entry, const std::string& why) {
    throw InputError(cfg.source() + ": key '" + key + "': entry '" + entry + "': " + why);
  };
  auto is_set = [](const std::string& set) {
    return set.find('=') != std::string::npos && set.front() != '=';
  };
  for (const std::string& set : cfg.strings("flutter.case_set")) {
    if (!is_set(set)) bad("flutter.case_set", set, "expected KEY=VALUE");
    r.push_back({set, std::nullopt});
  }
  const std::vector<double> machs = cfg.reals("flutter.mach");
  for (const std::string& entry : cfg.strings("flutter.mach_case_set")) {
    const size_t colon = entry.find(':');
    if (colon == std::string::npos) bad("flutter.mach_case_set", entry, "expected MACH: KEY=VALUE");
    const std::string m = entry.substr(0, colon);
    std::string set = entry.substr(colon + 1);
    set.erase(0, set.find_first_not_of(" \t"));
    char* end = nullptr;
    const double mach = std::strtod(m.c_str(), &end);
    if (end == m.c_str() || m.find_first_not_of(" \t", end - m.c_str()) != std::string::npos)
      bad("flutter.mach_case_set", entry, "'" + m + "' before the colon is not a Mach number");
    if (!is_set(set)) bad("flutter.mach_case_set", entry, "expected MACH: KEY=VALUE");
    const CaseOverride o{set, mach};
    // Kept, not refused: a `--set flutter.mach=[...]` that runs some of the
    // file's Mach numbers leaves the others' entries without a run.
    if (std::none_of(machs.begin(), machs.end(), [&](double x) { return o.applies_at(x); }) &&
        Environment::root())
      std::cout << "note: " << cfg.source() << ": flutter.mach_case_set entry '" << entry
                << "' applies to none of flutter.mach" << std::endl;
    r.push_back(o);
  }
  for (const std::string& set : cli_sets) r.push_back({set, std::nullopt});
  return r;
}

// `aero`: "cfd" or "analytic" (flutter.aero, or the time-domain model confirming a ROM boundary).
std::unique_ptr<st::AeroModel> make_model(const Config& cfg, st::AnalyticAeroModel::Method method,
                                          const std::string& out = "",
                                          const std::vector<std::string>& case_sets = {},
                                          std::string aero = "") {
  // flutter.aero selects the plug-in: coupled CFD runs of a case file, or analytic.
  if (aero.empty()) aero = cfg.string("flutter.aero");
  if (aero == "cfd") {
    if (!cfg.has("flutter.case"))
      throw InputError(cfg.source() +
                       ": key 'flutter.case': aero = \"cfd\" needs the "
                       "aeroelastic case file to run");
    auto model = std::make_unique<CfdAeroModel>(
        cfg.file("flutter.case"), st::section_from_config(cfg), out.empty() ? "" : out + "/runs",
        false, case_overrides(cfg, case_sets), static_cast<int>(cfg.integer("flutter.group_size")));
    // The case with each Mach number's overrides is checked before any run, so
    // that a wrong key stops the search at once rather than hours into it.
    for (double mach : cfg.reals("flutter.mach")) {
      try {
        model->check_case(mach);
      } catch (const InputError& e) {
        char where[64];
        std::snprintf(where, sizeof where, "the case with its overrides at M %g: ", mach);
        throw InputError(cfg.source() + ": " + where + e.what());
      }
    }
    return model;
  }
  if (!case_sets.empty())
    throw InputError(cfg.source() + ": --case-set '" + case_sets.front() +
                     "': only the CFD model (flutter.aero = \"cfd\") runs a case file");
  for (const char* key : {"flutter.case_set", "flutter.mach_case_set"})
    if (!cfg.strings(key).empty())
      throw InputError(cfg.source() + ": key '" + key +
                       "': only the CFD model (flutter.aero = \"cfd\") runs a case file");
  if (cfg.has("flutter.periods"))
    throw InputError(cfg.source() +
                     ": key 'flutter.periods': only the CFD model (flutter.aero = \"cfd\") runs "
                     "a case file (the analytic model's record length is analytic.periods)");
  return std::make_unique<st::AnalyticAeroModel>(
      st::section_from_config(cfg), st::thin_airfoil_from_config(cfg), method,
      st::time_domain_from_config(cfg), st::motion_from_config(cfg));
}

json point_json(const st::FlutterPoint& p) {
  return {{"mach", p.mach},
          {"vf", json_number(p.vf)},
          {"frequency_ratio", json_number(p.frequency_ratio)},
          {"kappa", json_number(p.kappa)},
          {"kind", p.onset ? "onset" : "recovery"},
          {"vf_lo", json_number(p.vf_lo)},
          {"vf_hi", json_number(p.vf_hi)},
          {"iterations", p.iterations},
          {"frequency_lo", json_number(p.frequency_lo)},
          {"frequency_hi", json_number(p.frequency_hi)},
          {"mode_change", p.mode_change}};
}

struct FlutterCliOptions {
  std::string file, out;
  std::vector<std::string> sets;
  std::vector<std::string> case_sets;  // overrides of flutter.case in every coupled run
  int group_size = 0;                  // 0: flutter.group_size
  bool resume = false;                 // take finished runs from DIR/runs (CfdAeroModel)
  int batch = 1;                       // coupled runs per solver (driver/batch_run.hpp)
};

void write_outputs(const std::string& out, const std::string& sweep, const std::string& pts,
                   const std::string& bnd, const json& j, bool plots, bool cfd);

void run_flutter_rom(const FlutterCliOptions& o, const Config& cfg, const std::string& out,
                     std::chrono::steady_clock::time_point t_start);

void run_flutter(const FlutterCliOptions& o) {
  auto t_start = std::chrono::steady_clock::now();
  Schema schema = st::flutter_boundary_schema();
  std::vector<std::string> sets = o.sets;
  if (o.group_size > 0) sets.push_back("flutter.group_size=" + std::to_string(o.group_size));
  Config cfg = Config::load(schema, o.file, sets);
  const bool root = Environment::root();
  st::FlutterSearchOptions search = st::flutter_search_from_config(cfg);
  auto method = st::analytic_method_from_config(cfg);
  std::vector<double> machs = cfg.reals("flutter.mach");
  if (machs.empty())
    throw InputError(o.file + ": key 'flutter.mach': give at least one Mach number");

  std::string out = o.out.empty() ? "out/" + fs::path(o.file).stem().string() : o.out;
  std::error_code ec;
  // On every rank, so that all see the same error before the collective set-up.
  fs::create_directories(out, ec);
  if (ec) throw IoError(out + ": cannot create the output folder: " + ec.message());
  if (cfg.string("flutter.aero") == "rom") return run_flutter_rom(o, cfg, out, t_start);
  auto model = make_model(cfg, method, out, o.case_sets);
  const bool cfd = cfg.string("flutter.aero") == "cfd";
  if (cfd) refuse_unused_motion(cfg, static_cast<const CfdAeroModel&>(*model), machs.front());
  if (cfd) static_cast<CfdAeroModel&>(*model).set_resume(o.resume);
  if (cfd) static_cast<CfdAeroModel&>(*model).set_batch(o.batch);
  if (!cfd && o.batch > 1) throw InputError("--batch: needs flutter.aero = \"cfd\"");
  par::root_only([&] { write_file_atomic(out + "/case.toml", cfg.dump()); });
  if (root && cfd) {
    const auto& m = static_cast<const CfdAeroModel&>(*model);
    std::cout << "osprey flutter-boundary " << o.file << ": " << Environment::size()
              << " rank(s) in " << m.groups() << " group(s) of "
              << cfg.integer("flutter.group_size") << " running the coupled runs" << std::endl;
  }

  std::unique_ptr<RecordingModel> recorder;
  st::AeroModel* used = model.get();
  if (cfg.boolean("flutter.write_responses") &&
      method == st::AnalyticAeroModel::Method::TimeDomain) {
    if (root) fs::create_directories(out + "/responses", ec);
    recorder = std::make_unique<RecordingModel>(*model, out + "/responses");
    used = recorder.get();
  }

  // The eigenvalue analysis of the same linear system, as a reference for the time domain.
  std::unique_ptr<st::AeroModel> reference;
  if (method == st::AnalyticAeroModel::Method::TimeDomain && !cfd)
    reference = make_model(cfg, st::AnalyticAeroModel::Method::Eigenvalues);

  std::ostringstream sweep, pts;
  sweep.precision(12);
  pts.precision(12);
  sweep << "mach,vf,growth_rate,frequency_ratio,kappa,source,refinement,valid,diverged,dtau,"
           "steps_per_period,bdf2_damping,rerun,superseded,unconverged,growth_rate_dt0"
        << sweep_class_header() << "\n";
  pts << "mach,vf,frequency_ratio,kappa,kind,vf_lo,vf_hi,iterations\n";
  json jpoints = json::array(), jref = json::array();
  size_t evaluations = 0;
  // All Mach numbers at once: their sweeps (and refinements) are independent.
  std::vector<st::FlutterSearchResult> results;
  try {
    results = st::find_flutter_boundary(*used, machs, search);
  } catch (const Interrupted& e) {
    par::root_only([&] {
      const json j{{"status", "interrupted"},
                   {"stopped_by", signal_name(e.signal())},
                   {"note", "the finished runs are in runs/; run the same command with --resume"}};
      write_file_atomic(out + "/summary.json", j.dump(2) + "\n");
    });
    throw Interrupted(e.signal(), std::string(e.what()) +
                                      "; the finished runs are kept: continue with the same "
                                      "command and --resume");
  }
  for (size_t mi = 0; mi < machs.size(); ++mi) {
    const double mach = machs[mi];
    const st::FlutterSearchResult& res = results[mi];
    evaluations += res.samples.size();
    for (auto& s : res.samples) {
      sweep << s.mach << "," << s.vf << "," << s.growth_rate << "," << s.frequency_ratio << ","
            << s.kappa << "," << s.source << "," << (s.refinement ? 1 : 0) << ","
            << (s.valid ? 1 : 0) << "," << (s.diverged ? 1 : 0) << "," << s.dtau << ","
            << s.steps_per_period << "," << s.bdf2_damping << "," << (s.rerun ? 1 : 0) << ","
            << (s.superseded ? 1 : 0) << "," << s.unconverged_fraction << "," << s.growth_rate_dt0;
      write_sweep_class_columns(sweep, s);
      sweep << "\n";
    }
    for (auto& p : res.points) {
      pts << p.mach << "," << p.vf << "," << p.frequency_ratio << "," << p.kappa << ","
          << (p.onset ? "onset" : "recovery") << "," << p.vf_lo << "," << p.vf_hi << ","
          << p.iterations << "\n";
      jpoints.push_back(point_json(p));
    }
    std::vector<st::FlutterPoint> ref_points;
    if (reference) {
      st::FlutterSearchOptions ro = search;
      ro.vf_tolerance = std::min(search.vf_tolerance, 1e-9);
      ro.refine = st::RefineMethod::Secant;
      ref_points = st::find_flutter_points(*reference, mach, ro).points;
      for (auto& p : ref_points) jref.push_back(point_json(p));
    }
    if (root) {
      std::cout << "Mach " << mach << ": " << res.points.size() << " flutter point(s)\n";
      for (size_t k = 0; k < res.points.size(); ++k) {
        auto& p = res.points[k];
        std::cout << "  " << (p.onset ? "onset   " : "recovery") << " V_F = " << p.vf
                  << "  omega/omega_alpha = " << p.frequency_ratio << "  kappa = " << p.kappa;
        if (k < ref_points.size())
          std::cout << "  (eigenvalues: " << ref_points[k].vf << ", difference "
                    << 100.0 * (p.vf - ref_points[k].vf) / ref_points[k].vf << " %)";
        std::cout << "\n";
        if (p.mode_change)
          std::cout << "           the bracket's samples oscillate at different frequencies ("
                    << p.frequency_lo << " at V_F " << p.vf_lo << ", " << p.frequency_hi
                    << " at V_F " << p.vf_hi
                    << "): growth rates of different motions, not one mode's flutter point "
                       "(mode_change in summary.json)\n";
      }
    }
  }

  json j;
  j["case"] = o.file;
  j["model"] = model->name();
  j["refine"] = st::refine_method_name(search.refine);
  j["mach"] = machs;
  j["points"] = jpoints;
  const json* first = nullptr;
  for (auto& p : jpoints)
    if (p["kind"] == "onset") {
      first = &p;
      break;
    }
  j["flutter_speed_index"] = first ? (*first)["vf"] : json(nullptr);
  j["frequency_ratio"] = first ? (*first)["frequency_ratio"] : json(nullptr);
  j["kappa"] = first ? (*first)["kappa"] : json(nullptr);
  if (reference) j["eigenvalue_reference"] = jref;
  j["evaluations"] = evaluations;
  if (cfd) {
    const auto& m = static_cast<const CfdAeroModel&>(*model);
    j["groups"] = m.groups();
    j["group_size"] = cfg.integer("flutter.group_size");
    j["runs_per_group"] = m.runs_per_group();
  }
  // The class of the motion per sample, its ranges and changes (issue 27); the
  // CFD runs' set-up is read again on the writing rank only.
  if (root)
    add_class_json(j, results, cfd ? static_cast<const CfdAeroModel*>(model.get()) : nullptr, out);
  j["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  j["status"] = "completed";
  par::root_only([&] {
    write_outputs(out, sweep.str(), pts.str(), boundary_csv(results), j,
                  cfg.boolean("flutter.plots"), cfd);
  });
}

void write_outputs(const std::string& out, const std::string& sweep, const std::string& pts,
                   const std::string& bnd, const json& j, bool plots, bool cfd) {
  write_file_atomic(out + "/sweep.csv", sweep);
  write_file_atomic(out + "/flutter_points.csv", pts);
  // The boundary over Mach (issue 8): the flutter points, one row each, and
  // where the class of the motion changes (issue 27, flutter_classes.hpp).
  write_file_atomic(out + "/boundary.csv", bnd);
  write_file_atomic(out + "/summary.json", j.dump(2) + "\n");
  std::cout << "wrote " << out << "/summary.json\n";
  if (plots)
    run_plot_script("plot_flutter_sweep.py",
                    {out + "/sweep.csv", out + "/flutter_points.csv", out + "/flutter_sweep.png"});
  if (plots && cfd)
    run_plot_script("plot_boundary.py", {out + "/boundary.csv", out + "/boundary.png"});
  if (plots) plot_classes(out);
}

// flutter.aero = "rom": a model per Mach number (identified from the CFD of
// flutter.case, from the thin-airfoil model, or read from rom.models), the
// boundary from the section's eigenvalues with it, optionally confirmed by
// time-domain runs at V_F (1 -+ rom.confirm_margin) around every point.
void run_flutter_rom(const FlutterCliOptions& o, const Config& cfg, const std::string& out,
                     std::chrono::steady_clock::time_point t_start) {
  const bool root = Environment::root();
  const st::RomOptions ro = st::rom_options_from_config(cfg);
  const st::SectionParams sp = st::section_from_config(cfg);
  std::string source = cfg.string("rom.source");
  if (source == "auto") source = cfg.has("flutter.case") ? "cfd" : "analytic";
  if (source == "cfd" && !cfg.has("flutter.case"))
    throw InputError(cfg.source() +
                     ": key 'flutter.case': rom.source = \"cfd\" needs the case file to identify "
                     "the aerodynamics from");
  if (source == "analytic" && !o.case_sets.empty())
    throw InputError(cfg.source() + ": --case-set '" + o.case_sets.front() +
                     "': rom.source = \"analytic\" runs no case file");
  const std::vector<double> machs = cfg.reals("flutter.mach");
  par::root_only([&] { write_file_atomic(out + "/case.toml", cfg.dump()); });

  // The models: given files first, then identified for the Mach numbers without one.
  std::vector<st::StateSpaceRom> models;
  json jmodels = json::array();
  const fs::path base = fs::path(cfg.source()).parent_path();
  for (const std::string& f : ro.models) {
    const fs::path p = fs::path(f).is_absolute() || fs::exists(f) ? fs::path(f) : base / f;
    try {
      models.push_back(read_rom_json(p.string()));
    } catch (const InputError& e) {
      throw InputError(cfg.source() + ": key 'rom.models': " + e.what());
    }
    json entry = {{"mach", models.back().mach},
                  {"order", models.back().order()},
                  {"file", p.string()},
                  {"source", "rom.models"}};
    // Its validation error, where the file holds one (osprey identify writes it).
    const json file = json::parse(read_file_bytes(p.string()), nullptr, false);
    if (file.is_object() && file.contains("validation_error"))
      entry["validation_error"] = file["validation_error"];
    jmodels.push_back(entry);
  }
  // Writes a model's files (the root of the ranks that identified it) and
  // returns its entry of summary.json.
  auto record_model = [&](const st::RomIdentification& r, const std::string& dir,
                          const std::string& from) {
    par::root_only([&] {
      fs::create_directories(dir);
      write_rom_json(dir + "/rom.json", r, ro, from);
      write_record_csv(dir + "/identification.csv", r.identification, r.identification_model);
      write_record_csv(dir + "/validation.csv", r.validation, r.validation_model);
    });
    if (par::root())
      std::cout << "ROM (" << from << ", M " << r.id.rom.mach << "): order " << r.id.rom.order()
                << ", fit error C_l " << r.id.fit_error(0) << " C_m " << r.id.fit_error(1)
                << ", validation C_l " << r.validation_error(0) << " C_m " << r.validation_error(1)
                << std::endl;
    return json(
        {{"mach", r.id.rom.mach},
         {"order", r.id.rom.order()},
         {"file", dir + "/rom.json"},
         {"source", from},
         {"fit_error", {json_number(r.id.fit_error(0)), json_number(r.id.fit_error(1))}},
         {"validation_error",
          {json_number(r.validation_error(0)), json_number(r.validation_error(1))}},
         {"linearity_difference",
          {json_number(r.linearity_difference(0)), json_number(r.linearity_difference(1))}}});
  };
  if (source == "analytic") {
    if (models.empty()) {
      // Incompressible: one model (Mach 0) serves every Mach number.
      const st::RomIdentification r =
          st::identify_thin_airfoil(sp.a, st::thin_airfoil_from_config(cfg), ro);
      jmodels.push_back(record_model(r, out + "/rom/analytic", "analytic"));
      models.push_back(r.id.rom);
    }
  } else {
    const std::vector<CaseOverride> over = case_overrides(cfg, o.case_sets);
    std::vector<double> todo;
    for (double mach : machs)
      if (std::none_of(models.begin(), models.end(),
                       [&](const st::StateSpaceRom& m) { return std::abs(m.mach - mach) <= 1e-9; }))
        todo.push_back(mach);
    // The Mach numbers go to groups of flutter.group_size ranks, each model
    // identified on its group's ranks; every rank then has all the models
    // (their rom.json texts gathered), in the order of flutter.mach.
    Ensemble ens(static_cast<int>(cfg.integer("flutter.group_size")));
    json mine = json::array();
    for (long k = ens.next(); k < static_cast<long>(todo.size()); k = ens.next()) {
      const double mach = todo[k];
      const Ensemble::OnGroup on(ens);
      std::vector<std::string> sets;
      for (const CaseOverride& c : over)
        if (c.applies_at(mach)) sets.push_back(c.set);
      // The elastic axis is the pitch pivot and the moment reference of the runs.
      char a[64];
      std::snprintf(a, sizeof a, "structure.a=%.17g", sp.a);
      sets.push_back(a);
      char dir[64];
      std::snprintf(dir, sizeof dir, "/rom/m%.4f", mach);
      const std::string from = "cfd:" + cfg.file("flutter.case");
      const st::RomIdentification r =
          identify_cfd(cfg.file("flutter.case"), sets, mach, ro, out + dir, !par::root());
      const json entry = record_model(r, out + dir, from);
      if (ens.group_root())
        mine.push_back({{"index", k}, {"rom", rom_json_text(r, ro, from)}, {"entry", entry}});
    }
    std::vector<std::pair<long, json>> got;
    for (const std::string& part : ens.all_gather(mine.dump()))
      for (const json& m : json::parse(part)) got.emplace_back(m.at("index").get<long>(), m);
    std::sort(got.begin(), got.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [k, m] : got) {
      models.push_back(parse_rom_json(m.at("rom").get<std::string>(),
                                      "the model of M " + std::to_string(todo[k])));
      jmodels.push_back(m.at("entry"));
    }
  }
  // A model that misses its validation record (rom.max_validation_error) is
  // not a description of the flow: its points are reported and flagged, and
  // the flutter speed index is the first onset of a valid one.
  std::vector<bool> model_valid;
  for (json& e : jmodels) {
    bool ok = true;
    if (e.contains("validation_error")) {
      const json& v = e["validation_error"];
      auto num = [](const json& x) {
        return x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN();
      };
      ok = v.is_array() && v.size() == 2 &&
           st::validation_within({num(v[0]), num(v[1])}, ro.max_validation_error);
    }
    e["valid"] = ok;
    model_valid.push_back(ok);
    if (!ok && root)
      std::cout << "ROM of M " << e["mach"].get<double>()
                << ": not valid (validation error above rom.max_validation_error = "
                << ro.max_validation_error << "); its flutter points are flagged valid = 0\n";
  }
  auto valid_at = [&](double mach) {
    for (size_t i = 0; i < models.size(); ++i)
      if (std::abs(models[i].mach - mach) <= 1e-9) return static_cast<bool>(model_valid[i]);
    return models.size() == 1 && static_cast<bool>(model_valid.front());  // incompressible
  };
  st::RomAeroModel model(sp, models, ro.band_factor);
  st::FlutterSearchOptions search = st::flutter_search_from_config(cfg);
  search.vf_sweep.clear();
  search.n_sweep = ro.n_sweep;
  const std::vector<st::FlutterSearchResult> results =
      st::find_flutter_boundary(model, machs, search);

  // Time-domain confirmation (CFD or analytic, as the models' source).
  std::vector<st::MachVf> confirm_at;
  for (const auto& res : results)
    for (const auto& p : res.points)
      for (double f : {1.0 - ro.confirm_margin, 1.0 + ro.confirm_margin})
        confirm_at.push_back({p.mach, p.vf * f, 0.0});
  std::vector<st::StabilitySample> confirmed;
  if (ro.confirm && !confirm_at.empty()) {
    auto td = make_model(cfg, st::AnalyticAeroModel::Method::TimeDomain, out + "/confirm",
                         o.case_sets, source == "cfd" ? "cfd" : "analytic");
    for (const auto& e : td->evaluate_all(confirm_at))
      confirmed.push_back(
          st::assess_stability(e, search.mu, search.analysis, search.bdf2_correction));
  }

  std::ostringstream sweep, pts, bnd, mcsv;
  for (auto* s : {&sweep, &pts, &bnd}) s->precision(12);
  sweep << "mach,vf,growth_rate,frequency_ratio,kappa,source,refinement,valid\n";
  pts << "mach,vf,frequency_ratio,kappa,kind,vf_lo,vf_hi,iterations\n";
  bnd << "mach,vf,frequency_ratio,kappa,kind,vf_lo,vf_hi,iterations,source,growth_below,"
         "growth_above,confirmed,in_band,valid\n";
  json jpoints = json::array(), jconfirm = json::array(), jref = json::array();
  json jcross = json::array();  // every traced branch's sign changes (modes.csv)
  std::unique_ptr<st::AeroModel> reference;
  if (source == "analytic")
    reference = std::make_unique<st::AnalyticAeroModel>(sp, st::thin_airfoil_from_config(cfg),
                                                        st::AnalyticAeroModel::Method::Eigenvalues);
  size_t ci = 0;
  for (size_t mi = 0; mi < machs.size(); ++mi) {
    const st::FlutterSearchResult& res = results[mi];
    const bool mvalid = valid_at(machs[mi]);
    std::vector<double> vfs;
    for (auto& s : res.samples) {
      sweep << s.mach << "," << s.vf << "," << s.growth_rate << "," << s.frequency_ratio << ","
            << s.kappa << "," << s.source << "," << (s.refinement ? 1 : 0) << ","
            << (s.valid && mvalid ? 1 : 0) << "\n";
      if (!s.refinement) vfs.push_back(s.vf);
    }
    // Every root against V_F (the V-g and root-locus data) on the sweep's points.
    st::SectionParams p = sp;
    const st::TypicalSection section(p);
    const auto traced = st::trace_rom_modes(section, model.model(machs[mi]), vfs, ro.band_factor);
    for (const auto& c : st::rom_mode_crossings(traced))
      jcross.push_back({{"mach", machs[mi]},
                        {"branch", c.branch},
                        {"label", c.label},
                        {"vf", c.vf},
                        {"vf_lo", c.vf_lo},
                        {"vf_hi", c.vf_hi},
                        {"frequency_ratio", c.frequency_ratio},
                        {"kind", c.onset ? "onset" : "recovery"}});
    const std::string m = modes_csv(traced, machs[mi]);
    mcsv << (mi == 0 ? m : m.substr(m.find('\n') + 1));
    std::vector<st::FlutterPoint> ref_points;
    if (reference) {
      st::FlutterSearchOptions r = search;
      r.vf_tolerance = std::min(search.vf_tolerance, 1e-9);
      ref_points = st::find_flutter_points(*reference, machs[mi], r).points;
      for (auto& q : ref_points) jref.push_back(point_json(q));
    }
    if (root)
      std::cout << "Mach " << machs[mi] << ": " << res.points.size() << " flutter point(s)\n";
    for (size_t k = 0; k < res.points.size(); ++k) {
      const st::FlutterPoint& q = res.points[k];
      pts << q.mach << "," << q.vf << "," << q.frequency_ratio << "," << q.kappa << ","
          << (q.onset ? "onset" : "recovery") << "," << q.vf_lo << "," << q.vf_hi << ","
          << q.iterations << "\n";
      json jp = point_json(q);
      jp["source"] = "rom";
      // A point at a reduced frequency above the identified band comes from an
      // unresolved root (the model's extrapolation): reported, flagged.
      const st::StateSpaceRom& mm = model.model(machs[mi]);
      const bool in_band = q.kappa <= ro.band_factor * mm.k_max;
      jp["in_band"] = in_band;
      std::string verdict;
      if (!confirmed.empty()) {
        const st::StabilitySample &lo = confirmed[ci], &hi = confirmed[ci + 1];
        ci += 2;
        const bool ok = lo.valid && hi.valid &&
                        (q.onset ? lo.growth_rate < 0 && hi.growth_rate > 0
                                 : lo.growth_rate > 0 && hi.growth_rate < 0);
        verdict = ok ? "yes" : "no";
        // The time-domain estimate: linear interpolation of the two growth rates.
        const double vtd =
            lo.vf - lo.growth_rate * (hi.vf - lo.vf) / (hi.growth_rate - lo.growth_rate);
        bnd << q.mach << "," << vtd << "," << 0.5 * (lo.frequency_ratio + hi.frequency_ratio)
            << ",nan," << (q.onset ? "onset" : "recovery") << "," << lo.vf << "," << hi.vf
            << ",0,time_domain," << lo.growth_rate << "," << hi.growth_rate << "," << verdict
            << ",," << (lo.valid && hi.valid ? 1 : 0) << "\n";
        jconfirm.push_back({{"mach", q.mach},
                            {"rom_vf", q.vf},
                            {"vf", json_number(vtd)},
                            {"vf_lo", lo.vf},
                            {"vf_hi", hi.vf},
                            {"growth_below", json_number(lo.growth_rate)},
                            {"growth_above", json_number(hi.growth_rate)},
                            {"confirmed", ok}});
        jp["confirmed"] = ok;
      }
      bnd << q.mach << "," << q.vf << "," << q.frequency_ratio << "," << q.kappa << ","
          << (q.onset ? "onset" : "recovery") << "," << q.vf_lo << "," << q.vf_hi << ","
          << q.iterations << ",rom,nan,nan," << verdict << "," << (in_band ? 1 : 0) << ","
          << (mvalid ? 1 : 0) << "\n";
      jp["valid"] = mvalid;
      jpoints.push_back(jp);
      if (root) {
        std::cout << "  " << (q.onset ? "onset   " : "recovery") << " V_F = " << q.vf
                  << "  omega/omega_alpha = " << q.frequency_ratio << "  kappa = " << q.kappa;
        if (k < ref_points.size())
          std::cout << "  (eigenvalues: " << ref_points[k].vf << ", difference "
                    << 100.0 * (q.vf - ref_points[k].vf) / ref_points[k].vf << " %)";
        if (!verdict.empty()) std::cout << "  time-domain confirmation: " << verdict;
        if (!mvalid) std::cout << "  (model not valid)";
        std::cout << "\n";
      }
    }
  }
  json j;
  j["case"] = o.file;
  j["model"] = "rom";
  j["rom_source"] = source;
  j["models"] = jmodels;
  j["mach"] = machs;
  j["points"] = jpoints;
  const json* first = nullptr;
  for (auto& q : jpoints)
    if (q["kind"] == "onset" && q["valid"].get<bool>()) {
      first = &q;
      break;
    }
  j["flutter_speed_index"] = first ? (*first)["vf"] : json(nullptr);
  j["frequency_ratio"] = first ? (*first)["frequency_ratio"] : json(nullptr);
  j["kappa"] = first ? (*first)["kappa"] : json(nullptr);
  if (reference) j["eigenvalue_reference"] = jref;
  if (ro.confirm) j["confirmation"] = jconfirm;
  j["mode_crossings"] = jcross;
  j["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  j["status"] = "completed";
  par::root_only([&] {
    write_file_atomic(out + "/sweep.csv", sweep.str());
    write_file_atomic(out + "/flutter_points.csv", pts.str());
    write_file_atomic(out + "/boundary.csv", bnd.str());
    write_file_atomic(out + "/modes.csv", mcsv.str());
    write_file_atomic(out + "/summary.json", j.dump(2) + "\n");
    std::cout << "wrote " << out << "/summary.json\n";
    if (cfg.boolean("flutter.plots")) {
      run_plot_script("plot_vg.py", {out + "/modes.csv", out + "/vg.png", out + "/root_locus.png"});
      if (machs.size() > 1)
        run_plot_script("plot_boundary.py", {out + "/boundary.csv", out + "/boundary.png"});
    }
  });
}

}  // namespace

void add_flutter_boundary_command(CLI::App& app, CommandResult& result) {
  auto o = std::make_shared<FlutterCliOptions>();
  auto* cmd = app.add_subcommand("flutter-boundary",
                                 "Flutter speed index over Mach: sweep V_F, bracket every sign "
                                 "change of the growth rate, refine");
  cmd->add_option("case", o->file, "BOUNDARY.toml ([structure], [motion], [flutter], [analytic])")
      ->required();
  cmd->add_option("-o,--output", o->out, "output folder (default out/<case stem>)");
  cmd->add_option("--set", o->sets, "override an option: section.key=value (repeatable)");
  cmd->add_option(
      "--case-set", o->case_sets,
      "aero = cfd: override an option of the case every coupled run uses "
      "(section.key=value, repeatable; Mach, V_F and [structure] come from the search)");
  cmd->add_flag("--resume", o->resume,
                "aero = cfd: continue a stopped search in the same -o folder (finished runs are "
                "taken from runs/, a stopped run continues from its checkpoint; a run of another "
                "resolved case runs again, one of an earlier build whose case lacks only options "
                "at their defaults here is taken)");
  cmd->add_option("-g,--group-size", o->group_size,
                  "MPI ranks per coupled run (default: flutter.group_size)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--batch", o->batch,
                  "aero = cfd: run up to K coupled runs of one Mach number together, each equal "
                  "to its own run: on a device in one solver, on CPU threads one run per thread "
                  "(one rank per group; docs/batch.md)")
      ->check(CLI::PositiveNumber);
  cmd->callback([o, &result]() {
    // Every rank runs the search (the CFD model spreads its runs over the ranks);
    // world rank 0 writes the outputs.
    run_flutter(*o);
    result.exit_code = 0;
  });
}

}  // namespace osprey::driver
