// Flat-plate grid generator and its [grid] options (see flat_plate.hpp).
#include "mesh/flat_plate.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "mesh/cgrid.hpp"

namespace osprey::mesh {

std::vector<double> geometric_stretch(int n, double length, double first) {
  if (n < 1 || !(length > 0) || !(first > 0) || first * n > length * (1 + 1e-12))
    throw InputError("flat plate: " + std::to_string(n) + " cells with a first cell of " +
                     std::to_string(first) + " do not stretch over a length of " +
                     std::to_string(length));
  // Sum of n cells first * r^k equals length; the sum grows with r, so bisect.
  auto total = [&](double r) {
    return std::fabs(r - 1.0) < 1e-12 ? first * n : first * (std::pow(r, n) - 1.0) / (r - 1.0);
  };
  double lo = 1.0, hi = 2.0;
  while (total(hi) < length) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (total(mid) < length ? lo : hi) = mid;
  }
  const double r = 0.5 * (lo + hi);
  std::vector<double> x(n + 1, 0.0);
  double d = first;
  for (int k = 1; k <= n; ++k, d *= r) x[k] = x[k - 1] + d;
  x[n] = length;  // exact end point
  return x;
}

Grid make_flat_plate(const FlatPlateSpec& s) {
  if (s.cells_upstream < 1 || s.cells_plate < 1 || s.cells_normal < 1)
    throw InputError("flat plate: cell counts must be positive");
  const std::vector<double> xu = geometric_stretch(s.cells_upstream, s.upstream, s.le_spacing);
  const std::vector<double> xp = geometric_stretch(s.cells_plate, s.plate_length, s.le_spacing);
  const std::vector<double> yn = geometric_stretch(s.cells_normal, s.height, s.wall_spacing);
  Block b;
  b.name = "flatplate";
  b.resize(s.cells_upstream + s.cells_plate, s.cells_normal);
  for (int j = 0; j <= b.nj; ++j)
    for (int i = 0; i <= b.ni; ++i) {
      b.X(i, j) = i <= s.cells_upstream ? -xu[s.cells_upstream - i] : xp[i - s.cells_upstream];
      b.Y(i, j) = yn[j];
    }
  auto seg = [](Side side, int begin, int end, BcType t, const char* name) {
    BoundarySegment x;
    x.side = side;
    x.begin = begin;
    x.end = end;
    x.type = t;
    x.name = name;
    return x;
  };
  b.segments = {seg(Side::IMin, 0, b.nj, BcType::FarField, "inflow"),
                seg(Side::IMax, 0, b.nj, BcType::Outflow, "outflow"),
                seg(Side::JMin, 0, s.cells_upstream, BcType::Symmetry, "upstream"),
                seg(Side::JMin, s.cells_upstream, b.ni, BcType::Wall, "plate"),
                seg(Side::JMax, 0, b.ni, BcType::Outflow, "top")};
  Grid g;
  g.blocks.push_back(b);
  return g;
}

void declare_flat_plate_options(Schema& s) {
  s.add("grid.plate_cells", OptType::Int, "`flatplate`: cells along the no-slip plate")
      .def(112)
      .min(1);
  s.add("grid.plate_cells_upstream", OptType::Int,
        "`flatplate`: cells along the symmetry plane ahead of the plate")
      .def(24)
      .min(1);
  s.add("grid.plate_length", OptType::Real, "`flatplate`: length of the plate (from x = 0)")
      .def(2.0)
      .positive()
      .unit("chords");
  s.add("grid.plate_upstream", OptType::Real,
        "`flatplate`: length of the symmetry plane ahead of the plate")
      .def(1.0 / 3.0)
      .positive()
      .unit("chords");
  s.add("grid.plate_height", OptType::Real, "`flatplate`: height of the domain")
      .def(1.0)
      .positive()
      .unit("chords");
  s.add("grid.plate_le_spacing", OptType::Real,
        "`flatplate`: streamwise cell size on both sides of the leading edge x = 0")
      .def(0.004)
      .positive()
      .unit("chords");
}

FlatPlateSpec flat_plate_spec_from(const Config& c) {
  FlatPlateSpec s;
  s.cells_plate = static_cast<int>(c.integer("grid.plate_cells"));
  s.cells_upstream = static_cast<int>(c.integer("grid.plate_cells_upstream"));
  s.cells_normal = static_cast<int>(c.integer("grid.cells_normal"));
  s.plate_length = c.real("grid.plate_length");
  s.upstream = c.real("grid.plate_upstream");
  s.height = c.real("grid.plate_height");
  s.le_spacing = c.real("grid.plate_le_spacing");
  if (c.has("grid.wall_spacing") && c.has("grid.y_plus"))
    throw InputError(c.source() +
                     ": keys 'grid.wall_spacing' and 'grid.y_plus' exclude each other (give one)");
  if (c.has("grid.wall_spacing")) {
    s.wall_spacing = c.real("grid.wall_spacing");
  } else if (c.has("grid.y_plus")) {
    if (!c.has("grid.reynolds"))
      throw InputError(c.source() + ": key 'grid.y_plus' needs 'grid.reynolds'");
    s.wall_spacing = wall_spacing_for_yplus(c.real("grid.y_plus"), c.real("grid.reynolds"));
  } else {
    throw InputError(c.source() +
                     ": source = \"flatplate\" needs 'grid.wall_spacing' or 'grid.y_plus' with "
                     "'grid.reynolds'");
  }
  return s;
}

}  // namespace osprey::mesh
