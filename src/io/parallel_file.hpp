// One flow/checkpoint file written collectively by all ranks of a decomposed
// run (parallel HDF5, MPI-IO driver), in the layout of the serial file
// (flow_file.hpp): a group per block of the undivided grid with whole-block
// datasets, so any rank count (or a serial run) reads it back. Each rank
// writes its pieces as hyperslabs of the block datasets, collective transfers.
#pragma once
#ifdef OSPREY_HAVE_MPI
#include <mpi.h>

#include <string>
#include <vector>

#include "io/flow_file.hpp"

namespace osprey::io {

// Where local block k (a piece) lies in the global block.
struct PiecePlace {
  int block = 0;
  int i0 = 0, j0 = 0;
};
struct GlobalBlock {
  std::string name;
  int ni = 0, nj = 0;
};

// `local.blocks[k]` is the piece at `place[k]`; every rank passes the same
// attributes, global blocks and field names. Rank 0 writes the .xdmf.
void write_file_parallel(MPI_Comm comm, const std::string& h5path, const FileData& local,
                         const std::vector<PiecePlace>& place,
                         const std::vector<GlobalBlock>& blocks, bool xdmf);

}  // namespace osprey::io
#endif
