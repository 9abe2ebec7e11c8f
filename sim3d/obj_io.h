// Wavefront OBJ output of triangle meshes (the 3D frames of INTERFACE.md "Output folder").
#pragma once
#include "simplex_mesh.h"

#include <string>

namespace aq::sim3d {

// Writes "v x y z" lines, then "f i j k" lines (1-based, shared vertices). Written to a temporary
// file in the same folder and renamed, so a reader never sees half a file; throws
// std::runtime_error naming the path when the file cannot be written.
void write_obj(const std::string& path, const SimplexMesh<3>& mesh);
// 2D polylines: "v x y 0" lines, then one "l i j" line a segment (load_polylines reads them back).
void write_obj(const std::string& path, const SimplexMesh<2>& mesh);

}  // namespace aq::sim3d
