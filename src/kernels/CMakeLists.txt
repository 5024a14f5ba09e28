# osprey_kernels: the Kokkos side of the flow solver: block packs and metrics,
# point functions (fluxes, switch, boundary states) and the named kernels
# (residual, dissipation, Runge-Kutta stages, residual smoothing, multigrid
# transfers, boundary conditions), viscous fluxes, the Spalart-Allmaras model
# and the wall distance.
add_library(osprey_kernels geometry.cpp boundary.cpp residual.cpp time_step.cpp reductions.cpp transfer.cpp
                           matrix_dissipation.cpp fused_residual.cpp lusgs.cpp viscous.cpp turbulence.cpp wall_distance.cpp
                           parallel.cpp halo.cpp grid_motion.cpp phase_timer.cpp kokkos_types.cpp host_partitions.cpp)
target_include_directories(osprey_kernels PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(osprey_kernels PUBLIC Kokkos::kokkos osprey_mesh osprey_core
                      PRIVATE osprey_build_flags)
string(TOUPPER "${OSPREY_EXEC_SPACE}" _es)
# "Default" is Kokkos' default space, a host one unless Kokkos has a device:
# then it is OpenMP where Kokkos has it, else Serial, with their code paths and
# the host flags below (a plain `cmake -S . -B build` without the presets got
# neither: 2.6 times the CPU time per cycle).
if(_es STREQUAL "DEFAULT" AND NOT "CUDA" IN_LIST Kokkos_DEVICES AND NOT "HIP" IN_LIST Kokkos_DEVICES)
  if("OPENMP" IN_LIST Kokkos_DEVICES)
    set(_es "OPENMP")
  elseif("SERIAL" IN_LIST Kokkos_DEVICES)
    set(_es "SERIAL")
  endif()
endif()
# Host back-ends: the kernels are compiled for OSPREY_HOST_ARCH (default
# x86-64-v3: AVX2 and FMA, every x86-64 server CPU of the last decade, where
# the configure step can run it), which doubles the vector width of the stage
# loops over SSE2. -ffp-contract=off keeps a * b + c two roundings, so the
# results do not depend on the instruction set (they equal the SSE2 build's).
if(_es MATCHES "^(OPENMP|SERIAL)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  if(NOT DEFINED OSPREY_HOST_ARCH)
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
    check_cxx_source_runs("#include <immintrin.h>
      int main() { volatile double x = 1.5; __m256d a = _mm256_set1_pd(x);
                   a = _mm256_fmadd_pd(a, a, a); return _mm256_cvtsd_f64(a) == 3.75 ? 0 : 1; }"
                          OSPREY_HOST_HAS_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
    set(_arch "")
    if(OSPREY_HOST_HAS_X86_64_V3)
      set(_arch "x86-64-v3")
    endif()
    set(OSPREY_HOST_ARCH "${_arch}" CACHE STRING "-march of the host kernels (empty: the compiler's default)")
  endif()
  if(OSPREY_HOST_ARCH)
    target_compile_options(osprey_kernels PRIVATE -march=${OSPREY_HOST_ARCH})
  endif()
  # -fno-math-errno: sqrt inlines without the errno branch (which kept the
  # vectoriser out of every loop with a square root); Osprey reads no errno.
  # -fno-trapping-math: operations of both arms of a select may run (if-
  # conversion); Osprey enables no floating-point traps. Neither changes a value.
  target_compile_options(osprey_kernels PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)
endif()
if(NOT _es STREQUAL "DEFAULT")
  target_compile_definitions(osprey_kernels PUBLIC OSPREY_EXEC_${_es})
endif()
if(OSPREY_LOOP_PATTERN STREQUAL "Flat")
  target_compile_definitions(osprey_kernels PUBLIC OSPREY_LOOP_FLAT)
endif()
if(OSPREY_ENABLE_MPI)
  # Halo exchange, global reductions and the case communicator (parallel.hpp, halo.cpp).
  target_link_libraries(osprey_kernels PUBLIC MPI::MPI_CXX)
  target_compile_definitions(osprey_kernels PUBLIC OSPREY_HAVE_MPI)
endif()
