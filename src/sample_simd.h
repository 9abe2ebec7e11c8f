// Multilinear sampling eight or four points at a time, with AVX-512 or AVX2, for the processors
// that have them: the batched samplers of interpolate.h (sample_velocities, sample_cells,
// sample_faces) behind the particles' Runge-Kutta stages and escape tests and the back-traces of
// advection, the hottest loops of a step (docs/performance.md). The same operations in the same
// order as the scalar samplers, so the same bits on any of the three paths
// (tests/test_step_kernels.cpp), with one exception: where the sampled data itself holds NaNs,
// the result is a NaN either way, but in 3D not always with the same sign and payload (the
// compiler orders the scalar blend's operands its own way).
#pragma once
#include "grid.h"

namespace aq {

// v[k] = sample_velocity(u, x[k]) for the first points of x[0, n), eight at a time where the
// processor has AVX-512 (F and DQ), then four at a time where it has AVX2; returns how many it
// sampled (the caller samples the rest), 0 where it has neither or a face index of u would not
// fit the 32-bit indices. max_lanes (8 or 4) caps the width, for the tests of each path.
template <int D> Index velocities_simd(const FaceField<D>& u, const Vec<D>* x, Vec<D>* v, Index n, int max_lanes = 8);

// out[k] = the multilinear sample of data (size values, resolution res) at index-space points
// g[k], as interpolate.cpp's linear_at gives it, for the first points of [0, n) in the same way.
template <int D>
Index linear_simd(const Real* data, Index size, const IVec<D>& res, const Vec<D>* g, Real* out, Index n, int max_lanes = 8);

// out[k] = interpolate.cpp's sample_cubic (clamped Catmull-Rom) of data at index-space points
// g[k], for the first points of [0, n) in the same way.
template <int D>
Index cubic_simd(const Real* data, Index size, const IVec<D>& res, const Vec<D>* g, Real* out, Index n, int max_lanes = 8);

}  // namespace aq
