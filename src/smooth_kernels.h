// The multigrid smoother's inner loops (multigrid_smooth.cpp's smooth_row): one colour's cells of a row
// that has all its neighbour rows, x[i] = (b[i] - sum of the neighbours' terms) * inv[i], the
// terms added in neighbour_sum_row's order (stencil_row.h), so that the result has its bits.
#pragma once
#include "types.h"

namespace aq {

// The cells i, i + 2, ... below end, in place in the row xr (the row's own pointers: u0 the
// couplings along x, u1 and u2 along the other axes with strides s1 and s2, b and inv the right
// side and the inverse diagonal). Returns the first cell past the run.
int colour_run_2d(int i, int end, const float* u0, const float* u1, Index s1, const float* b, const float* inv, float* xr);
int colour_run_3d(int i, int end, const float* u0, const float* u1, Index s1, const float* u2, Index s2, const float* b,
                  const float* inv, float* xr);

}  // namespace aq
