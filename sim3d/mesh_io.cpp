// OBJ and glTF / GLB meshes (see mesh_io.h). Every index and byte range is checked before it is
// read: files from elsewhere lie about their counts and offsets.
#include "mesh_io.h"

#include <tiny_gltf.h>
#include <tiny_obj_loader.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

namespace aq::sim3d {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw MeshFileError(path + ": " + what); }

std::string lower_extension(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

void require_readable(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path, "no such file");
    if (fs::is_directory(path, ec)) fail(path, "is a folder, not a mesh file");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot be read (permissions?)");
    if (in.peek() == std::ifstream::traits_type::eof()) fail(path, "is empty; expected an OBJ, glTF or GLB mesh");
}

template <int D> void require_finite(const std::string& path, const SimplexMesh<D>& m) {
    for (size_t i = 0; i < m.vertices.size(); ++i)
        if (!m.vertices[i].allFinite())
            fail(path, "vertex " + std::to_string(i + 1) + " has a coordinate that is not a finite number (NaN or inf)");
}

// --- OBJ --------------------------------------------------------------------------------------

struct ObjData {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
};

// tinyobjloader reads a coordinate it cannot parse ("nan", "inf", "1e999", a word) as 0, so the
// vertex lines are checked here first: every coordinate a finite number.
void check_obj_coordinates(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    for (long number = 1; std::getline(in, line); ++number) {
        if (line.size() < 2 || line[0] != 'v' || (line[1] != ' ' && line[1] != '\t')) continue;
        const char* p = line.c_str() + 1;
        for (int k = 0; k < 3; ++k) {
            while (*p == ' ' || *p == '\t') ++p;
            if (*p == '\0' || *p == '\r') {
                if (k < 2) fail(path, "line " + std::to_string(number) + ": a vertex needs at least two coordinates");
                break;
            }
            char* end = nullptr;
            const double v = std::strtod(p, &end);
            const bool word_ends = end != p && (*end == '\0' || *end == ' ' || *end == '\t' || *end == '\r');
            if (!word_ends || !std::isfinite(v))
                fail(path, "line " + std::to_string(number) + ": vertex coordinate '" +
                               std::string(p, size_t(std::strcspn(p, " \t\r"))) + "' is not a finite number (NaN or inf)");
            p = end;
        }
    }
}

ObjData read_obj(const std::string& path) {
    require_readable(path);
    check_obj_coordinates(path);
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;  // fans are made here, after the indices are checked
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config)) {
        std::string e = reader.Error();
        e.erase(std::remove(e.begin(), e.end(), '\n'), e.end());
        fail(path, "not a readable OBJ file" + (e.empty() ? std::string() : " (" + e + ")"));
    }
    // reader.Warning() (a missing .mtl, say) is no error: materials are not used.
    return {reader.GetAttrib(), reader.GetShapes()};
}

int checked_index(const std::string& path, const tinyobj::index_t& idx, size_t n_vertices) {
    if (idx.vertex_index < 0 || size_t(idx.vertex_index) >= n_vertices)
        fail(path, "a face or line uses vertex " + std::to_string(idx.vertex_index + 1) + " but the file has " +
                       std::to_string(n_vertices) + " vertices");
    return idx.vertex_index;
}

// --- glTF -------------------------------------------------------------------------------------

using Mat4 = Eigen::Matrix4d;

Mat4 node_matrix(const tinygltf::Node& node) {
    Mat4 m = Mat4::Identity();
    if (node.matrix.size() == 16) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[size_t(4 * c + r)];  // column-major
        return m;
    }
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    if (node.translation.size() == 3) t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4)  // (x, y, z, w)
        t.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized());
    if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
    return t.matrix();
}

// The bytes of accessor `index`: where element k starts is data + k * stride; every element
// lies inside its buffer view and the view inside its buffer, or the file is refused.
struct AccessorBytes {
    const unsigned char* data = nullptr;
    size_t stride = 0, count = 0;
    int component_type = 0, type = 0;
};

