polyskel_add_test(render SOURCES rasterizer_test.cpp point_splatting_test.cpp DEPS polyskel::render)
