# osprey_mesh: host-side grids: airfoil geometry, C-grid generation, Plot3D
# input/output, topology checks, the grid quality report and the [grid] case
# options. Plain C++ (Eigen for small dense blocks), no Kokkos.
add_library(osprey_mesh partition.cpp spline.cpp airfoil.cpp cgrid.cpp elliptic.cpp topology.cpp plot3d.cpp quality.cpp
                        grid_options.cpp
                        flat_plate.cpp)
target_include_directories(osprey_mesh PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(osprey_mesh PUBLIC osprey_core
                      PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json osprey_build_flags)
