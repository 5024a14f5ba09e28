// Halo exchange and rank-independent line solves of a decomposed grid level
// (docs/parallel.md). A level of a rank holds its pieces (mesh/partition.hpp)
// as blocks; sides at cuts and all original connections are `halo` segments,
// which the boundary lists skip and this module fills, in three phases that
// reproduce exactly the ghost values of the undivided grid:
//   A  connections (the C-grid wake cut ...): ghost layer l = donor interior
//      layer l, as apply_connections does; then the corner rule of the block,
//      whose inputs (side ghosts at the block's corners) are now complete;
//   B1 i-cuts: the two ghost columns from the i-neighbour's first columns,
//      rows extended into the ghost rows where the block side is not a cut;
//   B2 j-cuts: the two ghost rows from the j-neighbour, columns extended over
//      the neighbour's ghost columns (just filled by B1 or its boundary), which
//      also fills the corners where four pieces meet.
// Each phase packs its cells on the device into one buffer per peer rank and
// exchanges them with MPI_Isend / MPI_Irecv (device pointers when the build
// is GPU-aware, else a host copy); pieces of the same rank copy directly.
//
// The implicit residual smoothing solves tridiagonal systems along whole grid
// lines. A line cut into pieces is solved by the same Thomas recursion, cell
// for cell in the same order: each piece runs the forward sweep over its part
// when the carry (c', d') of the previous part has arrived, and the backward
// sweep when the first value of the next part has arrived (pipelined over
// all lines at once, one stage per piece along the line), so the result is
// bitwise that of the undivided line, whatever the rank count.
#pragma once
#include <memory>
#include <vector>

#include "kernels/flow_fields.hpp"
#include "mesh/partition.hpp"

namespace osprey {

// The decomposition of a case over the ranks of par::comm().
struct Decomposition {
  mesh::Grid global;  // the whole grid (host), for the line and connection maps
  mesh::Partition part;
  mesh::Grid local;  // this rank's pieces
  int rank = 0;
  Decomposition(const mesh::Grid& g, int ranks, int rank, int multiple);
};

struct HaloPlan;  // halo.cpp

// Builds the halo plan of level `level` of `g` (a geometry of d.local or its
// coarsening), attaches it to g and fills the ghost geometry across halos.
void attach_halo(Geometry& g, const std::shared_ptr<const Decomposition>& d, int level);

// How the corner ghosts of a block are filled between the phases: the
// extrapolation of the state (fill_corner_ghosts) or the copy of the side
// ghost of scalars (fill_scalar_ghosts, viscous.hpp).
enum class Corners { Extrapolate, Copy };

// Ghost exchange of a cell field (no-op without a plan): after the local
// boundary conditions of every piece.
void halo_exchange(const Geometry& g, const Field4& w, int nvar,
                   Corners corners = Corners::Extrapolate);

// Sum over all ranks of per-wall-face terms (n faces x 3, this rank's wall
// face list of the level) in the face order of the undivided grid, one term
// after the other as the serial reduction adds them: wall forces that do not
// depend on the rank count, so neither does the point-vortex circulation fed
// back from C_l.
void halo_ordered_wall_sum(const Geometry& g,
                           const Kokkos::View<Real* [3], Layout, MemSpace>& terms, Real out[3]);

// Position of each wall face of `g` (face-list order) in the wall face list of
// the undivided grid, and that list's length (for gathered surface outputs).
const std::vector<int>& halo_wall_keys(const Geometry& g);
int halo_wall_total(const Geometry& g);

// Residual smoothing along the global lines (smooth_residual on a decomposed level).
void halo_smooth_residual(const Geometry& g, const FlowFields& f, const SmoothingParams& sp);

// The Spalart-Allmaras line-implicit update (sa_implicit_update) on a
// decomposed level: the j lines (joined through the C-grid wake cut, as the
// undivided grid's) and, with `adi`, the i lines, solved through the cuts by
// the same pipeline, bitwise as on one rank.
void halo_sa_line_update(const Geometry& g, const Field4& nt, const Field4& res, const Field4& lhs,
                         const Field4& tmp, const Field3& dt, Real ratio, bool negative, bool adi,
                         Real max_decrease);

}  // namespace osprey
