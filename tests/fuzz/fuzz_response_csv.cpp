// Fuzz target: the response CSV that `osprey analyze` reads
// (structure/response.hpp, parse_response_csv, what read_response_csv calls).
// Checks on an accepted file: at least three rows, finite and strictly
// increasing tau, one entry per row in every column the series has, and the
// CSV the series writes (response.csv of analyze and run) reads back.
#include <cmath>

#include "fuzz_target.hpp"
#include "structure/response.hpp"

using namespace osprey;

namespace {

void check_series(const structure::ResponseSeries& r) {
  const size_t n = r.size();
  FUZZ_CHECK(n >= 3, "fewer than three rows");
  FUZZ_CHECK(r.h_over_b.size() == n && r.alpha_deg.size() == n, "motion column sizes");
  FUZZ_CHECK(!r.has_eta || (r.eta1.size() == n && r.eta2.size() == n), "modal column sizes");
  FUZZ_CHECK(!r.has_loads || (r.cl.size() == n && r.cm.size() == n && r.cd.size() == n),
             "load column sizes");
  for (size_t k = 0; k < n; ++k) {
    FUZZ_CHECK(
        std::isfinite(r.tau[k]) && std::isfinite(r.h_over_b[k]) && std::isfinite(r.alpha_deg[k]),
        "non-finite motion in row " + std::to_string(k));
    FUZZ_CHECK(k == 0 || r.tau[k] > r.tau[k - 1],
               "tau does not increase at row " + std::to_string(k));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::expect_reader_errors([&] {
    const structure::ResponseSeries r = structure::parse_response_csv(fuzz::text(data, size), "f");
    check_series(r);
    const structure::ResponseSeries back = fuzz::must_accept("the written CSV reads back", [&] {
      return structure::parse_response_csv(structure::response_csv_text(r), "written");
    });
    check_series(back);
    FUZZ_CHECK(
        back.size() == r.size() && back.has_eta == r.has_eta && back.has_loads == r.has_loads,
        "the written CSV reads back with other rows or columns");
  });
  return 0;
}
