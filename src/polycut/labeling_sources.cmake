set(POLYCUT_LABELING_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/alpha_expansion.cpp
  ${CMAKE_CURRENT_LIST_DIR}/chart_analysis.cpp
  ${CMAKE_CURRENT_LIST_DIR}/turning_points.cpp
  ${CMAKE_CURRENT_LIST_DIR}/graphcut_labeling.cpp)
