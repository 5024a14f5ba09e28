#include "driver/cfd_aero_model.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "driver/case_options.hpp"
#include "driver/unsteady_run.hpp"
#include "mesh/grid_options.hpp"
#include "structure/structure_options.hpp"

namespace osprey::driver {
namespace st = osprey::structure;

namespace {
std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
}  // namespace

CfdAeroModel::CfdAeroModel(std::string case_file, const st::SectionParams& section,
                           std::string out_dir, bool quiet, std::vector<std::string> extra_sets)
    : case_file_(std::move(case_file)),
      section_(section),
      out_dir_(std::move(out_dir)),
      quiet_(quiet),
      extra_(std::move(extra_sets)) {}

st::StabilityEvaluation CfdAeroModel::evaluate(double mach, double vf) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> sets = extra_;
  const std::vector<std::string> own = {
      "case.type=aeroelastic",
      "flow.mach=" + exact(mach),
      "structure.vf=" + exact(vf),
      "structure.a=" + exact(section_.a),
      "structure.x_alpha=" + exact(section_.x_alpha),
      "structure.r_alpha2=" + exact(section_.r_alpha2),
      "structure.omega_ratio=" + exact(section_.omega_ratio),
      "structure.mu=" + exact(section_.mu),
      "structure.damping=[" + exact(section_.damping[0]) + "," + exact(section_.damping[1]) + "]"};
  sets.insert(sets.end(), own.begin(), own.end());
  Schema schema;
  declare_case_options(schema);
  const Config cfg = Config::load(schema, case_file_, sets);
  const st::TypicalSection section(st::section_from_config(cfg));
  const st::MotionSpec motion = st::motion_from_config(cfg);
  const RunControl rc = run_control(cfg);
  const mesh::Grid grid = mesh::build_grid(cfg);
  FlowSolver solver(grid, solver_options(cfg));
  UnsteadyRun run(solver, section, motion, st::start_from_config(cfg), unsteady_settings(cfg));
  solver.full_multigrid_start();
  run.start(rc.max_iterations, rc.target_drop);
  while (run.steps_done() < run.total_steps()) run.step();
  st::StabilityEvaluation e;
  e.mach = mach;
  e.vf = vf;
  e.has_response = true;
  e.response = run.response();
  e.free_from = run.free_from();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!out_dir_.empty()) {
    char name[96];
    std::snprintf(name, sizeof name, "/m%.4f_vf%.6f", mach, vf);
    const std::string dir = out_dir_ + name;
    std::filesystem::create_directories(dir);
    st::write_response_csv(dir + "/response.csv", e.response);
    write_file_atomic(dir + "/steps.csv", run.steps_csv());
  }
  if (!quiet_) {
    const st::ResponseSummary a = run.analyze();
    std::cout << "  cfd run M " << mach << " V_F " << vf << ": growth rate " << a.growth_rate
              << ", omega/omega_alpha " << a.frequency_ratio << ", " << run.steps_done()
              << " steps, " << run.total_cycles() << " cycles, " << s << " s" << std::endl;
  }
  return e;
}

}  // namespace osprey::driver
