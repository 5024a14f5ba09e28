// `osprey grid CASE.toml [-o DIR] [--set section.key=value ...]`: builds the
// grid of a case file's [grid] section (generated C-grid or Plot3D file),
// writes DIR/grid.p2dfmt (formatted) or DIR/grid.x (unformatted) and
// DIR/quality.json, and prints what was built and the quality report.
#include <filesystem>
#include <iostream>
#include <memory>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/commands.hpp"
#include "driver/environment.hpp"
#include "kernels/parallel.hpp"
#include "mesh/grid_options.hpp"
#include "mesh/plot3d.hpp"
#include "mesh/quality.hpp"

namespace osprey::driver {
namespace {

// `osprey grid` validates the whole case file against the same schema as
// `osprey run` (declare_case_options gathers every module's sections, [grid]
// included), so a case file that runs also grids, and a typo in any section
// is reported here too.
Schema grid_command_schema() {
  Schema s;
  declare_case_options(s);
  return s;
}

struct GridArgs {
  std::string case_file;
  std::string out_dir = ".";
  std::vector<std::string> overrides;
};

}  // namespace

void add_grid_command(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<GridArgs>();
  auto* cmd = app.add_subcommand(
      "grid",
      "Build the grid of a case file's [grid] section; write it (Plot3D) and its quality report");
  cmd->add_option("case", args->case_file, "Case file (TOML) with a [grid] section")->required();
  cmd->add_option("-o,--output", args->out_dir, "Output directory (created if missing)");
  cmd->add_option("--set", args->overrides, "Override an option: section.key=value (repeatable)");
  cmd->callback([args, &result]() {
    const Schema schema = grid_command_schema();
    const Config cfg = Config::load(schema, args->case_file, args->overrides);
    mesh::BuiltGrid built = mesh::build_grid_detailed(cfg);
    const mesh::QualityReport q = mesh::quality_report(built.grid);
    par::root_only([&] {  // rank 0 writes; its error reaches every rank
      std::error_code ec;
      std::filesystem::create_directories(args->out_dir, ec);
      if (ec) throw IoError(args->out_dir + ": cannot create output directory: " + ec.message());
      mesh::Plot3dLayout lay;
      lay.formatted = cfg.string("grid.output_format") == "formatted";
      const std::string grid_file =
          (std::filesystem::path(args->out_dir) / (lay.formatted ? "grid.p2dfmt" : "grid.x"))
              .string();
      mesh::write_plot3d(built.grid, grid_file, lay);
      const std::string qfile = (std::filesystem::path(args->out_dir) / "quality.json").string();
      write_file_atomic(qfile, mesh::quality_json(q));
      std::cout << built.description << "\n"
                << mesh::quality_text(q) << "wrote " << grid_file << " and " << qfile << "\n";
    });
    result.exit_code = 0;
  });
}

}  // namespace osprey::driver
