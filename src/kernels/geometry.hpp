// Geometry and boundary topology of one grid level of a block pack, on the
// device: cell volumes, face area vectors, centroids, face centres, boundary
// face lists. The finest level is computed from node coordinates by Kokkos
// kernels; each coarser level is a 2x2 agglomeration of the finer one
// (volumes and face vectors summed, so coarse metrics close exactly, SPEC §6).
//
// Ghost-cell geometry (used by spectral radii, prolongation weights and viscous
// stencils, never for conservation) is the mirror image of the interior cell
// across a physical boundary face, or the donor cell across a connection;
// corner ghosts are extrapolated. The same rule serves every level.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "kernels/kokkos_types.hpp"
#include "mesh/grid.hpp"

namespace osprey {

// Boundary faces of one kind (structure of arrays on the device). Face k lies
// on side `side(k)` of block `block(k)` at cell `t(k)` along that side.
// Connections also hold the donor cell (dblock, dside, dt): ghost layer l of
// the face is the donor's interior layer l at cell dt.
struct FaceList {
  int n = 0;
  IntView1 block, side, t, seg;
  IntView1 dblock, dside, dt;
};

struct Boundaries {
  FaceList wall, farfield, symmetry, outflow, connection;
  // The faces of all five lists ordered by block and within a block by the
  // row of their cells: the list (in the order above: 0 wall ... 4
  // connection) and the index in it. One launch over them (the boundary
  // conditions) leaves the faces to the thread that works on their cells
  // (fill_faces in boundary.cpp).
  int n_all = 0;
  IntView1 all_list, all_face;
  // j-lines continued across JMin-to-JMin connections (the C-grid wake cut):
  // the donor block and column of column (b, i), or -1. Residual smoothing
  // solves such a pair of columns as one line through the cut.
  Kokkos::View<int**, Layout, MemSpace> jline_block, jline_col;
  bool jline_other_block = false;  // some column's partner is in another block
  // Host copy of the segments of each block (for outputs and coarsening).
  std::vector<std::vector<mesh::BoundarySegment>> segments;
  const FaceList& of(mesh::BcType t) const;
};

// The face views of a level, small enough to capture in a kernel.
struct FaceGeometry {
  Field4 si, sj, fci, fcj;
};

struct HaloPlan;  // decomposed levels only (halo.hpp)

struct Geometry {
  PackExtents ext;
  Field3 vol;       // cell volume (area in 2-D)
  Field4 si, sj;    // i- and j-face area vectors (b, 2, j, i), pointing to +i / +j
  Field4 fci, fcj;  // face centres (b, 2, j, i)
  Field4 sic, sjc;  // cell i- and j-direction vectors: mean of the cell's two faces
  Field4 xc;        // cell centroid (b, 2, j, i)
  Field4 xn;        // node coordinates (b, 2, j, i), finest level only
  Boundaries bc;
  int level = 0;
  std::vector<std::string> block_names;
  // Set on the levels of a decomposed case: halo segments are filled by the
  // exchange, reductions are global (halo.hpp).
  std::shared_ptr<const HaloPlan> halo;
  FaceGeometry faces() const { return {si, sj, fci, fcj}; }
};

// Maps (side, tangential cell t, layer l) to the ghost cell (l = 0 nearest the
// face) and to the interior cell at depth l, for a block with ni x nj cells.
KOKKOS_INLINE_FUNCTION void ghost_cell(int side, int t, int l, int ni, int nj, int& j, int& i) {
  switch (side) {
    case 0:
      i = -1 - l;
      j = t;
      break;  // IMin
    case 1:
      i = ni + l;
      j = t;
      break;  // IMax
    case 2:
      i = t;
      j = -1 - l;
      break;  // JMin
    default:
      i = t;
      j = nj + l;
      break;  // JMax
  }
}
KOKKOS_INLINE_FUNCTION void interior_cell(int side, int t, int l, int ni, int nj, int& j, int& i) {
  switch (side) {
    case 0:
      i = l;
      j = t;
      break;
    case 1:
      i = ni - 1 - l;
      j = t;
      break;
    case 2:
      i = t;
      j = l;
      break;
    default:
      i = t;
      j = nj - 1 - l;
      break;
  }
}
// Index of the boundary face of (side, t): for I sides an i-face, for J sides a j-face.
KOKKOS_INLINE_FUNCTION void boundary_face(int side, int t, int ni, int nj, int& j, int& i) {
  switch (side) {
    case 0:
      i = 0;
      j = t;
      break;
    case 1:
      i = ni;
      j = t;
      break;
    case 2:
      i = t;
      j = 0;
      break;
    default:
      i = t;
      j = nj;
      break;
  }
}
// +1 when the stored face vector of a boundary face points out of the block.
KOKKOS_INLINE_FUNCTION Real outward_sign(int side) {
  return (side == 1 || side == 3) ? 1.0 : -1.0;
}
KOKKOS_INLINE_FUNCTION bool is_i_side(int side) {
  return side < 2;
}

// Unit normal of a boundary face pointing out of the block, and the face centre.
KOKKOS_INLINE_FUNCTION void face_frame(const FaceGeometry& g, int b, int side, int t, int ni,
                                       int nj, Real& nx, Real& ny, Real& fx, Real& fy) {
  int fj, fi;
  boundary_face(side, t, ni, nj, fj, fi);
  const bool is = is_i_side(side);
  const Real sx = is ? g.si(b, 0, fj, fi) : g.sj(b, 0, fj, fi);
  const Real sy = is ? g.si(b, 1, fj, fi) : g.sj(b, 1, fj, fi);
  const Real sg = outward_sign(side) / kmath::sqrt(sx * sx + sy * sy);
  nx = sx * sg;
  ny = sy * sg;
  fx = is ? g.fci(b, 0, fj, fi) : g.fcj(b, 0, fj, fi);
  fy = is ? g.fci(b, 1, fj, fi) : g.fcj(b, 1, fj, fi);
}

// Finest level from the host grid: uploads nodes, computes metrics, builds the
// boundary lists, fills ghost geometry; throws InputError naming the block and
// cell on a non-positive volume.
Geometry build_geometry(const mesh::Grid& grid);

// Next coarser level by 2x2 agglomeration. Throws InputError when a block's cell
// counts or segment ends do not halve.
Geometry coarsen_geometry(const Geometry& fine);

// True when every block and segment of `g` halves (so coarsen_geometry works).
bool can_coarsen(const Geometry& g, std::string* why = nullptr);

// Fills ghost-cell volumes, direction vectors and centroids (mirror / donor / corner rule).
void fill_ghost_geometry(Geometry& g);

}  // namespace osprey
