add_executable(polyskel_bench_skeleton bench_skeleton.cpp)
target_include_directories(polyskel_bench_skeleton PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(polyskel_bench_skeleton PRIVATE POLYSKEL_BENCH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_link_libraries(polyskel_bench_skeleton PRIVATE polyskel::skeleton polyskel::io polyskel_test_support benchmark::benchmark)

add_executable(skeleton_make_variants make_variants.cpp)
target_link_libraries(skeleton_make_variants PRIVATE polyskel::io polyskel::geometry fmt::fmt)

# Accurate method vs CGAL's mean-curvature-flow skeleton on tubes with a known axis (issue 5).
add_executable(polyskel_bench_accurate bench_accurate.cpp)
target_include_directories(polyskel_bench_accurate PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(polyskel_bench_accurate PRIVATE polyskel::skeleton polyskel::io polyskel_test_support fmt::fmt)
if(CGAL_FOUND)
  target_compile_definitions(polyskel_bench_accurate PRIVATE POLYSKEL_HAVE_CGAL CGAL_EIGEN3_ENABLED)
  target_link_libraries(polyskel_bench_accurate PRIVATE CGAL::CGAL Eigen3::Eigen)
endif()
