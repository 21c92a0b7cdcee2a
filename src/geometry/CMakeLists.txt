polyskel_add_module(geometry
  SOURCES mesh_adjacency.cpp mesh_measures.cpp topology_report.cpp subdivision.cpp point_neighbours.cpp
  DEPS polyskel::core
  PRIVATE_DEPS TBB::tbb)
