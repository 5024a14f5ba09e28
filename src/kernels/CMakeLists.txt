# osprey_kernels: the Kokkos side of the flow solver: block packs and metrics,
# point functions (fluxes, switch, boundary states) and the named kernels
# (residual, dissipation, Runge-Kutta stages, residual smoothing, multigrid
# transfers, boundary conditions), viscous fluxes, the Spalart-Allmaras model
# and the wall distance.
add_library(osprey_kernels geometry.cpp boundary.cpp residual.cpp time_step.cpp reductions.cpp transfer.cpp
                           matrix_dissipation.cpp lusgs.cpp viscous.cpp turbulence.cpp wall_distance.cpp
                           parallel.cpp halo.cpp grid_motion.cpp phase_timer.cpp)
target_include_directories(osprey_kernels PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(osprey_kernels PUBLIC Kokkos::kokkos osprey_mesh osprey_core
                      PRIVATE osprey_build_flags)
string(TOUPPER "${OSPREY_EXEC_SPACE}" _es)
if(NOT _es STREQUAL "DEFAULT")
  target_compile_definitions(osprey_kernels PUBLIC OSPREY_EXEC_${_es})
endif()
if(OSPREY_LOOP_PATTERN STREQUAL "Flat")
  target_compile_definitions(osprey_kernels PUBLIC OSPREY_LOOP_FLAT)
endif()
if(OSPREY_ENABLE_MPI)
  # Halo exchange, global reductions and the case communicator (parallel.hpp, halo.cpp).
  target_link_libraries(osprey_kernels PUBLIC MPI::MPI_CXX)
  target_compile_definitions(osprey_kernels PUBLIC OSPREY_HAVE_MPI)
endif()
