# The labelling stages (graph cut, validity, turning points, hill climbing) are listed here;
# the volumetric stages (tets, deformation, positioning, map, hex) in volume_sources.cmake.
set(POLYCUT_LABELING_SOURCES)
set(POLYCUT_VOLUME_SOURCES)
include(${CMAKE_CURRENT_SOURCE_DIR}/labeling_sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/volume_sources.cmake OPTIONAL)
if(POLYCUT_LABELING_SOURCES OR POLYCUT_VOLUME_SOURCES)
  polyskel_add_module(polycut
    SOURCES ${POLYCUT_LABELING_SOURCES} ${POLYCUT_VOLUME_SOURCES}
    DEPS polyskel::core polyskel::geometry polyskel::io
    PRIVATE_DEPS TBB::tbb polyskel_maxflow polyskel_tetgen polyskel_cholmod)
else()
  add_library(polyskel_polycut INTERFACE)
  add_library(polyskel::polycut ALIAS polyskel_polycut)
  target_link_libraries(polyskel_polycut INTERFACE polyskel::core)
endif()
