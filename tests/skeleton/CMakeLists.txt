polyskel_add_test(skeleton SOURCES naive_skeleton_test.cpp skeleton_io_test.cpp image_tools_test.cpp DEPS polyskel::skeleton)
