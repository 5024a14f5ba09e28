// Cost of one launch on the host back-end, the figure behind the serial-launch
// thresholds of kernels/kokkos_types.hpp (perf/README.md, "Launch
// thresholds"): microseconds per Kokkos::parallel_for of n trivial items on
// the execution space (OpenMP: a fork-join of the team) and on Kokkos::Serial
// (where launch() puts small launches), for a few n. Thread count:
// OMP_NUM_THREADS. Prints JSON.
#include <chrono>
#include <cstdio>
#include <string>

#include "kernels/kokkos_types.hpp"

using namespace osprey;

namespace {

template <class Space>
double us_per_launch(int n, int reps, const Kokkos::View<double*, Layout, MemSpace>& a) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r)
    Kokkos::parallel_for(
        "bench_launch", IndexPolicy<Space>(0, n), KOKKOS_LAMBDA(int i) { a(i) += 1.0; });
  Kokkos::fence();
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count() / reps * 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  Kokkos::initialize(argc, argv);
  {
    const int reps = 100000;
    Kokkos::View<double*, Layout, MemSpace> a("a", 4096);
    std::printf("{\n \"concurrency\": %d,\n \"reps\": %d,\n \"launches\": [",
                compat::concurrency<ExecSpace>(), reps);
    const int ns[] = {0, 256, 1024, 4096};
    for (int k = 0; k < 4; ++k) {
      const double par = us_per_launch<ExecSpace>(ns[k], reps, a);
#if defined(KOKKOS_ENABLE_SERIAL)
      const double ser = us_per_launch<Kokkos::Serial>(ns[k], reps, a);
#else
      const double ser = -1.0;
#endif
      std::printf("%s\n  {\"items\": %d, \"exec_space_us\": %.3f, \"serial_us\": %.3f}",
                  k ? "," : "", ns[k], par, ser);
    }
    std::printf("\n ]\n}\n");
  }
  Kokkos::finalize();
}
