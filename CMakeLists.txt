# Osprey: transonic aeroelastic RANS solver on structured multiblock grids.
cmake_minimum_required(VERSION 3.20)
project(Osprey VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OSPREY_ENABLE_MPI "Build with MPI (Open MPI); off gives a serial-only binary" ON)
option(OSPREY_ENABLE_TESTS "Build the GoogleTest suites" ON)
option(OSPREY_ENABLE_PERF "Build the perf/ benchmarks" ON)
option(OSPREY_ENABLE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OSPREY_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(OSPREY_EXEC_SPACE "Default" CACHE STRING
    "Kokkos execution space for the flow kernels: Default, Serial, OpenMP, Cuda, HIP")
set_property(CACHE OSPREY_EXEC_SPACE PROPERTY STRINGS Default Serial OpenMP Cuda HIP)
# Cell kernels on GPUs: a flat range (consecutive threads on consecutive i,
# coalesced, no tile shape to tune); on CPUs MDRange tiles (docs/gpu.md).
if(OSPREY_EXEC_SPACE MATCHES "^(Cuda|HIP)$")
  set(_loop_default "Flat")
else()
  set(_loop_default "MDRange")
endif()
set(OSPREY_LOOP_PATTERN "${_loop_default}" CACHE STRING
    "How cell kernels are launched: MDRange (Kokkos::MDRangePolicy) or Flat (1-D range, decoded)")
set_property(CACHE OSPREY_LOOP_PATTERN PROPERTY STRINGS MDRange Flat)

# Kokkos: Kokkos_ROOT (variable or environment) wins; otherwise the prefix that
# scripts/bootstrap.sh installs into.
if(NOT DEFINED Kokkos_ROOT AND NOT DEFINED ENV{Kokkos_ROOT})
  if(DEFINED ENV{OSPREY_DEPS})
    list(APPEND CMAKE_PREFIX_PATH "$ENV{OSPREY_DEPS}/kokkos-3.4.1")
  else()
    list(APPEND CMAKE_PREFIX_PATH "$ENV{HOME}/.cache/osprey-deps/kokkos-3.4.1")
  endif()
endif()
find_package(Kokkos 3.4 REQUIRED)
include(cmake/OspreyKokkos.cmake)  # CUDA/HIP as a CMake language when Kokkos asks for it
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(OSPREY_ENABLE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
set(HDF5_PREFER_PARALLEL ${OSPREY_ENABLE_MPI})
find_package(HDF5 REQUIRED COMPONENTS C)
if(OSPREY_ENABLE_MPI AND NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "Osprey with MPI needs a parallel HDF5 (Debian: libhdf5-openmpi-dev)")
endif()

message(STATUS "Osprey: Kokkos ${Kokkos_VERSION} devices ${Kokkos_DEVICES} (${Kokkos_COMPILE_LANGUAGE}), exec space ${OSPREY_EXEC_SPACE}, "
               "loops ${OSPREY_LOOP_PATTERN}, MPI ${OSPREY_ENABLE_MPI}, HDF5 ${HDF5_VERSION} parallel ${HDF5_IS_PARALLEL}")

# Warnings and sanitizers apply to Osprey's own targets only.
add_library(osprey_build_flags INTERFACE)
target_compile_options(osprey_build_flags INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra>
  $<$<AND:$<BOOL:${OSPREY_WARNINGS_AS_ERRORS}>,$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>>:-Werror>
  $<$<COMPILE_LANG_AND_ID:CUDA,NVIDIA>:-Xcompiler=-Wall,-Wextra>)
# Host-only Eigen code in sources compiled as CUDA/HIP (driver): keep Eigen off the device path.
target_compile_definitions(osprey_build_flags INTERFACE
  "$<$<COMPILE_LANGUAGE:CUDA,HIP>:EIGEN_NO_CUDA;EIGEN_NO_HIP>")
if(OSPREY_ENABLE_SANITIZERS)
  target_compile_options(osprey_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                      -fno-sanitize-recover=undefined)
  target_link_options(osprey_build_flags INTERFACE -fsanitize=address,undefined)
endif()

include(cmake/OspreyTesting.cmake)

add_subdirectory(src/core)
add_subdirectory(src/mesh)
add_subdirectory(src/structure)
add_subdirectory(src/transition)
add_subdirectory(src/kernels)
add_subdirectory(src/io)
add_subdirectory(src/driver)
osprey_kokkos_language(osprey_kernels osprey_driver osprey)

if(OSPREY_ENABLE_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
  osprey_kokkos_language(osprey_test_main)
endif()
# Extra local directories with their own CMakeLists.txt (developer experiments
# outside the tree's targets), e.g. -DOSPREY_EXTRA_DIRS=dev.
set(OSPREY_EXTRA_DIRS "" CACHE STRING "Additional source directories to add (local tools)")
foreach(_d IN LISTS OSPREY_EXTRA_DIRS)
  add_subdirectory(${_d} ${CMAKE_BINARY_DIR}/extra/${_d})
endforeach()
if(OSPREY_ENABLE_PERF)
  add_subdirectory(perf)
  osprey_kokkos_language(bench_kernels bench_batch bench_launch)
endif()
