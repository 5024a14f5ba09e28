# MPI tests through mpiexec and the osprey executable (label `mpi`; `regression`
# too, as they run the solver): the sweep, the parallel flutter-boundary, the
# rank-count independence on 1-4 ranks, the parallel HDF5 files and restarts.
if(OSPREY_ENABLE_MPI AND TARGET osprey AND MPIEXEC_EXECUTABLE)
  # The test binary starts mpiexec itself (1 to 4 ranks); one ctest entry per subject.
  add_executable(parallel_mpi test_parallel.cpp)
  target_link_libraries(parallel_mpi PRIVATE osprey_io nlohmann_json::nlohmann_json GTest::gtest
                        GTest::gtest_main osprey_build_flags)
  target_compile_definitions(parallel_mpi PRIVATE OSPREY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             OSPREY_BIN="$<TARGET_FILE:osprey>" OSPREY_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                             OSPREY_FAIL_WRITE_LIB="$<TARGET_FILE:osprey_fail_write>")
  add_dependencies(parallel_mpi osprey osprey_fail_write)  # the preload library: tests/reliability
  foreach(_t sweep:Sweep.* ranks:Decomposition.* io:ParallelIo.* flutter:FlutterBoundary.*
          unsteady:Unsteady.* faults:Faults.* viscous:Viscous.* transition:Transition.*)
    string(REPLACE ":" ";" _p ${_t})
    list(GET _p 0 _name)
    list(GET _p 1 _filter)
    add_test(NAME parallel_mpi_${_name} COMMAND parallel_mpi --gtest_filter=${_filter})
    set_tests_properties(parallel_mpi_${_name} PROPERTIES LABELS "mpi;regression" TIMEOUT 600
                         ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=1")
  endforeach()
endif()
