// Kernel benchmark: times the residual kernels and the Runge-Kutta stage of the
// flow solver on a given grid and reports cell-stage updates per second, the
// threads, and the bytes and flops per cell-stage that the kernels must move
// and compute (for the roofline), as JSON with the commit and the device.
//
// usage: bench_kernels [--ni N --nj N | --case CASE.toml] [--steps N] [--peaks] [--json FILE]
// --peaks: also measures the machine's ceilings in the same process (STREAM
// triad bandwidth and FMA peak, with the threads of the kernels), for the
// roofline (perf/roofline.sh).
// Threads: OMP_NUM_THREADS (Kokkos is initialised once per process; perf/run_bench.sh
// runs 1 and 2 threads).
#include <algorithm>
#include <chrono>
#include <cmath>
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

// STREAM triad a = b + s c over arrays far larger than the caches, best of
// `reps` (bytes counted as STREAM does: 3 x 8 per element, no write-allocate).
double triad_gbytes_per_second(long n, int reps) {
  Kokkos::View<double*, Layout, MemSpace> a("triad_a", n), b("triad_b", n), c("triad_c", n);
  Kokkos::parallel_for(
      "triad_init", LongIndexPolicy<>(0, n), KOKKOS_LAMBDA(long k) {
        a(k) = 0.0;
        b(k) = 1.0;
        c(k) = 2.0;
      });
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    const double t = seconds(1, [&] {
      Kokkos::parallel_for(
          "stream_triad", LongIndexPolicy<>(0, n),
          KOKKOS_LAMBDA(long k) { a(k) = b(k) + 3.0 * c(k); });
    });
    best = std::min(best, t);
  }
  return 3.0 * 8.0 * n / best / 1e9;
}

// FMA peak: every thread runs 32 independent FMA chains (enough to cover the
// FMA latency of two pipes with 4-wide vectors) for `iters` steps; 2 flops each.
double fma_gflops_per_second(long iters, int reps) {
  const int items = compat::concurrency<ExecSpace>();
  Kokkos::View<double*, Layout, MemSpace> out("fma_out", items);
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    const double t = seconds(1, [&] {
      Kokkos::parallel_for(
          "fma_peak", index_policy(items), KOKKOS_LAMBDA(int k) {
            double x[32];
            for (int l = 0; l < 32; ++l) x[l] = 1.0 + 1e-3 * (l + k);
            const double m = 0.999999, a = 1e-7;
            for (long it = 0; it < iters; ++it) {
#if defined(_OPENMP)
#pragma omp simd
#endif
              for (int l = 0; l < 32; ++l) x[l] = std::fma(x[l], m, a);
            }
            double s = 0;
            for (int l = 0; l < 32; ++l) s += x[l];
            out(k) = s;
          });
    });
    best = std::min(best, t);
  }
  return 2.0 * 32.0 * iters * items / best / 1e9;
}

nlohmann::json machine_peaks() {
  const long n = 1L << 25;  // 3 arrays of 256 MiB
  return {{"stream_triad_gbytes_per_second", triad_gbytes_per_second(n, 10)},
          {"triad_elements", n},
          {"fma_peak_gflops_per_second", fma_gflops_per_second(20000000, 3)}};
}

}  // namespace

