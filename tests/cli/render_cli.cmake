# End-to-end tests of `polyskel render` and `polyskel view` (issue 7).
set(RV_DIR ${CMAKE_CURRENT_BINARY_DIR}/render_outputs)
file(MAKE_DIRECTORY ${RV_DIR})
set(spot ${PROJECT_SOURCE_DIR}/data/spot.obj)
# A 2 x 1 x 1 hex mesh (MEDIT), one hex sheared, and a two-node skeleton.
file(WRITE ${RV_DIR}/hexes.mesh "MeshVersionFormatted 2\nDimension 3\nVertices\n12\n0 0 0 0\n1 0 0 0\n2 0 0 0\n0 1 0 0\n1 1 0 0\n2 1 0 0\n0 0 1 0\n1 0 1 0\n2.6 0 1 0\n0 1 1 0\n1 1 1 0\n2.6 1 1 0\nHexahedra\n2\n1 2 5 4 7 8 11 10 0\n2 3 6 5 8 9 12 11 0\nEnd\n")
file(WRITE ${RV_DIR}/three_labels.txt "0\n1\n2\n")
file(WRITE ${RV_DIR}/line.skel "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n2\n0 0 0.2 0 0.1 1 1\n1 0 0.6 0 0.15 1 0\n")

polyskel_add_cli_test(NAME render_mesh ARGS render ${spot} -o ${RV_DIR}/spot.png --size 256 --json
                      PASS_REGEX "\"render_seconds\"")
polyskel_add_cli_test(NAME render_grid_and_glb ARGS render ${spot} -o ${RV_DIR}/spot_grid.png --grid --size 256
                      --glb ${RV_DIR}/spot.glb PASS_REGEX "wrote .*spot_grid.png and .*spot.glb")
polyskel_add_cli_test(NAME render_hexes ARGS render ${RV_DIR}/hexes.mesh -o ${RV_DIR}/hexes.png --size 256 --view iso
                      PASS_REGEX "wrote")
polyskel_add_cli_test(NAME render_skeleton_glb ARGS render ${spot} --skeleton ${RV_DIR}/line.skel -o ${RV_DIR}/skel.glb
                      PASS_REGEX "wrote .*skel.glb")
polyskel_add_cli_test(NAME render_poses ARGS render ${spot} ${spot} -o ${RV_DIR}/poses.png --size 128 PASS_REGEX "wrote")
polyskel_add_cli_failure_test(NAME render_refuses_bad_extension OUT_DIR ${RV_DIR}/bad_ext EXPECT ".png or .glb"
                              ARGS render ${spot} -o ${RV_DIR}/bad_ext/out.jpg)
polyskel_add_cli_failure_test(NAME render_refuses_wrong_label_count OUT_DIR ${RV_DIR}/bad_labels EXPECT "label"
                              ARGS render ${spot} --labels ${RV_DIR}/three_labels.txt -o ${RV_DIR}/bad_labels/out.png)
# The server starts, prints its address and stops by itself.
polyskel_add_cli_test(NAME view_prints_address ARGS view ${RV_DIR} --max-seconds 1
                      PASS_REGEX "serving on http://127\\.0\\.0\\.1:[0-9]+/")
if(TARGET polyskel_viewer)
  set_tests_properties(cli_view_prints_address PROPERTIES DEPENDS cli_render_mesh)
else()
  set_tests_properties(cli_view_prints_address PROPERTIES DISABLED TRUE)
endif()

# Failures: one line on stderr, non-zero exit, nothing served.
file(MAKE_DIRECTORY ${RV_DIR}/empty_folder)
polyskel_add_cli_failure_test(NAME view_missing_folder OUT_DIR ${RV_DIR}/view_fail1 EXPECT "no such folder"
                              ARGS view ${RV_DIR}/no_such_folder --max-seconds 1)
polyskel_add_cli_failure_test(NAME view_empty_folder OUT_DIR ${RV_DIR}/view_fail2 EXPECT "nothing to show"
                              ARGS view ${RV_DIR}/empty_folder --max-seconds 1)
polyskel_add_cli_failure_test(NAME view_file_not_folder OUT_DIR ${RV_DIR}/view_fail3 EXPECT "not a folder"
                              ARGS view ${spot} --max-seconds 1)

# The browser test: headless Chromium through playwright-core (skipped, exit 77, when absent).
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE AND TARGET polyskel_viewer)
  add_test(NAME cli_view_browser
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/view_e2e.mjs $<TARGET_FILE:polyskel_cli>
                   ${PROJECT_SOURCE_DIR}/data ${RV_DIR}/view_e2e ${POLYSKEL_VIEWER_NPM_DIR}/node_modules)
  set_tests_properties(cli_view_browser PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 180)
endif()
