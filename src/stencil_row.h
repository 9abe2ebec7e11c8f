// The off-diagonal part of the pressure stencil along one row of cells, shared by the double
// apply of PoissonSystem and the float smoother and residual of the multigrid (docs/performance.md).
#pragma once
#include "types.h"

#include <algorithm>
#include <array>
#include <vector>

namespace aq {

// out_row[i] = sum over the neighbours j of cell i of A_ij x_j, for the cells [lo, hi) of the row
// that starts at flat index base (c: the row's coordinates, c[0] = 0). `up[a][i]` is A_{i,i+e_a},
// zero at the domain's top side and wherever either cell is not an unknown, so no cell needs a
// test and the loops vectorize; the neighbours along the other axes exist unless the row lies on
// a side. out_row holds the row alone (out_row[i] for cell base + i): the smoother keeps it in a
// buffer of one row, which stays in the cache, rather than in an array of the whole grid.
template <class T, int D>
inline void neighbour_sum_row(const std::array<std::vector<T>, D>& up, const std::array<Index, D>& stride,
                              const IVec<D>& res, const IVec<D>& c, Index base, int lo, int hi, const T* __restrict x,
                              T* __restrict out_row) {
    const int nx = res[0];
    const T* u0 = up[0].data() + base;
    const T* xr = x + base;
    T* o = out_row;
    const int i0 = std::max(lo, 1), i1 = std::min(hi, nx - 1);
    bool inner = true;  // the row has neighbour rows on both sides along every other axis
    for (int a = 1; a < D; ++a) inner = inner && c[a] > 0 && c[a] + 1 < res[a];
    if (inner) {
        // All the terms of a cell in one pass, in the order of the passes below (the same bits):
        // one sweep of the row instead of 2D - 1, and at 256^3 the double apply moved 30 % more
        // GB/s (docs/performance.md).
        const T* u1 = up[1].data() + base;
        const T* u2 = D > 2 ? up[size_t(D - 1)].data() + base : u1;
        const Index s1 = stride[1], s2 = D > 2 ? stride[size_t(D - 1)] : 0;
        auto outer = [&](int i, T sum) {
            sum += u1[i - s1] * xr[i - s1];
            sum += u1[i] * xr[i + s1];
            if constexpr (D > 2) {
                sum += u2[i - s2] * xr[i - s2];
                sum += u2[i] * xr[i + s2];
            }
            return sum;
        };
        if (lo == 0) o[0] = outer(0, nx > 1 ? u0[0] * xr[1] : T(0));
        for (int i = i0; i < i1; ++i) o[i] = outer(i, u0[i - 1] * xr[i - 1] + u0[i] * xr[i + 1]);
        if (hi == nx && nx > 1) o[nx - 1] = outer(nx - 1, u0[nx - 2] * xr[nx - 2]);
        return;
    }
    if (lo == 0) o[0] = nx > 1 ? u0[0] * xr[1] : T(0);
    for (int i = i0; i < i1; ++i) o[i] = u0[i - 1] * xr[i - 1] + u0[i] * xr[i + 1];
    if (hi == nx && nx > 1) o[nx - 1] = u0[nx - 2] * xr[nx - 2];
    for (int a = 1; a < D; ++a) {
        const Index st = stride[size_t(a)];
        const T* ua = up[size_t(a)].data() + base;
        if (c[a] > 0)
            for (int i = lo; i < hi; ++i) o[i] += ua[i - st] * xr[i - st];
        if (c[a] + 1 < res[a])
            for (int i = lo; i < hi; ++i) o[i] += ua[i] * xr[i + st];
    }
}

}  // namespace aq
