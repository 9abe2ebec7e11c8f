// Multilinear sampling four points at a time with AVX2 gathers, for the processors that have them:
// the batched samplers of interpolate.h (sample_velocities, sample_cells, sample_faces) behind
// the particles' Runge-Kutta stages and escape tests and the back-traces of advection, the
// hottest loops of a step (docs/performance.md). The same operations in the same order as the
// scalar samplers, so the same bits (tests/test_step_kernels.cpp), with one exception: where the
// sampled data itself holds NaNs, the result is a NaN either way, but in 3D not always with the
// same sign and payload (the compiler orders the scalar blend's operands its own way).
#pragma once
#include "grid.h"

namespace aq {

// True when this processor and build can run velocities_avx2 on u (AVX2 present, and every face
// index of u fits the 32-bit gathers).
template <int D> bool velocities_avx2_usable(const FaceField<D>& u);

// v[k] = sample_velocity(u, x[k]) for k < n; n a multiple of 4. Call only if usable.
template <int D> void velocities_avx2(const FaceField<D>& u, const Vec<D>* x, Vec<D>* v, Index n);

// True when linear_avx2 can run on an array of n samples.
bool linear_avx2_usable(Index n);

// out[k] = the multilinear sample of data (resolution res) at index-space points g[k] for k < n,
// as interpolate.cpp's linear_at gives it; n a multiple of 4. Call only if usable.
template <int D> void linear_avx2(const Real* data, const IVec<D>& res, const Vec<D>* g, Real* out, Index n);

}  // namespace aq
