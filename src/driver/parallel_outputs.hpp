// Field files of runs on several ranks: one flow/checkpoint file in the serial
// layout written collectively (io/parallel_file.hpp), and restarts of a
// decomposed run from any such file, whatever rank count wrote it.
#pragma once
#include <string>

#include "driver/flow_solver.hpp"
#include "io/flow_file.hpp"

namespace osprey::driver {

// Writes `d` (flow_file_data of this rank) to `path`: rank 0 alone on one
// rank, collectively when decomposed. Every rank of the case calls it.
void write_flow_file(FlowSolver& s, const std::string& path, const io::FileData& d, bool xdmf);

// The state of this rank's pieces from a file of the whole grid.
void load_state_decomposed(FlowSolver& s, const io::FileData& d, const std::string& file);

}  // namespace osprey::driver
