# Volumetric stages of PolyCut (tets, deformation, positioning, map, hex), owned by the volume work.
set(POLYCUT_VOLUME_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/tet_meshing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycube_deformation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycube_positioning.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/polycube_charts.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/deformation_engine.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/self_intersection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/tet_untangling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/foldover_free_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/surface_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/map_distortion.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycube_quantization.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hex_meshing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hex_smoothing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hex_quality.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/triangle_bvh.cpp
  ${CMAKE_CURRENT_LIST_DIR}/polycube_volume.cpp)
