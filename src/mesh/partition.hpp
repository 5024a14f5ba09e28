// Domain decomposition of a multiblock grid over ranks (host side, identical
// on every rank). Each block is cut into a tensor product of px x py pieces;
// cut positions are multiples of `multiple` (2^(levels-1), so every piece
// coarsens on every multigrid level exactly like the block it comes from), and
// px x py is the factorisation of the block's rank share with the smallest
// largest piece (then the shortest cuts). With fewer ranks than blocks, whole
// blocks go to ranks, largest first to the least loaded. The pieces of a rank
// form its local Grid; every cut and every original connection becomes a
// `halo` segment, filled by the halo exchange (kernels/halo.hpp) instead of a
// boundary condition.
#pragma once
#include <string>
#include <vector>

#include "mesh/grid.hpp"

namespace osprey::mesh {

// Name of the segments the halo exchange fills (skipped by the boundary lists).
inline const char* halo_segment_name() {
  return "halo";
}

struct Piece {
  int block = 0;       // block of the global grid
  int pi = 0, pj = 0;  // position in the block's px x py tensor of pieces
  int i0 = 0, i1 = 0;  // cells [i0, i1) x [j0, j1) of the block
  int j0 = 0, j1 = 0;
  int rank = 0;
  int local = 0;  // index among the pieces (blocks) of its rank
  long cells() const { return static_cast<long>(i1 - i0) * (j1 - j0); }
};

struct Partition {
  int ranks = 1;
  std::vector<Piece> pieces;                 // block-major, then pj, then pi
  std::vector<int> px, py;                   // per block
  std::vector<std::vector<int>> icut, jcut;  // per block: px+1 / py+1 cut positions
  // Index of the piece of block b holding cell (i, j).
  int piece_at(int b, int i, int j) const;
  std::vector<long> cells_per_rank() const;
  double imbalance() const;  // max / mean cells per rank - 1
  std::string describe() const;
};

// Throws InputError when a block cannot be cut into its share of pieces of at
// least 2 * multiple cells in each direction.
Partition partition_grid(const Grid& g, int ranks, int multiple);

// The pieces of `rank` as blocks of their own (in Piece::local order).
Grid local_grid(const Grid& g, const Partition& p, int rank);

}  // namespace osprey::mesh
