#include "driver/flutter_classes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "driver/cfd_aero_model.hpp"
#include "driver/plotting.hpp"
#include "driver/response_json.hpp"

namespace osprey::driver {
namespace {

namespace st = osprey::structure;
namespace fs = std::filesystem;
using nlohmann::json;

// "stable_about_new" -> ("stable", "new"); a class without an equilibrium
// ("diverged", "undetermined") has an empty second part.
std::pair<std::string, std::string> split_class(const std::string& c) {
  const std::string about = "_about_";
  const size_t k = c.find(about);
  if (k == std::string::npos) return {c, ""};
  return {c.substr(0, k), c.substr(k + about.size())};
}

// The samples that say where the motion goes at their V_F, in ascending V_F: a
// superseded run was replaced by its rerun at a finer step, and an undetermined
// one says nothing (it would split a range of one class in two).
std::vector<const st::StabilitySample*> classified(const st::FlutterSearchResult& r) {
  std::vector<const st::StabilitySample*> v;
  for (const st::StabilitySample& s : r.samples)
    if (!s.superseded && s.motion_class != "undetermined") v.push_back(&s);
  std::stable_sort(v.begin(), v.end(), [](auto* a, auto* b) { return a->vf < b->vf; });
  return v;
}

// The class of the classified sample nearest to vf ("" if there is none).
std::string class_at(const std::vector<const st::StabilitySample*>& v, double vf) {
  const st::StabilitySample* best = nullptr;
  for (auto* s : v)
    if (!best || std::abs(s->vf - vf) < std::abs(best->vf - vf)) best = s;
  return best ? best->motion_class : "";
}

void put_number(std::ostream& os, double v) {
  if (std::isfinite(v))
    os << v;
  else
    os << "nan";
}

}  // namespace

std::string sweep_class_header() {
  return ",class,new_equilibrium,mean_h_over_b,mean_alpha_deg,mean_cl,mean_cm,lco,lco_h_over_b,"
         "lco_alpha_deg,saturated,steps,unconverged_steps,irregular";
}

void write_sweep_class_columns(std::ostream& os, const st::StabilitySample& s) {
  os << "," << s.motion_class << "," << (s.new_equilibrium ? 1 : 0);
  for (double v : {s.mean_h_over_b, s.mean_alpha_deg, s.mean_cl, s.mean_cm}) {
    os << ",";
    put_number(os, v);
  }
  os << "," << (s.lco ? 1 : 0);
  for (double v : {s.lco_h_over_b, s.lco_alpha_deg}) {
    os << ",";
    put_number(os, v);
  }
  os << "," << (s.saturated ? 1 : 0) << "," << s.steps << "," << s.unconverged_steps << ","
     << (s.irregular ? 1 : 0);
}

std::vector<ClassChange> class_changes(const st::FlutterSearchResult& r) {
  std::vector<ClassChange> out;
  const auto v = classified(r);
  for (size_t k = 1; k < v.size(); ++k) {
    const st::StabilitySample &a = *v[k - 1], &b = *v[k];
    if (a.motion_class == b.motion_class) continue;
    const auto [ka, ea] = split_class(a.motion_class);
    const auto [kb, eb] = split_class(b.motion_class);
    const bool sign_only =
        ea == eb && (ka == "stable" || ka == "unstable") && (kb == "stable" || kb == "unstable");
    if (sign_only) continue;
    ClassChange c;
    c.mach = r.mach;
    c.vf_lo = a.vf;
    c.vf_hi = b.vf;
    c.below = a.motion_class;
    c.above = b.motion_class;
    c.equilibrium = !ea.empty() && !eb.empty() && ea != eb;
    out.push_back(c);
  }
  return out;
}

std::vector<ClassRange> class_ranges(const st::FlutterSearchResult& r) {
  std::vector<ClassRange> out;
  for (auto* s : classified(r)) {
    if (out.empty() || out.back().motion_class != s->motion_class)
      out.push_back({r.mach, s->vf, s->vf, s->motion_class, 0});
    out.back().vf_to = s->vf;
    ++out.back().samples;
  }
  return out;
}

std::string boundary_csv(const std::vector<st::FlutterSearchResult>& results) {
  std::ostringstream os;
  os.precision(12);
  os << "mach,vf,frequency_ratio,kappa,kind,vf_lo,vf_hi,iterations,class_below,class_above\n";
  for (const st::FlutterSearchResult& r : results) {
    const auto v = classified(r);
    std::vector<std::pair<double, std::string>> rows;
    for (const st::FlutterPoint& p : r.points) {
      std::ostringstream row;
      row.precision(12);
      row << p.mach << "," << p.vf << "," << p.frequency_ratio << "," << p.kappa << ","
          << (p.onset ? "onset" : "recovery") << "," << p.vf_lo << "," << p.vf_hi << ","
          << p.iterations << "," << class_at(v, p.vf_lo) << "," << class_at(v, p.vf_hi) << "\n";
      rows.emplace_back(p.vf, row.str());
    }
    for (const ClassChange& c : class_changes(r)) {
      std::ostringstream row;
      row.precision(12);
      const double mid = 0.5 * (c.vf_lo + c.vf_hi);
      row << c.mach << "," << mid << ",nan,nan,"
          << (c.equilibrium ? "equilibrium_change" : "class_change") << "," << c.vf_lo << ","
          << c.vf_hi << ",0," << c.below << "," << c.above << "\n";
      rows.emplace_back(mid, row.str());
    }
    std::stable_sort(rows.begin(), rows.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& row : rows) os << row.second;
  }
  return os.str();
}

std::string recorded_response_name(double mach, double vf, double dtau) {
  char name[128];
  if (dtau > 0)
    std::snprintf(name, sizeof name, "m%.4f_vf%.10f_dtau%.6f.csv", mach, vf, dtau);
  else
    std::snprintf(name, sizeof name, "m%.4f_vf%.10f.csv", mach, vf);
  return name;
}

void add_class_json(json& j, const std::vector<st::FlutterSearchResult>& results,
                    const CfdAeroModel* cfd, const std::string& out) {
  // The grid is built again for the statement, once per Mach number (the
  // overrides may differ between Mach numbers; V_F and the step the search sets
  // change neither the grid nor the inner-iteration limits).
  std::map<double, json> setups;
  auto setup = [&](const st::StabilitySample& s) -> json {
    auto it = setups.find(s.mach);
    if (it == setups.end()) {
      json u;
      try {
        const CfdAeroModel::RunSetup rs = cfd->run_setup(s.mach, s.vf, 0.0);
        u = {{"grid", rs.grid},
             {"cells", rs.cells},
             {"grid_description", rs.grid_description},
             {"flow_model", rs.flow_model},
             {"case_dtau", rs.dtau},
             {"case_steps_per_period", rs.steps_per_period},
             {"inner_min", rs.inner_min},
             {"inner_max", rs.inner_max},
             {"inner_drop", rs.inner_drop}};
      } catch (const std::exception& e) {
        // The runs themselves set the case up, so this should not happen; the
        // search's results are written whatever the statement's fate.
        u = {{"setup_error", e.what()}};
      }
      it = setups.emplace(s.mach, u).first;
    }
    json u = it->second;
    // The step the run marched with: that of its response, else the one asked for.
    double dtau = s.dtau;
    if (!std::isfinite(dtau))
      dtau = s.requested_dtau > 0 ? s.requested_dtau : std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(dtau) && u.contains("case_dtau") && u["case_dtau"].get<double>() > 0)
      dtau = u["case_dtau"].get<double>();
    u["dtau"] = json_number(dtau);
    u["response_steps_per_period"] = json_number(s.steps_per_period);
    u["real_steps"] = s.steps;
    u["unconverged_steps"] = s.unconverged_steps;
    u["unconverged_fraction"] = json_number(s.unconverged_fraction);
    return u;
  };
  json samples = json::array(), ranges = json::array(), changes = json::array();
  for (const st::FlutterSearchResult& r : results) {
    for (const st::StabilitySample& s : r.samples) {
      json js{{"mach", s.mach},
              {"vf", s.vf},
              {"class", s.motion_class},
              {"source", s.source},
              {"refinement", s.refinement},
              {"rerun", s.rerun},
              {"superseded", s.superseded},
              {"valid", s.valid},
              {"diverged", s.diverged},
              {"growth_rate", json_number(s.growth_rate)},
              {"frequency_ratio", json_number(s.frequency_ratio)},
              {"new_equilibrium", s.new_equilibrium},
              {"mean_h_over_b", json_number(s.mean_h_over_b)},
              {"mean_alpha_deg", json_number(s.mean_alpha_deg)},
              {"mean_cl", json_number(s.mean_cl)},
              {"mean_cm", json_number(s.mean_cm)},
              {"lco", s.lco},
              {"lco_h_over_b", json_number(s.lco_h_over_b)},
              {"lco_alpha_deg", json_number(s.lco_alpha_deg)},
              {"saturated", s.saturated}};
      // The response file, relative to the output folder, where one was written.
      std::string response;
      if (cfd) {
        json run = setup(s);
        const std::string dir = cfd->run_folder(s.mach, s.vf, s.requested_dtau);
        if (!dir.empty()) {
          const std::string rel = fs::path(dir).lexically_relative(out).generic_string();
          run["dir"] = rel;
          if (fs::exists(dir + "/response.csv")) response = rel + "/response.csv";
        }
        js["run"] = run;
      } else if (s.source == "response") {
        const std::string rel =
            "responses/" + recorded_response_name(s.mach, s.vf, s.requested_dtau);
        if (fs::exists(out + "/" + rel)) response = rel;
      }
      js["response"] = response.empty() ? json(nullptr) : json(response);
      samples.push_back(js);
    }
    for (const ClassRange& c : class_ranges(r))
      ranges.push_back({{"mach", c.mach},
                        {"class", c.motion_class},
                        {"vf_from", c.vf_from},
                        {"vf_to", c.vf_to},
                        {"samples", c.samples}});
    for (const ClassChange& c : class_changes(r))
      changes.push_back({{"mach", c.mach},
                         {"kind", c.equilibrium ? "equilibrium_change" : "class_change"},
                         {"vf_lo", c.vf_lo},
                         {"vf_hi", c.vf_hi},
                         {"below", c.below},
                         {"above", c.above}});
  }
  j["samples"] = samples;
  j["class_ranges"] = ranges;
  j["class_changes"] = changes;
}

void plot_classes(const std::string& out) {
  run_plot_script("plot_equilibria.py", {out + "/sweep.csv", out + "/equilibria.png"});
  run_plot_script("plot_phase_portraits.py", {out + "/summary.json", out});
}

}  // namespace osprey::driver
