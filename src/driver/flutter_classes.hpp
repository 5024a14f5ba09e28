// The class of the motion per `osprey flutter-boundary` sample (issue 27: the
// multiple equilibrium points of the viscous Isogai section at M 0.875, seed
// chapter 8): the sweep.csv columns, the boundary.csv rows where the class
// changes between neighbouring samples, the summary.json samples (with the
// statement of each CFD run: grid, step, inner convergence, fraction of real
// steps at the inner cap) and the plots of the means and phase portraits.
// Kept apart from cmd_flutter.cpp, which calls these where it writes its rows.
// The vocabulary is structure::motion_class (docs/structure.md).
#pragma once
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "structure/flutter.hpp"

namespace osprey::driver {

class CfdAeroModel;

// sweep.csv: the columns after the existing ones (header with a leading comma),
// and one sample's values in the same order (written with the stream's precision).
std::string sweep_class_header();
void write_sweep_class_columns(std::ostream& os, const structure::StabilitySample& s);

// A change of class between two neighbouring samples of one Mach number (in
// V_F, superseded and undetermined samples left out). equilibrium: the motion
// moved between the original and a new equilibrium ("equilibrium_change");
// otherwise the kind of motion changed ("class_change"). A change of the sign
// of the growth rate about the same equilibrium is a flutter point (refined by
// the search) and is not repeated here.
struct ClassChange {
  double mach = 0.0, vf_lo = 0.0, vf_hi = 0.0;
  std::string below, above;
  bool equilibrium = false;
};
std::vector<ClassChange> class_changes(const structure::FlutterSearchResult& r);

// The V_F interval over which neighbouring samples share a class.
struct ClassRange {
  double mach = 0.0, vf_from = 0.0, vf_to = 0.0;
  std::string motion_class;
  int samples = 0;
};
std::vector<ClassRange> class_ranges(const structure::FlutterSearchResult& r);

// boundary.csv: flutter_points.csv's columns and rows first, unchanged, then
// class_below, class_above (the classes of the samples bracketing the row) and,
// in V_F order among the flutter points, a row per ClassChange (kind
// equilibrium_change or class_change, V_F the middle of its bracket,
// frequency_ratio and kappa nan, iterations 0).
std::string boundary_csv(const std::vector<structure::FlutterSearchResult>& results);

// The file a time-domain response of the analytic model is recorded in under
// DIR/responses/ (flutter.write_responses).
std::string recorded_response_name(double mach, double vf, double dtau);

// summary.json keys "samples" (every evaluation: V_F, class, means, LCO
// amplitudes, the response file where one was written, and for CFD the run's
// set-up and inner convergence), "class_ranges" and "class_changes". `cfd`:
// the CFD model (nullptr for the analytic one); `out`: the output folder.
void add_class_json(nlohmann::json& j, const std::vector<structure::FlutterSearchResult>& results,
                    const CfdAeroModel* cfd, const std::string& out);

// equilibria.png (mean h/b and alpha against V_F, class marked) from sweep.csv
// and phase_portraits_m<M>.png from the samples' responses in summary.json.
// Optional outputs: a missing matplotlib gives a warning, not an error.
void plot_classes(const std::string& out);

}  // namespace osprey::driver
