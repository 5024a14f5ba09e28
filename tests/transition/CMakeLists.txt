# Tests of osprey_transition. unit: closure and envelope values, similarity
# solutions (Blasius, Hiemenz, flat-plate transition), surface handling,
# intermittency and robustness. regression: reproduction of XFOIL 6.99 driven
# by its own edge velocity (tests/transition/data/xfoil, copied from
# ../shared/testdata/xfoil).
osprey_add_test(NAME transition_unit
  SOURCES test_closure.cpp test_similarity.cpp test_surface.cpp test_surface_csv.cpp
          test_robustness.cpp test_coupling.cpp
  LIBS osprey_transition LABELS unit TIMEOUT 60)
osprey_add_test(NAME transition_xfoil
  SOURCES test_xfoil.cpp
  LIBS osprey_transition LABELS regression TIMEOUT 120)

# `osprey ibl` end to end: input order and C_p checks (issue 21).
if(TARGET osprey)
  osprey_add_test(NAME transition_cli
    SOURCES test_cli.cpp
    LIBS osprey_transition nlohmann_json::nlohmann_json LABELS regression TIMEOUT 120)
  target_compile_definitions(transition_cli PRIVATE OSPREY_BIN="$<TARGET_FILE:osprey>")
  add_dependencies(transition_cli osprey)
endif()
