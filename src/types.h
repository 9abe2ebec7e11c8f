// Scalar and small-vector types shared by every module, and the per-dimension constants (ARCHITECTURE.md).
#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace aq {

using Real = double;
using Index = std::int64_t;

template <int D> using Vec = Eigen::Matrix<Real, D, 1>;
template <int D> using IVec = Eigen::Matrix<int, D, 1>;

// Counts that differ between 2D and 3D: never write a literal 4, 6 or 8.
template <int D> struct DimTraits {
    static_assert(D == 2 || D == 3, "aquaform solves in 2D or 3D");
    static constexpr int n_faces = 2 * D;      // faces of a cell
    static constexpr int n_corners = 1 << D;   // corners of a cell
};

// Unit vector along axis a. Every coordinate set by a compile-time index: a store at the run-time index a would leave the
// vector in memory, and reading it back whole stalls on store forwarding (docs/performance.md).
template <int D> inline IVec<D> unit(int a) {
    IVec<D> e;
    for (int b = 0; b < D; ++b) e[b] = b == a;
    return e;
}

}  // namespace aq
