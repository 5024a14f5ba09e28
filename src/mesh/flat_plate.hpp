// Flat-plate grid for viscous verification cases (the NASA TMR 2-D zero
// pressure gradient flat plate, turbmodels.larc.nasa.gov/flatplate.html):
// one block, x from -upstream to plate_length, y from 0 to height. Along
// j = 0 a symmetry plane ahead of the plate (x < 0) and the no-slip plate
// from x = 0; characteristic far field at the inflow (IMin); outflow faces
// (extrapolation with the free-stream back pressure) at the exit (IMax, as
// in TMR) and at the top (JMax). At the top TMR uses a characteristic far
// field; there the displacement flow v_top = U d(delta*)/dx leaves the
// domain, and a characteristic state answers it with p - p_inf = rho a v_top,
// an artificial pressure gradient along the plate (cp ~ 0.01 at M 0.2, Re 5e6,
// which raises C_f by about 2 %); a pressure boundary keeps p = p_inf.
// Streamwise spacing is geometric away from the leading edge on both sides
// (the same spacing le_spacing on either side of x = 0); wall-normal spacing
// is geometric from the first-cell height wall_spacing. The TMR grids also
// cluster at the leading edge and stretch towards the wall; this generator
// produces a grid of the same kind, not the TMR files.
#pragma once
#include <vector>

#include "core/config.hpp"
#include "mesh/grid.hpp"

namespace osprey::mesh {

struct FlatPlateSpec {
  int cells_upstream = 24;  // symmetry part, x in [-upstream, 0)
  int cells_plate = 112;    // no-slip plate, x in [0, plate_length]
  int cells_normal = 96;    // y in [0, height]
  double upstream = 1.0 / 3.0;
  double plate_length = 2.0;
  double height = 1.0;
  double le_spacing = 0.004;   // streamwise cell size at the leading edge (both sides)
  double wall_spacing = 2e-6;  // first-cell height at the wall
};

// Throws InputError when a count is not positive or a spacing does not fit
// (first cell larger than the uniform spacing of its stretch).
Grid make_flat_plate(const FlatPlateSpec& s);

// Node coordinates 0 = x_0 < ... < x_n = length with x_1 = first and a
// constant growth ratio (found by bisection; 1 when first = length / n).
std::vector<double> geometric_stretch(int n, double length, double first);

// [grid] keys of `source = "flatplate"` (grid.plate_*), declared by
// declare_grid_options, and the spec from them; the first-cell height is
// grid.wall_spacing, or from grid.y_plus and grid.reynolds with the same
// flat-plate estimate as the C-grid (cgrid.hpp), and the normal cell count is
// grid.cells_normal.
void declare_flat_plate_options(Schema& s);
FlatPlateSpec flat_plate_spec_from(const Config& c);

}  // namespace osprey::mesh
