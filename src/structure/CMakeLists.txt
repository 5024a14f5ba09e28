# osprey_structure: host-side structural dynamics (plain C++17 + Eigen, no Kokkos):
# the Isogai typical section and its modal BDF2 integrator, the coupling structs
# and rigid grid motion, prescribed/release motions, analytic thin-airfoil
# aerodynamics, response analysis (peak fit, spectrum, matrix pencil) and the
# flutter-boundary search; designed excitations, reduced-order aerodynamics
# identified from them (OKID/ERA) and the section's eigenproblem with them.
add_library(osprey_structure
  typical_section.cpp
  modal_bdf2.cpp
  coupling.cpp
  structural_model.cpp
  thin_airfoil.cpp
  analytic_run.cpp
  response.cpp
  response_analysis.cpp
  matrix_pencil.cpp
  flutter.cpp
  excitation.cpp
  rom.cpp
  rom_flutter.cpp
  structure_options.cpp
  state_io.cpp)
target_include_directories(osprey_structure PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(osprey_structure PUBLIC osprey_core Eigen3::Eigen PRIVATE osprey_build_flags)
