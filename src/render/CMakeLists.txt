polyskel_add_module(render
  SOURCES camera.cpp rasterizer.cpp point_splatting.cpp
  DEPS polyskel::core
  PRIVATE_DEPS TBB::tbb fmt::fmt opencv_core opencv_imgproc)
target_include_directories(polyskel_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
