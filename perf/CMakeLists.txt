# Benchmarks (not tests): timings with JSON output; see perf/README.md.
add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE osprey_driver osprey_build_flags)
# The machine-ceiling probes (--peaks) with the kernels' instruction set, so
# the FMA peak is the one the kernels could reach.
if(OSPREY_HOST_ARCH)
  target_compile_options(bench_kernels PRIVATE -march=${OSPREY_HOST_ARCH})
endif()
# Batched ensembles against one run after another (perf/batch_bench.sh).
add_executable(bench_batch bench_batch.cpp)
target_link_libraries(bench_batch PRIVATE osprey_driver osprey_build_flags)
# Cost of one launch (the serial-launch thresholds of kernels/kokkos_types.hpp).
add_executable(bench_launch bench_launch.cpp)
target_link_libraries(bench_launch PRIVATE osprey_kernels osprey_build_flags)
