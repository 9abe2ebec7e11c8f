// `aquaform mesh-check MESH [--json]` (INTERFACE.md "Commands"): what a mesh file holds and
// whether it is closed, in plain words.
#pragma once
#include <iosfwd>
#include <string>

namespace aq::app {

// Reads MESH (.obj, .gltf, .glb: a triangle mesh; an OBJ of 'l' lines only: 2D polylines) and
// prints one line of counts, then one line for each problem found (mesh_warnings), or with json
// {"vertices", "faces", "boundary_edges", "nonmanifold_edges", "misoriented_edges",
//  "degenerate_faces", "volume", "closed", "dim"}. The volume is the signed enclosed volume (area
// in 2D) in the file's units; for an open mesh it depends on the origin. Exit 0 when the file
// was read (an open mesh included); InputError when it cannot be read as a mesh.
int run_mesh_check(const std::string& path, bool json, std::ostream& out);

}  // namespace aq::app
