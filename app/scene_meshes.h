// Mesh items of a scene's source and target (SPEC §4; INTERFACE.md "Scene files"): OBJ, glTF or
// GLB files in 3D, OBJ polylines in 2D, placed in the domain and turned into signed distances.
#pragma once
#include "scene.h"
#include "simplex_mesh.h"

#include <string>
#include <vector>

namespace aq::app {

// `item` holds the key "mesh" at `path`; a relative file resolves against base_dir and is stored
// absolute. `subtract` receives the item's flag.
MeshItem parse_mesh_item(const std::string& origin, const std::string& base_dir, const Json& item,
                         const std::string& path, bool& subtract);
Json mesh_item_json(const MeshItem& m);

// Reads the item's file (sim3d/mesh_io.h; its errors become InputErrors naming `key` and the
// scene) and places it: "contain" scales it uniformly and centres it so that its box fits the
// domain less the margin on each side, "none" keeps the file's coordinates as metres. Appends
// what is odd about the mesh (mesh_warnings) to `warnings`.
template <int D>
SimplexMesh<D> load_item_mesh(const SceneConfig& scene, const MeshItem& item, const std::string& key,
                              std::vector<std::string>& warnings);

// A mesh file's topology said in plain words, one line each: its holes (boundary edges),
// non-manifold edges, faces of opposite orientation and degenerate faces; none for a clean
// closed mesh. `name` starts each line.
template <int D> std::vector<std::string> mesh_warnings(const std::string& name, const MeshCheck& check);

}  // namespace aq::app
