#include "driver/rom_driver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/response_json.hpp"
#include "driver/unsteady_run.hpp"
#include "kernels/parallel.hpp"
#include "mesh/grid_options.hpp"
#include "structure/excitation.hpp"
#include "structure/structure_options.hpp"

namespace osprey::driver {
namespace st = osprey::structure;
using nlohmann::json;

namespace {

std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

json matrix_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json r = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}

json vec2_json(const Eigen::Vector2d& v) {
  return json::array({json_number(v(0)), json_number(v(1))});
}

// The record of a finished run of exactly this set-up in `dir` (a search that
// was stopped and started again): a run writes case.toml after its response and
// steps, so case.toml marks it complete, and its text equal to this run's dump
// means the same case, design and solver settings.
std::optional<CfdRecord> finished_run(const std::string& dir, const std::string& dump,
                                      double ustar) {
  namespace fs = std::filesystem;
  if (dir.empty() || !fs::exists(dir + "/case.toml") || !fs::exists(dir + "/response.csv") ||
      !fs::exists(dir + "/steps.csv") || read_file_bytes(dir + "/case.toml") != dump)
    return std::nullopt;
  const st::ResponseSeries r = st::read_response_csv(dir + "/response.csv");
  if (!r.has_loads) throw InputError(dir + "/response.csv: no cl/cm columns (not a ROM run's)");
  CfdRecord out;
  if (r.size() < 3) throw InputError(dir + "/response.csv: fewer than 3 samples");
  out.record = st::record_from_response(r, ustar * (r.tau[1] - r.tau[0]));
  out.cl0 = r.cl[0];
  out.cm0 = r.cm[0];
  // steps.csv: one line per real step; its 'converged' column says whether the
  // inner iterations reached their target.
  std::istringstream in(read_file_bytes(dir + "/steps.csv"));
  std::string line;
  std::getline(in, line);
  int col = -1, c = 0;
  for (size_t a = 0, b; a <= line.size(); a = b + 1, ++c) {
    b = line.find(',', a);
    if (b == std::string::npos) b = line.size();
    if (line.compare(a, b - a, "converged") == 0) col = c;
  }
  if (col < 0) throw InputError(dir + "/steps.csv: line 1: no 'converged' column");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    ++out.steps;
    size_t a = 0;
    for (int k = 0; k < col && a != std::string::npos; ++k) a = line.find(',', a) + 1;
    if (a == std::string::npos || a == 0 || line.compare(a, 1, "0") == 0) ++out.unconverged_steps;
  }
  return out;
}

}  // namespace

const Schema& identify_schema() {
  // A Config refers to its schema: one that outlives every run's.
  static const Schema schema = [] {
    Schema s;
    declare_case_options(s);
    st::declare_rom_options(s);
    return s;
  }();
  return schema;
}

