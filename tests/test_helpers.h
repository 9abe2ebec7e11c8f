// Shared fixtures for the core tests: grids and fields in either dimension.
#pragma once
#include "grid.h"

#include <doctest/doctest.h>

#include <stdlib.h>

#include <cmath>

#include <filesystem>
#include <string>
#include <type_traits>

namespace aq::test {

// A cubic-celled grid of n cells per side on the unit box.
template <int D> GridShape<D> unit_grid(int n) { return GridShape<D>(IVec<D>::Constant(n), 1.0 / n); }

// A point of the unit box, not on any symmetry plane of the tests' shapes.
template <int D> Vec<D> off_center(Real x = 0.52, Real y = 0.47, Real z = 0.51) {
    Vec<D> c;
    c[0] = x;
    c[1] = y;
    if constexpr (D == 3) c[2] = z;
    return c;
}

// A smooth field with plenty of divergence, zero on the walls (the projection and solver tests'
// right-hand side).
template <int D> FaceField<D> swirl(const GridShape<D>& g) {
    FaceField<D> u(g);
    const Real pi = std::acos(-1.0);
    for (int a = 0; a < D; ++a)
        for_each_face(g, a, [&](const IVec<D>& c, Index i) {
            const Vec<D> x = g.face_center(a, c);
            Real v = std::sin(pi * x[a]) * (1 + a);
            for (int b = 0; b < D; ++b) v *= b == a ? 1 : std::cos(2 * pi * x[b] + 0.3 * a);
            u.u[a][size_t(i)] = v;
        });
    return u;
}

// A fresh folder under /tmp for one test, removed with everything in it at the end.
struct TempDir {
    std::filesystem::path path;
    explicit TempDir(const std::string& prefix = "aq_test") {
        std::string name = "/tmp/" + prefix + "_XXXXXX";
        path = mkdtemp(name.data());
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

}  // namespace aq::test
