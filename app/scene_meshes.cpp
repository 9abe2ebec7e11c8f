// Mesh items of a scene's source and target (see scene_meshes.h).
#include "scene_meshes.h"

#include "json_reader.h"
#include "mesh_io.h"

#include <filesystem>

namespace aq::app {

namespace {

const std::vector<std::pair<std::string, MeshItem::Fit>> k_mesh_fits = {{"contain", MeshItem::Fit::Contain},
                                                                        {"none", MeshItem::Fit::None}};

template <int D> SimplexMesh<D> read_mesh_file(const std::string& path) {
    if constexpr (D == 2) return sim3d::load_polylines(path);
    else return sim3d::load_mesh(path);
}

std::string count(Index n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }

}  // namespace

MeshItem parse_mesh_item(const std::string& origin, const std::string& base_dir, const Json& item,
                         const std::string& path, bool& subtract) {
    const ObjectReader r(origin, item, path, {"mesh", "fit", "margin", "subtract"});
    MeshItem m;
    subtract = r.boolean("subtract", false);
    const std::string file = r.string("mesh", "");
    r.require(!file.empty(), "mesh", "expected the path of an .obj, .gltf or .glb file");
    namespace fs = std::filesystem;
    const fs::path full = fs::path(file).is_absolute() ? fs::path(file) : fs::path(base_dir) / file;
    std::error_code ec;
    r.require(fs::is_regular_file(full, ec), "mesh",
              "file '" + full.string() + "' not found (relative paths are relative to the scene file)");
    m.path = fs::absolute(full, ec).lexically_normal().string();
    m.fit = enum_of(r.choice("fit", "contain", words_of(k_mesh_fits)), k_mesh_fits);
    m.margin = r.number("margin", m.margin);
    r.require(m.margin >= 0 && m.margin < 0.5, "margin", "expected a fraction of the domain in [0, 0.5)");
    return m;
}

Json mesh_item_json(const MeshItem& m) {
    Json item;
    item["mesh"] = m.path;
    item["fit"] = word_of(m.fit, k_mesh_fits);
    item["margin"] = m.margin;
    return item;
}

template <int D> std::vector<std::string> mesh_warnings(const std::string& name, const MeshCheck& c) {
    // In 2D the "edges" where faces meet are the polylines' vertices (simplex_mesh.h).
    const char* edge = D == 2 ? "vertex" : "edge";
    const char* edges = D == 2 ? "vertices" : "edges";
    std::vector<std::string> out;
    if (c.boundary_edges > 0)
        out.push_back(name + ": the mesh is open: " + count(c.boundary_edges, "boundary ", "boundary ") +
                      (c.boundary_edges == 1 ? edge : edges) + " (" + (D == 2 ? "polylines that do not close" : "holes") +
                      "); its inside is taken where the generalized winding number exceeds 1/2, which closes holes "
                      "small against the shape");
    if (c.nonmanifold_edges > 0)
        out.push_back(name + ": " + count(c.nonmanifold_edges, "non-manifold ", "non-manifold ") +
                      (c.nonmanifold_edges == 1 ? edge : edges) + " (in more than two faces); the winding number still "
                      "gives an inside, but check the mesh");
    if (c.misoriented_edges > 0)
        out.push_back(name + ": " + count(c.misoriented_edges, "", "") + (c.misoriented_edges == 1 ? edge : edges) +
                      " between faces of opposite orientation; where the faces disagree the inside may be wrong: "
                      "orient them consistently");
    if (c.degenerate_faces > 0)
        out.push_back(name + ": " + count(c.degenerate_faces, "degenerate face", "degenerate faces") +
                      " (zero " + (D == 2 ? "length" : "area") + " or a repeated vertex), ignored");
    return out;
}

template <int D>
SimplexMesh<D> load_item_mesh(const SceneConfig& scene, const MeshItem& item, const std::string& key,
                              std::vector<std::string>& warnings) {
    SimplexMesh<D> mesh;
    try {
        mesh = read_mesh_file<D>(item.path);
    } catch (const sim3d::MeshFileError& e) {
        throw InputError(scene.file + ": key '" + key + "': " + e.what());
    }
    for (const std::string& w : mesh_warnings<D>(item.path, check(mesh))) warnings.push_back(w);
    if (item.fit == MeshItem::Fit::None) return mesh;
    Vec<D> lo = mesh.vertices.front(), hi = lo;
    for (const auto& f : mesh.faces)
        for (int v : f) {
            lo = lo.cwiseMin(mesh.vertices[size_t(v)]);
            hi = hi.cwiseMax(mesh.vertices[size_t(v)]);
        }
    Real scale = std::numeric_limits<Real>::infinity();
    Vec<D> size;
    for (int a = 0; a < D; ++a) {
        size[a] = scene.size[size_t(a)];
        const Real extent = hi[a] - lo[a];
        if (extent > 0) scale = std::min(scale, size[a] * (1 - 2 * item.margin) / extent);
    }
    if (!(scale < std::numeric_limits<Real>::infinity()))
        throw InputError(scene.file + ": key '" + key + "': '" + item.path + "' has no extent (all its vertices coincide)");
    const Vec<D> from = 0.5 * (lo + hi), to = 0.5 * size;
    for (auto& x : mesh.vertices) x = to + scale * (x - from);
    return mesh;
}

template std::vector<std::string> mesh_warnings<2>(const std::string&, const MeshCheck&);
template std::vector<std::string> mesh_warnings<3>(const std::string&, const MeshCheck&);
template SimplexMesh<2> load_item_mesh<2>(const SceneConfig&, const MeshItem&, const std::string&, std::vector<std::string>&);
template SimplexMesh<3> load_item_mesh<3>(const SceneConfig&, const MeshItem&, const std::string&, std::vector<std::string>&);

}  // namespace aq::app
