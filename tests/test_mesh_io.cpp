// Mesh files in (sim3d/mesh_io.h) and the commands and runs that read them: the reference meshes,
// glTF and GLB written here byte by byte, and every kind of broken file, each a clear exit 2.
#include "cli_helpers.h"
#include "mesh_io.h"
#include "scene.h"
#include "scene_fields.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstring>
#include <vector>

using namespace aq;
using namespace aq::test::cli;

namespace {

std::string mesh_path(const char* name) { return std::string(AQ_SOURCE_DIR) + "/meshes/" + name; }

// A unit tetrahedron's buffer: 4 float3 positions (48 bytes), then 12 uint16 indices (24 bytes),
// outward faces.
std::vector<unsigned char> tetra_buffer() {
    const float p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const uint16_t idx[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    std::vector<unsigned char> b(sizeof p + sizeof idx);
    std::memcpy(b.data(), p, sizeof p);
    std::memcpy(b.data() + sizeof p, idx, sizeof idx);
    return b;
}

// The glTF JSON of the tetrahedron, with the buffer at `uri` (nothing for a GLB's own chunk),
// the node's translation, the primitive's mode and the accessors' counts and offsets as given.
std::string tetra_gltf(const std::string& uri, int mode = 4, int position_count = 4, int index_offset = 0,
                       const char* translation = "[2, 0, 0]") {
    const std::string buffer = uri.empty() ? R"({"byteLength": 72})" : R"({"byteLength": 72, "uri": ")" + uri + R"("})";
    return std::string(R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0, "translation": )") + translation + R"(, "scale": [1, 2, 1]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": )" + std::to_string(mode) + R"(}]}],
  "buffers": [)" + buffer + R"(],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" + std::to_string(position_count) +
           R"(, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]},
                {"bufferView": 1, "byteOffset": )" + std::to_string(index_offset) +
           R"(, "componentType": 5123, "count": 12, "type": "SCALAR"}]})";
}

void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// A GLB: the 12-byte header, the JSON chunk padded with spaces, the BIN chunk padded with zeros.
std::vector<unsigned char> glb(std::string json, std::vector<unsigned char> bin) {
    while (json.size() % 4) json += ' ';
    while (bin.size() % 4) bin.push_back(0);
    std::vector<unsigned char> out;
    auto u32 = [&](uint32_t v) {
        for (int k = 0; k < 4; ++k) out.push_back(static_cast<unsigned char>(v >> (8 * k)));
    };
    u32(0x46546C67);  // "glTF"
    u32(2);
    u32(uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    u32(uint32_t(json.size()));
    u32(0x4E4F534A);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    u32(uint32_t(bin.size()));
    u32(0x004E4942);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
    return out;
}

}  // namespace

TEST_CASE("mesh_io: the reference meshes load as the provenance table says; a missing .mtl is no error") {
    const SimplexMesh<3> spot = sim3d::load_mesh(mesh_path("spot.obj"));  // references spot.mtl, which is absent
    CHECK(spot.n_vertices() == 2930);
    CHECK(spot.n_faces() == 5856);
    const MeshCheck cs = check(spot);
    CHECK(cs.closed);
    CHECK(cs.misoriented_edges == 0);
    CHECK(spot.signed_volume() == doctest::Approx(0.718).epsilon(1e-3));
    const SimplexMesh<3> bunny = sim3d::load_mesh(mesh_path("bunny_open.obj"));
    CHECK(bunny.n_vertices() == 2503);
    CHECK(bunny.n_faces() == 4968);
    CHECK(check(bunny).boundary_edges == 42);
    CHECK_FALSE(check(bunny).closed);
}

TEST_CASE("mesh_io: OBJ polygons become fans, 'l' lines 2D polylines; glTF and GLB with node transforms") {
    const test::TempDir tmp("mesh_io");
    write_text(tmp / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1 4/1/1\n");
    const SimplexMesh<3> quad = sim3d::load_mesh(tmp / "quad.obj");
    CHECK(quad.n_faces() == 2);
    CHECK(quad.face_area_normal(0).z() + quad.face_area_normal(1).z() == doctest::Approx(1.0));  // area 1, +z

    write_text(tmp / "square.obj", "v 0 0 5\nv 2 0 5\nv 2 1 5\nv 0 1 5\nl 1 2 3 4\n");  // closed by the loader
    const SimplexMesh<2> square = sim3d::load_polylines(tmp / "square.obj");
    CHECK(square.n_faces() == 4);
    CHECK(check(square).closed);
    CHECK(square.signed_volume() == doctest::Approx(2.0));

    // The tetrahedron, translated by (2, 0, 0) and stretched 2x along y: volume 1/6 * 2.
    write_bytes(tmp / "tetra.bin", tetra_buffer());
    write_text(tmp / "tetra.gltf", tetra_gltf("tetra.bin"));
    write_bytes(tmp / "tetra.glb", glb(tetra_gltf(""), tetra_buffer()));
    for (const char* name : {"tetra.gltf", "tetra.glb"}) {
        CAPTURE(name);
        const SimplexMesh<3> m = sim3d::load_mesh(tmp / name);
        CHECK(m.n_faces() == 4);
        CHECK(check(m).closed);
        CHECK(m.signed_volume() == doctest::Approx(2.0 / 6));
        CHECK(m.vertices[3] == Vec<3>(2, 0, 1));
        CHECK(m.vertices[2] == Vec<3>(2, 2, 0));
    }
    // Non-indexed: the same 12 corners as plain positions.
    const SimplexMesh<3> indexed = sim3d::load_mesh(tmp / "tetra.gltf");
    std::vector<unsigned char> flat(12 * 12);
    for (int k = 0; k < 12; ++k) {
        const Vec<3> x = sim3d::load_mesh(tmp / "tetra.gltf").vertices[size_t(indexed.faces[size_t(k / 3)][size_t(k % 3)])];
        const float f[3] = {float(x.x() - 2), float(x.y() / 2), float(x.z())};
        std::memcpy(flat.data() + 12 * k, f, 12);
    }
    write_bytes(tmp / "flat.bin", flat);
    write_text(tmp / "flat.gltf", R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "buffers": [{"byteLength": 144, "uri": "flat.bin"}], "bufferViews": [{"buffer": 0, "byteLength": 144}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 12, "type": "VEC3"}]})");
    const SimplexMesh<3> flat_mesh = sim3d::load_mesh(tmp / "flat.gltf");
    CHECK(flat_mesh.n_faces() == 4);
    CHECK(flat_mesh.signed_volume() == doctest::Approx(1.0 / 6));
}

TEST_CASE("mesh_io: broken mesh files exit 2 with one line naming the file and the problem, never a crash") {
    const test::TempDir tmp("mesh_bad");
    write_bytes(tmp / "tetra.bin", tetra_buffer());
    write_text(tmp / "empty.obj", "");
    write_text(tmp / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    write_text(tmp / "inf.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n");
    write_text(tmp / "index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    write_text(tmp / "points.obj", "v 0 0 0\nv 1 0 0\n");
    write_bytes(tmp / "picture.obj", std::vector<unsigned char>{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13});
    write_text(tmp / "lines.gltf", tetra_gltf("tetra.bin", 1));                     // mode LINES: no triangles
    write_text(tmp / "count.gltf", tetra_gltf("tetra.bin", 4, 400));                // 400 positions in 48 bytes
    write_text(tmp / "offset.gltf", tetra_gltf("tetra.bin", 4, 4, 20));             // indices past their view
    write_text(tmp / "outside.gltf", tetra_gltf("../outside.bin"));                 // leaves the folder
    write_text(tmp / "garbage.gltf", "{ this is not json");
    write_text(tmp / "mesh.ply", "ply\n");
    const struct {
        const char* file;
        const char* says;
    } cases[] = {
        {"empty.obj", "is empty"},
        {"nan.obj", "not a finite number"},
        {"inf.obj", "not a finite number"},
        {"index.obj", "vertex 7 but the file has 3 vertices"},
        {"points.obj", "no faces"},
        {"picture.obj", "no vertices and no faces"},
        {"lines.gltf", "holds no triangles"},
        {"count.gltf", "claims 400 elements"},
        {"offset.gltf", "claims 12 elements at offset 20"},
        {"outside.gltf", "outside the file's folder"},
        {"garbage.gltf", "not a readable glTF file"},
        {"mesh.ply", "unknown mesh format '.ply'"},
        {"missing.obj", "no such file"},
        {"folder.obj", "is a folder"},
    };
    std::filesystem::create_directory(tmp / "folder.obj");
    for (const auto& c : cases) {
        const std::string file = c.file;
        CAPTURE(file);
        const Result r = run_exe(tmp, "mesh-check " + quote(tmp / c.file));
        CHECK(r.code == 2);
        CHECK(n_lines(r.err) == 1);
        CHECK(contains(r.err, c.file));
        CHECK(contains(r.err, c.says));
        INFO(r.err);
        // The same file as a scene's target: exit 2, the key named.
        write_text(tmp / "scene.json", std::string(R"({"dim": 3, "grid": {"res": [16, 16, 16], "size": [1, 1, 1]},
          "source": {"sphere": {"center": [0.5, 0.5, 0.5], "radius": 0.2}}, "target": {"mesh": ")") +
                                           (tmp / c.file) + R"("}, "time": {"frames": 1}})");
        const Result run = run_exe(tmp, "run " + quote(tmp / "scene.json") + " --out " + quote(tmp / "out") + " --quiet");
        CHECK(run.code == 2);
        CHECK(n_lines(run.err) == 1);
        const bool not_a_file = std::string(c.file) == "missing.obj" || std::string(c.file) == "folder.obj";
        CHECK(contains(run.err, not_a_file ? "not found" : c.says));
        CHECK(contains(run.err, "target"));
    }
}

TEST_CASE("mesh_io: an open mesh gets a warning with its boundary edges and runs; a non-manifold one a warning") {
    const test::TempDir tmp("mesh_warn");
    // Two tetrahedra sharing the edge 0-1 with a third face on it: three faces on one edge.
    write_text(tmp / "fin.obj",
               "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 -1 0\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 2 5\n");
    const struct {
        std::string mesh;
        const char* says;
    } cases[] = {{mesh_path("bunny_open.obj"), "42 boundary edges"}, {tmp / "fin.obj", "non-manifold edge"}};
    for (const auto& c : cases) {
        CAPTURE(c.mesh);
        write_text(tmp / "scene.json", R"({"dim": 3, "grid": {"res": [24, 24, 24], "size": [1, 1, 1]},
          "fluid": {"gravity": [0, 0, 0]}, "source": {"sphere": {"center": [0.5, 0.5, 0.5], "radius": 0.2}},
          "target": {"mesh": ")" + c.mesh + R"("}, "time": {"frames": 2}})");
        const Result r = run_exe(tmp, "run " + quote(tmp / "scene.json") + " --out " + quote(tmp / "out") + " --quiet");
        CHECK(r.code == 0);
        CHECK(contains(r.err, c.says));
        CHECK(contains(r.out + r.err, "2 frames"));
        const Result m = run_exe(tmp, "mesh-check " + quote(c.mesh));
        CHECK(m.code == 0);
        CHECK(contains(m.out, c.says));
        CHECK(contains(m.out, "not closed"));
    }
}

TEST_CASE("mesh_io: mesh-check and sdf on the reference meshes, as JSON") {
    const test::TempDir tmp("mesh_cmd");
    const Result c = run_exe(tmp, "mesh-check --json " + quote(mesh_path("spot.obj")));
    REQUIRE(c.code == 0);
    const auto j = nlohmann::json::parse(c.out);
    CHECK(j["vertices"] == 2930);
    CHECK(j["faces"] == 5856);
    CHECK(j["boundary_edges"] == 0);
    CHECK(j["nonmanifold_edges"] == 0);
    CHECK(j["degenerate_faces"] == 0);
    CHECK(j["closed"] == true);
    CHECK(j["volume"].get<double>() == doctest::Approx(0.718).epsilon(1e-3));

    const Result s = run_exe(tmp, "sdf " + quote(mesh_path("bunny_open.obj")) + " --res 48 --json --out " + quote(tmp / "s.png"));
    REQUIRE(s.code == 0);
    const auto k = nlohmann::json::parse(s.out);
    CHECK(k["res"] == 48);
    CHECK(k["closed"] == false);
    // Coarse, but the holes are still closed by the winding number (0.15 % at 96^3, test_mesh_query).
    CHECK(std::abs(k["inside_volume"].get<double>() / 7.50e-4 - 1) < 0.02);
    CHECK(k["min"].get<double>() < 0);
    CHECK(std::filesystem::file_size(tmp / "s.png") > 10000);
}

TEST_CASE("mesh_io: aquaform strip draws a 3D run's OBJ frames with its target; no target, no iou.png") {
    const test::TempDir tmp("strip3d");
    const std::string scene = tmp / "s.json";
    write_text(scene, R"({"dim": 3, "grid": {"res": [20, 20, 20], "size": [1, 1, 1]}, "fluid": {"gravity": [0, 0, 0]},
      "source": {"sphere": {"center": [0.5, 0.5, 0.5], "radius": 0.22}},
      "target": {"mesh": ")" + mesh_path("spot.obj") + R"("}, "time": {"frames": 3}})");
    REQUIRE(run_exe(tmp, "run " + quote(scene) + " --out " + quote(tmp / "with") + " --quiet").code == 0);
    CHECK(std::filesystem::is_regular_file(tmp / "with/target.obj"));
    const Result r = run_exe(tmp, "strip " + quote(tmp / "with") + " --times 0.05");
    REQUIRE(r.code == 0);
    const cv::Mat strip = cv::imread(tmp / "with/strip.png", cv::IMREAD_COLOR);
    REQUIRE(!strip.empty());
    // The liquid's blue (B > R by far) and the target's orange (R > B) are both drawn.
    int blue = 0, orange = 0;
    for (int y = 0; y < strip.rows; ++y)
        for (int x = 0; x < strip.cols; ++x) {
            const cv::Vec3b p = strip.at<cv::Vec3b>(y, x);
            blue += p[0] > p[2] + 60;
            orange += p[2] > p[0] + 60;
        }
    CHECK(blue > 2000);
    CHECK(orange > 500);
    CHECK(std::filesystem::is_regular_file(tmp / "with/iou.png"));

    write_text(scene, R"({"dim": 3, "grid": {"res": [16, 16, 16], "size": [1, 1, 1]},
      "source": {"box": {"min": [0, 0, 0], "max": [0.3, 0.5, 1]}}, "time": {"frames": 2}})");
    REQUIRE(run_exe(tmp, "run " + quote(scene) + " --out " + quote(tmp / "without") + " --quiet").code == 0);
    CHECK(run_exe(tmp, "strip " + quote(tmp / "without")).code == 0);
    CHECK(std::filesystem::is_regular_file(tmp / "without/strip.png"));
    CHECK_FALSE(std::filesystem::is_regular_file(tmp / "without/iou.png"));
    const Result missing = run_exe(tmp, "strip " + quote(tmp / "nowhere"));
    CHECK(missing.code == 2);
    CHECK(contains(missing.err, "nowhere"));
}