AccessorBytes accessor_bytes(const std::string& path, const tinygltf::Model& model, int index, const char* what) {
    const std::string name = std::string(what) + " accessor " + std::to_string(index);
    if (index < 0 || size_t(index) >= model.accessors.size()) fail(path, name + " does not exist");
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    if (a.sparse.isSparse) fail(path, name + " is sparse, which is not supported; export without sparse accessors");
    if (a.bufferView < 0 || size_t(a.bufferView) >= model.bufferViews.size())
        fail(path, name + " has no valid buffer view");
    const tinygltf::BufferView& v = model.bufferViews[size_t(a.bufferView)];
    if (v.buffer < 0 || size_t(v.buffer) >= model.buffers.size()) fail(path, name + "'s buffer view has no valid buffer");
    const tinygltf::Buffer& b = model.buffers[size_t(v.buffer)];
    const int comp = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    const int n_comp = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (comp <= 0 || n_comp <= 0) fail(path, name + " has an unknown component type or type");
    const size_t elem = size_t(comp) * size_t(n_comp);
    const size_t stride = v.byteStride ? v.byteStride : elem;
    if (stride < elem) fail(path, name + ": its byte stride is shorter than one element");
    if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset)
        fail(path, name + "'s buffer view (offset " + std::to_string(v.byteOffset) + ", length " +
                       std::to_string(v.byteLength) + ") runs past its buffer of " + std::to_string(b.data.size()) +
                       " bytes");
    if (a.count == 0) fail(path, name + " has no elements");
    // (count - 1) * stride + elem bytes from the accessor's offset, all within the view.
    const size_t span_max = v.byteLength;
    if (a.byteOffset > span_max || (a.count - 1) > (span_max - a.byteOffset) / stride ||
        (a.count - 1) * stride + elem > span_max - a.byteOffset)
        fail(path, name + " claims " + std::to_string(a.count) + " elements at offset " + std::to_string(a.byteOffset) +
                       ", more than its buffer view's " + std::to_string(v.byteLength) + " bytes hold");
    return {b.data.data() + v.byteOffset + a.byteOffset, stride, a.count, a.componentType, a.type};
}

std::vector<Vec<3>> read_positions(const std::string& path, const tinygltf::Model& model, int index) {
    const AccessorBytes acc = accessor_bytes(path, model, index, "POSITION");
    if (acc.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT || acc.type != TINYGLTF_TYPE_VEC3)
        fail(path, "POSITION accessor " + std::to_string(index) + " is not three floats a vertex");
    std::vector<Vec<3>> out(acc.count);
    for (size_t k = 0; k < acc.count; ++k) {
        float xyz[3];
        std::memcpy(xyz, acc.data + k * acc.stride, sizeof xyz);
        out[k] = Vec<3>(xyz[0], xyz[1], xyz[2]);
    }
    return out;
}

std::vector<uint32_t> read_indices(const std::string& path, const tinygltf::Model& model, int index) {
    const AccessorBytes acc = accessor_bytes(path, model, index, "index");
    if (acc.type != TINYGLTF_TYPE_SCALAR) fail(path, "index accessor " + std::to_string(index) + " is not scalar");
    std::vector<uint32_t> out(acc.count);
    for (size_t k = 0; k < acc.count; ++k) {
        const unsigned char* p = acc.data + k * acc.stride;
        switch (acc.component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out[k] = *p; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t s; std::memcpy(&s, p, 2); out[k] = s; break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: std::memcpy(&out[k], p, 4); break;
        default: fail(path, "index accessor " + std::to_string(index) + " is not of unsigned integers");
        }
    }
    return out;
}

// External buffers only in the glTF's own folder (no "../", no absolute paths elsewhere).
struct BufferFolder {
    fs::path folder;
    std::string file;
    std::string refused;  // the first path refused, for the message
};

bool inside_folder(const std::string& filepath, BufferFolder& guard) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::path(filepath), ec);
    if (!ec && p.parent_path() == guard.folder) return true;
    if (guard.refused.empty()) guard.refused = filepath;
    return false;
}

bool buffer_exists(const std::string& filepath, void* user) {
    return inside_folder(filepath, *static_cast<BufferFolder*>(user)) && tinygltf::FileExists(filepath, nullptr);
}

