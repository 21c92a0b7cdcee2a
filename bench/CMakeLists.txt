# Benchmarks (Google Benchmark executables and scripts), one folder per module; not part of ctest.
foreach(module core io polycut skeleton registration render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
