// SimplexMesh<D> geometry (normals, measures, signed volume) and edge topology check (see simplex_mesh.h).
#include "simplex_mesh.h"

#include <Eigen/Geometry>  // cross products

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>

namespace aq {

namespace {

// The one place where 2D and 3D differ: the oriented measure of a face. 2D: the edge b - a rotated
// clockwise, so a counter-clockwise loop has outward normals. 3D: (b - a) x (c - a) / 2.
inline Vec<2> area_normal(const SimplexMesh<2>& m, const std::array<int, 2>& f) {
    const Vec<2> e = m.vertices[size_t(f[1])] - m.vertices[size_t(f[0])];
    return Vec<2>(e.y(), -e.x());
}
inline Vec<3> area_normal(const SimplexMesh<3>& m, const std::array<int, 3>& f) {
    const Vec<3>& a = m.vertices[size_t(f[0])];
    return 0.5 * (m.vertices[size_t(f[1])] - a).cross(m.vertices[size_t(f[2])] - a);
}

// Each face's contribution to the enclosed volume, measured from the origin: the signed area of
// the triangle (0, a, b) in 2D and the signed volume of the tetrahedron (0, a, b, c) in 3D.
inline Real volume_term(const SimplexMesh<2>& m, const std::array<int, 2>& f) {
    const Vec<2>& a = m.vertices[size_t(f[0])];
    const Vec<2>& b = m.vertices[size_t(f[1])];
    return 0.5 * (a.x() * b.y() - a.y() * b.x());
}
inline Real volume_term(const SimplexMesh<3>& m, const std::array<int, 3>& f) {
    const Vec<3>& a = m.vertices[size_t(f[0])];
    return a.dot(m.vertices[size_t(f[1])].cross(m.vertices[size_t(f[2])])) / 6.0;
}

template <int D> bool has_repeated_vertex(const std::array<int, D>& f) {
    for (int i = 0; i < D; ++i)
        for (int j = i + 1; j < D; ++j)
            if (f[size_t(i)] == f[size_t(j)]) return true;
    return false;
}

// A (D-1)-simplex of a face ("edge": a vertex pair in 3D, one vertex in 2D) under a key that
// ignores direction, and +-1 for the direction the face runs through it. Two faces that agree in
// orientation run through their shared edge in opposite directions.
struct EdgeUse {
    std::uint64_t key;
    int sign;
    bool operator<(const EdgeUse& o) const { return key < o.key; }
};

void collect_edges(const std::array<int, 2>& f, std::vector<EdgeUse>& out) {
    out.push_back({std::uint64_t(std::uint32_t(f[0])), -1});  // the segment leaves its start
    out.push_back({std::uint64_t(std::uint32_t(f[1])), +1});  // and enters its end
}
void collect_edges(const std::array<int, 3>& f, std::vector<EdgeUse>& out) {
    for (int i = 0; i < 3; ++i) {
        const int a = f[size_t(i)], b = f[size_t((i + 1) % 3)];
        if (a == b) continue;  // a repeated vertex: only the proper edges count
        const auto lo = std::uint64_t(std::uint32_t(std::min(a, b)));
        const auto hi = std::uint64_t(std::uint32_t(std::max(a, b)));
        out.push_back({(lo << 32) | hi, a < b ? +1 : -1});
    }
}

}  // namespace

template <int D> Vec<D> SimplexMesh<D>::face_area_normal(Index f) const {
    return area_normal(*this, faces[size_t(f)]);
}

template <int D> Vec<D> SimplexMesh<D>::face_normal(Index f) const {
    const Vec<D> n = face_area_normal(f);
    const Real len = n.norm();
    return len > 0 ? Vec<D>(n / len) : Vec<D>(Vec<D>::Zero());
}

template <int D> Real SimplexMesh<D>::face_measure(Index f) const { return face_area_normal(f).norm(); }

template <int D> Vec<D> SimplexMesh<D>::face_centroid(Index f) const {
    Vec<D> c = Vec<D>::Zero();
    for (int v : faces[size_t(f)]) c += vertices[size_t(v)];
    return c / Real(D);
}

template <int D> Real SimplexMesh<D>::signed_volume() const {
    Real v = 0;
    for (const Face& f : faces) v += volume_term(*this, f);
    return v;
}

template <int D> MeshCheck check(const SimplexMesh<D>& mesh) {
    MeshCheck r;

    // Zero measure is relative: to the face's longest edge in 3D (a sliver of any size with a
    // non-zero height is a valid triangle), to the mesh's extent in 2D (a segment has no shape).
    Real extent = 0;
    if (!mesh.vertices.empty()) {
        Vec<D> lo = mesh.vertices[0], hi = mesh.vertices[0];
        for (const Vec<D>& x : mesh.vertices) { lo = lo.cwiseMin(x); hi = hi.cwiseMax(x); }
        extent = (hi - lo).norm();
    }
    constexpr Real rel_eps = 1e-12;

    std::vector<EdgeUse> uses;
    uses.reserve(mesh.faces.size() * size_t(D));
    for (Index fi = 0; fi < mesh.n_faces(); ++fi) {
        const auto& f = mesh.faces[size_t(fi)];
        bool degenerate = has_repeated_vertex<D>(f);
        if (!degenerate) {
            Real scale = extent;
            if constexpr (D == 3) {
                scale = 0;
                for (int i = 0; i < 3; ++i)
                    scale = std::max(scale, (mesh.vertices[size_t(f[size_t(i)])] -
                                             mesh.vertices[size_t(f[size_t((i + 1) % 3)])]).norm());
                scale *= scale;
            }
            degenerate = mesh.face_measure(fi) <= rel_eps * scale;
        }
        if (degenerate) ++r.degenerate_faces;
        if constexpr (D == 2) {
            if (f[0] == f[1]) continue;  // a segment from a vertex to itself has no ends
        }
        collect_edges(f, uses);
    }

    std::sort(uses.begin(), uses.end());
    for (size_t i = 0; i < uses.size();) {
        size_t j = i;
        int sign_sum = 0;
        while (j < uses.size() && uses[j].key == uses[i].key) sign_sum += uses[j++].sign;
        const size_t n_uses = j - i;
        if (n_uses == 1) ++r.boundary_edges;
        else if (n_uses > 2) ++r.nonmanifold_edges;
        else if (sign_sum != 0) ++r.misoriented_edges;
        i = j;
    }
    r.closed = r.boundary_edges == 0 && r.nonmanifold_edges == 0;
    return r;
}

SimplexMesh<3> subdivided(const SimplexMesh<3>& m) {
    SimplexMesh<3> out;
    out.vertices = m.vertices;
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
        const auto key = std::minmax(a, b);
        const auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        out.vertices.push_back(0.5 * (m.vertices[size_t(a)] + m.vertices[size_t(b)]));
        return mid[key] = int(out.vertices.size()) - 1;
    };
    for (const auto& f : m.faces) {
        const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
        out.faces.push_back({f[0], ab, ca});
        out.faces.push_back({f[1], bc, ab});
        out.faces.push_back({f[2], ca, bc});
        out.faces.push_back({ab, bc, ca});
    }
    return out;
}

template struct SimplexMesh<2>;
template struct SimplexMesh<3>;
template MeshCheck check(const SimplexMesh<2>&);
template MeshCheck check(const SimplexMesh<3>&);

}  // namespace aq
