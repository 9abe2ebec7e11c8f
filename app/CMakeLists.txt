# The `aquaform` executable: CLI (CLI11), scene files (nlohmann-json), runs and outputs.
add_library(aquaform_app STATIC
  json_reader.cpp
  scene.cpp
  scene_pictures.cpp
  scene_fields.cpp
  session.cpp
  output.cpp
  sdf_command.cpp
  compare_command.cpp
  bench_command.cpp
  metrics_reader.cpp
  demo_pictures.cpp
  grid_limits.cpp
  scene_meshes.cpp
  mesh_check_command.cpp
  bench_mesh.cpp
  morph_command.cpp
)
target_include_directories(aquaform_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(aquaform_app PUBLIC AQ_VERSION="${PROJECT_VERSION}" AQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(aquaform_app PUBLIC aquaform_core aquaform_sim2d aquaform_sim3d nlohmann_json::nlohmann_json
                      PRIVATE aq_warnings)

# CLI11 stays in main.cpp alone: its header is slow to compile (STACK.md).
add_executable(aquaform main.cpp)
target_link_libraries(aquaform PRIVATE aquaform_app aquaform_gui CLI11::CLI11 aq_warnings)
