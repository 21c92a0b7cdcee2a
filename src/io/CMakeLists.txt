polyskel_add_module(io
  SOURCES io_util.cpp read_mesh.cpp read_obj.cpp read_off.cpp read_ply.cpp read_stl.cpp read_xyz.cpp
          write_mesh.cpp labels_io.cpp volume_io.cpp
  DEPS polyskel::core
  PRIVATE_DEPS fmt::fmt)