bool read_buffer_file(std::vector<unsigned char>* out, std::string* err, const std::string& filepath, void* user) {
    if (!inside_folder(filepath, *static_cast<BufferFolder*>(user))) {
        if (err) *err = "refused";
        return false;
    }
    return tinygltf::ReadWholeFile(out, err, filepath, nullptr);
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;  // textures are not used; never decode them
}

void append_primitive(const std::string& path, const tinygltf::Model& model, const tinygltf::Primitive& prim,
                      const Mat4& m, SimplexMesh<3>& mesh) {
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
        return;  // points and lines hold no surface
    const auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) fail(path, "a triangle primitive has no POSITION attribute");
    const std::vector<Vec<3>> local = read_positions(path, model, pos->second);
    const int base = int(mesh.vertices.size());
    for (const Vec<3>& x : local) mesh.vertices.push_back((m * x.homogeneous()).hnormalized());
    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
        idx = read_indices(path, model, prim.indices);
        for (uint32_t i : idx)
            if (i >= local.size())
                fail(path, "an index (" + std::to_string(i) + ") is out of range: the primitive has " +
                               std::to_string(local.size()) + " vertices");
    } else {
        idx.resize(local.size());
        for (size_t i = 0; i < idx.size(); ++i) idx[i] = uint32_t(i);
    }
    // A mirroring transform turns the faces inside out; swapping two corners turns them back.
    const bool flip = m.topLeftCorner<3, 3>().determinant() < 0;
    auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
        if (flip) std::swap(b, c);
        mesh.faces.push_back({base + int(a), base + int(b), base + int(c)});
    };
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        for (size_t k = 0; k + 2 < idx.size(); k += 3) add(idx[k], idx[k + 1], idx[k + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t k = 0; k + 2 < idx.size(); ++k)
            k % 2 ? add(idx[k + 1], idx[k], idx[k + 2]) : add(idx[k], idx[k + 1], idx[k + 2]);
    } else {
        for (size_t k = 1; k + 1 < idx.size(); ++k) add(idx[0], idx[k], idx[k + 1]);
    }
}

SimplexMesh<3> load_gltf(const std::string& path, bool binary) {
    require_readable(path);
    tinygltf::TinyGLTF loader;
    BufferFolder guard;
    std::error_code ec;
    guard.folder = fs::weakly_canonical(fs::absolute(path), ec).parent_path();
    guard.file = path;
    tinygltf::FsCallbacks callbacks{&buffer_exists, &tinygltf::ExpandFilePath, &read_buffer_file,
                                    &tinygltf::WriteWholeFile, &guard};
    loader.SetFsCallbacks(callbacks);
    loader.SetImageLoader(&skip_image, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                           : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    if (!guard.refused.empty())
        fail(path, "a buffer points outside the file's folder (" + guard.refused +
                       "); external buffers must sit next to the glTF file");
    if (!ok) {
        std::replace(err.begin(), err.end(), '\n', ' ');
        while (!err.empty() && err.back() == ' ') err.pop_back();
        fail(path, std::string("not a readable ") + (binary ? "GLB" : "glTF") + " file" +
                       (err.empty() ? std::string() : " (" + err + ")"));
    }
    SimplexMesh<3> mesh;
    std::function<void(int, const Mat4&, int)> visit = [&](int n, const Mat4& parent, int level) {
        if (n < 0 || size_t(n) >= model.nodes.size()) fail(path, "a scene or node refers to node " + std::to_string(n) + ", which does not exist");
        if (level > int(model.nodes.size())) fail(path, "its node hierarchy has a cycle");
        const tinygltf::Node& node = model.nodes[size_t(n)];
        const Mat4 m = parent * node_matrix(node);
        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= model.meshes.size()) fail(path, "node " + std::to_string(n) + " refers to a mesh that does not exist");
            for (const auto& prim : model.meshes[size_t(node.mesh)].primitives) append_primitive(path, model, prim, m, mesh);
        }
        for (int c : node.children) visit(c, m, level + 1);
    };
    if (!model.scenes.empty()) {
        const int s = model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size() ? model.defaultScene : 0;
        for (int n : model.scenes[size_t(s)].nodes) visit(n, Mat4::Identity(), 0);
    } else {  // no scene: every mesh as it is
        for (const auto& me : model.meshes)
            for (const auto& prim : me.primitives) append_primitive(path, model, prim, Mat4::Identity(), mesh);
    }
    if (mesh.faces.empty()) fail(path, "holds no triangles (only points, lines or no meshes); expected a triangle mesh");
    return mesh;
}

}  // namespace

