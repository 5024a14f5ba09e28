# tests of regression
osprey_add_test(NAME regression_unsteady SOURCES test_unsteady.cpp LIBS osprey_driver LABELS regression KOKKOS TIMEOUT 600)
