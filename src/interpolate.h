// Linear, clamped-cubic and smooth (C1 Hermite) sampling of cell and MAC face fields (positions in metres).
#pragma once
#include "grid.h"

#include <vector>

namespace aq {

// Multilinear sample of an x-fastest array of resolution res at index-space point g
// (g = 0 is the first sample); points outside are clamped to the array.
template <int D> Real sample_linear(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>& g);
// Tensor-product Catmull-Rom, clamped to the range of the 2^D surrounding samples so that it
// never overshoots (the usual monotone fix for semi-Lagrangian advection).
template <int D> Real sample_cubic(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>& g);
// A smooth (C1) interpolant, unclamped, for the closest-point iteration of Chopp (2001, §3):
// the tensor-product cubic Hermite whose node slopes are fourth-order central differences
// (6^D samples, exact for cubics, O(h^4); Catmull-Rom's second-order slopes give O(h^3)).
// Optionally returns the analytic gradient in index space (zero along an axis where g is
// clamped to the array).
template <int D>
Real sample_hermite_smooth(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>& g, Vec<D>* grad_g = nullptr);

// Index-space position of x for cell-centred samples, and for the faces of one axis.
template <int D> Vec<D> cell_coords(const GridShape<D>& grid, const Vec<D>& x);
template <int D> Vec<D> face_coords(const GridShape<D>& grid, int axis, const Vec<D>& x);

template <int D> Real sample(const CellField<D>& f, const Vec<D>& x);
template <int D> Real sample_cubic(const CellField<D>& f, const Vec<D>& x);
// The same for a cell field; grad (if given) is d f / d x in world units.
template <int D> Real sample_hermite_smooth(const CellField<D>& f, const Vec<D>& x, Vec<D>* grad = nullptr);
template <int D> Real sample_face(const FaceField<D>& u, int axis, const Vec<D>& x);
template <int D> Real sample_face_cubic(const FaceField<D>& u, int axis, const Vec<D>& x);
template <int D> Vec<D> sample_velocity(const FaceField<D>& u, const Vec<D>& x);
// v[k] = sample_velocity(u, x[k]) for k < n, the same bits: a block of independent samples, whose
// memory reads the processor overlaps (the particles' stages, docs/performance.md).
template <int D> void sample_velocities(const FaceField<D>& u, const Vec<D>* x, Vec<D>* v, Index n);
// out[k] = sample(f, x[k]) and out[k] = sample_face(u, axis, x[k]) for k < n, the same bits, in
// batches (src/sample_simd.h).
template <int D> void sample_cells(const CellField<D>& f, const Vec<D>* x, Real* out, Index n);
template <int D> void sample_faces(const FaceField<D>& u, int axis, const Vec<D>* x, Real* out, Index n);
// out[k] = sample_cubic(f, x[k]) for k < n, the same bits, in batches.
template <int D> void sample_cells_cubic(const CellField<D>& f, const Vec<D>* x, Real* out, Index n);

}  // namespace aq
