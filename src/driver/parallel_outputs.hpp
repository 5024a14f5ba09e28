// Field files of runs on several ranks: one flow/checkpoint file in the serial
// layout written collectively (io/parallel_file.hpp), and restarts of a
// decomposed run from any such file, whatever rank count wrote it.
#pragma once
#include <string>

#include "driver/flow_solver.hpp"
#include "io/flow_file.hpp"
#include "kernels/reductions.hpp"

namespace osprey::driver {

// Writes `d` (flow_file_data of this rank) to `path`: rank 0 alone on one
// rank, collectively when decomposed. Every rank of the case calls it.
void write_flow_file(FlowSolver& s, const std::string& path, const io::FileData& d, bool xdmf);

// The wall faces of all ranks in the order and indexing of the undivided grid
// (block, segment, t of its blocks), on every rank.
WallFaceData gather_wall_faces(FlowSolver& s, const WallFaceData& mine);

// The state of this rank's pieces from a file of the whole grid.
void load_state_decomposed(FlowSolver& s, const io::FileData& d, const std::string& file);

}  // namespace osprey::driver
