# Fuzz targets of the readers users feed (tests/fuzz/README.md). Each target
# is one libFuzzer entry point, fuzz_NAME.cpp, with seeds in corpus/NAME/,
# built
#   fuzz_NAME            with mutation_driver.cpp, by any compiler: ASan and
#                        UBSan where the compiler has them, and the reader sources
#                        compiled again with them (the libraries of a Release
#                        build have none) and with -fsanitize-coverage=trace-pc
#                        where available, which guides the mutation; ctest runs
#                        each for OSPREY_FUZZ_SECONDS (label fuzz);
#   fuzz_NAME_libfuzzer  where the compiler is clang with -fsanitize=fuzzer, for
#                        coverage-guided runs by hand (not in ctest).
# A new target: fuzz_NAME.cpp, corpus/NAME/ and one line
#   osprey_add_fuzz_target(NAME READERS src/... LIBS lib...)
# READERS: the library sources the target exercises (compiled again with the
# sanitizers); LIBS: the libraries for the rest (and for the readers' include
# directories and flags).
option(OSPREY_ENABLE_FUZZ "Build the fuzz targets and their ctest runs (tests/fuzz)" ON)
if(NOT OSPREY_ENABLE_FUZZ)
  return()
endif()
include(CheckCXXSourceCompiles)

set(OSPREY_FUZZ_SECONDS 30 CACHE STRING
    "Seconds each fuzz test runs under ctest (OSPREY_FUZZ_SECONDS in the environment overrides)")

function(_osprey_fuzz_flags_work var)
  set(CMAKE_REQUIRED_FLAGS "${ARGN}")
  string(REPLACE ";" " " CMAKE_REQUIRED_FLAGS "${CMAKE_REQUIRED_FLAGS}")
  set(CMAKE_REQUIRED_LINK_OPTIONS ${ARGN})
  set(CMAKE_REQUIRED_QUIET ON)
  check_cxx_source_compiles("int main() { return 0; }" ${var})
endfunction()

set(_san -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
         -fno-omit-frame-pointer)
_osprey_fuzz_flags_work(OSPREY_FUZZ_HAVE_SANITIZERS ${_san})
if(NOT OSPREY_FUZZ_HAVE_SANITIZERS)
  message(STATUS "Osprey fuzz targets: no ASan/UBSan with this compiler, built without them")
  set(_san "")
endif()
# The callback it calls is the mutation driver's; the check brings its own.
set(CMAKE_REQUIRED_FLAGS -fsanitize-coverage=trace-pc)
set(CMAKE_REQUIRED_QUIET ON)
check_cxx_source_compiles("extern \"C\" void __sanitizer_cov_trace_pc() {}\nint main() { return 0; }"
                          OSPREY_FUZZ_HAVE_TRACE_PC)
