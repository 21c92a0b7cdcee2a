polyskel_add_module(skeleton
  SOURCES skeleton_graph.cpp skeleton_io.cpp image_tools.cpp shape_parts.cpp voxel_topology.cpp
          naive_skeleton.cpp perceptual_skeleton.cpp surface_noise.cpp
          contour_symmetry.cpp symmetry_matching.cpp solid_probe.cpp mesh_genus.cpp accurate_slices.cpp accurate_skeleton.cpp
  DEPS polyskel::core polyskel::geometry polyskel::render
  PRIVATE_DEPS TBB::tbb fmt::fmt opencv_core opencv_imgproc)
target_include_directories(polyskel_skeleton SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
