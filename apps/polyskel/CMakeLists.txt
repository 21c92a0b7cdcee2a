add_executable(polyskel_cli
  main.cpp command.cpp
  cmd_info.cpp cmd_check.cpp cmd_polycube.cpp cmd_skeleton.cpp cmd_register.cpp cmd_render.cpp
  cmd_view.cpp picture_inputs.cpp)
set_target_properties(polyskel_cli PROPERTIES OUTPUT_NAME polyskel)
target_link_libraries(polyskel_cli PRIVATE
  polyskel::core polyskel::geometry polyskel::io polyskel::polycut polyskel::skeleton
  polyskel::registration polyskel::render CLI11::CLI11 nlohmann_json::nlohmann_json)
polyskel_set_warnings(polyskel_cli)
target_compile_definitions(polyskel_cli PRIVATE POLYSKEL_VIEWER_DIR="${POLYSKEL_VIEWER_DIR}")
if(TARGET polyskel_viewer)
  add_dependencies(polyskel_cli polyskel_viewer)
endif()
