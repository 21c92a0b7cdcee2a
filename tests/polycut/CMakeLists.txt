# Labelling tests in labeling_tests.cmake, volumetric tests in volume_tests.cmake.
set(POLYCUT_LABELING_TESTS)
set(POLYCUT_VOLUME_TESTS)
include(${CMAKE_CURRENT_SOURCE_DIR}/labeling_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/volume_tests.cmake OPTIONAL)
if(POLYCUT_LABELING_TESTS OR POLYCUT_VOLUME_TESTS)
  polyskel_add_test(polycut SOURCES ${POLYCUT_LABELING_TESTS} ${POLYCUT_VOLUME_TESTS}
                    DEPS polyskel::polycut polyskel::io)
endif()
