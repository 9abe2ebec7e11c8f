// The V-cycle's team helpers, shared by multigrid.cpp and multigrid_smooth.cpp.
//
// The V-cycle runs inside one parallel region (apply). Each kernel shares its loop among the
// threads of that region (an orphaned `omp for`, one barrier at its end) instead of opening a
// region of its own: a fork and a join cost microseconds, and a V-cycle at 256^2 opened about 140
// regions (docs/performance.md). A level of at most MultigridOptions::solo_cells cells is too
// small to share; one thread runs it and everything below it (solo: plain loops, no work-sharing)
// while the others wait. Either way every cell gets the same operations in the same order, so the
// result does not depend on the number of threads.
#pragma once
#include "grid.h"
#include "ordered_sum.h"

#include <algorithm>
#include <utility>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace aq::mg {

template <class F> void team_for(Index n, bool solo, F&& f) {
    if (solo) {
        for (Index i = 0; i < n; ++i) f(i);
        return;
    }
#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) f(i);
}

// f() on one thread of the team (the caller when solo), the others waiting at its end.
template <class F> void team_single(bool solo, F&& f) {
    if (solo) {
        f();
        return;
    }
#pragma omp single
    f();
}

// v = 0, shared among the team in blocks.
inline void team_zero(std::vector<float>& v, bool solo) {
    constexpr Index block = 1 << 14;
    const Index n = Index(v.size()), blocks = (n + block - 1) / block;
    team_for(blocks, solo, [&](Index k) { std::fill(v.begin() + k * block, v.begin() + std::min(n, (k + 1) * block), 0.f); });
}

// v = 0 within the rows' spans of a level (span: its rows' ranges; nx cells a row), shared
// among the team.
inline void team_span_zero(std::vector<float>& v, const std::vector<std::pair<int, int>>& span, int nx, bool solo) {
    team_for(Index(span.size()), solo, [&](Index row) {
        const auto [lo, hi] = span[size_t(row)];
        if (lo < hi) std::fill(v.begin() + row * nx + lo, v.begin() + row * nx + hi, 0.f);
    });
}

// f(c, i) for the active cells i of one row (row: its index among the rows along x, span: the
// range that holds its active cells), c the cell's coordinates.
template <int D, class F>
void for_each_active_in_row(const IVec<D>& res, const std::pair<int, int>& span, const std::vector<char>& active, Index row,
                            F&& f) {
    const auto [lo, hi] = span;
    if (lo >= hi) return;
    IVec<D> c = GridShape<D>::unflat(res, row * res[0]);  // the row's first cell
    for (int x = lo; x < hi; ++x) {
        const Index i = row * res[0] + x;
        if (!active[size_t(i)]) continue;
        c[0] = x;
        f(c, i);
    }
}

// A row of scratch for the calling thread, at least n long: the smoother's neighbour sums, which
// stay in the cache instead of going through an array of the whole level (docs/performance.md).
inline float* row_scratch(int n) {
    thread_local std::vector<float> row;
    if (row.size() < size_t(n)) row.resize(size_t(n));
    return row.data();
}

// Calls f(row, c) for every row of a box (the cells along axis 0 that share the other
// coordinates), shared among the team; c holds the row's coordinates with c[0] = 0.
template <int D, class F> void for_each_row(const IVec<D>& res, bool solo, F&& f) {
    Index rows = 1;
    for (int a = 1; a < D; ++a) rows *= res[a];
    if (solo) {
        for_rows<D>(res, 0, rows, f);
        return;
    }
    const auto [lo, hi] = my_static_share(rows);  // the rows an `omp for` would give this thread
    for_rows<D>(res, lo, hi, f);
#pragma omp barrier
}

// The calling thread's share of the team (1 and 0 when the level is solo).
inline std::pair<int, int> team_size_and_rank(bool solo) {
#ifdef _OPENMP
    if (!solo) return {omp_get_num_threads(), omp_get_thread_num()};
#endif
    (void)solo;
    return {1, 0};
}

// Thread t's band of slabs [first, second) among `threads` (bands: find_bands' split, used when
// it was made for this many threads; otherwise an even split), and the narrowest band's width.
inline std::pair<int, int> band_of(const std::vector<int>& bands, int slabs, int t, int threads, int* narrowest) {
    if (bands.size() != size_t(threads) + 1) {
        const auto [a, b] = static_share(Index(slabs), threads, t);
        if (narrowest) *narrowest = slabs / threads;
        return {int(a), int(b)};
    }
    if (narrowest) {
        *narrowest = slabs;
        for (int k = 0; k < threads; ++k) *narrowest = std::min(*narrowest, bands[size_t(k) + 1] - bands[size_t(k)]);
    }
    return {bands[size_t(t)], bands[size_t(t) + 1]};
}

// f(row, c) for every row of the calling thread's band of slabs (every row when solo), c the
// row's first cell's coordinates; then a barrier, as an `omp for` would end with.
template <int D, class F>
void band_rows(const IVec<D>& res, const std::vector<int>& bands, bool solo, F&& f) {
    const auto [threads, t] = team_size_and_rank(solo);
    const auto [a, b] = band_of(bands, res[D - 1], t, threads, nullptr);
    const Index rows_per_slab = GridShape<D>::count(res) / res[D - 1] / res[0];
    for_rows<D>(res, a * rows_per_slab, b * rows_per_slab, f);
    if (threads > 1) {
#pragma omp barrier
    }
}

}  // namespace aq::mg
