# osprey_add_test(NAME name SOURCES a.cpp ... LIBS lib ... LABELS unit|regression [KOKKOS] [TIMEOUT s])
#   KOKKOS: link the custom main that starts MPI and Kokkos (tests/support/test_main.cpp);
#   otherwise GoogleTest's own main, and the sources must not include Kokkos
#   (host-only libraries; cmake/OspreyKokkos.cmake).
function(osprey_add_test)
  cmake_parse_arguments(T "KOKKOS" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest osprey_build_flags)
  if(T_KOKKOS)
    target_link_libraries(${T_NAME} PRIVATE osprey_test_main)
    osprey_kokkos_language(${T_NAME})
  else()
    target_link_libraries(${T_NAME} PRIVATE GTest::gtest_main)
    # C++ on every back-end: Kokkos headers would be a compile error in a CUDA/HIP build.
    target_compile_definitions(${T_NAME} PRIVATE OSPREY_HOST_ONLY_TU)
  endif()
  target_compile_definitions(${T_NAME} PRIVATE OSPREY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(OSPREY_ENABLE_SANITIZERS OR CMAKE_BUILD_TYPE STREQUAL "Debug")
    # Unoptimised code with ASan/UBSan and Kokkos bounds checks runs 10-50 times
    # slower (unit_viscous's Couette study: about 10 s optimised, over 10 min here).
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * 10")
  endif()
  set(T_ENV "OMP_PROC_BIND=false;OSPREY_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(OSPREY_ENABLE_SANITIZERS)
    # Leaks of Open MPI / hwloc at MPI_Init are suppressed (tests/lsan.supp); full
    # unwinding so the suppressions see the library frames.
    list(APPEND T_ENV "OMPI_MCA_mca_base_component_disable_dlclose=1"
         "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:fast_unwind_on_malloc=0:print_suppressions=0")
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       ENVIRONMENT "${T_ENV}")
endfunction()
