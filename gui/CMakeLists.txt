# The GUI (issue #5). aquaform_gui_model: what the window shows and edits, without GL or ImGui
# (the simulation thread, the view picture, the edited scene), so that tests run it headless.
# aquaform_gui: the GLFW + Dear ImGui window, a library the `aquaform` executable links.
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
add_library(aquaform_gui_model STATIC
  gui_state.cpp
  sim_worker.cpp
  view_image.cpp
  view3d.cpp
  camera3d.cpp
)
target_include_directories(aquaform_gui_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aquaform_gui_model PUBLIC aquaform_app aquaform_sim2d aquaform_sim3d glm::glm Threads::Threads PRIVATE aq_warnings)

if(NOT AQ_BUILD_GUI)
  add_library(aquaform_gui INTERFACE)  # the executable then says the GUI was not built
  return()
endif()

find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's libimgui.a already holds the GLFW and OpenGL3 backends (STACK.md); their headers are in
# /usr/include/imgui/backends.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

add_library(aquaform_gui STATIC
  gui_app.cpp
  viewport.cpp
  widgets.cpp
  panels.cpp
  panel_scene.cpp
  panel_control.cpp
  panel_sketch.cpp
  panel_output.cpp
  viewport3d.cpp
  panel_morph.cpp
)
target_include_directories(aquaform_gui SYSTEM PRIVATE ${IMGUI_INCLUDEDIR} ${IMGUI_INCLUDEDIR}/backends)
target_compile_definitions(aquaform_gui PUBLIC AQ_HAVE_GUI=1)
target_link_libraries(aquaform_gui PUBLIC aquaform_gui_model PRIVATE PkgConfig::IMGUI glfw OpenGL::GL aq_warnings)
