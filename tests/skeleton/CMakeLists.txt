polyskel_add_test(skeleton SOURCES naive_skeleton_test.cpp skeleton_io_test.cpp image_tools_test.cpp
                  contour_symmetry_test.cpp accurate_skeleton_test.cpp DEPS polyskel::skeleton)
polyskel_add_cli_failure_test(NAME skeleton_bad_output_extension OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/cli_skel_ext
  EXPECT "unknown extension"
  ARGS skeleton ${PROJECT_SOURCE_DIR}/tests/skeleton/CMakeLists.txt -o ${CMAKE_CURRENT_BINARY_DIR}/cli_skel_ext/out.txt)
polyskel_add_cli_failure_test(NAME skeleton_unreadable_input OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/cli_skel_bad
  EXPECT "CMakeLists.txt"
  ARGS skeleton ${PROJECT_SOURCE_DIR}/tests/skeleton/CMakeLists.txt -o ${CMAKE_CURRENT_BINARY_DIR}/cli_skel_bad/out.skel)