unset(CMAKE_REQUIRED_FLAGS)
set(_cov "")
if(OSPREY_FUZZ_HAVE_TRACE_PC)
  set(_cov -fsanitize-coverage=trace-pc)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
  check_cxx_source_compiles(
    "#include <cstdint>\n#include <cstddef>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }"
    OSPREY_FUZZ_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
endif()
if(NOT OSPREY_FUZZ_HAVE_LIBFUZZER)
  set(OSPREY_FUZZ_HAVE_LIBFUZZER OFF)
endif()
if(NOT OSPREY_FUZZ_HAVE_TRACE_PC)
  set(OSPREY_FUZZ_HAVE_TRACE_PC OFF)
endif()
message(STATUS "Osprey fuzz targets: sanitizers ${OSPREY_FUZZ_HAVE_SANITIZERS}, coverage "
               "${OSPREY_FUZZ_HAVE_TRACE_PC}, libFuzzer ${OSPREY_FUZZ_HAVE_LIBFUZZER}, "
               "${OSPREY_FUZZ_SECONDS} s per target in ctest")

# Optimised, but with asserts on and full debug information for the reports.
set(_common -O1 -g -UNDEBUG)
# toml++ stays the packaged library, as users run it. Its header-only form
# (instrumented) stops at once on a known UB of toml++ 3.3.0 (a non-ASCII
# character where whitespace may be reaches __builtin_unreachable;
# marzer/tomlplusplus#190, #295), which the packaged build answers with a
# parse error (tests/fuzz/README.md).

# One object library per reader source and build variant, shared by the targets.
function(_osprey_fuzz_object out src variant)
  string(MAKE_C_IDENTIFIER "${variant}_${src}" id)
  set(t osprey_fuzzobj_${id})
  if(NOT TARGET ${t})
    add_library(${t} OBJECT ${PROJECT_SOURCE_DIR}/${src})
    foreach(l IN LISTS ARGN)
      target_include_directories(${t} PRIVATE $<TARGET_PROPERTY:${l},INCLUDE_DIRECTORIES>)
      target_compile_definitions(${t} PRIVATE $<TARGET_PROPERTY:${l},COMPILE_DEFINITIONS>)
      target_compile_options(${t} PRIVATE $<TARGET_PROPERTY:${l},COMPILE_OPTIONS>)
    endforeach()
    target_link_libraries(${t} PRIVATE osprey_build_flags)
    if(variant STREQUAL "libfuzzer")
      target_compile_options(${t} PRIVATE ${_common} -fsanitize=fuzzer-no-link,address,undefined)
    else()
      target_compile_options(${t} PRIVATE ${_common} ${_san} ${_cov})
    endif()
  endif()
  set(${out} ${t} PARENT_SCOPE)
endfunction()

# The mutation driver itself: sanitized, not coverage-instrumented (it holds
# the coverage callback).
add_library(osprey_fuzz_driver OBJECT mutation_driver.cpp)
target_compile_options(osprey_fuzz_driver PRIVATE ${_common} ${_san})
target_link_libraries(osprey_fuzz_driver PRIVATE osprey_build_flags)
if(OSPREY_FUZZ_HAVE_SANITIZERS)
  target_compile_definitions(osprey_fuzz_driver PRIVATE OSPREY_FUZZ_SANITIZED)
endif()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
math(EXPR _fuzz_timeout "${OSPREY_FUZZ_SECONDS} * 2 + 120")

function(osprey_add_fuzz_target NAME)
  cmake_parse_arguments(F "" "" "READERS;LIBS" ${ARGN})
  set(objs "")
  foreach(src IN LISTS F_READERS)
    _osprey_fuzz_object(o ${src} driver ${F_LIBS})
    list(APPEND objs ${o})
  endforeach()
  add_executable(fuzz_${NAME} fuzz_${NAME}.cpp)
  target_include_directories(fuzz_${NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fuzz_${NAME} PRIVATE ${_common} ${_san} ${_cov})
  target_link_options(fuzz_${NAME} PRIVATE ${_san})
  # Objects come before the libraries on the link line: the sanitized readers
  # are the ones linked, the libraries supply what the readers call.
  target_link_libraries(fuzz_${NAME} PRIVATE osprey_fuzz_driver ${objs} ${F_LIBS}
                                             osprey_build_flags)
  add_test(NAME fuzz_${NAME}
           COMMAND fuzz_${NAME} -seconds=${OSPREY_FUZZ_SECONDS}
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${NAME}-
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${NAME})
  set_tests_properties(fuzz_${NAME} PROPERTIES LABELS fuzz TIMEOUT ${_fuzz_timeout}
                       ENVIRONMENT "OMP_PROC_BIND=false")

  if(OSPREY_FUZZ_HAVE_LIBFUZZER)
    set(lobjs "")
    foreach(src IN LISTS F_READERS)
      _osprey_fuzz_object(o ${src} libfuzzer ${F_LIBS})
      list(APPEND lobjs ${o})
    endforeach()
    add_executable(fuzz_${NAME}_libfuzzer fuzz_${NAME}.cpp)
    target_include_directories(fuzz_${NAME}_libfuzzer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(fuzz_${NAME}_libfuzzer PRIVATE ${_common}
                                                          -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${NAME}_libfuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${NAME}_libfuzzer PRIVATE ${lobjs} ${F_LIBS} osprey_build_flags)
  endif()
endfunction()

# The schema of `osprey run` is declared in the driver, whose headers are
# Kokkos': with Kokkos compiled as CUDA/HIP the target would need that language.
if(Kokkos_COMPILE_LANGUAGE STREQUAL "CXX")
  osprey_add_fuzz_target(case_toml
    READERS src/core/config.cpp src/mesh/grid_options.cpp src/mesh/flat_plate.cpp
            src/mesh/airfoil.cpp src/structure/structure_options.cpp
    LIBS osprey_driver)
endif()
osprey_add_fuzz_target(plot3d READERS src/mesh/plot3d.cpp LIBS osprey_mesh)
osprey_add_fuzz_target(surface_csv
  READERS src/transition/surface_csv.cpp src/transition/surface.cpp
          src/transition/edge_state.cpp
  LIBS osprey_transition)
osprey_add_fuzz_target(response_csv READERS src/structure/response.cpp LIBS osprey_structure)
osprey_add_fuzz_target(checkpoint_bin
  READERS src/io/record_file.cpp src/structure/state_io.cpp src/structure/response.cpp
  LIBS osprey_io osprey_structure)
osprey_add_fuzz_target(checkpoint_h5 READERS src/io/flow_file.cpp src/core/checksum.cpp
  LIBS osprey_io)

# The defects the fuzz targets found, as unit tests.
osprey_add_test(NAME reader_regressions SOURCES test_reader_regressions.cpp
                LIBS osprey_mesh osprey_structure LABELS unit TIMEOUT 60)

# The input errors the command line must give (exit code 2, the key and the
# --set argument named, case.name kept inside out/).
if(TARGET osprey)
  osprey_add_test(NAME cli_input_errors SOURCES test_input_errors.cpp LIBS osprey_driver
                  LABELS unit TIMEOUT 120)
  target_compile_definitions(cli_input_errors PRIVATE OSPREY_BIN="$<TARGET_FILE:osprey>")
  if(OSPREY_ENABLE_MPI AND MPIEXEC_EXECUTABLE)
    target_compile_definitions(cli_input_errors PRIVATE OSPREY_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  add_dependencies(cli_input_errors osprey)
endif()
