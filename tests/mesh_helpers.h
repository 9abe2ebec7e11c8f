// Meshes of simple shapes for the mesh tests: a sphere's, outward, in either dimension.
#pragma once
#include "simplex_mesh.h"

#include <cmath>

namespace aq::test {

// About c of radius r, outward: a regular polygon of n sides (2D), or an icosahedron subdivided
// n times with its vertices put back on the sphere (3D: 20 * 4^n triangles).
template <int D> SimplexMesh<D> sphere_mesh(const Vec<D>& c, Real r, int n) {
    if constexpr (D == 2) {
        SimplexMesh<2> m;
        for (int k = 0; k < n; ++k) {
            const Real t = 2 * M_PI * k / n;
            m.vertices.push_back(c + r * Vec<2>(std::cos(t), std::sin(t)));
            m.faces.push_back({k, (k + 1) % n});
        }
        return m;
    } else {
        const Real t = (1 + std::sqrt(5.0)) / 2;
        SimplexMesh<3> m;
        m.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
        m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9},  {5, 11, 4},
                   {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6},  {3, 6, 8},
                   {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
        for (auto& x : m.vertices) x.normalize();
        for (int level = 0; level < n; ++level) {
            m = subdivided(m);
            for (auto& x : m.vertices) x.normalize();
        }
        for (auto& x : m.vertices) x = c + r * x;
        return m;
    }
}

}  // namespace aq::test
