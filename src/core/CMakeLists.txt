# osprey_core: host-only utilities shared by every module (errors, validated
# TOML configuration, atomic file writes, version). No Kokkos here, so that the
# host libraries (structure, transition, mesh) can use it.
find_package(Git QUIET)
set(OSPREY_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _c
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _r)
  if(_r EQUAL 0)
    set(OSPREY_GIT_COMMIT "${_c}")
  endif()
endif()
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/osprey/version.hpp @ONLY)

add_library(osprey_core config.cpp atomic_file.cpp checksum.cpp)
target_include_directories(osprey_core PUBLIC ${PROJECT_SOURCE_DIR}/src
                                              ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(osprey_core PUBLIC tomlplusplus::tomlplusplus PRIVATE osprey_build_flags)
