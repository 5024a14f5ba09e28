# End-to-end regression cases (label `regression`): inputs/ case files run
# through the solver, checked against published bands and method properties.
include_directories(${PROJECT_SOURCE_DIR}/tests)
osprey_add_test(NAME regression_flat_plate SOURCES test_flat_plate.cpp
                LIBS osprey_driver LABELS regression KOKKOS TIMEOUT 600)
