// A response time series of the section and its CSV form (issue 4 item 6):
//   tau,h_over_b,alpha_deg,eta1,eta2,cl,cm,cd
// Reading accepts any column order and extra columns; tau, h_over_b and
// alpha_deg are required, eta1/eta2 and cl/cm/cd are optional (in pairs/triples).
#pragma once
#include <string>
#include <vector>

#include "structure/coupling.hpp"
#include "structure/state_io.hpp"

namespace osprey::structure {

struct ResponseSeries {
  std::vector<double> tau, h_over_b, alpha_deg;
  std::vector<double> eta1, eta2;  // empty unless has_eta
  std::vector<double> cl, cm, cd;  // empty unless has_loads
  bool has_eta = false;
  bool has_loads = false;

  size_t size() const { return tau.size(); }
  void clear();
  // Appends one sample; enables the modal and load columns.
  void append(const SectionMotion& m, const AeroLoads& l);
};

// CSV text with the fixed eight-column header above; columns the series lacks
// are written as nan (and read back as absent).
std::string response_csv_text(const ResponseSeries& r);
void write_response_csv(const std::string& path, const ResponseSeries& r);  // atomic
// Throws InputError naming the file, line and column for anything malformed:
// missing file or column, a non-number, tau not strictly increasing, fewer than 3 rows.
ResponseSeries read_response_csv(const std::string& path);
ResponseSeries parse_response_csv(const std::string& text, const std::string& name);

// The series in the exact state text of state_io.hpp (bit for bit): the response
// record of an unsteady checkpoint, and the responses a flutter-boundary batch
// exchanges between MPI groups.
void write_response_state(StateWriter& w, const ResponseSeries& r);
ResponseSeries read_response_state(StateReader& r);

}  // namespace osprey::structure
