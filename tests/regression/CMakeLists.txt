# End-to-end regression cases (label `regression`): inputs/ case files run
# through the solver, checked against published bands and method properties.
include_directories(${PROJECT_SOURCE_DIR}/tests)
osprey_add_test(NAME regression_euler_airfoil SOURCES test_euler_airfoil.cpp
                LIBS osprey_driver LABELS regression KOKKOS TIMEOUT 900)
osprey_add_test(NAME regression_unsteady SOURCES test_unsteady.cpp LIBS osprey_driver LABELS regression KOKKOS TIMEOUT 600)
osprey_add_test(NAME regression_flat_plate SOURCES test_flat_plate.cpp
                LIBS osprey_driver LABELS regression KOKKOS TIMEOUT 600)
osprey_add_test(NAME regression_steady_restart SOURCES test_steady_restart.cpp
                LIBS osprey_driver LABELS regression KOKKOS TIMEOUT 300)
osprey_add_test(NAME regression_free_transition SOURCES test_free_transition.cpp
                LIBS osprey_driver LABELS regression KOKKOS TIMEOUT 300)
osprey_add_test(NAME regression_batch SOURCES test_batch.cpp LIBS osprey_driver LABELS regression KOKKOS TIMEOUT 600)
