// Field files of runs on several ranks: one flow/checkpoint file in the serial
// layout, the pieces of all ranks gathered to rank 0, which writes it (an
// in-memory HDF5 image written atomically: one error path, the same on every
// rank); and restarts of a decomposed run from any such file, whatever rank
// count wrote it (rank 0 reads and checks the file, every rank gets its bytes).
#pragma once
#include <string>

#include "driver/flow_solver.hpp"
#include "io/flow_file.hpp"
#include "kernels/reductions.hpp"

namespace osprey::driver {

// Writes `d` (flow_file_data of this rank) to `path`. Every rank of the case
// calls it; a failure throws the same IoError on every rank.
void write_flow_file(FlowSolver& s, const std::string& path, const io::FileData& d, bool xdmf);

// The FileData of the undivided grid from every rank's pieces (on rank 0;
// empty elsewhere).
io::FileData gather_file_data(FlowSolver& s, const io::FileData& mine);

// Interior values of a cell field of the finest level (nvar = f's variable
// extent) in the layout of the undivided grid: block after block, then
// variable, j, i. On rank 0 (empty elsewhere); on one rank, this rank's view.
std::vector<double> gather_field(FlowSolver& s, const Field4& f);
// Sets this rank's cells of `f` (interior; ghosts untouched) from values in
// that layout (the whole grid, on every rank). Throws InputError naming
// `what` when the count does not fit the grid.
void scatter_field(FlowSolver& s, const Field4& f, const std::vector<double>& all,
                   const std::string& what);

// A field file on every rank of the case, its size and CRC-32 checked by rank
// 0 (`verified`: false for a file written before the checksums).
io::FileData read_field_file(const std::string& path, bool* verified = nullptr);

// The wall faces of all ranks in the order and indexing of the undivided grid
// (block, segment, t of its blocks), on every rank.
WallFaceData gather_wall_faces(FlowSolver& s, const WallFaceData& mine);
WallFaceData gather_wall_faces(const Geometry& g, const Decomposition& dc,
                               const WallFaceData& mine);
// Per-face values of this rank's wall faces (nv per face, face-list order)
// for all wall faces of the undivided grid in its order, on every rank.
std::vector<double> gather_wall_values(const Geometry& g, const std::vector<double>& mine, int nv);

// The state of this rank's pieces from a file of the whole grid.
void load_state_decomposed(FlowSolver& s, const io::FileData& d, const std::string& file);

}  // namespace osprey::driver
