polyskel_add_module(render
  SOURCES camera.cpp rasterizer.cpp point_splatting.cpp
          png_io.cpp text_overlay.cpp shading.cpp volume_surface.cpp result_picture.cpp gltf_export.cpp
  DEPS polyskel::core polyskel::geometry
  PRIVATE_DEPS TBB::tbb fmt::fmt opencv_core opencv_imgproc ZLIB::ZLIB TinyGLTF::TinyGLTF)
target_include_directories(polyskel_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
