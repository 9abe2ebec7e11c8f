// Where the multigrid's levels lie (see multigrid.h): each holds a box of its grid, the finest
// the unknowns' bounding box, and the storage is made anew only when the boxes change.
#include "multigrid.h"

#include "big_array.h"

#include <algorithm>
#include <utility>

namespace aq {

namespace {

// The grid's flat index of the first cell of row `row` of a level's box (res, its origin org in a
// grid of size full), or -1 for a row past the grid's far side.
template <int D> Index grid_row_start(const IVec<D>& res, const IVec<D>& org, const IVec<D>& full, Index row) {
    IVec<D> c = GridShape<D>::unflat(res, row * res[0]);
    c += org;
    for (int a = 1; a < D; ++a)
        if (c[a] >= full[a]) return -1;
    return GridShape<D>::flat(full, c);
}

}  // namespace

template <int D> void MultigridPreconditioner<D>::allocate(Level& L, const IVec<D>& res) {
    L.res = res;
    L.n = GridShape<D>::count(res);
    Index s = 1;
    for (int a = 0; a < D; ++a) { L.stride[size_t(a)] = s; s *= res[a]; }
    const size_t n = size_t(L.n);
    assign_large(L.diag, n, 0.f);
    assign_large(L.inv_diag, n, 0.f);
    for (int a = 0; a < D; ++a) {
        assign_large(L.up[size_t(a)], n, 0.f);
        assign_large(L.wfar[size_t(a)], n, 0.25f);
    }
    assign_large(L.active, n, char(0));
    assign_large(L.anchored, n, char(0));
    assign_large(L.x, n, 0.f);
    assign_large(L.b, n, 0.f);
    assign_large(L.r, n, 0.f);
    L.written.clear();
    L.span.clear();
}

// The levels of a grid, halved down to at most coarsest_cells cells: as many as for levels that
// held their whole grids, so that the hierarchy does not depend on where the liquid is. Each
// holds a box of its grid, placed by place_levels.
template <int D> void MultigridPreconditioner<D>::build_levels(const IVec<D>& res0) {
    if (!levels_.empty() && levels_[0].full == res0) return;  // same grid: the storage is reused
    levels_.clear();
    IVec<D> res = res0;
    for (;;) {
        Level L;
        L.full = res;
        levels_.push_back(std::move(L));
        if (GridShape<D>::count(res) <= opt_.coarsest_cells || (res.array() <= 1).all()) break;
        res = (res.array() + 1) / 2;
    }
}

namespace {

// A level's box [lo, hi) of its grid (size full; hi exclusive), with its origin even (so that a
// cell's block is its box coordinates halved plus a constant, as in the grid, and its colour the
// parity of its box coordinates' sum), and odd along every axis but the slowest, so that the
// parity of a cell's flat index in the box is its colour: a slab's cells of one colour are every
// other cell (the smoother's slab runs; multigrid_smooth.cpp). That may take it one cell past the
// grid's far side: such a cell is never active.
template <int D> std::pair<IVec<D>, IVec<D>> level_box(IVec<D> lo, IVec<D> hi, const IVec<D>& full) {
    for (int a = 0; a < D; ++a) {
        lo[a] = std::max(0, lo[a]) & ~1;
        hi[a] = std::clamp(hi[a], lo[a] + 1, full[a]);
        if (a < D - 1 && (hi[a] - lo[a]) % 2 == 0) hi[a] += 1;
    }
    return {lo, IVec<D>(hi - lo)};
}

}  // namespace

// The finest level's box: the unknowns' bounding box, 2 cells wider on each side (the liquid
// moves about a cell a step, and a new box means new storage). A free surface's liquid is a
// fraction of its grid, and the levels' rows are then the liquid's, next to each other in memory:
// at 128^3 the dam break's finest rows were 32 active cells every 128, and its V-cycle 1.6x slower
// than with the boxes (docs/performance.md).
template <int D> std::pair<IVec<D>, IVec<D>> MultigridPreconditioner<D>::finest_box(const PoissonSystem<D>& A) {
    const IVec<D> full = A.grid().res;
    const auto& spans = A.spans();
    IVec<D> lo = full, hi = IVec<D>::Zero();  // hi exclusive
    IVec<D> c = IVec<D>::Zero();
    for (size_t row = 0; row < spans.size(); ++row, GridShape<D>::next_row(full, c)) {
        const auto [x0, x1] = spans[row];
        if (x0 >= x1) continue;
        lo[0] = std::min(lo[0], x0);
        hi[0] = std::max(hi[0], x1);
        for (int a = 1; a < D; ++a) {
            lo[a] = std::min(lo[a], c[a]);
            hi[a] = std::max(hi[a], c[a] + 1);
        }
    }
    if ((hi.array() <= lo.array()).any()) { lo.setZero(); hi = IVec<D>::Ones(); }  // no unknowns
    constexpr int slack = 2;
    return level_box<D>(IVec<D>(lo.array() - slack), IVec<D>(hi.array() + slack), full);
}

// New boxes only when the unknowns leave the finest one, or fill much less of it than a new one.
// A coarse level's box holds the blocks of the finer box's cells and one more on each side (the
// far block a cell interpolates from, which the grid has unless at its side), so that prolong_add
// and restrict_to find in the box every block they would in the grid.
template <int D> void MultigridPreconditioner<D>::place_levels(const PoissonSystem<D>& A) {
    build_levels(A.grid().res);
    Level& L = levels_[0];
    const auto [org, res] = finest_box(A);
    const bool fresh = L.x.empty();
    const bool inside = !fresh && (org.array() >= L.org.array()).all() && ((org + res).array() <= (L.org + L.res).array()).all();
    if (inside && double(L.n) <= 1.5 * double(GridShape<D>::count(res))) return;
    L.org = org;
    allocate(L, res);
    L.grid_start.resize(size_t(L.n / L.res[0]));
    for (Index row = 0; row < Index(L.grid_start.size()); ++row)
        L.grid_start[size_t(row)] = grid_row_start<D>(L.res, L.org, L.full, row);
    for (size_t l = 1; l < levels_.size(); ++l) {
        const Level& f = levels_[l - 1];
        Level& c = levels_[l];
        const auto [corg, cres] = level_box<D>(IVec<D>(f.org.array() / 2 - 1), IVec<D>((f.org + f.res).array() / 2 + 2), c.full);
        c.org = corg;
        allocate(c, cres);
    }
    for (Level& V : levels_) V.solo = V.n <= opt_.solo_cells;
}

#define AQ_LEVELS(D)                                                                                                    \
    template void MultigridPreconditioner<D>::allocate(Level&, const IVec<D>&);                                         \
    template void MultigridPreconditioner<D>::build_levels(const IVec<D>&);                                             \
    template std::pair<IVec<D>, IVec<D>> MultigridPreconditioner<D>::finest_box(const PoissonSystem<D>&);               \
    template void MultigridPreconditioner<D>::place_levels(const PoissonSystem<D>&);
AQ_LEVELS(2)
AQ_LEVELS(3)
#undef AQ_LEVELS

}  // namespace aq
