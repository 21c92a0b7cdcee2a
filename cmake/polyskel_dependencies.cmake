# All dependencies come from Debian packages (scripts/install_deps.sh); nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
# OpenCV core + imgproc from libopencv-imgproc-dev. Its CMake package file ships only with the
# full libopencv-dev (GUI stacks included), so look the two libraries up directly.
find_path(OpenCV_INCLUDE_DIRS opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(component core imgproc)
  find_library(OPENCV_${component}_LIBRARY opencv_${component} REQUIRED)
  add_library(opencv_${component} INTERFACE)
  target_include_directories(opencv_${component} SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(opencv_${component} INTERFACE ${OPENCV_${component}_LIBRARY})
endforeach()
find_package(Threads REQUIRED)
# Pictures (PNG through zlib) and glTF export (Debian libtinygltf-dev ships a shared library).
find_package(ZLIB REQUIRED)
find_package(TinyGLTF REQUIRED)

# Debian's libmaxflow-dev ships a pkg-config file, no CMake package.
find_path(MAXFLOW_INCLUDE_DIR maxflow.h PATH_SUFFIXES maxflow-3.0 REQUIRED)
find_library(MAXFLOW_LIBRARY maxflow REQUIRED)
add_library(polyskel_maxflow INTERFACE)
target_include_directories(polyskel_maxflow SYSTEM INTERFACE ${MAXFLOW_INCLUDE_DIR})
target_link_libraries(polyskel_maxflow INTERFACE ${MAXFLOW_LIBRARY})

# Debian's libtet1.5-dev: tetgen.h + libtet.so, compiled with TETLIBRARY.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)
add_library(polyskel_tetgen INTERFACE)
target_include_directories(polyskel_tetgen SYSTEM INTERFACE ${TETGEN_INCLUDE_DIR})
target_compile_definitions(polyskel_tetgen INTERFACE TETLIBRARY)
target_link_libraries(polyskel_tetgen INTERFACE ${TETGEN_LIBRARY})

# Debian's libsuitesparse-dev: CHOLMOD (sparse Cholesky of the PolyCut deformation), no CMake package.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(polyskel_cholmod INTERFACE)
target_include_directories(polyskel_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(polyskel_cholmod INTERFACE ${CHOLMOD_LIBRARY})

if(POLYSKEL_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(POLYSKEL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  if(POLYSKEL_WITH_CGAL)
    find_package(CGAL QUIET)
  endif()
endif()
