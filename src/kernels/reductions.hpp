// Reductions over a level: residual norms, the first non-physical cell (for
// divergence stops), wall pressure forces and the wall pressure distribution.
#pragma once
#include <vector>

#include "kernels/flow_fields.hpp"

namespace osprey {

struct Sum4 {
  Real v[4] = {0, 0, 0, 0};
  KOKKOS_INLINE_FUNCTION Sum4& operator+=(const Sum4& o) {
    for (int k = 0; k < 4; ++k) v[k] += o.v[k];
    return *this;
  }
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile Sum4& o) volatile {
    for (int k = 0; k < 4; ++k) v[k] += o.v[k];
  }
};

// Root mean square of res/vol (the rate of change of each conserved variable)
// over the interior cells, and the number of cells.
struct ResidualNorms {
  Real rms[NVAR] = {0, 0, 0, 0};
  long cells = 0;
};
ResidualNorms residual_norms(const Geometry& g, const Field4& res);
// Over the blocks [b0, b1) only (one case of a batch; not decomposed levels'
// global sum unless the range is the whole pack).
ResidualNorms residual_norms(const Geometry& g, const Field4& res, int b0, int b1);

// First interior cell (lowest block, j, i) whose state is NaN or has
// non-positive density or pressure; found = false when all are physical.
struct BadCell {
  bool found = false;
  int block = -1, j = -1, i = -1;
  Real rho = 0, p = 0;
  long count = 0, cells = 0;  // flagged cells of this rank's part of the level, all its cells
};
BadCell find_bad_cell(const Geometry& g, const FlowFields& f, const Gas& gas);
// First interior cell whose residual f.res is not finite (rho and p: its state).
BadCell find_nonfinite_residual(const Geometry& g, const FlowFields& f, const Gas& gas);

// Wall pressure of a wall face, the same value the wall flux uses.
KOKKOS_INLINE_FUNCTION Real wall_pressure(const Field3& p, bool linear, int b, int side, int t,
                                          int ni, int nj) {
  int c0j, c0i, c1j, c1i;
  interior_cell(side, t, 0, ni, nj, c0j, c0i);
  interior_cell(side, t, 1, ni, nj, c1j, c1i);
  const Real p0 = p(b, c0j, c0i), p1 = p(b, c1j, c1i);
  const Real pw = linear ? 1.5 * p0 - 0.5 * p1 : p0;
  return pw > 0.0 ? pw : p0;
}

// Pressure force on the walls, (p_w - p_inf) integrated, and its moment about
// (xref, yref), positive counter-clockwise (nose-up pitching is clockwise).
struct WallForces {
  Real fx = 0, fy = 0, mz = 0;
};
// `k0`, `k1`: the wall faces [k0, k1) of the level's list only (one case of a
// batch; k1 < 0: to the end), summed as the whole list of that case's run.
WallForces wall_pressure_forces(const Geometry& g, const FlowFields& f, const BoundaryParams& bp,
                                Real xref, Real yref, int k0 = 0, int k1 = -1);

// Per wall face (in face-list order): block, segment, side, t, centre and p_w.
struct WallFaceData {
  std::vector<int> block, seg, side, t;
  std::vector<Real> x, y, sx, sy, pw;
};
WallFaceData wall_face_data(const Geometry& g, const FlowFields& f, const BoundaryParams& bp);

}  // namespace osprey
