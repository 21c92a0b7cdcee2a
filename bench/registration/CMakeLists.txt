# bench_registration: pose registration (thesis Appendix A) vs a point-to-point ICP, on generated
# articulated pairs with a known answer, on real pose sequences, and speed on subdivided poses.
# Uses the generated shapes of the test suite, so it needs POLYSKEL_BUILD_TESTS.
if(TARGET polyskel_test_support)
  add_executable(polyskel_bench_registration bench_registration.cpp
                 ${PROJECT_SOURCE_DIR}/tests/registration/articulated_pose.cpp)
  target_include_directories(polyskel_bench_registration PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(polyskel_bench_registration PRIVATE polyskel::registration polyskel::io
                        polyskel::geometry polyskel_test_support fmt::fmt TBB::tbb)
  polyskel_set_warnings(polyskel_bench_registration)
endif()
