# 3D front end: meshes, marching cubes and OBJ output. The dimension is fixed here.
add_library(aquaform_sim3d STATIC
  marching_cubes.cpp
  obj_io.cpp
  mesh_io.cpp
  mesh_picture.cpp
  vdb_io.cpp
)
target_include_directories(aquaform_sim3d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(aquaform_sim3d SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(aquaform_sim3d PUBLIC aquaform_core ${OpenCV_LIBS} PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF OpenVDB::openvdb aq_warnings)
