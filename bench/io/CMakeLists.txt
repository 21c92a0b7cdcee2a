# bench_io: read/write times of the mesh readers and writers, on a generated 100K-face torus
# and on the large shared models when ../shared/data is present (or on files given as args).
add_executable(polyskel_bench_io bench_io.cpp)
target_link_libraries(polyskel_bench_io PRIVATE polyskel::io fmt::fmt)
target_compile_definitions(polyskel_bench_io PRIVATE POLYSKEL_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
polyskel_set_warnings(polyskel_bench_io)
