# Fault injection through the osprey executable (label `reliability`; also
# `regression`, as it runs the solver): signals at random points with the
# restarts, a full disk for every output (fail_write.c, preloaded), damaged
# checkpoints, divergence location, outputs over inputs. docs/reliability.md.
if(TARGET osprey)
  add_library(osprey_fail_write MODULE fail_write.c)
  target_link_libraries(osprey_fail_write PRIVATE ${CMAKE_DL_LIBS})
  osprey_add_test(NAME reliability_faults SOURCES test_reliability.cpp
    LIBS osprey_io nlohmann_json::nlohmann_json LABELS "reliability;regression" TIMEOUT 900)
  target_compile_definitions(reliability_faults PRIVATE OSPREY_BIN="$<TARGET_FILE:osprey>"
                             OSPREY_FAIL_WRITE_LIB="$<TARGET_FILE:osprey_fail_write>")
  add_dependencies(reliability_faults osprey osprey_fail_write)
endif()
