# osprey_io: HDF5 field files with XDMF descriptions, checkpoints, CSV/JSON outputs.
add_library(osprey_io flow_file.cpp record_file.cpp)
target_include_directories(osprey_io PUBLIC ${PROJECT_SOURCE_DIR}/src ${HDF5_INCLUDE_DIRS})
target_link_libraries(osprey_io PUBLIC ${HDF5_C_LIBRARIES} osprey_core nlohmann_json::nlohmann_json
                      PRIVATE osprey_build_flags)
if(OSPREY_ENABLE_MPI)
  target_link_libraries(osprey_io PUBLIC MPI::MPI_CXX)
  target_compile_definitions(osprey_io PUBLIC OSPREY_HAVE_MPI)
endif()