CfdRecord run_excitation(const std::string& case_file, const std::vector<std::string>& sets,
                         double mach, const st::ExcitationSpec& x, int steps_per_period,
                         const std::string& dir, bool quiet) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> all = sets;
  // V_F only sets the structure's time unit: the flow sees the motion in
  // s = U t / b whatever it is, and the record is in s.
  const std::vector<std::string> own = {
      "case.type=forced",
      "flow.mach=" + exact(mach),
      "motion.kind=excitation",
      std::string("motion.excitation_signal=") + st::excitation_signal_name(x.signal),
      "motion.excitation_alpha_deg=" + exact(x.alpha_deg),
      "motion.excitation_h_over_b=" + exact(x.h_over_b),
      "motion.excitation_kmax=" + exact(x.k_max),
      "motion.excitation_length=" + exact(x.length),
      "motion.excitation_ramp=" + exact(x.ramp),
      "motion.excitation_variant=" + std::to_string(x.variant),
      "unsteady.steps_per_period=" + std::to_string(steps_per_period),
      "unsteady.stop_at_lco=false"};
  all.insert(all.end(), own.begin(), own.end());
  const Config cfg = Config::load(identify_schema(), case_file, all);
  if (cfg.has("unsteady.dtau"))
    throw InputError(cfg.source() +
                     ": key 'unsteady.dtau': the identification step is set by rom.kmax and "
                     "rom.steps_per_period; remove unsteady.dtau");
  const st::TypicalSection section(st::section_from_config(cfg));
  const double ustar = section.ustar(section.params().vf);
  if (auto done = finished_run(dir, cfg.dump(), ustar)) {
    if (!quiet && par::root())
      std::cout << "  excitation run M " << mach << " (" << st::excitation_signal_name(x.signal)
                << ", variant " << x.variant << "): reusing the finished run in " << dir << " ("
                << done->steps << " steps, " << done->unconverged_steps
                << " with unconverged inner iterations; same case.toml)" << std::endl;
    return *done;
  }
  const st::MotionSpec motion = st::motion_from_config(cfg);
  const RunControl rc = run_control(cfg);
  const UnsteadySettings us = unsteady_settings(cfg);
  const mesh::Grid grid = mesh::build_grid(cfg);
  FlowSolver solver(grid, solver_options(cfg));
  UnsteadyRun run(solver, section, motion, st::start_from_config(cfg), us);
  solver.full_multigrid_start();
  run.start(rc.max_iterations, rc.target_drop);
  // A RANS excitation run takes an hour or more: a line every tenth of the steps
  // shows in a log that it is progressing and how its inner iterations converge.
  const long tenth = std::max(1L, run.total_steps() / 10);
  while (!run.done()) {
    const StepReport sr = run.step();
    if (!quiet && par::root() && sr.retries > 0)
      std::cout << "    " << run.retry_note(sr) << std::endl;
    if (!quiet && par::root() && run.steps_done() % tenth == 0)
      std::cout << "    " << run.progress() << ", "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                << " s" << std::endl;
  }
  const st::ResponseSeries& r = run.response();
  CfdRecord out;
  out.record = st::record_from_response(r, ustar * run.dtau());
  out.cl0 = r.cl[0];
  out.cm0 = r.cm[0];
  out.steps = run.steps_done();
  out.unconverged_steps = run.unconverged_steps();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!dir.empty())
    par::root_only([&] {
      std::filesystem::create_directories(dir);
      st::write_response_csv(dir + "/response.csv", r);
      write_file_atomic(dir + "/steps.csv", run.steps_csv());
      write_file_atomic(dir + "/case.toml", cfg.dump());
    });
  if (!quiet && par::root())
    std::cout << "  excitation run M " << mach << " (" << st::excitation_signal_name(x.signal)
              << ", variant " << x.variant << ", alpha " << x.alpha_deg << " deg, h/b "
              << x.h_over_b << "): " << out.steps << " steps of ds " << out.record.ds << " ("
              << out.unconverged_steps << " with unconverged inner iterations), " << out.seconds
              << " s" << std::endl;
  return out;
}

st::RomIdentification identify_cfd(const std::string& case_file,
                                   const std::vector<std::string>& sets, double mach,
                                   const st::RomOptions& o, const std::string& dir, bool quiet) {
  auto sub = [&](const char* name) { return dir.empty() ? std::string() : dir + "/" + name; };
  CfdRecord id = run_excitation(case_file, sets, mach, o.identification_signal(),
                                o.steps_per_period, sub("identification"), quiet);
  // The model's step is the identification step in s; the flow's record must have it.
  if (std::abs(id.record.ds - o.ds()) > 1e-9 * o.ds())
    throw std::logic_error("rom: the identification run's step differs from the design's");
  CfdRecord val = run_excitation(case_file, sets, mach, o.validation_signal_spec(),
                                 o.steps_per_period, sub("validation"), quiet);
  st::IdentificationRecord lin;
  if (o.linearity_check)
    lin = run_excitation(case_file, sets, mach, o.linearity_signal(), o.steps_per_period,
                         sub("linearity"), quiet)
              .record;
  return st::identify_and_validate(std::move(id.record), std::move(val.record), std::move(lin), o,
                                   mach, id.cl0, id.cm0);
}

void write_rom_json(const std::string& path, const st::RomIdentification& r,
                    const st::RomOptions& o, const std::string& source) {
  write_file_atomic(path, rom_json_text(r, o, source));
}

