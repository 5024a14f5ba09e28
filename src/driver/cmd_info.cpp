// `osprey info`: version, Kokkos backends and threads, MPI and HDF5 versions.
#include <iostream>

#include "driver/commands.hpp"
#include "driver/environment.hpp"

namespace osprey::driver {

void add_info_command(CLI::App& app, CommandResult& result) {
  auto* cmd =
      app.add_subcommand("info", "Print the version, Kokkos backends and threads, MPI and HDF5");
  cmd->callback([&result]() {
    if (Environment::root()) std::cout << build_info();
    result.exit_code = 0;
  });
}

}  // namespace osprey::driver
