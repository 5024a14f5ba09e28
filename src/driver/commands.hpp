// Sub-commands of the `osprey` executable. Each lives in its own cmd_*.cpp and
// registers itself on the CLI11 app; main.cpp calls the add_* functions and
// runs whichever sub-command was chosen. A command's callback returns the
// process exit code through `exit_code`.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace osprey::driver {

struct CommandResult {
  int exit_code = 0;
};

void add_run_command(CLI::App& app, CommandResult& result);               // cmd_run.cpp
void add_info_command(CLI::App& app, CommandResult& result);              // cmd_info.cpp
void add_options_command(CLI::App& app, CommandResult& result);           // cmd_options.cpp
void add_analyze_command(CLI::App& app, CommandResult& result);           // cmd_analyze.cpp
void add_flutter_boundary_command(CLI::App& app, CommandResult& result);  // cmd_flutter.cpp
void add_ibl_command(CLI::App& app, CommandResult& result);               // cmd_ibl.cpp
void add_grid_command(CLI::App& app, CommandResult& result);              // cmd_grid.cpp
void add_sweep_command(CLI::App& app, CommandResult& result);             // cmd_sweep.cpp
void add_identify_command(CLI::App& app, CommandResult& result);          // cmd_identify.cpp

// `osprey run` on the current case communicator (kernels/parallel.hpp), for
// the sweep: throws what the run throws; returns its exit code.
int run_case_file(const std::string& case_file, const std::string& out_dir,
                  const std::vector<std::string>& sets, bool quiet);

}  // namespace osprey::driver
