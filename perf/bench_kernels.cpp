// Kernel benchmark: times the residual kernels and the Runge-Kutta stage of the
// flow solver on a given grid and reports cell-stage updates per second, the
// threads, and the bytes and flops per cell-stage that the kernels must move
// and compute (for the roofline), as JSON with the commit and the device.
//
// usage: bench_kernels [--ni N --nj N | --case CASE.toml] [--steps N] [--json FILE]
// Threads: OMP_NUM_THREADS (Kokkos is initialised once per process; perf/run_bench.sh
// runs 1 and 2 threads).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/config.hpp"
#include "driver/case_options.hpp"
#include "driver/environment.hpp"
#include "driver/flow_solver.hpp"
#include "kernels/lusgs.hpp"
#include "mesh/grid_options.hpp"
#include "osprey/version.hpp"

using namespace osprey;

namespace {

// A smooth, stretched wall-bounded box (wall at j = 0, far field elsewhere):
// the same kernels and memory traffic per cell as an airfoil C-grid.
mesh::Grid box_grid(int ni, int nj) {
  mesh::Grid g;
  mesh::Block b;
  b.name = "bench";
  b.resize(ni, nj);
  for (int j = 0; j <= nj; ++j)
    for (int i = 0; i <= ni; ++i) {
      const double s = static_cast<double>(i) / ni, t = static_cast<double>(j) / nj;
      b.X(i, j) = 4.0 * s + 0.2 * t * std::sin(6.0 * s);
      b.Y(i, j) = 2.0 * (std::exp(3.0 * t) - 1.0) / (std::exp(3.0) - 1.0);
    }
  auto seg = [](mesh::Side side, int n, mesh::BcType t) {
    mesh::BoundarySegment s;
    s.side = side;
    s.end = n;
    s.type = t;
    s.name = mesh::bc_name(t);
    return s;
  };
  b.segments = {seg(mesh::Side::IMin, nj, mesh::BcType::FarField),
                seg(mesh::Side::IMax, nj, mesh::BcType::FarField),
                seg(mesh::Side::JMin, ni, mesh::BcType::Wall),
                seg(mesh::Side::JMax, ni, mesh::BcType::FarField)};
  g.blocks.push_back(b);
  return g;
}

template <class F>
double seconds(int reps, F&& f) {
  Kokkos::fence();
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) f();
  Kokkos::fence();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
}

}  // namespace

