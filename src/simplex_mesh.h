// SimplexMesh<D>: closed polylines (D = 2) and triangle meshes (D = 3) as one type; geometry and topology checks.
#pragma once
#include "types.h"

#include <array>
#include <vector>

namespace aq {

// What check() found. In 2D the "edges" of the mesh are its vertices (where two segments meet):
// the names follow the 3D case so that one report serves both.
struct MeshCheck {
    Index boundary_edges = 0;     // 3D: edges in one face; 2D: vertices used by one segment
    Index nonmanifold_edges = 0;  // in more than two faces (segments)
    Index misoriented_edges = 0;  // in two faces that run through it the same way (inconsistent orientation)
    Index degenerate_faces = 0;   // zero measure or a repeated vertex
    bool closed = false;          // no boundary and no non-manifold edge
};

// Vertices and faces of D vertices each: segments in 2D, triangles in 3D. Orientation convention:
// counter-clockwise polylines and triangles counter-clockwise seen from outside, so that normals
// point outward and the enclosed volume is positive.
template <int D> struct SimplexMesh {
    using Face = std::array<int, D>;

    std::vector<Vec<D>> vertices;
    std::vector<Face> faces;

    Index n_vertices() const { return Index(vertices.size()); }
    Index n_faces() const { return Index(faces.size()); }
    bool empty() const { return faces.empty(); }

    // Normal scaled by the measure: the rotated edge (dy, -dx) in 2D, half the cross product in 3D.
    // The morph's volume constraint (SPEC §6) sums exactly this.
    Vec<D> face_area_normal(Index f) const;
    // Unit outward normal; zero for a degenerate face.
    Vec<D> face_normal(Index f) const;
    // Length (2D) or area (3D).
    Real face_measure(Index f) const;
    Vec<D> face_centroid(Index f) const;
    // Signed enclosed area (2D, shoelace) or volume (3D, sum of det(a, b, c) / 6); exact and
    // origin-independent for closed meshes, negative when the orientation is inside out.
    Real signed_volume() const;
};

// Each triangle into four through its edges' midpoints, shared between neighbours (a closed mesh
// stays closed and keeps its orientation): four times the faces.
SimplexMesh<3> subdivided(const SimplexMesh<3>& mesh);

// Edge topology and degenerate faces. A face with a repeated vertex counts as degenerate and
// contributes only its proper edges.
template <int D> MeshCheck check(const SimplexMesh<D>& mesh);

}  // namespace aq
