#include "kernels/host_partitions.hpp"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <string>
#include <type_traits>
#include <vector>

#include "kernels/kokkos_types.hpp"
#include "kernels/parallel.hpp"

#if defined(KOKKOS_ENABLE_OPENMP)
#include <omp.h>
#endif

namespace osprey {

namespace {
// Kokkos 4 removed OpenMP::partition_master (its partition_space gives
// instances, which the launches do not take): there a batch is one batch.
#if defined(KOKKOS_ENABLE_OPENMP) && KOKKOS_VERSION < 40000
constexpr bool kCanPartition = std::is_same_v<ExecSpace, Kokkos::OpenMP>;
#else
constexpr bool kCanPartition = false;
#endif
}  // namespace

int batch_partitions(int cases) {
  if (!kCanPartition || cases < 2 || par::size() != 1) return 1;
  int p = std::min(compat::concurrency<ExecSpace>(), cases);
  if (const char* e = std::getenv("OSPREY_BATCH_PARTITIONS"); e && e[0])
    p = std::min(p, std::max(1, std::atoi(e)));
  return std::max(1, p);
}

void run_host_partitions(int n, const std::function<void(int)>& f) {
  // (More partitions than threads: one after another.)
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(n, 1)));
  auto guarded = [&](int p) {
    try {
      f(p);
    } catch (...) {
      errors[static_cast<std::size_t>(p)] = std::current_exception();
    }
  };
#if defined(KOKKOS_ENABLE_OPENMP) && KOKKOS_VERSION < 40000
  const int threads = compat::concurrency<ExecSpace>();
  if (kCanPartition && n > 1 && n <= threads) {
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(std::max(levels, 2));  // partition_master needs nesting
    Kokkos::OpenMP::partition_master(
        [&](int p, int) {
          const par::OneRankScope one;  // MPI_THREAD_FUNNELED: no MPI off the main thread
          guarded(p);
        },
        n, std::max(1, threads / n));
    omp_set_max_active_levels(levels);
  } else
#endif
  {
    for (int p = 0; p < n; ++p) guarded(p);
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

void run_on_one_thread(const std::function<void()>& f) {
  std::exception_ptr error;
#if defined(KOKKOS_ENABLE_OPENMP) && KOKKOS_VERSION < 40000
  if (kCanPartition && compat::concurrency<ExecSpace>() > 1) {
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(std::max(levels, 2));
    // One partition: its thread is the calling one (MPI calls stay allowed).
    Kokkos::OpenMP::partition_master(
        [&](int, int) {
          try {
            f();
          } catch (...) {
            error = std::current_exception();
          }
        },
        1, 1);
    omp_set_max_active_levels(levels);
    if (error) std::rethrow_exception(error);
    return;
  }
#endif
  f();
}

}  // namespace osprey
