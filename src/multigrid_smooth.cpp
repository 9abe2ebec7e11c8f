// The multigrid smoother (see multigrid.h): red-black Gauss-Seidel as a wavefront over the
// threads' bands of slabs, and the extra sweeps on the boundary cells.
#include "multigrid.h"

#include "multigrid_team.h"
#include "smooth_kernels.h"
#include "stencil_row.h"
#include "wavefront.h"

#include <algorithm>

namespace aq {

using namespace mg;

// The threads' bands of slabs (along the slowest axis) for the smoother, the residual and the
// prolongation, split so that each holds about the same work: a row costs its span and a little
// more. A free surface's liquid lies mostly in some slabs (a pool at the bottom of a 2D box holds
// every liquid row of the lower threads'), and an even split of the slabs left one thread twice
// the other's work: casa's smoothing took 22.7 against 13.3 ms (docs/performance.md). The bands
// never change a result: the kernels that use them give every cell the same operations whatever
// thread runs it. Sized for omp_get_max_threads(); a team of another size splits evenly.
template <int D> void MultigridPreconditioner<D>::find_bands(Level& L) const {
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    const int slabs = L.res[D - 1], nx = L.res[0];
    const Index rows_per_slab = L.stride[size_t(D - 1)] / nx;
    std::vector<double> work(size_t(slabs) + 1, 0);  // prefix sums of the slabs' work
    for (int k = 0; k < slabs; ++k) {
        double w = 0;
        for (Index row = k * rows_per_slab; row < (k + 1) * rows_per_slab; ++row) {
            const auto [lo, hi] = L.span[size_t(row)];
            w += 4 + (hi > lo ? hi - lo + 16 : 0);
        }
        work[size_t(k) + 1] = work[size_t(k)] + w;
    }
    L.bands = balanced_bands(work, threads);
}

// One Gauss-Seidel half-sweep over the cells of one colour ((sum of coordinates) % 2 == color)
// of one row (c: its first cell's coordinates). Cells of one colour only read the other, so rows
// may go in any order with the same result. A row with all its neighbour rows updates the colour's
// cells only (colour_run_2d/3d); a row on a side of the box computes the update of all its cells
// with the shared row kernel into a row of scratch, then keeps its colour's (the discarded half
// reads cells that other rows may be writing, and none of it is used).
template <int D> void MultigridPreconditioner<D>::smooth_row(const Level& L, Index row, const IVec<D>& c, int color) const {
    const auto [lo, hi] = L.span[size_t(row)];
    if (lo >= hi) return;
    const int nx = L.res[0];
    int parity = color;
    bool inner = nx > 2;  // a row with both neighbour rows along every other axis
    for (int a = 1; a < D; ++a) {
        parity += c[a];
        inner = inner && c[a] > 0 && c[a] + 1 < L.res[a];
    }
    const Index base = row * nx;
    float* x = L.x.data();
    const float* inv = L.inv_diag.data() + base;
    const float* b = L.b.data() + base;
    const int first = lo + ((lo + parity) & 1);
    if (!inner) {
        float* t = row_scratch(nx);
        neighbour_sum_row<float, D>(L.up, L.stride, L.res, c, base, lo, hi, x, t);
        for (int i = first; i < hi; i += 2) x[base + i] = (b[i] - t[i]) * inv[i];  // 0 where inactive
        return;
    }
    // Any other row: neighbour_sum_row's sums, term for term in its order (the same bits), for the
    // colour's cells only, so half the arithmetic.
    float* xr = x + base;
    const float* u0 = L.up[0].data() + base;
    std::array<const float*, D> ua{};
    std::array<Index, D> st{};
    for (int a = 1; a < D; ++a) {
        ua[size_t(a)] = L.up[size_t(a)].data() + base;
        st[size_t(a)] = L.stride[size_t(a)];
    }
    auto others = [&](int i, float s) {  // the terms along the axes other than x
        for (int a = 1; a < D; ++a) {
            s += ua[size_t(a)][i - st[size_t(a)]] * xr[i - st[size_t(a)]];
            s += ua[size_t(a)][i] * xr[i + st[size_t(a)]];
        }
        return s;
    };
    int i = first;
    if (i == 0) {
        xr[0] = (b[0] - others(0, u0[0] * xr[1])) * inv[0];
        i = 2;
    }
    const int end = std::min(hi, nx - 1);
    if (i < end) {
        if constexpr (D == 2) i = colour_run_2d(i, end, u0, ua[1], st[1], b, inv, xr);
        else i = colour_run_3d(i, end, u0, ua[1], st[1], ua[2], st[2], b, inv, xr);
    }
    if (i == nx - 1 && hi == nx) xr[i] = (b[i] - others(i, u0[i - 1] * xr[i - 1])) * inv[i];
}

// One half-sweep over the whole level, its rows shared among the team.
template <int D> void MultigridPreconditioner<D>::smooth(const Level& L, int color) const {
    band_rows<D>(L.res, L.bands, L.solo, [&](Index row, const IVec<D>& c) { smooth_row(L, row, c, color); });
}

// One half-sweep over slab k: the rows whose coordinate along the slowest axis is k (a row in 2D,
// a plane of rows in 3D).
//
// A 3D slab with both neighbour slabs, in a level odd along x and y (every level's box is;
// place_levels), is
// one run of every other cell from its first active row's span to its last's: a cell's colour is
// then the parity of its flat index, and the cells between the rows' spans are inactive (x stays
// 0: b and the inverse diagonal are 0 there) or outside the level's grid, whose couplings with
// the rows' ends are 0, so every active cell takes colour_run_3d's terms in its order, those of
// its missing neighbours adding zeros: the same values. The rows of the liquid are short (32
// cells of the dam break at 128^3) and a row's set-up cost as much as its cells; one run a slab
// took the smoothing from about 2.4 to 1.1 ns a cell (docs/performance.md).
template <int D> void MultigridPreconditioner<D>::smooth_slab(const Level& L, int k, int color) const {
    const Index rows = L.stride[size_t(D - 1)] / L.res[0];
    if constexpr (D == 3) {
        if ((L.res[0] & 1) && (L.res[1] & 1) && k > 0 && k + 1 < L.res[2]) {
            Index r0 = Index(k) * rows, r1 = Index(k + 1) * rows;
            while (r0 < r1 && L.span[size_t(r0)].first >= L.span[size_t(r0)].second) ++r0;
            while (r1 > r0 && L.span[size_t(r1 - 1)].first >= L.span[size_t(r1 - 1)].second) --r1;
            if (r0 == r1) return;
            const int nx = L.res[0];
            const Index base = Index(k) * L.stride[2];  // the slab's first cell; a slab's size is odd
            const int lo = int((r0 - Index(k) * rows) * nx + L.span[size_t(r0)].first);
            const int hi = int((r1 - 1 - Index(k) * rows) * nx + L.span[size_t(r1 - 1)].second);
            const int first = lo + ((lo + int(base & 1) + color) & 1);  // flat index parity = colour
            colour_run_3d(first, hi, L.up[0].data() + base, L.up[1].data() + base, L.stride[1], L.up[2].data() + base,
                          L.stride[2], L.b.data() + base, L.inv_diag.data() + base, L.x.data() + base);
            return;
        }
    }
    IVec<D> c = IVec<D>::Zero();
    c[D - 1] = k;
    for (Index row = Index(k) * rows; row < Index(k + 1) * rows; ++row, GridShape<D>::next_row(L.res, c)) smooth_row(L, row, c, color);
}

// `half` half-sweeps, colours alternating from `color`: as a wavefront over the slabs
// (wavefront.h), each thread in its band. Bands too narrow for the depth split it into chunks;
// fewer than 4 slabs a thread fall back to whole half-sweeps.
template <int D> void MultigridPreconditioner<D>::smooth_sweeps(const Level& L, int color, int half) const {
    const int slabs = L.res[D - 1];
    const auto [threads, t] = team_size_and_rank(L.solo);
    int narrowest = slabs;
    const auto [a, b] = band_of(L.bands, slabs, t, threads, &narrowest);
    const int depth = threads == 1 ? half : std::min(half, narrowest / 2);
    if (!opt_.wavefront || depth < 2) {
        for (int h = 0; h < half; ++h) smooth(L, color ^ (h & 1));
        return;
    }
    wavefront_sweeps(slabs, a, b, threads, half, depth, [&](int k, int h) { smooth_slab(L, k, color ^ (h & 1)); });
}

// Gauss-Seidel over the boundary cells in list order (forward, pre-smoothing) or reverse
// (post-smoothing: the adjoint, which keeps the V-cycle symmetric). Serial: the order matters.
template <int D> void MultigridPreconditioner<D>::smooth_boundary(const Level& L, bool forward) const {
    team_single(L.solo, [&] { smooth_boundary_serial(L, forward); });
}

template <int D> void MultigridPreconditioner<D>::smooth_boundary_serial(const Level& L, bool forward) const {
    const Index nb = Index(L.boundary.size());
    for (int sweep = 0; sweep < opt_.boundary_sweeps; ++sweep)
        for (Index k = 0; k < nb; ++k) {
            const Index q = L.boundary[size_t(forward ? k : nb - 1 - k)];
            Index rest = q;
            float s = L.b[size_t(q)];
            for (int a = 0; a < D; ++a) {
                const int ca = int(rest % L.res[a]);
                rest /= L.res[a];
                const Index st = L.stride[size_t(a)];
                if (ca > 0) s -= L.up[size_t(a)][size_t(q - st)] * L.x[size_t(q - st)];
                if (ca + 1 < L.res[a]) s -= L.up[size_t(a)][size_t(q)] * L.x[size_t(q + st)];
            }
            L.x[size_t(q)] = s * L.inv_diag[size_t(q)];
        }
}

#define AQ_SMOOTHER(D)                                                                                                  \
    template void MultigridPreconditioner<D>::find_bands(Level&) const;                                                 \
    template void MultigridPreconditioner<D>::smooth_row(const Level&, Index, const IVec<D>&, int) const;              \
    template void MultigridPreconditioner<D>::smooth(const Level&, int) const;                                         \
    template void MultigridPreconditioner<D>::smooth_slab(const Level&, int, int) const;                               \
    template void MultigridPreconditioner<D>::smooth_sweeps(const Level&, int, int) const;                             \
    template void MultigridPreconditioner<D>::smooth_boundary(const Level&, bool) const;                               \
    template void MultigridPreconditioner<D>::smooth_boundary_serial(const Level&, bool) const;
AQ_SMOOTHER(2)
AQ_SMOOTHER(3)
#undef AQ_SMOOTHER

}  // namespace aq
