# Tests of the volumetric PolyCut stages.
set(POLYCUT_VOLUME_TESTS
  ${CMAKE_CURRENT_LIST_DIR}/surface_refinement_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tet_meshing_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/boundary_refinement_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycube_positioning_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycube_edge_orientation_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/surface_map_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/foldover_free_map_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hex_soft_min_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycube_volume_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hex_meshing_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hex_smoothing_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/small_chart_absorption_test.cpp)
