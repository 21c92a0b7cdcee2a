polyskel_add_test(registration
  SOURCES articulated_pose.cpp gaussian_curvature_test.cpp rigid_fit_test.cpp pose_registration_test.cpp
          icp_test.cpp
  DEPS polyskel::registration polyskel::geometry)

# CLI tests: a fixture writes generated poses, then the polyskel program runs on them.
add_executable(polyskel_registration_cli_data write_cli_poses.cpp articulated_pose.cpp)
target_include_directories(polyskel_registration_cli_data PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(polyskel_registration_cli_data PRIVATE polyskel_test_support polyskel::io)
set(data ${CMAKE_CURRENT_BINARY_DIR}/cli_data)
set(out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
add_test(NAME registration_cli_data COMMAND polyskel_registration_cli_data ${data})
set_tests_properties(registration_cli_data PROPERTIES FIXTURES_SETUP registration_cli LABELS cli)

polyskel_add_cli_test(NAME register_json PASS_REGEX "\"matrix\"" ARGS register ${data}/source.obj ${data}/target.obj --json)
polyskel_add_cli_test(NAME register_text PASS_REGEX "RMS on ROI" ARGS register ${data}/source.obj ${data}/target.obj)
polyskel_add_cli_test(NAME register_trimmed PASS_REGEX "\"trimming_rounds\": [1-9]" ARGS register ${data}/source.obj
                      ${data}/target.obj --fit trimmed --json)
polyskel_add_cli_failure_test(NAME register_trimmed_with_consensus OUT_DIR ${out}/fail5 EXPECT "Trimmed"
  ARGS register ${data}/source.obj ${data}/target.obj --fit trimmed --roi-choice consensus -o ${out}/fail5/a.obj)
polyskel_add_cli_test(NAME register_outputs ARGS register ${data}/source.obj ${data}/target.obj
                      -o ${out}/aligned.obj --roi-out ${out}/roi.txt --roi-choice consensus)
polyskel_add_cli_test(NAME register_outputs_readable PASS_REGEX "vertices" ARGS info ${out}/aligned.obj)
polyskel_add_cli_test(NAME register_sequence PASS_REGEX "\"poses\"" ARGS register --sequence ${data}/source.obj
                      ${data}/target.obj ${data}/target2.obj -o ${out}/sequence --json)
polyskel_add_cli_failure_test(NAME register_connectivity_differs OUT_DIR ${out}/fail1 EXPECT "face 17 is"
  ARGS register ${data}/source.obj ${data}/other.obj -o ${out}/fail1/aligned.obj --roi-out ${out}/fail1/roi.txt)
polyskel_add_cli_failure_test(NAME register_degenerate_roi OUT_DIR ${out}/fail2 EXPECT "degenerate ROI"
  ARGS register ${data}/line.obj ${data}/line2.obj -o ${out}/fail2/aligned.obj)
polyskel_add_cli_failure_test(NAME register_sequence_connectivity OUT_DIR ${out}/fail3 EXPECT "connectivity"
  ARGS register --sequence ${data}/source.obj ${data}/target.obj ${data}/smaller.obj -o ${out}/fail3)
polyskel_add_cli_failure_test(NAME register_three_files OUT_DIR ${out}/fail4 EXPECT "SOURCE and TARGET"
  ARGS register ${data}/source.obj ${data}/target.obj ${data}/target2.obj -o ${out}/fail4/a.obj)
set_tests_properties(cli_register_json cli_register_text cli_register_trimmed cli_register_trimmed_with_consensus
                     cli_register_outputs cli_register_sequence
                     cli_register_connectivity_differs cli_register_degenerate_roi cli_register_sequence_connectivity
                     cli_register_three_files PROPERTIES FIXTURES_REQUIRED registration_cli)
set_tests_properties(cli_register_outputs PROPERTIES FIXTURES_SETUP registration_cli_out)
set_tests_properties(cli_register_outputs_readable PROPERTIES FIXTURES_REQUIRED "registration_cli;registration_cli_out")
