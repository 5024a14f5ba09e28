// Wall distance for the Spalart-Allmaras model (SPEC §4): the exact distance
// of every cell centroid to the wall polyline, the union of the straight
// segments of all wall faces of the pack. Computed once per grid by brute
// force (cells x wall faces; a few 1e7 point-segment distances for the
// largest 2-D grids), which is exact also where the nearest wall point is a
// corner such as a sharp trailing edge (where a distance along grid lines or
// to the nearest wall node would be wrong: TMR SA page, "minimum distance").
#pragma once
#include "kernels/geometry.hpp"

namespace osprey {

// Distance from (px, py) to the segment from (ax, ay) to (bx, by).
KOKKOS_INLINE_FUNCTION Real point_segment_distance(Real px, Real py, Real ax, Real ay, Real bx,
                                                   Real by) {
  const Real ex = bx - ax, ey = by - ay;
  const Real l2 = ex * ex + ey * ey;
  Real t = l2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / l2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  const Real dx = px - ax - t * ex, dy = py - ay - t * ey;
  return kmath::sqrt(dx * dx + dy * dy);
}

// Writes the distance of every interior cell centroid of `g` into var 0 of
// `dist` (ghosts untouched). Without wall faces the distance is `far` (the
// SA destruction then vanishes).
void wall_distance(const Geometry& g, const Field4& dist, Real far = 1e30);

}  // namespace osprey
