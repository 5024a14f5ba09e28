# Tests: GoogleTest through ctest with labels `unit` and `regression`.
# Kokkos tests link osprey_test_main (starts MPI and Kokkos); host-only tests use gtest_main.
add_library(osprey_test_main STATIC support/test_main.cpp)
target_link_libraries(osprey_test_main PUBLIC GTest::gtest osprey_kernels PRIVATE osprey_build_flags)
if(OSPREY_ENABLE_MPI)
  target_link_libraries(osprey_test_main PUBLIC MPI::MPI_CXX)
  target_compile_definitions(osprey_test_main PRIVATE OSPREY_HAVE_MPI)
endif()

add_subdirectory(mesh)
add_subdirectory(structure)
add_subdirectory(transition)
add_subdirectory(unit)
add_subdirectory(regression)
add_subdirectory(parallel)
add_subdirectory(reliability)
add_subdirectory(fuzz)
