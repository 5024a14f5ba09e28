// Kokkos type aliases and launch helpers for every Osprey kernel (the one
// header that names execution and memory spaces, view types and policies).
//
// Data layout. Fields of all blocks of a rank (and of several cases later) are
// packed into one view, indexed (block, [variable,] j, i), LayoutRight, so `i`
// is the unit-stride index. Cell kernels map the innermost loop / consecutive
// GPU threads to consecutive `i`: on CPUs the i-loop vectorises, on GPUs a warp
// reads one contiguous row of a variable (coalesced). Variables are outside
// (j, i) (structure of arrays), so every point function reads one cache line
// or transaction per variable. Blocks of different sizes are padded to the
// largest block of the pack; the per-block extents (PackExtents) mask the rest.
//
// Index convention (all kernels): logical cell indices of block b run over
// [0, ni(b)) x [0, nj(b)); ghosts are -NG..-1 and ni..ni+NG-1 (likewise j).
// Fields are Kokkos OffsetViews whose (j, i) indices start at -NG, so kernels
// use logical indices directly. Ranges are half-open [begin, end).
// Face i of a cell row is the face between cells i-1 and i: i-faces run over
// [0, ni] and share the (j, i) index space of the cells (likewise j-faces).
#pragma once
#include <string>

#include <Kokkos_OffsetView.hpp>

#include "kernels/kokkos_compat.hpp"

