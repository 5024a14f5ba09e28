// `osprey options [--markdown]`: the reference of every case-file key, generated
// from the schemas (docs/options.md is this output; a test keeps them equal).
#include <iostream>

#include "driver/case_schema.hpp"
#include "driver/commands.hpp"
#include "structure/structure_options.hpp"

namespace osprey::driver {

std::string options_reference() {
  Schema run;
  declare_case_options(run);
  return run.markdown("Case-file options of `osprey run`") + "\n" +
         structure::flutter_boundary_schema().markdown(
             "Case-file options of `osprey flutter-boundary`") +
         "\n" + [] {
           Schema rom;
           structure::declare_rom_options(rom);
           return rom.markdown(
               "Further case-file options of `osprey identify` (with those of `osprey run`)");
         }();
}

void add_options_command(CLI::App& app, CommandResult& result) {
  auto* cmd =
      app.add_subcommand("options", "Print the reference of every case-file option (Markdown)");
  cmd->add_flag("--markdown", "Markdown output (the default and only format)");
  cmd->callback([&result]() {
    std::cout << options_reference();
    result.exit_code = 0;
  });
}

}  // namespace osprey::driver
