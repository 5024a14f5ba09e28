# osprey_driver: case set-up, the steady/unsteady time loops and multigrid
# cycle, the coupling to the host libraries, and the command-line interface.
add_library(osprey_driver
  environment.cpp interrupt.cpp plotting.cpp flow_solver.cpp viscous_model.cpp viscous_options.cpp
  viscous_outputs.cpp steady_run.cpp case_options.cpp run_outputs.cpp
  unsteady_options.cpp unsteady_run.cpp batch_run.cpp cmd_run_unsteady.cpp cfd_aero_model.cpp
  cmd_info.cpp cmd_analyze.cpp cmd_flutter.cpp cmd_ibl.cpp cmd_run.cpp cmd_options.cpp cmd_grid.cpp
  cmd_sweep.cpp cmd_identify.cpp rom_driver.cpp ensemble.cpp parallel_outputs.cpp free_transition.cpp
  steady_case.cpp steady_batch.cpp
  flutter_classes.cpp)
target_include_directories(osprey_driver PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(osprey_driver PUBLIC osprey_kernels osprey_io osprey_mesh osprey_structure
                      osprey_transition osprey_core CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE osprey_build_flags)
target_compile_definitions(osprey_driver PRIVATE OSPREY_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
# The command-line front ends and file readers that need no solver (toml++, CLI11):
# C++ on every back-end, Kokkos-free (cmake/OspreyKokkos.cmake).
osprey_host_only(osprey_driver cmd_analyze.cpp cmd_flutter.cpp cmd_ibl.cpp cmd_info.cpp
                 cmd_options.cpp cmd_sweep.cpp ensemble.cpp interrupt.cpp plotting.cpp
                 unsteady_options.cpp flutter_classes.cpp)

add_executable(osprey main.cpp)
target_link_libraries(osprey PRIVATE osprey_driver osprey_build_flags)
osprey_host_only(osprey main.cpp)
