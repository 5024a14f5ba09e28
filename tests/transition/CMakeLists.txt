# Tests of osprey_transition. unit: closure and envelope values, similarity
# solutions (Blasius, Hiemenz, flat-plate transition), surface handling,
# intermittency and robustness. regression: reproduction of XFOIL 6.99 driven
# by its own edge velocity (tests/transition/data/xfoil, copied from
# ../shared/testdata/xfoil).
osprey_add_test(NAME transition_unit
  SOURCES test_closure.cpp test_similarity.cpp test_surface.cpp test_robustness.cpp
  LIBS osprey_transition LABELS unit TIMEOUT 60)
osprey_add_test(NAME transition_xfoil
  SOURCES test_xfoil.cpp
  LIBS osprey_transition LABELS regression TIMEOUT 120)
