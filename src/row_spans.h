// Where the cells of a kind lie, row by row (the cells below a threshold, the unknowns, the
// active cells of a level), and which faces can touch them: for the loops over faces near the
// liquid, which skip the rest of each row of the face grid instead of testing its faces one by
// one (docs/performance.md).
#pragma once
#include "grid.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace aq {

// Per row of nx points along x (the n points in rows, flat index row * nx + x), the range
// [lo, hi) that holds the points where in(i) holds (lo = hi: none), the rows in parallel.
template <class In> std::vector<std::pair<int, int>> row_ranges(Index n, int nx, In&& in) {
    const Index rows = n / nx;
    std::vector<std::pair<int, int>> span(size_t(rows), {0, 0});
#pragma omp parallel for schedule(static)
    for (Index row = 0; row < rows; ++row) {
        const Index base = row * nx;
        int lo = 0, hi = nx;
        while (lo < nx && !in(base + lo)) ++lo;
        while (hi > lo && !in(base + hi - 1)) --hi;
        span[size_t(row)] = {lo, hi};
    }
    return span;
}

// Per row of cells along x, the range that holds its cells with phi < threshold.
template <int D> std::vector<std::pair<int, int>> cell_row_spans(const CellField<D>& phi, Real threshold) {
    return row_ranges(phi.shape.n_cells(), phi.shape.res[0], [&](Index i) { return phi[i] < threshold; });
}

// The range [x0, x1) of the row of axis-a faces whose first face is c (c[0] = 0; row: its index
// among the face grid's rows) that holds every face with a cell in cell_row_spans: a face of
// axis 0 lies between cells x - 1 and x of one row of cells, any other between two rows.
template <int D>
std::pair<int, int> face_row_range(const IVec<D>& res, const std::vector<std::pair<int, int>>& spans, int a, Index row,
                                   const IVec<D>& c) {
    if (a == 0) {
        const auto [lo, hi] = spans[size_t(row)];
        return lo < hi ? std::pair<int, int>{lo, hi + 1} : std::pair<int, int>{0, 0};
    }
    int lo = res[0], hi = 0;
    for (int side = 0; side < 2; ++side) {  // the rows of cells below and above the faces along a
        IVec<D> cell = c;
        cell[a] -= 1 - side;
        if (cell[a] < 0 || cell[a] >= res[a]) continue;
        const auto [l, h] = spans[size_t(GridShape<D>::flat(res, cell) / res[0])];
        if (l >= h) continue;
        lo = std::min(lo, l);
        hi = std::max(hi, h);
    }
    return lo < hi ? std::pair<int, int>{lo, hi} : std::pair<int, int>{0, 0};
}

// f(c, i) for the points of each row's range (ranges: one per row along x of a box of resolution
// r; c the point's coordinates, i its flat index), the rows shared among the threads.
template <int D, class F> void for_each_in_row_ranges(const IVec<D>& r, const std::vector<std::pair<int, int>>& ranges, F&& f) {
#pragma omp parallel for schedule(static)
    for (Index row = 0; row < Index(ranges.size()); ++row) {
        const auto [x0, x1] = ranges[size_t(row)];
        if (x0 >= x1) continue;
        IVec<D> c = GridShape<D>::unflat(r, row * r[0]);
        for (int x = x0; x < x1; ++x) {
            c[0] = x;
            f(static_cast<const IVec<D>&>(c), row * r[0] + x);
        }
    }
}

// f(c, f) for the faces of axis a (c: coordinates in the face grid, f: flat index) in each row's
// face_row_range of spans, the rows shared among the threads in order, as a parallel loop over
// the face grid would, without the faces that cannot touch a cell of the spans.
template <int D, class F>
void for_each_face_near(const IVec<D>& res, const std::vector<std::pair<int, int>>& spans, int a, F&& f) {
    IVec<D> fr = res;
    fr[a] += 1;
    const Index rows = GridShape<D>::count(fr) / fr[0];
#pragma omp parallel for schedule(static)
    for (Index row = 0; row < rows; ++row) {
        IVec<D> c = GridShape<D>::unflat(fr, row * fr[0]);
        const auto [x0, x1] = face_row_range<D>(res, spans, a, row, c);
        for (int x = x0; x < x1; ++x) {
            c[0] = x;
            f(static_cast<const IVec<D>&>(c), row * fr[0] + x);
        }
    }
}

}  // namespace aq
