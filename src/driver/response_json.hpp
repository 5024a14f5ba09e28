// The flutter-analysis result of a response (structure::ResponseSummary) as
// the summary.json keys and the peaks.csv table shared by `osprey analyze` and
// the aeroelastic `osprey run`, so both write the same names and formats.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "structure/response_analysis.hpp"

namespace osprey::driver {

// A finite number, or null (JSON has no NaN).
inline nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// Growth-rate fit, frequencies, classification, means and LCO of `s` into `j`.
inline void add_response_summary(nlohmann::json& j, const structure::ResponseSummary& s) {
  j["growth_rate"] = json_number(s.growth_rate);
  j["frequency_ratio"] = json_number(s.frequency_ratio);
  j["frequency_ratio_spectrum"] = json_number(s.frequency_ratio_spectrum);
  j["kappa"] = json_number(s.kappa);
  j["response_steps_per_period"] = json_number(s.steps_per_period);
  j["bdf2_damping"] = json_number(s.bdf2_damping);
  j["growth_rate_dt0"] = json_number(s.growth_rate_dt0);
  j["frequency_ratio_dt0"] = json_number(s.frequency_ratio_dt0);
  j["classification"] = s.classification;
  j["stable"] =
      s.determined ? nlohmann::json(s.stable) : nlohmann::json(nullptr);  // null: undetermined
  j["mean_h_over_b"] = json_number(s.mean_h_over_b);
  j["mean_alpha_deg"] = json_number(s.mean_alpha_deg);
  j["mean_cl"] = json_number(s.mean_cl);
  j["mean_cm"] = json_number(s.mean_cm);
  j["lco"] = s.lco;
  j["lco_h_over_b"] = json_number(s.lco_h_over_b);
  j["lco_alpha_deg"] = json_number(s.lco_alpha_deg);
  j["time_to_lco"] = json_number(s.time_to_lco);
  j["saturated"] = s.saturated;
  j["irregular"] = s.irregular;
  j["tau0"] = json_number(s.fit.tau0);
  j["h0"] = json_number(s.fit.h0);
  j["fit_prefactor"] = json_number(s.fit.prefactor);
  j["r_squared"] = json_number(s.fit.r_squared);
  j["ln_scatter"] = json_number(s.fit.ln_scatter);
  j["n_peaks"] = s.fit.n_peaks;
  j["notes"] = s.notes;
}

// peaks.csv: every |h/b| peak (in the record's h/b) and whether the fit used it.
inline std::string response_peaks_csv(const structure::ResponseSummary& s) {
  std::ostringstream pk;
  pk.precision(12);
  pk << "tau,h_over_b_peak,in_fit\n";
  for (auto& p : s.peaks)
    pk << p.tau << "," << p.value + s.reference_h_over_b << "," << (p.tau >= s.fit.tau0 ? 1 : 0)
       << "\n";
  return pk.str();
}

}  // namespace osprey::driver
