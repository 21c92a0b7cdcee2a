# Tests of the labelling stages (graph cut, chart analysis, turning points, hill climbing).
set(POLYCUT_LABELING_TESTS
  ${CMAKE_CURRENT_LIST_DIR}/alpha_expansion_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/boundary_straightening_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/chart_analysis_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycut_labeling_test.cpp)
