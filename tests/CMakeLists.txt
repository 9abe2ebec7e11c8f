# One doctest executable; the main lives in its own translation unit (STACK.md: compile time).
add_executable(aquaform_tests
  test_main.cpp
  test_grid.cpp
  test_shapes.cpp
  test_interpolate.cpp
  test_level_set.cpp
  test_particle_level_set.cpp
  test_projection.cpp
  test_still_water.cpp
  test_poisson_convergence.cpp
  test_multigrid.cpp
  test_step_kernels.cpp
  test_frame_image.cpp
  test_marching_cubes.cpp
  test_simplex_mesh.cpp
  test_scene.cpp
  test_cli.cpp
  test_dam_break.cpp
  test_drop_in_pool.cpp
  test_viscosity.cpp
  test_two_phase.cpp
  test_surface_tension.cpp
  test_rising_bubble.cpp
  test_target_image.cpp
  test_target_image_io.cpp
  test_compare.cpp
  test_demo_pictures.cpp
  test_control.cpp
  test_targets_2d.cpp
  test_sketch_canvas.cpp
  test_gui_model.cpp
  test_warm_start.cpp
  test_run_outputs.cpp
  test_shape_report.cpp
  test_mesh_query.cpp
  test_mesh_io.cpp
  test_targets_3d.cpp
  test_vdb_io.cpp
  test_gui_view3d.cpp
  test_morph.cpp
  test_mesh_control.cpp
)
target_link_libraries(aquaform_tests PRIVATE aquaform_app aquaform_sim3d aquaform_gui_model doctest::doctest OpenVDB::openvdb aq_warnings)
# AQ_SOURCE_DIR comes with aquaform_app.
target_compile_definitions(aquaform_tests PRIVATE AQ_EXE="$<TARGET_FILE:aquaform>")
add_dependencies(aquaform_tests aquaform)

include(doctest)
doctest_discover_tests(aquaform_tests)

# The GUI smoke test under Xvfb (issue #5): screenshots of the default scene, checked by a small
# OpenCV program.
if(AQ_BUILD_GUI)
  add_executable(gui_screenshot_check gui_screenshot_check.cpp)
  target_link_libraries(gui_screenshot_check PRIVATE ${OpenCV_LIBS} aq_warnings)
  target_include_directories(gui_screenshot_check SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  add_test(NAME gui_screenshot
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gui_smoke.sh $<TARGET_FILE:aquaform>
                   $<TARGET_FILE:gui_screenshot_check> ${CMAKE_CURRENT_BINARY_DIR}/gui_smoke)
  set_tests_properties(gui_screenshot PROPERTIES LABELS gui)
endif()
