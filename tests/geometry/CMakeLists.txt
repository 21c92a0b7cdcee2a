polyskel_add_test(geometry SOURCES mesh_adjacency_test.cpp topology_report_test.cpp subdivision_test.cpp DEPS polyskel::geometry)
