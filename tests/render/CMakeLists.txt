polyskel_add_test(render
  SOURCES rasterizer_test.cpp point_splatting_test.cpp png_io_test.cpp shading_test.cpp volume_surface_test.cpp
          gltf_export_test.cpp result_picture_test.cpp
  DEPS polyskel::render ZLIB::ZLIB TinyGLTF::TinyGLTF)
