add_executable(polyskel_bench_skeleton bench_skeleton.cpp)
target_include_directories(polyskel_bench_skeleton PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(polyskel_bench_skeleton PRIVATE POLYSKEL_BENCH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_link_libraries(polyskel_bench_skeleton PRIVATE polyskel::skeleton polyskel::io polyskel_test_support benchmark::benchmark)

add_executable(skeleton_make_variants make_variants.cpp)
target_link_libraries(skeleton_make_variants PRIVATE polyskel::io polyskel::geometry fmt::fmt)
