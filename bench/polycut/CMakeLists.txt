# polycut_hex_stages: the hex stages (quantisation, hex mesh, smoothing, metrics) re-run on a stored
# map; see hex_stages.cpp. hex_models.sh runs the whole pipeline.
add_executable(polycut_hex_stages hex_stages.cpp)
target_link_libraries(polycut_hex_stages PRIVATE polyskel::polycut polyskel::io fmt::fmt)
target_include_directories(polycut_hex_stages PRIVATE ${PROJECT_SOURCE_DIR}/src)
polyskel_set_warnings(polycut_hex_stages)
