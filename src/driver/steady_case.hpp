// One steady case of `osprey run` from its set-up to its outputs, in the parts
// that a single run (cmd_run.cpp) and a batched sweep (steady_batch.cpp)
// share, so that a case of a batch writes what its own run writes:
// the folder and case.toml, the history rows, summary.json and the final
// outputs (checkpoint, flow file, surface.csv, plots).
#pragma once
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "driver/case_schema.hpp"
#include "driver/flow_solver.hpp"

namespace osprey::driver {

// The options of `osprey run` (one schema for every case a process loads).
const Schema& run_schema();

struct SteadyCase {
  Config cfg;
  RunControl rc;
  std::string case_file, name, out;
  bool quiet = false;
  std::chrono::steady_clock::time_point t0;
  long it = 0, it0 = 0;  // iteration now, and the one the run (re)started from
  double drop = 0;       // orders of the density residual below the reference
  Coefficients co;
  std::string hist;  // history.csv text so far
};

// Loads the case, names its output folder (`out_dir`, else output.directory,
// else out/<name>), refuses to overwrite its inputs and creates the folder.
SteadyCase open_case(const std::string& case_file, const std::string& out_dir,
                     const std::vector<std::string>& sets, bool quiet);

std::string history_header(bool turbulent);
// One row of history.csv after iteration s.it (the SA residual with SA).
void append_history_row(SteadyCase& s, const FlowSolver& solver, double wall,
                        const ResidualNorms& n);

// summary.json; `status`: completed, interrupted (signal) or diverged.
nlohmann::json steady_summary(const SteadyCase& s, FlowSolver& solver, const std::string& status,
                              const std::string& why);
void write_steady_summary(const SteadyCase& s, FlowSolver& solver, const std::string& status,
                          const std::string& why);

// After the last iteration: the coefficients of the final state, checkpoint.h5
// (with the reference residual r0 and the history), history.csv, transition.csv,
// flow.h5, surface.csv, summary.json, plots and the closing lines.
void finish_steady_case(SteadyCase& s, FlowSolver& solver, double r0);

}  // namespace osprey::driver
