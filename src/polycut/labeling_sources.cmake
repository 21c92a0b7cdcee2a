set(POLYCUT_LABELING_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/alpha_expansion.cpp
  ${CMAKE_CURRENT_LIST_DIR}/chart_analysis.cpp
  ${CMAKE_CURRENT_LIST_DIR}/turning_points.cpp
  ${CMAKE_CURRENT_LIST_DIR}/labeling_defects.cpp
  ${CMAKE_CURRENT_LIST_DIR}/graphcut_labeling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/labeling_constraints.cpp
  ${CMAKE_CURRENT_LIST_DIR}/validity_repair.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hill_climbing.cpp
  # realisability of a labelling (some order of its planes embeds every face), used by the
  # clean-ups and by the positioning
  ${CMAKE_CURRENT_LIST_DIR}/detail/polycube_charts.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycube_edge_orientation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/boundary_straightening.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycut_labeling.cpp)
