polyskel_add_module(core
  SOURCES error.cpp log.cpp progress.cpp atomic_file.cpp parallel.cpp
  DEPS Eigen3::Eigen spdlog::spdlog fmt::fmt
  PRIVATE_DEPS TBB::tbb)