std::string rom_json_text(const st::RomIdentification& r, const st::RomOptions& o,
                          const std::string& source) {
  const st::StateSpaceRom& m = r.id.rom;
  json poles = json::array();
  for (const auto& z : m.poles()) {
    const std::complex<double> w = st::bdf2_sigma(z) / m.ds;  // per semichord travelled
    poles.push_back({{"z", {z.real(), z.imag()}},
                     {"s_per_semichord", {json_number(w.real()), json_number(w.imag())}},
                     {"bdf2_principal", st::bdf2_principal(z)}});
  }
  json cand = json::array();
  for (const auto& c : r.id.candidates)
    cand.push_back({{"order", c.order},
                    {"fit_error", json_number(c.fit_error)},
                    {"admissible", c.admissible},
                    {"why", c.why}});
  json j;
  j["format"] = "osprey-rom";
  j["version"] = 1;
  j["source"] = source;
  j["method"] = "OKID/ERA (Juang, Phan, Horta & Longman 1993; Juang & Pappa 1985)";
  j["model"] =
      "x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k]; u = (h/b, alpha [rad]), "
      "y = (C_l - cl0, C_m - cm0) about the elastic axis; step ds semichords (s = U t / b)";
  j["mach"] = m.mach;
  j["ds"] = m.ds;
  j["k_max"] = m.k_max;
  j["cl0"] = m.cl0;
  j["cm0"] = m.cm0;
  j["order"] = m.order();
  j["A"] = matrix_json(m.A);
  j["B"] = matrix_json(m.B);
  j["C"] = matrix_json(m.C);
  j["D"] = matrix_json(m.D);
  j["poles"] = poles;
  j["observer_order"] = r.id.observer_order;
  j["markov_blocks"] = r.id.markov_blocks;
  j["numerical_rank"] = r.id.numerical_rank;
  j["regression_condition"] = json_number(r.id.regression_condition);
  j["regression_residual"] = json_number(r.id.regression_residual);
  j["regularization"] = r.id.regularization;
  j["hankel_singular_values"] = r.id.hankel_singular_values;
  j["order_tolerance"] = o.order_tolerance;
  j["order_candidates"] = cand;
  j["fit_error"] = vec2_json(r.id.fit_error);
  j["validation_error"] = vec2_json(r.validation_error);
  j["max_validation_error"] = o.max_validation_error;
  j["valid"] = st::validation_within(r.validation_error, o.max_validation_error);
  j["linearity_difference"] = vec2_json(r.linearity_difference);
  j["linearity_factor"] = o.linearity_factor;
  j["error_definition"] = "||y - y_model|| / ||y|| per output (C_l, C_m) over the record";
  j["design"] = {{"signal", st::excitation_signal_name(o.signal)},
                 {"validation_signal", st::excitation_signal_name(o.validation_signal)},
                 {"alpha_deg", o.alpha_deg},
                 {"h_over_b", o.h_over_b},
                 {"length", o.length},
                 {"steps_per_period", o.steps_per_period}};
  return j.dump(1) + "\n";
}

st::StateSpaceRom read_rom_json(const std::string& path) {
  return parse_rom_json(read_file_bytes(path), path);
}

