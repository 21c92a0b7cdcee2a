polyskel_add_test(core SOURCES atomic_file_test.cpp union_find_test.cpp DEPS polyskel::core)
