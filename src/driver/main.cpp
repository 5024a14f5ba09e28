// The `osprey` executable: starts MPI and Kokkos, dispatches to a sub-command,
// turns errors into a message and a non-zero exit code.
#include <iostream>

#include "core/error.hpp"
#include "driver/commands.hpp"
#include "driver/environment.hpp"
#include "driver/interrupt.hpp"

int main(int argc, char** argv) {
  using namespace osprey;
  driver::Environment env(argc, argv);
  driver::install_stop_handlers();
  CLI::App app{"Osprey: transonic aeroelastic solver (JST/multigrid RANS, flutter, e^N transition)",
               "osprey"};
  app.set_version_flag("--version", driver::version_line());
  app.require_subcommand(1);
  driver::CommandResult result;
  driver::add_run_command(app, result);
  driver::add_info_command(app, result);
  driver::add_options_command(app, result);
  driver::add_analyze_command(app, result);
  driver::add_flutter_boundary_command(app, result);
  driver::add_ibl_command(app, result);
  driver::add_grid_command(app, result);
  driver::add_sweep_command(app, result);
  driver::add_identify_command(app, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (105, 106, ...) are not the input-error code README
    // promises; --help and --version stay 0. Every rank parses the same
    // arguments, so every rank exits alike; rank 0 prints.
    const int code = driver::Environment::root() ? app.exit(e) : e.get_exit_code();
    return code == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::cerr << "osprey: input error: " << e.what() << "\n";
    return 2;
  } catch (const DivergenceError& e) {
    std::cerr << "osprey: diverged: " << e.what() << "\n";
    return 3;
  } catch (const IoError& e) {
    std::cerr << "osprey: i/o error: " << e.what() << "\n";
    return 4;
  } catch (const Interrupted& e) {
    if (driver::Environment::root()) std::cerr << "osprey: interrupted: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const std::exception& e) {
    std::cerr << "osprey: error: " << e.what() << "\n";
    return 1;
  }
  return result.exit_code;
}
