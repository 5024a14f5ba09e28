# Tests of osprey_structure (host-only: GoogleTest's own main).
#   unit:       section, BDF2 integrator, coupling interface, thin-airfoil aerodynamics,
#               response analysis / matrix pencil, options; reduced-order aerodynamics
#               (excitations, OKID/ERA, the eigenproblem with an identified model)
#   regression: the time-domain flutter pipeline against the eigenvalue analysis, and
#               the `osprey analyze` / `osprey flutter-boundary` commands end to end
osprey_add_test(NAME structure_unit
  SOURCES test_typical_section.cpp test_modal_bdf2.cpp test_coupling.cpp test_thin_airfoil.cpp
          test_response_analysis.cpp test_options.cpp
  LIBS osprey_structure LABELS unit TIMEOUT 60)

osprey_add_test(NAME structure_rom
  SOURCES test_rom.cpp
  LIBS osprey_structure LABELS unit TIMEOUT 60)

osprey_add_test(NAME structure_flutter
  SOURCES test_flutter.cpp
  LIBS osprey_structure LABELS regression TIMEOUT 120)

if(TARGET osprey)
  osprey_add_test(NAME structure_cli
    SOURCES test_cli.cpp
    LIBS osprey_structure nlohmann_json::nlohmann_json LABELS regression TIMEOUT 120)
  target_compile_definitions(structure_cli PRIVATE OSPREY_BIN="$<TARGET_FILE:osprey>")
  add_dependencies(structure_cli osprey)
endif()
