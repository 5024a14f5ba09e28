// Throughput of batched ensembles (driver/batch_run.hpp, docs/batch.md):
// K coupled runs of one case at K speed indices, either as one batch in one
// solver (--mode batch) or one after another (--mode single), real steps of
// all cases per second of the stepping loop (the steady starts are not
// timed: a batch converges one start for the cases that share it, which is a
// saving of its own, reported separately). Thread count: OMP_NUM_THREADS.
// perf/batch_bench.sh runs both modes alternately and writes the JSON.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "driver/batch_run.hpp"
#include "driver/case_options.hpp"
#include "driver/case_schema.hpp"
#include "driver/environment.hpp"
#include "mesh/grid_options.hpp"
#include "structure/structure_options.hpp"

using namespace osprey;
namespace st = osprey::structure;

int main(int argc, char** argv) {
  driver::Environment env(argc, argv);
  std::string case_file = "inputs/isogai_euler_coarse.toml", mode = "batch", json_file;
  int k = 8, steps = 16, npart = 0, per_solver = 0;
  double vf0 = 0.4, dvf = 0.1;  // case c at V_F vf0 + c dvf
  std::vector<std::string> sets = {"motion.release_periods=0.03125", "run.max_iterations=100"};
  for (int a = 1; a < argc; ++a) {
    const std::string o = argv[a];
    auto next = [&]() -> std::string { return a + 1 < argc ? argv[++a] : ""; };
    if (o == "--case")
      case_file = next();
    else if (o == "--mode")
      mode = next();
    else if (o == "--cases")
      k = std::stoi(next());
    else if (o == "--steps")
      steps = std::stoi(next());
    else if (o == "--vf")
      vf0 = std::stod(next());
    else if (o == "--vf-step")
      dvf = std::stod(next());
    else if (o == "--cases-per-solver")
      per_solver = std::stoi(next());
    else if (o == "--partitions")
      npart = std::stoi(next());
    else if (o == "--json")
      json_file = next();
    else if (o == "--set")
      sets.push_back(next());
    else {
      std::cerr << "usage: bench_batch [--case CASE.toml] [--mode batch|single] [--cases K] "
                   "[--steps N] [--vf V] [--vf-step D] [--partitions P] [--cases-per-solver C] "
                   "[--set KEY=VALUE ...] "
                   "[--json FILE]\n";
      return 2;
    }
  }
  Schema schema;
  driver::declare_case_options(schema);
  // The coupled (free) phase from the third step on; a shorter steady start.
  auto config = [&](double vf) {
    std::vector<std::string> all = sets;
    all.push_back("structure.vf=" + std::to_string(vf));
    return Config::load(schema, case_file, all);
  };
  std::vector<Config> cfgs;
  std::vector<driver::BatchCase> cases;
  for (int c = 0; c < k; ++c) {
    cfgs.push_back(config(vf0 + dvf * c));
    const Config& g = cfgs.back();
    cases.push_back({st::TypicalSection(st::section_from_config(g)), st::motion_from_config(g),
                     st::start_from_config(g), driver::unsteady_settings(g)});
  }
  const mesh::Grid grid = mesh::build_grid(cfgs[0]);
  const driver::SolverOptions so = driver::solver_options(cfgs[0]);
  const driver::RunControl rc = driver::run_control(cfgs[0]);
  using clock = std::chrono::steady_clock;
  double step_s = 0, start_s = 0;
  long case_steps = 0, cycles = 0;
  int partitions = 1;
  std::vector<double> part_s;  // each partition's own stepping
  if (mode == "batch") {
    // As osprey flutter-boundary --batch runs it: split over the host
    // partitions of the threads (--partitions P; 0 automatic, 1 one batch).
    driver::PartitionedBatch run(grid, so, cases, npart, per_solver);
    run.run(rc.max_iterations, rc.target_drop, {}, steps);
    partitions = run.partitions();
    for (int q = 0; q < partitions; ++q) part_s.push_back(run.step_seconds(q));
    start_s = run.start_seconds();
    step_s = run.step_seconds();
    case_steps = run.case_steps();
    for (int c = 0; c < k; ++c) cycles += run.total_cycles(c);
  } else {
    for (int c = 0; c < k; ++c) {
      const auto t0 = clock::now();
      driver::FlowSolver s(grid, so);
      driver::UnsteadyRun run(s, cases[c].section, cases[c].motion, cases[c].start, cases[c].u);
      s.full_multigrid_start();
      run.start(rc.max_iterations, rc.target_drop);
      const auto t1 = clock::now();
      for (int n = 0; n < steps; ++n) run.step();
      Kokkos::fence();
      const auto t2 = clock::now();
      start_s += std::chrono::duration<double>(t1 - t0).count();
      step_s += std::chrono::duration<double>(t2 - t1).count();
      case_steps += run.steps_done();
      cycles += run.total_cycles();
    }
  }
  const nlohmann::json j{{"case", case_file},
                         {"mode", mode},
                         {"cases", k},
                         {"steps", steps},
                         {"cells_per_case", grid.cells()},
                         {"concurrency", Kokkos::DefaultExecutionSpace().concurrency()},
                         {"partitions", partitions},
                         {"cases_per_solver", per_solver},
                         {"partition_stepping_seconds", part_s},
                         {"case_steps", case_steps},
                         {"inner_cycles", cycles},
                         {"stepping_seconds", step_s},
                         {"start_seconds", start_s},
                         {"case_steps_per_second", case_steps / step_s}};
  std::cout << j.dump(1) << std::endl;
  if (!json_file.empty()) std::ofstream(json_file) << j.dump(1) << "\n";
  return 0;
}
