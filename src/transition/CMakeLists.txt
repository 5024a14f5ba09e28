# osprey_transition: host-side transition prediction (plain C++17 + Eigen, no
# Kokkos): surface extraction, compressible integral boundary layer with
# XFOIL 6.99 / Drela-Giles 1987 closures, e^N envelope (XFOIL refit, DG87,
# Sturdza), Cebeci intermittency, and the CSV I/O of `osprey ibl`.
add_library(osprey_transition
  edge_state.cpp closure.cpp amplification.cpp surface.cpp boundary_layer.cpp
  intermittency.cpp transition.cpp surface_csv.cpp coupling.cpp)
target_include_directories(osprey_transition PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(osprey_transition PUBLIC osprey_core Eigen3::Eigen PRIVATE osprey_build_flags)
