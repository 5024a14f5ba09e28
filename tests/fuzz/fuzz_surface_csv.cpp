// Fuzz target: the surface CSV of `osprey ibl` (transition/surface_csv.hpp)
// and what the command does with it before the boundary-layer march: the
// edge speed from C_p and the split at the stagnation point.
// Checks on an accepted file: x, y and the value column have one finite
// entry per data row, and the split covers every face once.
#include <cmath>
#include <vector>

#include "fuzz_target.hpp"
#include "transition/surface.hpp"
#include "transition/surface_csv.hpp"

using namespace osprey;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::expect_reader_errors([&] {
    const transition::SurfaceTable t = transition::parse_surface_csv(fuzz::text(data, size), "f");
    const size_t n = t.x.size();
    FUZZ_CHECK(n > 0 && t.y.size() == n && t.value.size() == n, "column sizes");
    for (size_t k = 0; k < n; ++k)
      FUZZ_CHECK(std::isfinite(t.x[k]) && std::isfinite(t.y[k]) && std::isfinite(t.value[k]),
                 "non-finite value in row " + std::to_string(k));
    transition::FreeStream fs;  // the command's defaults at M 0.5, Re 1e6
    fs.mach = 0.5;
    fs.reynolds = 1e6;
    const transition::WallSurface w = transition::wall_surface_from_table(t, fs);
    FUZZ_CHECK(w.ue.size() == n, "edge speeds");
    const transition::SurfaceSplit s = transition::split_surface(w);
    FUZZ_CHECK(s.upper.faces.size() + s.lower.faces.size() + s.at_stagnation.size() == n,
               "the split does not cover every face once");
  });
  return 0;
}
