// The multigrid smoother's inner loops (see smooth_kernels.h).
#include "smooth_kernels.h"

namespace aq {

// Cells of one colour read only the other's, so the loops vectorize; the rows next to the row
// (x -+ s) are not written, hence __restrict. Each is built twice, for AVX2 and for any x86-64, the
// processor choosing at load time: eight lanes instead of four took the finest level's smoothing
// 0.69 -> 0.55 ms a V-cycle at 512^2 (docs/performance.md). Neither has FMA, so both give the
// same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define AQ_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define AQ_CLONES
#endif
AQ_CLONES int colour_run_2d(int i, int end, const float* __restrict u0, const float* __restrict u1, Index s1,
                            const float* __restrict b, const float* __restrict inv, float* xr) {
    const float* __restrict xd = xr - s1;
    const float* __restrict xu = xr + s1;
    const float* __restrict u1d = u1 - s1;
    for (; i < end; i += 2) {
        float s = u0[i - 1] * xr[i - 1] + u0[i] * xr[i + 1];
        s += u1d[i] * xd[i];
        s += u1[i] * xu[i];
        xr[i] = (b[i] - s) * inv[i];
    }
    return i;
}

AQ_CLONES int colour_run_3d(int i, int end, const float* __restrict u0, const float* __restrict u1, Index s1,
                            const float* __restrict u2, Index s2, const float* __restrict b, const float* __restrict inv,
                            float* xr) {
    const float* __restrict x1d = xr - s1;
    const float* __restrict x1u = xr + s1;
    const float* __restrict x2d = xr - s2;
    const float* __restrict x2u = xr + s2;
    const float* __restrict u1d = u1 - s1;
    const float* __restrict u2d = u2 - s2;
    for (; i < end; i += 2) {
        float s = u0[i - 1] * xr[i - 1] + u0[i] * xr[i + 1];
        s += u1d[i] * x1d[i];
        s += u1[i] * x1u[i];
        s += u2d[i] * x2d[i];
        s += u2[i] * x2u[i];
        xr[i] = (b[i] - s) * inv[i];
    }
    return i;
}

}  // namespace aq
