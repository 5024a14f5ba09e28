// Outputs of a flow run: flow.h5/.xdmf and checkpoints from the solver's
// finest level, surface.csv from the wall faces, and restart input.
#pragma once
#include <string>
#include <vector>

#include "driver/flow_solver.hpp"
#include "io/flow_file.hpp"

namespace osprey::driver {

// Cell fields of the finest level (density, velocity, pressure, Mach, C_p and
// the conserved variables for restarts), with the nodes when `with_nodes`.
io::FileData flow_file_data(FlowSolver& s, bool with_nodes);

// Sets the finest-level state from a file written by flow_file_data; throws
// InputError naming the file when the blocks do not match the grid.
void load_state(FlowSolver& s, const std::string& file);
// The same from a file already read (`file` names it in errors).
void load_state(FlowSolver& s, const io::FileData& d, const std::string& file);

// Checkpoint of a steady run (`osprey run`): the state of load_state with the
// cycle count, the reference of the residual drop and the history so far
// (history.csv's text); written atomically by rank 0 with its checksum.
void write_steady_checkpoint(FlowSolver& s, const std::string& path, long iteration,
                             double residual_reference, const std::string& history = "");

// Continues a steady run from a checkpoint of write_steady_checkpoint: the
// state (with rho nu~ and the forced-transition intermittency of RANS runs),
// the cycle count and the far-field circulation of the restored lift, so the
// next cycles are those the uninterrupted run would have made.
struct SteadyRestart {
  long iteration = 0;
  double residual_reference = 0;  // 0: not in the file
  std::string history;            // history.csv up to `iteration` (empty: not in the file)
  bool verified = false;          // false: a file without a checksum (older osprey)
  std::string note;               // something the console should say (empty: nothing)
};
SteadyRestart restart_steady(FlowSolver& s, const std::string& file);

// surface.csv: one row per wall face (block, segment, i-or-j index, x, y, s, cp),
// s the arc length along each wall segment from its first face; viscous runs
// add cf, cf_edge, yplus, dstar, theta, ue (viscous_outputs.hpp); free
// transition adds the IBL of the final flow at the applied x_tr: x_c (body
// frame), ibl_n, ibl_h, ibl_theta, ibl_dstar, ibl_cf (tau_w / q_inf),
// gamma_tr and ibl_upper (1 on the upper surface, 0 on the lower).
void write_surface_csv(FlowSolver& s, const std::string& path);

// Dumps the state the failing cycle started from (FlowSolver::diagnose_cycle
// left it in the solver) to `h5path` (+ .xdmf) with the cell field
// "diverged" = 1 on the cells of `f`, 0 elsewhere. Collective.
void write_diverged_state(FlowSolver& s, const std::string& h5path, const StateFault& f);

// Refuses (InputError) an output folder in which one of `outputs` (file
// names) is one of the case's input files (the case file itself, its grid or
// coordinate files): `osprey run case.toml -o .` must not overwrite case.toml.
// Removes the temporary files (NAME.tmp.PID) that a killed process left in
// `out`: those whose process is gone (a live one may still be writing).
void remove_stale_temporaries(const std::string& out);

void refuse_overwriting_inputs(const std::string& out, const std::vector<std::string>& outputs,
                               const std::vector<std::string>& inputs);

}  // namespace osprey::driver