int main(int argc, char** argv) {
  driver::Environment env(argc, argv);
  int ni = 512, nj = 128, steps = 20;
  std::string case_file, json_file;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    auto next = [&]() -> std::string { return a + 1 < argc ? argv[++a] : ""; };
    if (k == "--ni")
      ni = std::stoi(next());
    else if (k == "--nj")
      nj = std::stoi(next());
    else if (k == "--steps")
      steps = std::stoi(next());
    else if (k == "--case")
      case_file = next();
    else if (k == "--json")
      json_file = next();
    else {
      std::cerr
          << "usage: bench_kernels [--ni N --nj N | --case CASE.toml] [--steps N] [--json FILE]\n";
      return 2;
    }
  }
  driver::SolverOptions opt;
  opt.bc.far.fs.mach = 0.8;
  opt.bc.far.fs.alpha = 1.25 * M_PI / 180;
  mesh::Grid grid;
  std::string grid_name;
  if (!case_file.empty()) {
    Schema s;
    driver::declare_case_options(s);
    const Config c = Config::load(s, case_file);
    grid = mesh::build_grid(c);
    opt = driver::solver_options(c);
    opt.mg.levels = 1;
    opt.lusgs.enabled = false;  // the RK step is timed; the LU-SGS sweeps separately
    grid_name = case_file;
  } else {
    grid = box_grid(ni, nj);
    grid_name = "box " + std::to_string(ni) + "x" + std::to_string(nj);
  }
  driver::FlowSolver solver(grid, opt);
  for (int k = 0; k < 5; ++k) solver.iterate();  // warm up, and leave the free stream
  const Geometry& g = solver.geometry();
  FlowFields& f = solver.fields();
  const double cells = static_cast<double>(solver.cells());
  const int stages = static_cast<int>(opt.rk.alpha.size());
  int diss_stages = 0;
  for (double b : opt.rk.beta) diss_stages += b > 0;

  // Per-kernel times (one call each) and the whole RK step.
  const double t_bc = seconds(steps, [&] { apply_boundary_conditions(g, f, opt.bc); });
  const double t_aux = seconds(steps, [&] { compute_cell_aux(g, f, opt.gas); });
  const double t_conv = seconds(steps, [&] { convective_fluxes(g, f, opt.gas); });
  const double t_diss = seconds(steps, [&] { dissipation_fluxes(g, f, opt.diss, opt.gas); });
  const double t_asm = seconds(steps, [&] { assemble_residual(g, f, true, 0.56); });
  const double t_res = seconds(steps, [&] { stage_residual(g, f); });
  const double t_smooth = seconds(steps, [&] { smooth_residual(g, f, opt.smoothing); });
  const double t_upd = seconds(steps, [&] { rk_update(g, f, 0.0); });
  // LU-SGS sweeps (kernels/lusgs.hpp) on the same residual; the state they
  // move is restored afterwards.
  Kokkos::deep_copy(f.w0.view(), f.w.view());
  const double t_lusgs =
      seconds(steps, [&] { lusgs_step(g, f, opt.gas, LusgsParams{}, opt.diss, 1000.0); });
  Kokkos::deep_copy(f.w.view(), f.w0.view());
  const double t_step = seconds(steps, [&] { solver.iterate(); });
  const double updates = cells * stages / t_step;

  // Compulsory memory traffic per cell and call (8-byte words, stencil neighbours
  // assumed cached): aux reads W, 2 direction vectors, u_g, writes p and 2 radii;
  // each flux direction reads W and the face vector (+ grid speed), writes 4
  // fluxes; dissipation reads W, p and both radii per direction, writes 4;
  // assembly reads 8 or 16 face fluxes and R_d, writes R_c (and R_d);
  // stage residual reads R_c, R_d, P, writes R; smoothing sweeps twice per
  // direction (forward: R, radii -> d', c'; backward: d', c' -> R);
  // the update reads W0, R, dt, vol and writes W.
  const double words_aux = 10 + 3, words_conv = 2 * (4 + 3 + 4), words_diss = 2 * (4 + 3 + 4);
  const double words_asm_d = 16 + 4 + 8, words_asm = 8 + 4, words_res = 12 + 4;
  const double words_smooth = opt.smoothing.mode == Smoothing::Off ? 0 : 2 * (4 + 2 + 5 + 5 + 4);
  const double words_upd = 4 + 4 + 2 + 4;
  const double words_stage =
      words_aux + words_conv + words_res + words_smooth + words_upd +
      (diss_stages * (words_diss + words_asm_d) + (stages - diss_stages) * words_asm) / stages;
  // Floating-point operations per cell and call, counted from the point functions
  // (a division or square root counted as one): aux 40; central flux 31 per face;
  // dissipation per face: 2 switches x 12, eps 4, 4 variables x 9, radius 4;
  // assembly 4 x 3 (+ 4 x 6 with R_d); stage residual 8; smoothing 4 x 5 x 2 directions
  // + 10 coefficient work; update 2 + 4 x 2.
  const double fl_aux = 40, fl_conv = 2 * 31, fl_diss = 2 * (24 + 4 + 36 + 4);
  const double fl_asm_d = 12 + 24, fl_asm = 12, fl_res = 8;
  const double fl_smooth = opt.smoothing.mode == Smoothing::Off ? 0 : 4 * 5 * 2 + 10;
  const double fl_upd = 10;
  const double flops_stage =
      fl_aux + fl_conv + fl_res + fl_smooth + fl_upd +
      (diss_stages * (fl_diss + fl_asm_d) + (stages - diss_stages) * fl_asm) / stages;

  // LU-SGS per cell: each sweep reads W and dW of two neighbours, two face
  // vectors and speeds, the radii of three cells, vol (and R forward), and
  // writes dW; the update reads W and dW and writes W. Flops: two neighbour
  // terms of two convective fluxes (2 x 20) and 12 more, the diagonal 10,
  // the scaling 8 per sweep; the update's limiter about 40.
  const double words_lusgs = 2 * (8 + 8 + 4 + 2 + 6 + 1 + 4 + 4) - 4 + 12;
  const double flops_lusgs = 2 * (2 * 52 + 10 + 8) + 40;

  nlohmann::json j;
  j["benchmark"] = "rk_stage_kernels";
  j["commit"] = OSPREY_GIT_COMMIT;
  j["version"] = OSPREY_VERSION_STRING;
  j["device"] = ExecSpace::name();
  j["threads"] = compat::concurrency<ExecSpace>();
  j["grid"] = grid_name;
  j["cells"] = cells;
  j["stages_per_step"] = stages;
  j["steps_timed"] = steps;
  j["seconds_per_rk_step"] = t_step;
  j["cell_stage_updates_per_second"] = updates;
  j["bytes_per_cell_stage"] = 8.0 * words_stage;
  j["flops_per_cell_stage"] = flops_stage;
  j["arithmetic_intensity_flop_per_byte"] = flops_stage / (8.0 * words_stage);
  j["achieved_gbytes_per_second"] = updates * 8.0 * words_stage / 1e9;
  j["achieved_gflops_per_second"] = updates * flops_stage / 1e9;
  j["lusgs"] = {{"seconds_per_step", t_lusgs},
                {"cell_updates_per_second", cells / t_lusgs},
                {"bytes_per_cell", 8.0 * words_lusgs},
                {"flops_per_cell", flops_lusgs},
                {"launches_per_step", 2 * (g.ext.ni_max + g.ext.nj_max - 1) + 1}};
  j["kernel_seconds_per_call"] = {{"boundary_conditions", t_bc},    {"cell_aux", t_aux},
                                  {"convective_fluxes", t_conv},    {"dissipation_fluxes", t_diss},
                                  {"assemble_residual", t_asm},     {"stage_residual", t_res},
                                  {"residual_smoothing", t_smooth}, {"rk_update", t_upd}};
  const std::string text = j.dump(2);
  std::cout << text << std::endl;
  if (!json_file.empty()) std::ofstream(json_file) << text << "\n";
  return 0;
}
