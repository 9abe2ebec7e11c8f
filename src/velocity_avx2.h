// sample_velocities (interpolate.h) four points at a time with AVX2 gathers, for the processors
// that have them: the particles' Runge-Kutta stages and the back-traces of advection are the
// hottest loops of a step (docs/performance.md). The same operations in the same order as the
// scalar sample_velocity, so the same bits (tests/test_step_kernels.cpp).
#pragma once
#include "grid.h"

namespace aq {

// True when this processor and build can run velocities_avx2 on u (AVX2 present, and every face
// index of u fits the 32-bit gathers).
template <int D> bool velocities_avx2_usable(const FaceField<D>& u);

// v[k] = sample_velocity(u, x[k]) for k < n; n a multiple of 4. Call only if usable.
template <int D> void velocities_avx2(const FaceField<D>& u, const Vec<D>* x, Vec<D>* v, Index n);

}  // namespace aq