st::StateSpaceRom parse_rom_json(const std::string& text, const std::string& path) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path + ": not a JSON file (" + std::string(e.what()) + ")");
  }
  auto need = [&](const char* key) -> const json& {
    if (!j.is_object() || !j.contains(key))
      throw InputError(path + ": key '" + key + "' missing (not a rom.json of osprey identify?)");
    return j.at(key);
  };
  if (need("format") != "osprey-rom") throw InputError(path + ": key 'format': not \"osprey-rom\"");
  auto number = [&](const char* key) {
    const json& v = need(key);
    if (!v.is_number()) throw InputError(path + ": key '" + key + "': not a number");
    return v.get<double>();
  };
  auto matrix = [&](const char* key, long rows, long cols) {
    const json& v = need(key);
    if (!v.is_array() || (rows >= 0 && static_cast<long>(v.size()) != rows))
      throw InputError(path + ": key '" + key + "': expected " + std::to_string(rows) + " rows");
    Eigen::MatrixXd m(static_cast<long>(v.size()), cols);
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_array() || static_cast<long>(v[i].size()) != cols)
        throw InputError(path + ": key '" + key + "': row " + std::to_string(i) + " needs " +
                         std::to_string(cols) + " numbers");
      for (long c = 0; c < cols; ++c) {
        if (!v[i][c].is_number() || !std::isfinite(v[i][c].get<double>()))
          throw InputError(path + ": key '" + key + "': row " + std::to_string(i) +
                           " holds a non-number");
        m(static_cast<long>(i), c) = v[i][c].get<double>();
      }
    }
    return m;
  };
  st::StateSpaceRom m;
  const long n = static_cast<long>(number("order"));
  if (n < 1 || n > 10000) throw InputError(path + ": key 'order': must be 1-10000");
  m.A = matrix("A", n, n);
  m.B = matrix("B", n, 2);
  m.C = matrix("C", 2, n);
  m.D = matrix("D", 2, 2);
  m.ds = number("ds");
  m.k_max = number("k_max");
  m.mach = number("mach");
  m.cl0 = number("cl0");
  m.cm0 = number("cm0");
  if (!(m.ds > 0)) throw InputError(path + ": key 'ds': must be positive");
  if (!(m.k_max > 0)) throw InputError(path + ": key 'k_max': must be positive");
  return m;
}

void write_record_csv(const std::string& path, const st::IdentificationRecord& r,
                      const Eigen::MatrixXd& model) {
  std::ostringstream o;
  o.precision(12);
  o << "s,h_over_b,alpha_deg,dcl,dcm,dcl_model,dcm_model\n";
  for (long k = 0; k < r.size(); ++k)
    o << k * r.ds << "," << r.u(0, k) << "," << r.u(1, k) * 180.0 / M_PI << "," << r.y(0, k) << ","
      << r.y(1, k) << "," << model(0, k) << "," << model(1, k) << "\n";
  write_file_atomic(path, o.str());
}

st::IdentificationRecord read_record_csv(const std::string& path) {
  std::istringstream in(read_file_bytes(path));
  std::string line;
  if (!std::getline(in, line) || line.rfind("s,h_over_b,alpha_deg,dcl,dcm", 0) != 0)
    throw InputError(path + ": line 1: expected the header s,h_over_b,alpha_deg,dcl,dcm,...");
  std::vector<std::array<double, 5>> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::array<double, 5> v{};
    const char* p = line.c_str();
    for (double& x : v) {
      char* end = nullptr;
      x = std::strtod(p, &end);
      if (end == p || !std::isfinite(x))
        throw InputError(path + ": line " + std::to_string(n) + ": not a number");
      p = *end == ',' ? end + 1 : end;
    }
    rows.push_back(v);
  }
  if (rows.size() < 3) throw InputError(path + ": fewer than 3 samples");
  st::IdentificationRecord r;
  r.ds = rows[1][0] - rows[0][0];
  const long n = static_cast<long>(rows.size());
  r.u.resize(2, n);
  r.y.resize(2, n);
  for (long k = 0; k < n; ++k) {
    if (std::abs(rows[k][0] - k * r.ds) > 1e-6 * (1.0 + k * r.ds))
      throw InputError(path + ": line " + std::to_string(k + 2) + ": s is not k ds");
    r.u.col(k) << rows[k][1], rows[k][2] * M_PI / 180.0;
    r.y.col(k) << rows[k][3], rows[k][4];
  }
  return r;
}

std::string modes_csv(const std::vector<st::RomModeSample>& samples, double mach) {
  std::ostringstream o;
  o.precision(12);
  o << "mach,vf,branch,label,growth_rate,frequency_ratio,resolved\n";
  for (const auto& s : samples)
    o << mach << "," << s.vf << "," << s.branch << "," << s.label << "," << s.growth_rate << ","
      << s.frequency_ratio << "," << (s.resolved ? 1 : 0) << "\n";
  return o.str();
}

}  // namespace osprey::driver
