// Meshes from files: Wavefront OBJ (tinyobjloader) and glTF / GLB (tinygltf), as SimplexMesh<D>.
#pragma once
#include "simplex_mesh.h"

#include <stdexcept>
#include <string>

namespace aq::sim3d {

// A file that cannot be read as a mesh. what() is one line that starts with the path and says
// what is wrong (an empty file, a coordinate that is not finite, an index out of range, a
// buffer outside the file's folder, no triangles, ...).
struct MeshFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A 3D triangle mesh: .obj (polygons split into fans; a missing .mtl is no error; vt and vn are
// ignored), .gltf or .glb (every triangle primitive of every mesh in the default scene, node
// transforms applied, indexed or not; external buffers only in the file's own folder, images
// never read). Vertices are shared where the file shares them.
SimplexMesh<3> load_mesh(const std::string& path);

// Whether the file is a 2D mesh: an .obj with 'l' lines and no 'f' faces (a missing or unreadable
// file is not; load_mesh or load_polylines then says why).
bool holds_polylines(const std::string& path);

// A 2D mesh: the closed polylines of an OBJ file's `l` lines (x and y of each `v`; z ignored). A
// line whose last vertex is not its first is closed by a segment back to it.
SimplexMesh<2> load_polylines(const std::string& path);

}  // namespace aq::sim3d
