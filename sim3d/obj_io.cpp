// Wavefront OBJ output, written atomically (see obj_io.h).
#include "obj_io.h"

#include "atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace aq::sim3d {

void write_obj(const std::string& path, const SimplexMesh<3>& mesh) {
    write_atomically(path, [&](const std::string& tmp) {
        std::FILE* file = std::fopen(tmp.c_str(), "wb");
        if (!file) return false;
        bool ok = std::fprintf(file, "# aquaform liquid surface: %lld vertices, %lld triangles\n",
                               static_cast<long long>(mesh.n_vertices()), static_cast<long long>(mesh.n_faces())) > 0;
        // %.9g keeps single precision exactly and a thousandth of a micrometre on a metre domain.
        for (const Vec<3>& x : mesh.vertices)
            if (ok) ok = std::fprintf(file, "v %.9g %.9g %.9g\n", x.x(), x.y(), x.z()) > 0;
        for (const auto& f : mesh.faces)
            if (ok) ok = std::fprintf(file, "f %d %d %d\n", f[0] + 1, f[1] + 1, f[2] + 1) > 0;
        // A full disk often shows only when the buffer is flushed.
        return std::fclose(file) == 0 && ok;
    });
}

void write_obj(const std::string& path, const SimplexMesh<2>& mesh) {
    write_atomically(path, [&](const std::string& tmp) {
        std::FILE* file = std::fopen(tmp.c_str(), "wb");
        if (!file) return false;
        bool ok = true;
        for (const Vec<2>& x : mesh.vertices)
            if (ok) ok = std::fprintf(file, "v %.9g %.9g 0\n", x.x(), x.y()) > 0;
        for (const auto& s : mesh.faces)
            if (ok) ok = std::fprintf(file, "l %d %d\n", s[0] + 1, s[1] + 1) > 0;
        return std::fclose(file) == 0 && ok;
    });
}

}  // namespace aq::sim3d
