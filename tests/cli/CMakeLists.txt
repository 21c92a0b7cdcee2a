# End-to-end tests of the polyskel program. Modules add their own CLI tests next to their unit
# tests with polyskel_add_cli_test / polyskel_add_cli_failure_test (defined here).
set(POLYSKEL_EXPECT_FAILURE ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh CACHE INTERNAL "")

add_test(NAME cli_help COMMAND polyskel_cli --help)
add_test(NAME cli_version COMMAND polyskel_cli --version)
add_test(NAME cli_unknown_subcommand COMMAND polyskel_cli frobnicate)
set_tests_properties(cli_unknown_subcommand PROPERTIES WILL_FAIL TRUE)
set_tests_properties(cli_help cli_version cli_unknown_subcommand PROPERTIES LABELS cli)
include(${CMAKE_CURRENT_SOURCE_DIR}/polycube_cli.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/render_cli.cmake)
