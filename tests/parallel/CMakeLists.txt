# MPI tests through mpiexec and the osprey executable (label `mpi`; `regression`
# too, as they run the solver): the sweep and the rank-count independence.
if(OSPREY_ENABLE_MPI AND TARGET osprey AND MPIEXEC_EXECUTABLE)
  osprey_add_test(NAME parallel_mpi SOURCES test_parallel.cpp
    LIBS osprey_io nlohmann_json::nlohmann_json LABELS mpi regression TIMEOUT 900)
  target_compile_definitions(parallel_mpi PRIVATE OSPREY_BIN="$<TARGET_FILE:osprey>"
                             OSPREY_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(parallel_mpi osprey)
endif()
