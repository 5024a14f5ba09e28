# Host-side grid module tests (no Kokkos): geometry and splines, Plot3D,
# C-grid generation and quality, topology, [grid] options.
osprey_add_test(NAME mesh_geometry SOURCES test_geometry.cpp LIBS osprey_mesh LABELS unit TIMEOUT 60)
osprey_add_test(NAME mesh_plot3d SOURCES test_plot3d.cpp LIBS osprey_mesh LABELS unit TIMEOUT 60)
osprey_add_test(NAME mesh_cgrid SOURCES test_cgrid.cpp LIBS osprey_mesh LABELS unit TIMEOUT 60)
osprey_add_test(NAME mesh_partition SOURCES test_partition.cpp LIBS osprey_mesh LABELS unit TIMEOUT 60)
target_include_directories(mesh_partition PRIVATE ${PROJECT_SOURCE_DIR}/tests)
osprey_add_test(NAME mesh_topology SOURCES test_topology.cpp LIBS osprey_mesh LABELS unit TIMEOUT 60)
osprey_add_test(NAME mesh_options SOURCES test_options.cpp
                LIBS osprey_mesh nlohmann_json::nlohmann_json LABELS unit TIMEOUT 60)
