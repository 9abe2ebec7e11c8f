# 2D front end: images, PNG frames and plots (OpenCV). The dimension is fixed here.
add_library(aquaform_sim2d STATIC
  coverage_contour.cpp
  frame_image.cpp
  picture_strip.cpp
  plot.cpp
  sketch_canvas.cpp
  contour_keyframes.cpp
  target_image.cpp
)
target_include_directories(aquaform_sim2d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(aquaform_sim2d SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(aquaform_sim2d PUBLIC aquaform_core ${OpenCV_LIBS} PRIVATE aq_warnings)
