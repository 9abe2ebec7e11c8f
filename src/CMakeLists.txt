# The solver core: std + Eigen (+ OpenMP) only. Linking nothing else keeps the layer rule honest.
add_library(aquaform_core STATIC
  atomic_file.cpp
  big_array.cpp
  grid.cpp
  shapes.cpp
  interpolate.cpp
  sample_simd.cpp
  level_set.cpp
  overlap.cpp
  advect.cpp
  extrapolate.cpp
  poisson.cpp
  poisson_null_space.cpp
  pcg.cpp
  multigrid.cpp
  kinematic.cpp
  particle_level_set.cpp
  viscosity.cpp
  air_pockets.cpp
  control.cpp
  volume_match.cpp
  liquid_solver.cpp
  simplex_mesh.cpp
  mesh_query.cpp
  mesh_sdf.cpp
  morph.cpp
  mesh_control.cpp
  multigrid_levels.cpp
  multigrid_smooth.cpp
  smooth_kernels.cpp
  warm_start.cpp
  shape_report.cpp
)
target_include_directories(aquaform_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The SIMD samplers must give the scalar samplers' bits (src/sample_simd.h). GCC contracts a
# multiply and an add into one FMA whenever the target has it (-march=native, -mfma), in the
# intrinsics too, and differently in the two paths; keep every product and sum rounded apart.
set_source_files_properties(interpolate.cpp sample_simd.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(aquaform_core PUBLIC Eigen3::Eigen PRIVATE aq_warnings)
if(AQ_OPENMP)
  target_link_libraries(aquaform_core PUBLIC OpenMP::OpenMP_CXX)
endif()