TEST_CASE("mesh_io: a 2D target from OBJ polylines is the polygon's signed distance (fit none and contain)") {
    const test::TempDir tmp("poly2d");
    // A square of side 0.4 centred at (0.5, 0.5), clockwise on purpose (|w| > 1/2 takes either way).
    write_text(tmp / "square.obj", "v 0.3 0.3\nv 0.3 0.7\nv 0.7 0.7\nv 0.7 0.3\nl 1 2 3 4 1\n");
    const std::string base = R"({"dim": 2, "grid": {"res": [64, 64], "size": [1, 1]},
      "source": {"sphere": {"center": [0.5, 0.5], "radius": 0.2}}, )";
    for (const char* fit : {"none", "contain"}) {
        CAPTURE(fit);
        const app::SceneConfig scene = app::load_scene_text(
            base + R"("target": {"mesh": "square.obj", "fit": ")" + fit + R"(", "margin": 0.3}})", "poly", {}, tmp.path.string());
        const CellField<2> phi = app::items_sdf<2>(scene, scene.d2.target, "target");
        Real worst = 0;
        test::for_each_point_serial<2>(phi.shape.res, [&](const IVec<2>& c, Index i) {
            const Vec<2> q = (phi.shape.cell_center(c) - Vec<2>(0.5, 0.5)).cwiseAbs() - Vec<2>(0.2, 0.2);
            const Real exact = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);  // a box's signed distance
            if (std::abs(exact) < 3 * phi.shape.h) worst = std::max(worst, std::abs(phi[i] - exact));
        });
        MESSAGE(std::string(fit) << ": worst error in the band " << worst / phi.shape.h << " h");
        // A polygon's distance is exact; tinyobjloader reads the coordinates as floats (0.3 becomes
        // 0.30000001), which "contain" (margin 0.3 maps the square onto itself) scales away.
        CHECK(worst < 1e-7);
    }
}