namespace osprey {

using Real = double;
constexpr int NG = 2;  // ghost layers on every side

#if defined(OSPREY_EXEC_SERIAL)
using ExecSpace = Kokkos::Serial;
#elif defined(OSPREY_EXEC_OPENMP)
using ExecSpace = Kokkos::OpenMP;
#elif defined(OSPREY_EXEC_CUDA)
using ExecSpace = Kokkos::Cuda;
#elif defined(OSPREY_EXEC_HIP)
using ExecSpace = Kokkos::HIP;
#else
using ExecSpace = Kokkos::DefaultExecutionSpace;
#endif
using MemSpace = ExecSpace::memory_space;
using Layout = Kokkos::LayoutRight;
using HostSpace = Kokkos::HostSpace;

template <class T>
using OffsetView = Kokkos::Experimental::OffsetView<T, Layout, MemSpace>;
// (block, var, j, i): conserved/primitive state, residuals, face fluxes.
using Field4 = OffsetView<Real****>;
using CField4 = OffsetView<const Real****>;
// (block, j, i): volumes, pressure, spectral radii, time steps.
using Field3 = OffsetView<Real***>;
using CField3 = OffsetView<const Real***>;
using IntView1 = Kokkos::View<int*, Layout, MemSpace>;
using CIntView1 = Kokkos::View<const int*, Layout, MemSpace>;
using RealView1 = Kokkos::View<Real*, Layout, MemSpace>;

// Per-block extents of a pack (device copies for kernels, host copies for set-up).
struct PackExtents {
  int nb = 0;  // blocks in the pack
  int ni_max = 0, nj_max = 0;
  IntView1 ni, nj;  // cells of each block
  Kokkos::View<int*, Layout, HostSpace> ni_h, nj_h;
};

// Which index set a kernel runs over (half-open, logical indices).
enum class Region {
  Cells,        // interior cells
  CellsGhosts,  // interior + all ghost cells (corners included)
  IFaces,       // i-faces of interior rows: i in [0, ni], j in [0, nj)
  JFaces,       // j-faces of interior columns: i in [0, ni), j in [0, nj]
  Nodes,        // grid nodes: i in [0, ni], j in [0, nj]
};

struct RegionBounds {
  int ilo, ihi_off, jlo, jhi_off;  // [ilo, ni + ihi_off) x [jlo, nj + jhi_off)
};

KOKKOS_INLINE_FUNCTION constexpr RegionBounds bounds(Region r) {
  switch (r) {
    case Region::Cells:
      return {0, 0, 0, 0};
    case Region::CellsGhosts:
      return {-NG, NG, -NG, NG};
    case Region::IFaces:
      return {0, 1, 0, 0};
    case Region::JFaces:
      return {0, 0, 0, 1};
    case Region::Nodes:
      return {0, 1, 0, 1};
  }
  return {0, 0, 0, 0};
}

// Launch policies: every kernel's iteration space is spelled here and nowhere
// else. Multi-dimensional ranges iterate Right in and across tiles (the last
// index, i, fastest): on CUDA/HIP, whose MDRange default is Left, consecutive
// threads then walk i (coalesced loads of one row of a variable) instead of
// the block index b (extent 1 on most grids: idle threads, strided loads); on
// host back-ends the innermost loop of a tile is unit stride. The loop
// pattern of cell kernels (MDRange tiles or a flattened range) is
// OSPREY_LOOP_PATTERN (CMake; Flat is the default on GPUs).
template <class Space = ExecSpace>
using IndexPolicy = Kokkos::RangePolicy<Space, Kokkos::IndexType<int>>;
template <class Space = ExecSpace>
using LongIndexPolicy = Kokkos::RangePolicy<Space, Kokkos::IndexType<long>>;
template <class Space = ExecSpace>
using Policy2D =
    Kokkos::MDRangePolicy<Space, Kokkos::Rank<2, Kokkos::Iterate::Right, Kokkos::Iterate::Right>,
                          Kokkos::IndexType<int>>;
template <class Space = ExecSpace>
using Policy3D =
    Kokkos::MDRangePolicy<Space, Kokkos::Rank<3, Kokkos::Iterate::Right, Kokkos::Iterate::Right>,
                          Kokkos::IndexType<int>>;

// (b, j, i) over [0, nb) x [0, nj_max) x [0, ni_max): the interior cells of
// every block of a pack, padding included (kernels mask i >= ni(b), j >= nj(b)).
inline Policy3D<> pack_cells_policy(const PackExtents& e) {
  return Policy3D<>({0, 0, 0}, {e.nb, e.nj_max, e.ni_max});
}
// (b, j, i) over an explicit box.
inline Policy3D<> box_policy(int b0, int j0, int i0, int b1, int j1, int i1) {
  return Policy3D<>({b0, j0, i0}, {b1, j1, i1});
}
// (k, l): the faces k in [0, n) of a face list and the ghost layers l in [0, NG).
inline Policy2D<> face_layer_policy(int n) {
  return Policy2D<>({0, 0}, {n, NG});
}
// k in [k0, k1) (face lists, message buffers).
inline IndexPolicy<> index_policy(int k0, int k1) {
  return IndexPolicy<>(k0, k1);
}
inline IndexPolicy<> index_policy(int n) {
  return IndexPolicy<>(0, n);
}

// Where a launch runs. A multigrid cycle launches some 2000 kernels (each
// level's boundary conditions, stages, smoothing; the coarse levels visited
// most often), and every OpenMP parallel region costs a fork-join of the
// team: 3-3.5 us on two threads of the 2-core CI machine, 1.2 us even on one,
// 0.02 us on Kokkos::Serial (perf/bench_launch), against some 20-50 ns of
// work per cell. On the OpenMP back-end a launch with less work than its kind's
// threshold (or any launch when the pool has one thread) therefore runs on
// the calling thread (Kokkos::Serial, the same host memory). The thresholds
// were measured on two threads (perf/README.md, "Launch thresholds"): a
// batch's coarsest level (2304 cells) gains on both, a single coarse run's
// 1152-cell level does not; face lists pay from about 1000 items, fewer than
// their cost alone suggests, because a serial face kernel reads the cells
// next to the boundaries of the other thread's blocks out of its cache.
// GPUs launch on the device. OSPREY_SERIAL_WORK="CELLS,FACES,LINES" overrides them (for
// measuring them on another machine).
#if defined(OSPREY_EXEC_OPENMP) && defined(KOKKOS_ENABLE_SERIAL)
#define OSPREY_SERIAL_SMALL_LAUNCHES 1
#endif
// A scope of host launches whose functors copy many Views (the boundary
// conditions): no reference counting of those copies on host back-ends
// (compat::UntrackedViews; each counted copy is an atomic increment and
// decrement, several per cent of a coarse level's time); nothing on GPUs.
// Only launches and View copies that end within the scope: no allocation,
// no halo exchange.
#if defined(OSPREY_EXEC_OPENMP) || defined(OSPREY_EXEC_SERIAL)
using HostUntrackedViews = compat::UntrackedViews;
#else
struct HostUntrackedViews {
  HostUntrackedViews() {}  // user-provided: a scope guard, not an unused variable
};
#endif

enum class LaunchKind { Cells, Faces, Lines };
constexpr long kSerialCells = 2048, kSerialFaces = 1024, kSerialLines = 2048;

long serial_work_threshold(LaunchKind kind);  // kokkos_types.cpp

// Kokkos::parallel_for of f over make(space), the policy of the execution
// space that runs `work` items of the given kind.
template <class Make, class F>
void launch(const std::string& name, long work, const Make& make, const F& f,
            LaunchKind kind = LaunchKind::Cells) {
#if defined(OSPREY_SERIAL_SMALL_LAUNCHES)
  if (work < serial_work_threshold(kind) || compat::concurrency<ExecSpace>() == 1) {
    Kokkos::parallel_for(name, make(Kokkos::Serial()), f);
    return;
  }
#else
  (void)work;
  (void)kind;
#endif
  Kokkos::parallel_for(name, make(ExecSpace()), f);
}

// Runs f(k) for k in [0, n) (face lists, corner cells).
template <class F>
void for_each_index(const std::string& name, int n, const F& f) {
  launch(
      name, n, [&](auto space) { return IndexPolicy<decltype(space)>(0, n); }, f,
      LaunchKind::Faces);
}

// Runs f(k, l) for the faces k in [0, n) of a face list and the ghost layers
// l in [0, NG) (boundary conditions).
template <class F>
void for_each_face_layer(const std::string& name, int n, const F& f) {
  launch(
      name, static_cast<long>(n) * NG,
      [&](auto space) {
        return Policy2D<decltype(space)>({0, 0}, {n, NG});
      },
      f, LaunchKind::Faces);
}

// Runs f(b, j, i) over `region` of every block of the pack, in one launch.
// The loop pattern (MDRange or a flattened 1-D range) is a build option
// (OSPREY_LOOP_PATTERN) measured in perf/.
template <class F>
void for_each_cell(const std::string& name, const PackExtents& e, Region region, const F& f) {
  const RegionBounds rb = bounds(region);
  const IntView1 ni = e.ni, nj = e.nj;
  const int imax = e.ni_max + rb.ihi_off, jmax = e.nj_max + rb.jhi_off;
  const long work = static_cast<long>(e.nb) * (imax - rb.ilo) * (jmax - rb.jlo);
#if defined(OSPREY_LOOP_FLAT)
  const int li = imax - rb.ilo, lj = jmax - rb.jlo;
  const long n = static_cast<long>(e.nb) * li * lj;
  launch(
      name, work, [&](auto space) { return LongIndexPolicy<decltype(space)>(0, n); },
      KOKKOS_LAMBDA(long k) {
        const int i = rb.ilo + static_cast<int>(k % li);
        const long r = k / li;
        const int j = rb.jlo + static_cast<int>(r % lj);
        const int b = static_cast<int>(r / lj);
        if (i < ni(b) + rb.ihi_off && j < nj(b) + rb.jhi_off) f(b, j, i);
      });
#else
  launch(
      name, work,
      [&](auto space) {
        return Policy3D<decltype(space)>({0, rb.jlo, rb.ilo}, {e.nb, jmax, imax});
      },
      KOKKOS_LAMBDA(int b, int j, int i) {
        if (i < ni(b) + rb.ihi_off && j < nj(b) + rb.jhi_off) f(b, j, i);
      });
#endif
}

// Unrolls a loop over the NVAR variables of a cell completely before the
// vectoriser sees the cell loop (GCC vectorises no loop nest with two inner
// loops); put it right before such a `for (int v ...)`.
#if defined(__GNUC__) && !defined(__clang__) && !defined(__CUDACC__)
#define OSPREY_UNROLL_VARS _Pragma("GCC unroll 4")
#else
#define OSPREY_UNROLL_VARS
#endif
// Marks a loop of independent iterations for the host vectoriser (OpenMP
// builds; nothing on GPUs, where a thread runs the loop alone).
#if (defined(OSPREY_EXEC_OPENMP) || defined(OSPREY_EXEC_SERIAL)) && defined(_OPENMP)
#define OSPREY_SIMD _Pragma("omp simd")
#else
#define OSPREY_SIMD
#endif

// Inlines every call of a host row loop into it (the cell lambda and its
// point functions), which the vectoriser needs; GCC's size heuristics left
// large cell bodies as calls.
#if defined(__GNUC__) && !defined(__CUDACC__) && !defined(__HIPCC__)
#define OSPREY_FLATTEN __attribute__((flatten))
#else
#define OSPREY_FLATTEN
#endif

// Runs a cell kernel over the interior cells of every block (Region::Cells)
// for bodies the host compiler should vectorise. The functor has two entry
// points: f(b, j, i) for any cell, and f.interior(b, j, i) for cells none
// of whose four faces lies on a block side (1 <= i < ni - 1, 1 <= j < nj - 1),
// which must compute the same thing without the boundary-face branches. On
// host back-ends the threads share a flat range of rows (b, j); a row runs
// its two end cells through f and the cells between through f.interior in an
// `omp simd` loop (unit stride, no branches: MDRange's tiles and the boundary
// branches kept GCC from vectorising the body). The functor is copied into
// the row so that the compiler sees its members as loop invariants (stores to
// the fields cannot alias a local copy). On GPUs f(b, j, i) over
// for_each_cell's index space, consecutive threads along i (coalesced).
// `active` (FlowFields::active; empty: all): blocks with 0 are skipped (the
// masked cases of a batch, whose results are not used).
template <class F>
void for_each_cell_split(const std::string& name, const PackExtents& e, const F& f,
                         const IntView1& active = IntView1()) {
  const IntView1 act = active;
  const bool masked = act.extent(0) > 0;
#if defined(OSPREY_EXEC_OPENMP) || defined(OSPREY_EXEC_SERIAL)
  const IntView1 ni = e.ni, nj = e.nj;
  const int lj = e.nj_max;
  launch(
      name, static_cast<long>(e.nb) * lj * e.ni_max,
      [&](auto space) { return IndexPolicy<decltype(space)>(0, e.nb * lj); },
      KOKKOS_LAMBDA(int r) OSPREY_FLATTEN {
        const int b = r / lj, j = r % lj;
        const int n_i = ni(b), n_j = nj(b);
        if (j >= n_j || (masked && act(b) == 0)) return;
        const compat::UntrackedViews untracked;
        const F fl = f;
        if (j == 0 || j == n_j - 1 || n_i < 3) {
          for (int i = 0; i < n_i; ++i) fl(b, j, i);
          return;
        }
        fl(b, j, 0);
#if defined(_OPENMP)
#pragma omp simd
#endif
        for (int i = 1; i < n_i - 1; ++i) fl.interior(b, j, i);
        fl(b, j, n_i - 1);
      });
#else
  for_each_cell(
      name, e, Region::Cells, KOKKOS_LAMBDA(int b, int j, int i) {
        if (!masked || act(b) != 0) f(b, j, i);
      });
#endif
}

// Runs f(b, j, i) over `region` like for_each_cell, with the i-loop of a row
// innermost and marked `omp simd` on host back-ends (for simple bodies whose
// cells are independent); on GPUs for_each_cell.
template <class F>
void for_each_cell_vec(const std::string& name, const PackExtents& e, Region region, const F& f) {
#if defined(OSPREY_EXEC_OPENMP) || defined(OSPREY_EXEC_SERIAL)
  const RegionBounds rb = bounds(region);
  const IntView1 ni = e.ni, nj = e.nj;
  const int lj = e.nj_max + rb.jhi_off - rb.jlo;
  launch(
      name, static_cast<long>(e.nb) * lj * (e.ni_max + rb.ihi_off - rb.ilo),
      [&](auto space) { return IndexPolicy<decltype(space)>(0, e.nb * lj); },
      KOKKOS_LAMBDA(int r) OSPREY_FLATTEN {
        const int b = r / lj, j = rb.jlo + r % lj;
        if (j >= nj(b) + rb.jhi_off) return;
        const int i1 = ni(b) + rb.ihi_off;
        const compat::UntrackedViews untracked;
        const F fl = f;
#if defined(_OPENMP)
#pragma omp simd
#endif
        for (int i = rb.ilo; i < i1; ++i) fl(b, j, i);
      });
#else
  for_each_cell(name, e, region, f);
#endif
}

// Grid lines one work item of a line solve takes together where the lines
// are neighbours (the residual smoothing's j-lines): on host back-ends a
// batch the compiler vectorises across (unit stride along i); on GPUs one
// line per thread, consecutive threads on consecutive lines (coalesced).
// The i-lines (a row stride apart, each a chain of dependent divisions) go
// in batches of kLineBatchI rows on host back-ends: the vector width of
// doubles, so that the rows' divisions share one vector instruction.
#if defined(OSPREY_EXEC_OPENMP) || defined(OSPREY_EXEC_SERIAL)
constexpr int kLineBatch = 8;
constexpr int kLineBatchI = 4;
#else
constexpr int kLineBatch = 1;
constexpr int kLineBatchI = 1;
#endif

// Runs f(b, l) for the lines l in [0, n_max) of every block of a pack (line
// solves: one work item per grid line; f skips l >= n(b)); `work`: the cells
// of all lines (for launch; default 64 per line). A flat range, so
// that host threads share the lines: an MDRange's default host tile spans its
// whole last dimension, which would put all lines of a block on one thread.
template <class F>
void for_each_line(const std::string& name, int nb, int n_max, const F& f, long work = -1) {
  launch(
      name, work < 0 ? static_cast<long>(nb) * n_max * 64 : work,
      [&](auto space) { return IndexPolicy<decltype(space)>(0, nb * n_max); },
      KOKKOS_LAMBDA(int k) { f(k / n_max, k % n_max); }, LaunchKind::Lines);
}

// Wavefront sweeps (the LU-SGS factors): cell (i, j) needs its lower
// neighbours (i-1, j) and (i, j-1) first (the backward sweep the upper ones).
// The cells are grouped into tiles of ti x tj cells; the tiles of a plane
// tile_i + tile_j = s depend only on those of plane s - 1, and a tile's cells
// run in row order (backward: reversed), which meets the dependencies, so any
// tiling gives the same result bit for bit. GPUs take single-cell tiles: one
// launch per hyperplane i + j = s, consecutive threads along i. Host
// back-ends take tiles of 32 x 8 cells (a plane of 2-8 tiles: fewer
// launches, and rows of unit stride in cache), and the whole block as one
// tile when the pool has one thread (one launch per sweep).
struct WavefrontTiles {
  int ti = 1, tj = 1;    // tile size in cells
  int nti = 0, ntj = 0;  // tiles along i and j of the largest block of the pack
  int planes() const { return nti + ntj - 1; }
};
inline WavefrontTiles wavefront_tiles(const PackExtents& e) {
  WavefrontTiles t;
#if defined(OSPREY_EXEC_OPENMP) || defined(OSPREY_EXEC_SERIAL)
  if (compat::concurrency<ExecSpace>() == 1) {
    t.ti = e.ni_max > 0 ? e.ni_max : 1;
    t.tj = e.nj_max > 0 ? e.nj_max : 1;
  } else {
    t.ti = 32;
    t.tj = 8;
  }
#endif
  t.nti = (e.ni_max + t.ti - 1) / t.ti;
  t.ntj = (e.nj_max + t.tj - 1) / t.tj;
  return t;
}
// Runs f(b, i0, i1, j0, j1) for the tiles of plane s of every block, clipped
// to the block: cells [i0, i1) x [j0, j1), none empty.
template <class F>
void for_each_wavefront_tile(const std::string& name, const PackExtents& e, const WavefrontTiles& t,
                             int s, const F& f) {
  const IntView1 ni = e.ni, nj = e.nj;
  const int nti = t.nti, ntj = t.ntj, ti = t.ti, tj = t.tj;
  launch(
      name, static_cast<long>(e.nb) * nti * ti * tj,
      [&](auto space) { return IndexPolicy<decltype(space)>(0, e.nb * nti); },
      KOKKOS_LAMBDA(int k) OSPREY_FLATTEN {
        const int b = k / nti, ci = k % nti, cj = s - ci;
        if (cj < 0 || cj >= ntj) return;
        const int i0 = ci * ti, j0 = cj * tj;
        const int i1 = i0 + ti < ni(b) ? i0 + ti : ni(b);
        const int j1 = j0 + tj < nj(b) ? j0 + tj : nj(b);
        if (i0 < i1 && j0 < j1) f(b, i0, i1, j0, j1);
      },
      LaunchKind::Lines);
}

// Allocation helpers: fields sized for a pack, ghosts and one extra face row
// included: (j, i) in [-NG, n_max + NG] (zero-initialised).
inline Field4 make_field4(const std::string& label, const PackExtents& e, int nvar) {
  return Field4(label, {0, e.nb - 1}, {0, nvar - 1}, {-NG, e.nj_max + NG}, {-NG, e.ni_max + NG});
}
inline Field3 make_field3(const std::string& label, const PackExtents& e) {
  return Field3(label, {0, e.nb - 1}, {-NG, e.nj_max + NG}, {-NG, e.ni_max + NG});
}

}  // namespace osprey
