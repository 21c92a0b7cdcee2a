# The browser viewer served by `polyskel view`: the page and the three.js modules it imports,
# installed from npm (locked versions, viewer/package-lock.json) by scripts/build_viewer.sh
# into the build tree. Nothing is fetched when the page runs. Without npm the target is
# skipped and `polyskel view` says the page is missing.
set(POLYSKEL_VIEWER_DIR ${CMAKE_BINARY_DIR}/share/polyskel/viewer CACHE INTERNAL "built viewer page")
set(POLYSKEL_VIEWER_NPM_DIR ${CMAKE_BINARY_DIR}/viewer-npm CACHE INTERNAL "npm install folder of the viewer")
find_program(NPM_EXECUTABLE npm)
if(NPM_EXECUTABLE)
  set(stamp ${POLYSKEL_VIEWER_DIR}/vendor/three/build/three.module.js)
  add_custom_command(
    OUTPUT ${stamp}
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/build_viewer.sh ${POLYSKEL_VIEWER_NPM_DIR} ${POLYSKEL_VIEWER_DIR}
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS package.json package-lock.json index.html viewer.js viewer.css ${PROJECT_SOURCE_DIR}/scripts/build_viewer.sh
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "viewer: three.js from npm and the page")
  add_custom_target(polyskel_viewer ALL DEPENDS ${stamp})
else()
  message(STATUS "npm not found: the viewer page of `polyskel view` is not built")
endif()