int main(int argc, char** argv) {
  driver::Environment env(argc, argv);
  int ni = 512, nj = 128, steps = 20;
  std::string case_file, json_file;
  bool with_peaks = false;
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
    else if (k == "--peaks")
      with_peaks = true;
    else {
      std::cerr << "usage: bench_kernels [--ni N --nj N | --case CASE.toml] [--steps N] [--peaks] "
                   "[--json FILE]\n";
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

  // Per-kernel times (one call each, the kernels of one RK stage as
  // FlowSolver runs them) and the whole RK step.
  const bool variable = opt.smoothing.mode == Smoothing::Variable;
  const bool smoothing = opt.smoothing.mode != Smoothing::Off;
  const bool scaled = smoothing && opt.smoothing.time_step_scaled;
  ResidualStage diss_st, conv_st;
  diss_st.beta = 0.56;  // a blending stage: reads and writes R_d
  diss_st.scale = scaled;
  conv_st = diss_st;
  conv_st.dissipation = false;
  const double t_bc = seconds(steps, [&] { apply_boundary_conditions(g, f, opt.bc); });
  const double t_aux = seconds(steps, [&] { compute_cell_aux(g, f, opt.gas); });
  const double t_fdiss =
      seconds(steps, [&] { fused_residual(g, f, opt.diss, opt.bc, opt.gas, diss_st); });
  const double t_fconv =
      seconds(steps, [&] { fused_residual(g, f, opt.diss, opt.bc, opt.gas, conv_st); });
  const double t_smooth = seconds(steps, [&] { smooth_residual_lines(g, f, opt.smoothing); });
  Kokkos::deep_copy(f.w0.view(), f.w.view());
  const double t_upd = seconds(steps, [&] { rk_update(g, f, 0.0, false, scaled); });
  // LU-SGS sweeps (kernels/lusgs.hpp) on the same residual; the state they
  // move is restored afterwards.
  Kokkos::deep_copy(f.w0.view(), f.w.view());
  const double t_lusgs =
      seconds(steps, [&] { lusgs_step(g, f, opt.gas, LusgsParams{}, opt.diss, 1000.0); });
  Kokkos::deep_copy(f.w.view(), f.w0.view());
  const double t_step = seconds(steps, [&] { solver.iterate(); });
  const double updates = cells * stages / t_step;

  // Compulsory memory traffic of each kernel as written: every array it
  // reads counted once over the index range it touches (ghost rows and face
  // rows included), every array it writes once more; stencil neighbours are
  // taken from cache, write-allocate reads are not counted. 8-byte words.
  const double ni_c = g.ext.ni_h(0), nj_c = g.ext.nj_h(0);  // the box is one block
  const double n_int = cells, n_all = (ni_c + 2 * NG) * (nj_c + 2 * NG);
  const double n_cross = n_int + 2.0 * NG * (ni_c + nj_c);  // interior + ghost rows, no corners
  const double n_fi = (ni_c + 1) * nj_c, n_fj = ni_c * (nj_c + 1);
  const double n_ghost = n_all - n_int;
  const bool moving = f.moving;
  // Boundary conditions: each ghost cell reads its mirror cell and the face
  // vector, writes its state.
  const double w_bc = n_ghost * (4 + 2 + 4);
  // Cell aux: W, the two direction vectors (and u_g), writes p, lam_i, lam_j.
  const double w_aux = n_all * (4 + 4 + (moving ? 2 : 0) + 3);
  // Fused residual: W, p, lam_i, lam_j over the cross stencil; face vectors
  // (and face grid speeds); R_d read (beta < 1) and written; vol and dt for
  // the scaling; res written. The convective stage reads W, the face
  // vectors, R_d, vol and dt.
  const double w_fdiss = n_cross * (4 + 3) + (n_fi + n_fj) * (2 + (moving ? 1 : 0)) +
                         n_int * (4 + 4 + (scaled ? 2 : 0) + 4);
  const double w_fconv =
      n_cross * 4 + (n_fi + n_fj) * (2 + (moving ? 1 : 0)) + n_int * (4 + (scaled ? 2 : 0) + 4);
  // Smoothing, constant coefficients: each direction reads and writes res in
  // place (the coefficients are one table); variable: also lam_i, lam_j and
  // the stored d', c' (written forward, read backward).
  const double w_smooth = !smoothing ? 0.0 : 2 * n_int * (variable ? 4 + 4 + 2 + 5 + 5 : 4 + 4);
  // Update: W0, res, dt, vol read, W written (the first stage reads W and
  // writes W0 instead of reading W0: the same count).
  const double w_upd = n_int * (4 + 4 + 2 + 4);
  // Per stage: the boundary fill and update every stage; aux and the
  // dissipative pass on the stages with beta > 0, the convective pass on the
  // others (aux also there with variable smoothing).
  const double w_stage = w_bc + w_smooth + w_upd +
                         (diss_stages * (w_aux + w_fdiss) +
                          (stages - diss_stages) * (w_fconv + (variable ? w_aux : 0.0))) /
                             stages;

  // Floating-point operations as written, counted from the point functions
  // (a division, square root, fabs, fmin or fmax counted as one): gas.prim 10,
  // central flux 33 (face mean 8, prim, relative speed 4, flux 11), pressure
  // switch 16, JST coefficients 6, scalar dissipation of a face 86 (2
  // switches, coefficients, spectral-radius factor 4, 4 variables x 10 and 4
  // energy-variable sums); cell aux 39 (prim, sound speed 3, two radii 13).
  const double fl_face_conv = 33, fl_face_diss = 2 * 16 + 6 + 4 + 44;
  const double fl_aux = 39 * n_all / n_int;
  const double fl_sums = 4 * 3;                        // east - west + north - south, per variable
  const double fl_res = 4 * 2 + (scaled ? 1 + 4 : 0);  // r = rc - d (+ P) and the scaling
  const double fl_fdiss = 4 * fl_face_conv + fl_sums + 4 * fl_face_diss + fl_sums + 4 * 3 + fl_res;
  const double fl_fconv = 4 * fl_face_conv + fl_sums + fl_res;
  // Smoothing: forward 3 per variable, backward 2, per direction.
  const double fl_smooth = !smoothing ? 0.0 : 2 * 4 * 5;
  const double fl_upd = 6 + (scaled ? 5 : 0) + 4 * 2;
  const double fl_stage = fl_smooth + fl_upd +
                          (diss_stages * (fl_aux + fl_fdiss) +
                           (stages - diss_stages) * (fl_fconv + (variable ? fl_aux : 0.0))) /
                              stages;

  // LU-SGS per cell: each sweep reads W and dW of two neighbours, two face
  // vectors and speeds, the radii of three cells, vol (and R forward), and
  // writes dW; the update reads W and dW and writes W. Flops: two neighbour
  // terms of two convective fluxes (2 x 20) and 12 more, the diagonal 10,
  // the scaling 8 per sweep; the update's limiter about 40.
  const double words_lusgs = 2 * (8 + 8 + 4 + 2 + 6 + 1 + 4 + 4) - 4 + 12;
  const double flops_lusgs = 2 * (2 * 52 + 10 + 8) + 40;

  // Machine ceilings of the same run (--peaks): STREAM triad and FMA peak.
  nlohmann::json peaks;
  if (with_peaks) peaks = machine_peaks();

  auto kernel = [&](double t, double words, double flops_per_cell) {
    return nlohmann::json{{"seconds_per_call", t},
                          {"bytes_per_cell", 8.0 * words / n_int},
                          {"flops_per_cell", flops_per_cell},
                          {"gbytes_per_second", 8.0 * words / t / 1e9},
                          {"gflops_per_second", flops_per_cell * n_int / t / 1e9},
                          {"cell_updates_per_second", n_int / t}};
  };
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
  j["bytes_per_cell_stage"] = 8.0 * w_stage / n_int;
  j["flops_per_cell_stage"] = fl_stage;
  j["arithmetic_intensity_flop_per_byte"] = fl_stage / (8.0 * w_stage / n_int);
  j["achieved_gbytes_per_second"] = updates * 8.0 * w_stage / n_int / 1e9;
  j["achieved_gflops_per_second"] = updates * fl_stage / 1e9;
  j["lusgs"] = {{"seconds_per_step", t_lusgs},
                {"cell_updates_per_second", cells / t_lusgs},
                {"bytes_per_cell", 8.0 * words_lusgs},
                {"flops_per_cell", flops_lusgs},
                {"launches_per_step", 2 * (g.ext.ni_max + g.ext.nj_max - 1) + 1}};
  j["kernels"] = {{"boundary_conditions", kernel(t_bc, w_bc, 0.0)},
                  {"cell_aux", kernel(t_aux, w_aux, fl_aux)},
                  {"fused_residual_dissipative", kernel(t_fdiss, w_fdiss, fl_fdiss)},
                  {"fused_residual_convective", kernel(t_fconv, w_fconv, fl_fconv)},
                  {"residual_smoothing", kernel(t_smooth, w_smooth, fl_smooth)},
                  {"rk_update", kernel(t_upd, w_upd, fl_upd)}};
  if (with_peaks) j["peaks"] = peaks;
  const std::string text = j.dump(2);
  std::cout << text << std::endl;
  if (!json_file.empty()) std::ofstream(json_file) << text << "\n";
  return 0;
}
