// `aquaform mesh-check` (see mesh_check_command.h).
#include "mesh_check_command.h"

#include "mesh_io.h"
#include "scene.h"
#include "scene_meshes.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <ostream>

namespace aq::app {

namespace {

template <int D> int report(const std::string& path, const SimplexMesh<D>& mesh, bool json, std::ostream& out) {
    const MeshCheck c = check(mesh);
    const Real volume = mesh.signed_volume();
    if (json) {
        nlohmann::ordered_json j;
        j["vertices"] = mesh.n_vertices();
        j["faces"] = mesh.n_faces();
        j["boundary_edges"] = c.boundary_edges;
        j["nonmanifold_edges"] = c.nonmanifold_edges;
        j["misoriented_edges"] = c.misoriented_edges;
        j["degenerate_faces"] = c.degenerate_faces;
        j["volume"] = volume;
        j["closed"] = c.closed;
        j["dim"] = D;
        out << j.dump() << "\n";
        return 0;
    }
    char line[400];
    const char* what = D == 2 ? "segments" : "triangles";
    if (c.closed && c.misoriented_edges == 0) {
        std::snprintf(line, sizeof line, "%s: %lld vertices, %lld %s; closed and consistently oriented; %s %.6g%s",
                      path.c_str(), (long long)mesh.n_vertices(), (long long)mesh.n_faces(), what,
                      D == 2 ? "area" : "volume", volume, volume < 0 ? " (negative: the faces point inwards)" : "");
    } else {
        std::snprintf(line, sizeof line,
                      "%s: %lld vertices, %lld %s; %s; %s %.6g (as the faces are; it depends on the origin while "
                      "the mesh is open)",
                      path.c_str(), (long long)mesh.n_vertices(), (long long)mesh.n_faces(), what,
                      c.closed ? "closed, but not consistently oriented" : "not closed", D == 2 ? "area" : "volume",
                      volume);
    }
    out << line << "\n";
    for (const std::string& w : mesh_warnings<D>(path, c)) out << w << "\n";
    return 0;
}

}  // namespace

int run_mesh_check(const std::string& path, bool json, std::ostream& out) {
    try {
        if (sim3d::holds_polylines(path)) return report<2>(path, sim3d::load_polylines(path), json, out);
        return report<3>(path, sim3d::load_mesh(path), json, out);
    } catch (const sim3d::MeshFileError& e) {
        throw InputError(e.what());
    }
}

}  // namespace aq::app