SimplexMesh<3> load_mesh(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path, "no such file");
    if (fs::is_directory(path, ec)) fail(path, "is a folder, not a mesh file");
    const std::string ext = lower_extension(path);
    SimplexMesh<3> mesh;
    if (ext == ".gltf" || ext == ".glb") {
        mesh = load_gltf(path, ext == ".glb");
    } else if (ext == ".obj") {
        const ObjData obj = read_obj(path);
        const size_t nv = obj.attrib.vertices.size() / 3;
        mesh.vertices.resize(nv);
        for (size_t i = 0; i < nv; ++i)
            mesh.vertices[i] = Vec<3>(obj.attrib.vertices[3 * i], obj.attrib.vertices[3 * i + 1], obj.attrib.vertices[3 * i + 2]);
        for (const auto& shape : obj.shapes) {
            size_t k = 0;
            for (const int n : shape.mesh.num_face_vertices) {
                if (k + size_t(n) > shape.mesh.indices.size()) fail(path, "a face has fewer indices than it claims");
                std::vector<int> poly(static_cast<size_t>(n));
                for (int j = 0; j < n; ++j) poly[size_t(j)] = checked_index(path, shape.mesh.indices[k + size_t(j)], nv);
                k += size_t(n);
                for (int j = 1; j + 1 < n; ++j) mesh.faces.push_back({poly[0], poly[size_t(j)], poly[size_t(j + 1)]});
            }
        }
        if (mesh.faces.empty())
            fail(path, nv == 0 ? "holds no vertices and no faces; is it an OBJ mesh file?"
                               : "has vertices but no faces ('f' lines); expected a closed triangle or polygon mesh");
    } else {
        fail(path, "unknown mesh format '" + ext + "'; expected .obj, .gltf or .glb");
    }
    require_finite(path, mesh);
    return mesh;
}

bool holds_polylines(const std::string& path) {
    if (lower_extension(path) != ".obj") return false;
    std::ifstream in(path, std::ios::binary);
    std::string line;
    bool lines = false;
    while (std::getline(in, line)) {
        if (line.rfind("f ", 0) == 0) return false;
        if (line.rfind("l ", 0) == 0) lines = true;
    }
    return lines;
}

SimplexMesh<2> load_polylines(const std::string& path) {
    if (lower_extension(path) != ".obj") fail(path, "2D shapes are read from OBJ files ('v x y' and 'l' lines)");
    const ObjData obj = read_obj(path);
    const size_t nv = obj.attrib.vertices.size() / 3;
    SimplexMesh<2> mesh;
    mesh.vertices.resize(nv);
    for (size_t i = 0; i < nv; ++i) mesh.vertices[i] = Vec<2>(obj.attrib.vertices[3 * i], obj.attrib.vertices[3 * i + 1]);
    for (const auto& shape : obj.shapes) {
        size_t k = 0;
        for (const int n : shape.lines.num_line_vertices) {
            if (k + size_t(n) > shape.lines.indices.size()) fail(path, "a line has fewer indices than it claims");
            std::vector<int> line(static_cast<size_t>(n));
            for (int j = 0; j < n; ++j) line[size_t(j)] = checked_index(path, shape.lines.indices[k + size_t(j)], nv);
            k += size_t(n);
            for (int j = 0; j + 1 < n; ++j) mesh.faces.push_back({line[size_t(j)], line[size_t(j + 1)]});
            if (n > 2 && line.front() != line.back()) mesh.faces.push_back({line.back(), line.front()});
        }
    }
    if (mesh.faces.empty()) fail(path, "has no 'l' lines; a 2D shape is a set of closed polylines");
    require_finite(path, mesh);
    return mesh;
}

}  // namespace aq::sim3d
