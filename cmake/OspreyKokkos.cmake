# Kokkos' compile language. A Kokkos configured with
# Kokkos_ENABLE_COMPILE_AS_CMAKE_LANGUAGE=ON (CUDA or HIP without nvcc_wrapper /
# a launcher) exports Kokkos_COMPILE_LANGUAGE (CUDA, HIP); every source that
# includes a Kokkos header must then be compiled in that language, for the
# architectures Kokkos was built for. Kokkos 3.x and host-only 4.x builds: CXX,
# nothing to do.
if(NOT DEFINED Kokkos_COMPILE_LANGUAGE)  # Kokkos < 4.0 does not export it
  set(Kokkos_COMPILE_LANGUAGE CXX)
endif()
if(NOT Kokkos_COMPILE_LANGUAGE STREQUAL "CXX")
  set(_lang ${Kokkos_COMPILE_LANGUAGE})
  if(NOT DEFINED CMAKE_${_lang}_ARCHITECTURES)
    set(CMAKE_${_lang}_ARCHITECTURES ${Kokkos_${_lang}_ARCHITECTURES})
  endif()
  set(CMAKE_${_lang}_STANDARD 17)
  set(CMAKE_${_lang}_STANDARD_REQUIRED ON)
  set(CMAKE_${_lang}_EXTENSIONS OFF)
  enable_language(${_lang})
  unset(_lang)
endif()

# osprey_host_only(target src ...): sources of the target that must not see
# Kokkos (they include toml++, CLI11 or other host-only libraries, whose
# templates the device compilers' front ends do not all accept). They stay C++
# on every back-end and are compiled with OSPREY_HOST_ONLY_TU, which makes an
# include of kernels/kokkos_types.hpp a compile error on CPU builds too, so CI
# keeps the split that a CUDA or HIP build needs (docs/gpu.md).
function(osprey_host_only tgt)
  get_target_property(dir ${tgt} SOURCE_DIR)
  set(abs)
  foreach(s IN LISTS ARGN)
    cmake_path(ABSOLUTE_PATH s BASE_DIRECTORY "${dir}")
    list(APPEND abs "${s}")
  endforeach()
  set_property(TARGET ${tgt} APPEND PROPERTY OSPREY_HOST_SOURCES ${abs})
  set_source_files_properties(${abs} TARGET_DIRECTORY ${tgt}
                              PROPERTIES COMPILE_DEFINITIONS OSPREY_HOST_ONLY_TU)
endfunction()

# osprey_kokkos_language(target ...): compile the .cpp sources of the targets in
# Kokkos' language (no-op when it is CXX), except their osprey_host_only ones.
# Callable from any directory.
function(osprey_kokkos_language)
  if(Kokkos_COMPILE_LANGUAGE STREQUAL "CXX")
    return()
  endif()
  foreach(tgt IN LISTS ARGN)
    get_target_property(srcs ${tgt} SOURCES)
    get_target_property(dir ${tgt} SOURCE_DIR)
    get_target_property(host ${tgt} OSPREY_HOST_SOURCES)
    set(abs)
    foreach(s IN LISTS srcs)
      if(s MATCHES "\\.cpp$")
        cmake_path(ABSOLUTE_PATH s BASE_DIRECTORY "${dir}")
        if(host AND "${s}" IN_LIST host)
          continue()
        endif()
        list(APPEND abs "${s}")
      endif()
    endforeach()
    set_source_files_properties(${abs} TARGET_DIRECTORY ${tgt}
                                PROPERTIES LANGUAGE ${Kokkos_COMPILE_LANGUAGE})
  endforeach()
endfunction()
