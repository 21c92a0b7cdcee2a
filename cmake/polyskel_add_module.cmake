# polyskel_add_module(NAME SOURCES a.cpp ... DEPS target ... [PRIVATE_DEPS target ...])
# Builds static library polyskel_<NAME> (alias polyskel::<NAME>) with the public headers
# under include/ and warnings on our code only.
function(polyskel_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target polyskel_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(polyskel::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                       PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  polyskel_set_warnings(${target})
endfunction()

function(polyskel_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endfunction()

# polyskel_add_test(NAME SOURCES a_test.cpp ... DEPS target ...)
# One GoogleTest executable per module; each TEST is a CTest test labelled "unit".
function(polyskel_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target polyskel_${name}_tests)
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} polyskel_test_support GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    POLYSKEL_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    POLYSKEL_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  polyskel_set_warnings(${target})
  gtest_discover_tests(${target} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

# polyskel_add_cli_test(NAME name ARGS ... [PASS_REGEX regex])
# Runs the polyskel program; passes on exit 0 (and a matching output when PASS_REGEX is set).
function(polyskel_add_cli_test)
  cmake_parse_arguments(ARG "" "NAME;PASS_REGEX" "ARGS" ${ARGN})
  add_test(NAME cli_${ARG_NAME} COMMAND polyskel_cli ${ARG_ARGS})
  set_tests_properties(cli_${ARG_NAME} PROPERTIES LABELS cli)
  if(ARG_PASS_REGEX)
    set_tests_properties(cli_${ARG_NAME} PROPERTIES PASS_REGULAR_EXPRESSION "${ARG_PASS_REGEX}")
  endif()
endfunction()

# polyskel_add_cli_failure_test(NAME name OUT_DIR dir EXPECT substring ARGS ...)
# Passes when polyskel exits non-zero with one stderr line containing EXPECT, leaving OUT_DIR empty.
function(polyskel_add_cli_failure_test)
  cmake_parse_arguments(ARG "" "NAME;OUT_DIR;EXPECT" "ARGS" ${ARGN})
  add_test(NAME cli_${ARG_NAME}
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/expect_failure.sh ${ARG_OUT_DIR} ${ARG_EXPECT}
                   -- $<TARGET_FILE:polyskel_cli> ${ARG_ARGS})
  set_tests_properties(cli_${ARG_NAME} PROPERTIES LABELS cli)
endfunction()
