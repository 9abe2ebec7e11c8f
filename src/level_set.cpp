// Level-set geometry (see level_set.h).
#include "level_set.h"

#include "big_array.h"
#include "interpolate.h"
#include "ordered_sum.h"
#include "row_spans.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace aq {

namespace {

// Distance from cell c (next to a sign change) to the interface: phi / |grad phi| with central
// differences (exact for a linear phi, SPEC §1 step 3), capped by the nearest crossing found
// along an axis by linear interpolation (the interface is at most that far away).

template <int D> Real interface_distance(const CellField<D>& phi, const IVec<D>& c) {
    const GridShape<D>& g = phi.shape;
    const Real p = phi(c);
    if (p == 0) return 0;
    Real nearest = std::numeric_limits<Real>::max();
    for (int a = 0; a < D; ++a) {
        for (int s = -1; s <= 1; s += 2) {
            IVec<D> n = c;
            n[a] += s;
            if (!g.inside(n)) continue;
            const Real q = phi(n);
            if ((p < 0) != (q < 0)) nearest = std::min(nearest, g.h * p / (p - q));
        }
    }
    if (nearest == std::numeric_limits<Real>::max()) return -1;  // not next to the interface
    const Real grad = gradient(phi, c).norm();
    return grad > 1e-12 ? std::min(std::abs(p) / grad, nearest) : nearest;
}

// Cells where phi is not resolved: an axis second difference above h |grad phi| / 2, i.e. a
// level-set curvature radius under about 2 h (a kink, a sheet or filament a cell or two thick,
// the union of particle spheres of Enright et al. 2002). A cubic through such data over- or
// undershoots and moves the zero level (a one-cell sheet thickens by ~0.1 h per call), so the
// closest points are not used there.
template <int D> std::vector<char> rough_cells(const CellField<D>& phi, const std::vector<char>& band) {
    const GridShape<D>& g = phi.shape;
    std::vector<char> rough(size_t(g.n_cells()), 0);
    for_each_cell(g, [&](const IVec<D>& c, Index i) {
        if (!band[size_t(i)]) return;
        Real s = 0;
        for (int a = 0; a < D; ++a) {
            if (c[a] == 0 || c[a] == g.res[a] - 1) continue;
            s = std::max(s, std::abs(phi(c + unit<D>(a)) - 2 * phi[i] + phi(c - unit<D>(a))));
        }
        rough[size_t(i)] = s > 0.5 * g.h * gradient(phi, c).norm();
    });
    return rough;
}

// Chopp (2001, "Some improvements of the fast marching method", §3): the closest point to x0 on
// the zero level of a C1 piecewise cubic interpolant of phi, by his two-part Newton step
//   delta1 = -p(x) grad p / |grad p|^2                               (onto the zero level)
//   delta2 = (x0 - x) - ((x0 - x).grad p / |grad p|^2) grad p        (along it, towards x0)
// from x = x0. Chopp's bicubic takes its node slopes from second-order differences (that is
// Catmull-Rom); its O(h^3) zero level moves by ~1e-4 h per call at R/h = 16, which repeated
// reinitialization accumulates (curvature off by 5 % after 20 calls), so we use the Hermite
// cubic with fourth-order slopes (sample_hermite_smooth, 6^D samples, 100x less drift).
// Returns the distance |x0 - x*|, or -1 when the iteration does not converge within r_max,
// leaves the box of cell centres, crosses the zero level on the way (x* is then not the
// closest point), or ends where the interpolant is not trusted; the caller then falls back to
// first order (Chopp's fallback too).
template <int D>
Real closest_point_distance(const CellField<D>& phi, const std::vector<char>& rough, const Vec<D>& x0, Real r_max) {
    const GridShape<D>& g = phi.shape;
    const Vec<D> lo = g.cell_center(IVec<D>::Zero());
    const Vec<D> hi = g.cell_center(g.res - IVec<D>::Ones());
    // The zero-level residual must be tiny; the tangential position need not be, since the
    // distance is stationary at the closest point (an offset e changes it by O(e^2 / h)).
    const Real tol_normal = 1e-9 * g.h, tol_tangent = 1e-6 * g.h;
    constexpr int n_iterations = 20;
    Vec<D> x = x0;
    Real p0 = 0;
    for (int it = 0; it < n_iterations; ++it) {
        Vec<D> grad;
        const Real p = sample_hermite_smooth(phi, x, &grad);
        if (it == 0) p0 = p;
        const Real g2 = grad.squaredNorm();
        if (!(g2 > 1e-12)) return -1;
        const Vec<D> delta1 = -p / g2 * grad;
        const Vec<D> r = x0 - x;
        const Vec<D> delta2 = r - r.dot(grad) / g2 * grad;
        Vec<D> step = delta1 + delta2;
        const Real len = step.norm();
        if (len > g.h) step *= g.h / len;  // no jumps across the band from a flat spot
        x += step;
        if ((x - x0).squaredNorm() > r_max * r_max) return -1;
        if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) return -1;
        if (delta1.norm() < tol_normal && delta2.norm() < tol_tangent) {
            const Real p_mid = sample_hermite_smooth<D>(phi, (x0 + x) / 2);
            if ((p_mid < 0) != (p0 < 0)) return -1;
            // The interpolant is only trusted where the data is smooth (see rough_cells) and its
            // 6^D stencil lies inside the grid (clamped samples bend it near the walls, which
            // thickens a film on a wall by ~0.1 h per call).
            const Vec<D> gx = cell_coords(g, x);
            IVec<D> lo_c, hi_c;
            for (int a = 0; a < D; ++a) {
                const int base = int(std::floor(gx[a]));
                if (base < 2 || base + 3 > g.res[a] - 1) return -1;
                lo_c[a] = base - 1;
                hi_c[a] = base + 2;
            }
            bool smooth = true;
            for_each_in_box<D>(lo_c, hi_c, [&](const IVec<D>& c) { smooth = smooth && !rough[size_t(g.index(c))]; });
            return smooth ? (x - x0).norm() : -1;
        }
    }
    return -1;
}

// Godunov upwind solution of |grad d| = 1 from the neighbour minima (Zhao 2005); m is sorted
// in place (a sorting network: the same order std::sort gives, without its call).
template <int D> Real eikonal_update(Real m[D], Real h) {
    auto order = [&](int i, int j) { if (m[j] < m[i]) std::swap(m[i], m[j]); };
    if constexpr (D == 2) {
        order(0, 1);
    } else {
        order(0, 1);
        order(1, 2);
        order(0, 1);
    }
    Real u = m[0] + h;
    for (int k = 1; k < D && u > m[k]; ++k) {
        // Solve sum_{j<=k} (u - m_j)^2 = h^2 for the larger root.
        Real s = 0, s2 = 0;
        for (int j = 0; j <= k; ++j) { s += m[j]; s2 += m[j] * m[j]; }
        const Real n = k + 1;
        const Real disc = s * s - n * (s2 - h * h);
        u = (s + std::sqrt(std::max(disc, Real(0)))) / n;
    }
    return u;
}

// One fast-sweeping pass (Zhao 2005) over a grid of resolution res, with axis a running down
// when bit a of dirs is set: Gauss-Seidel in place. Each update reads the one before it along x,
// so a plain row is a chain of dependent square roots and divisions; this loop was most of a
// reinitialization's cost. Rows along x are therefore taken k_skew at a time, each one cell
// behind the row before it in the sweep: cell (x, y) then still comes after (x -+ 1, y) and
// (x, y -+ 1) and before (x +- 1, y) and (x, y +- 1), which is all the sweep's order means
// (Detrixhe, Gibou, Min 2013 use the same fact across hyperplanes), so the result is the very
// bits of the plain order, while the k_skew independent chains overlap in the processor.
//
// span[row] (rows numbered by flat index / nx) holds the x range outside which every cell of the
// row is fixed; the sweep visits only the blocks' union of those ranges (the narrow band).
//
// changed[row] is the number of the last sweep (of the call's 2^D n_rounds, counted from 0) in
// which a cell of the row got smaller, -1 before the first. A block whose rows and their
// neighbours along the outer axes have not changed since the previous sweep is skipped: each of
// its cells would read the very values of its last update, whose minimum it already holds, so
// the visit could not change it (the "locking" of Bak, McLaughlin and Renzi 2010). The skip is
// exact, and most of the second round's blocks, which only confirm the first's, are skipped.
template <int D>
void sweep_distance(std::vector<Real>& d, const std::vector<char>& fixed, const std::vector<std::pair<int, int>>& span,
                    const IVec<D>& res, int dirs, int sweep, std::vector<int>& changed, Real h, Real big) {
    constexpr int k_skew = 4;
    Index stride[D];
    for (int a = 0; a < D; ++a) stride[a] = a == 0 ? 1 : stride[a - 1] * res[a - 1];
    const int nx = res[0], ny = res[1];
    const bool x_down = dirs & 1, y_down = (dirs >> 1) & 1;
    Real* dd = d.data();
    const char* fx = fixed.data();
    // The update of cell x of the row at base (y: its index along axis 1; has_lo, has_hi: whether
    // the cell has a neighbour below and above along each outer axis).
    auto update = [&](int x, Index base, int y, const bool* has_lo, const bool* has_hi) {
        const Index i = base + x;
        if (fx[i]) return false;
        Real m[D];
        Real best = big;
        if (x > 0) best = std::min(best, dd[i - 1]);
        if (x < nx - 1) best = std::min(best, dd[i + 1]);
        m[0] = best;
        bool any = best < big;
        best = big;
        if (y > 0) best = std::min(best, dd[i - stride[1]]);
        if (y < ny - 1) best = std::min(best, dd[i + stride[1]]);
        m[1] = best;
        any = any || best < big;
        for (int a = 2; a < D; ++a) {
            best = big;
            if (has_lo[a]) best = std::min(best, dd[i - stride[a]]);
            if (has_hi[a]) best = std::min(best, dd[i + stride[a]]);
            m[a] = best;
            any = any || best < big;
        }
        if (!any) return false;
        const Real u = eikonal_update<D>(m, h);
        if (!(u < dd[i])) return false;
        dd[i] = u;
        return true;
    };
    // The planes (the outer axes, 2 and up) in the sweep's order, and the blocks of k_skew rows
    // in each. In 3D the planes are pipelined over the threads: a group of k_sync blocks of
    // plane q starts once plane q - 1 has done the same group. It then reads that plane's new
    // values, and plane q - 1 has read its neighbours in plane q before they change, which is
    // again the sweep's order: the result is the same on any thread count. (Block by block the
    // planes' cache lines travel between the cores at every step and 2 threads gain nothing;
    // groups of 8 blocks gain about 20 % at 128^3.)
    constexpr int k_sync = 8;
    const Index n_planes = GridShape<D>::count(res) / (Index(nx) * ny);
    const int n_blocks = (ny + k_skew - 1) / k_skew;
    auto plane_at = [&](Index q, Index& plane_base, bool* has_lo, bool* has_hi) {
        plane_base = 0;
        for (int a = 2; a < D; ++a) {
            const int k = int(q % res[a]);
            q /= res[a];
            const int ca = ((dirs >> a) & 1) ? res[a] - 1 - k : k;
            plane_base += ca * stride[a];
            has_lo[a] = ca > 0;
            has_hi[a] = ca < res[a] - 1;
        }
    };
    // Whether a row (its index, y, and the plane's neighbours) may change in this sweep.
    auto stale = [&](Index row, int y, const bool* has_lo, const bool* has_hi) {
        const int since = sweep - 1;
        if (changed[size_t(row)] >= since) return true;
        if (y > 0 && changed[size_t(row - 1)] >= since) return true;
        if (y < ny - 1 && changed[size_t(row + 1)] >= since) return true;
        for (int a = 2; a < D; ++a) {
            const Index rs = stride[a] / nx;
            if (has_lo[a] && changed[size_t(row - rs)] >= since) return true;
            if (has_hi[a] && changed[size_t(row + rs)] >= since) return true;
        }
        return false;
    };
    auto do_block = [&](Index plane_base, int b, const bool* has_lo, const bool* has_hi) {
        const int r0 = b * k_skew, n_rows = std::min(k_skew, ny - r0);
        int ys[k_skew];
        Index bases[k_skew];
        int k0 = nx, k1 = 0;  // the rows' spans, in sweep order (k runs along the sweep)
        bool any_stale = false;
        for (int r = 0; r < n_rows; ++r) {
            ys[r] = y_down ? ny - 1 - (r0 + r) : r0 + r;
            bases[r] = plane_base + ys[r] * stride[1];
            const auto [lo, hi] = span[size_t(bases[r] / nx)];
            if (lo >= hi) continue;
            k0 = std::min(k0, x_down ? nx - hi : lo);
            k1 = std::max(k1, x_down ? nx - lo : hi);
            any_stale = any_stale || stale(bases[r] / nx, ys[r], has_lo, has_hi);
        }
        // (Rows are not skipped one by one: a row's update reads the row before it in the block,
        // which may change in this very sweep.)
        if (k0 >= k1 || !any_stale) return;
        bool row_changed[k_skew] = {};
        for (int t = k0; t < k1 + n_rows - 1; ++t)
            for (int r = 0; r < n_rows; ++r) {
                const int k = t - r;  // row r is r cells behind row 0
                if (k < k0 || k >= k1) continue;
                if (update(x_down ? nx - 1 - k : k, bases[r], ys[r], has_lo, has_hi)) row_changed[r] = true;
            }
        for (int r = 0; r < n_rows; ++r)
            if (row_changed[r]) changed[size_t(bases[r] / nx)] = sweep;
    };
    std::vector<std::atomic<int>> blocks_done(static_cast<size_t>(n_planes));
    for (auto& n : blocks_done) n.store(0, std::memory_order_relaxed);
#pragma omp parallel if (n_planes > 1)
    {
        int n_threads = 1, me = 0;
#ifdef _OPENMP
        n_threads = omp_get_num_threads();
        me = omp_get_thread_num();
#endif
        for (Index q = me; q < n_planes; q += n_threads) {
            Index plane_base;
            bool has_lo[D] = {}, has_hi[D] = {};
            plane_at(q, plane_base, has_lo, has_hi);
            for (int b0 = 0; b0 < n_blocks; b0 += k_sync) {
                const int b1 = std::min(b0 + k_sync, n_blocks);
                if (q > 0)
                    for (int spins = 0; blocks_done[size_t(q - 1)].load(std::memory_order_acquire) < b1;) {
                        if (spins < 256) ++spins;
                        else std::this_thread::yield();  // the other plane's thread is behind
                    }
                for (int b = b0; b < b1; ++b) do_block(plane_base, b, has_lo, has_hi);
                blocks_done[size_t(q)].store(b1, std::memory_order_release);
            }
        }
    }
}

}  // namespace

template <int D> void reinitialize_in_box(CellField<D>& phi, int n_rounds, bool high_order, Real narrow_band) {
    const GridShape<D>& g = phi.shape;
    const Index n = g.n_cells();
    const Real big = std::numeric_limits<Real>::max() / 4;
    std::vector<Real> d;
    assign_large(d, size_t(n), big);
    std::vector<char> fixed(size_t(n), 0);
    // The cells next to a sign change get interface_distance; the test for one comes first, row
    // by row with flat offsets, since at 136^3 nearly all cells have none.
    const int nx = g.res[0];
#pragma omp parallel for schedule(static)
    for (Index row = 0; row < n / nx; ++row) {
        IVec<D> c = g.coord(row * nx);
        Index off[2 * (D - 1)];  // the neighbour rows along the outer axes
        int n_off = 0;
        for (int a = 1; a < D; ++a) {
            const Index sa = GridShape<D>::stride(g.res, a);
            if (c[a] > 0) off[n_off++] = -sa;
            if (c[a] < g.res[a] - 1) off[n_off++] = sa;
        }
        const Real* p = phi.data.data() + row * nx;
        for (int x = 0; x < nx; ++x) {
            const bool neg = p[x] < 0;
            bool next_to = p[x] == 0 || (x > 0 && (p[x - 1] < 0) != neg) || (x < nx - 1 && (p[x + 1] < 0) != neg);
            for (int k = 0; k < n_off && !next_to; ++k) next_to = (p[x + off[k]] < 0) != neg;
            if (!next_to) continue;
            c[0] = x;
            const Real di = interface_distance(phi, c);
            const Index i = row * nx + x;
            if (di >= 0) { d[size_t(i)] = di; fixed[size_t(i)] = 1; }
        }
    }
    // The narrow band (reinitialize): the cells within narrow_band cells (box distance) of a cell
    // next to the interface, which holds every cell nearer than that and all the cells nearer
    // the interface than it, so the sweeps find the same distances there. (Choosing it by
    // |old phi| < narrow_band h instead lets it go stale: a cell clamped at the band's edge keeps
    // that value as the surface comes nearer, where the air's velocity is 0.)
    const Real far = narrow_band * g.h;
    std::vector<char> band_far;
    if (far < std::numeric_limits<Real>::infinity())  // (a band wider than the grid is all of it)
        band_far = dilate_box<D>(g.res, fixed, int(std::ceil(std::min<Real>(narrow_band, g.res.maxCoeff()))));
    if (high_order) {
        // Band: the cells within band_cells (box distance) of a cell next to the interface. It
        // holds the 6^D interpolation stencil of every interface point and the 3^D curvature
        // stencil of the cells next to the interface, so the next call's interpolant and the
        // curvature read only closest-point distances.
        constexpr int band_cells = 3;
        const std::vector<char> band = dilate_box<D>(g.res, fixed, band_cells);
        const Real r_max = (band_cells + 1.5) * std::sqrt(Real(D)) * g.h;
        const std::vector<char> rough = rough_cells(phi, band);  // only read within the band
        // Cells are independent: each reads only the input phi.
#pragma omp parallel for schedule(dynamic, 256)
        for (Index i = 0; i < n; ++i) {
            if (!band[size_t(i)]) continue;
            const Real di = phi[i] == 0 ? 0 : closest_point_distance(phi, rough, g.cell_center(g.coord(i)), r_max);
            if (di < 0) continue;
            // A cell next to the interface keeps its first-order distance when Newton's point is
            // clearly farther (it found another piece of the interface).
            if (fixed[size_t(i)] && di > d[size_t(i)] + 0.25 * g.h) continue;
            d[size_t(i)] = di;
            fixed[size_t(i)] = 1;
        }
    }
    bool any_fixed = std::any_of(fixed.begin(), fixed.end(), [](char f) { return f != 0; });
    if (!any_fixed) return;  // no interface: phi keeps its sign everywhere, nothing to measure from

    // A cell beyond the narrow band is held at `big`, which the sweep skips (a fixed cell) and its
    // neighbours read as no neighbour; it ends at +-far.
    if (!band_far.empty()) {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i)
            if (!band_far[size_t(i)]) fixed[size_t(i)] = 1;
    }
    // Each row's range of cells to sweep (all of it without a band).
    const std::vector<std::pair<int, int>> span = row_ranges(n, nx, [&](Index i) { return !fixed[size_t(i)]; });
    std::vector<int> changed(span.size(), -1);
    for (int round = 0, sweep = 0; round < n_rounds; ++round)
        for (int dirs = 0; dirs < DimTraits<D>::n_corners; ++dirs, ++sweep)
            sweep_distance<D>(d, fixed, span, g.res, dirs, sweep, changed, g.h, big);
    for_each_cell(g, [&](const IVec<D>&, Index i) {
        const Real di = std::min(d[size_t(i)], far);
        phi[i] = phi[i] < 0 ? -di : di;
    });
}

// The domain's sides are walls, not interfaces (SPEC §2), so the distance must not feel them:
// an interface that meets a wall at an angle has its nearest points, for the cells along the
// wall, beyond the wall in the sweep's view. We therefore redistance on a copy padded with
// k_pad layers extrapolated linearly across each side, which continues such an interface
// straight through the wall (exact for a plane; a tilted two-phase still water stays still
// only with it), and copy the interior back.
constexpr int k_pad = 4;

template <int D> void reinitialize(CellField<D>& phi, int n_rounds, bool high_order, Real band_cells) {
    const GridShape<D>& g = phi.shape;
    const GridShape<D> gp(g.res + IVec<D>::Constant(2 * k_pad), g.h, g.origin - Vec<D>::Constant(k_pad * g.h));
    CellField<D> padded(gp);
    // The interior, row by row.
    const int nx = g.res[0];
    IVec<D> rows = g.res;
    rows[0] = 1;
    for_each_point<D>(rows, [&](const IVec<D>& r, Index row) {
        const auto from = phi.data.begin() + row * nx;
        std::copy(from, from + nx, padded.data.begin() + gp.index(IVec<D>(r + IVec<D>::Constant(k_pad))));
    });
    // Axis by axis, so the corner blocks extrapolate values already extrapolated along earlier
    // axes: along axis a the k_pad layers beyond each side, over the whole padded range of the
    // earlier axes and the interior of the later ones (not filled yet). Each cell reads the two
    // interior cells along a next to its side, so the cells of one side are independent.
    for (int a = 0; a < D; ++a) {
        const int n = g.res[a];
        for (const bool low : {true, false}) {
            IVec<D> box = gp.res, lo = IVec<D>::Zero();
            for (int b = a + 1; b < D; ++b) { box[b] = g.res[b]; lo[b] = k_pad; }
            box[a] = k_pad;
            lo[a] = low ? 0 : k_pad + n;
            for_each_point<D>(box, [&](const IVec<D>& q, Index) {
                const IVec<D> c = q + lo;
                const int k = c[a] - k_pad;  // index along a in the original grid
                const int edge = k < 0 ? 0 : n - 1, inner = n > 1 ? (k < 0 ? 1 : n - 2) : edge;
                const int m = k < 0 ? -k : k - (n - 1);  // cells beyond the side
                IVec<D> e = c, in = c;
                e[a] = edge + k_pad;
                in[a] = inner + k_pad;
                padded(c) = padded(e) + m * (padded(e) - padded(in));
            });
        }
    }
    reinitialize_in_box(padded, n_rounds, high_order, band_cells);
    for_each_cell(g, [&](const IVec<D>& c, Index i) { phi[i] = padded(c + IVec<D>::Constant(k_pad)); });
}

template <int D> void extend_distance(CellField<D>& phi, const std::vector<char>& fixed, int n_rounds) {
    const GridShape<D>& g = phi.shape;
    const Index n = g.n_cells();
    if (std::none_of(fixed.begin(), fixed.end(), [](char f) { return f != 0; })) return;
    const Real big = std::numeric_limits<Real>::max() / 4;
    std::vector<Real> d;
    assign_large(d, size_t(n), big);
    for (Index i = 0; i < n; ++i)
        if (fixed[size_t(i)]) d[size_t(i)] = std::abs(phi[i]);
    const std::vector<std::pair<int, int>> span = row_ranges(n, g.res[0], [&](Index i) { return !fixed[size_t(i)]; });
    std::vector<int> changed(span.size(), -1);
    for (int round = 0, sweep = 0; round < n_rounds; ++round)
        for (int dirs = 0; dirs < DimTraits<D>::n_corners; ++dirs, ++sweep)
            sweep_distance<D>(d, fixed, span, g.res, dirs, sweep, changed, g.h, big);
    for (Index i = 0; i < n; ++i)
        if (!fixed[size_t(i)]) phi[i] = phi[i] < 0 ? -d[size_t(i)] : d[size_t(i)];
}

template <int D> Vec<D> gradient(const CellField<D>& phi, const IVec<D>& c) {
    const GridShape<D>& g = phi.shape;
    Vec<D> grad;
    for (int a = 0; a < D; ++a) {
        IVec<D> lo = c, hi = c;
        lo[a] = std::max(c[a] - 1, 0);
        hi[a] = std::min(c[a] + 1, g.res[a] - 1);
        const int span = hi[a] - lo[a];
        grad[a] = span > 0 ? (phi(hi) - phi(lo)) / (span * g.h) : 0;
    }
    return grad;
}

template <int D> Real curvature(const CellField<D>& phi, const IVec<D>& c) {
    // kappa = (|g|^2 tr H - g^T H g) / |g|^3 with central differences: the expanded form of
    // div(grad phi / |grad phi|).
    const GridShape<D>& g = phi.shape;
    // Beyond a domain side phi is continued linearly (walls are not interfaces, SPEC §2): a
    // clamped stencil would halve the gradient there and give a plane meeting a wall a curvature
    // of order 1/h, i.e. a spurious jump sigma/h at every contact line.
    auto at = [&](const IVec<D>& q) {
        IVec<D> e = q;
        for (int a = 0; a < D; ++a) e[a] = std::clamp(q[a], 0, g.res[a] - 1);
        Real v = phi(e);
        for (int a = 0; a < D; ++a) {
            const int m = q[a] - e[a];  // cells beyond the side along a (0 inside)
            if (m == 0 || g.res[a] < 2) continue;
            IVec<D> in = e;
            in[a] -= m > 0 ? 1 : -1;
            v += std::abs(m) * (phi(e) - phi(in));
        }
        return v;
    };
    const Real h = g.h, p0 = phi(c);
    Vec<D> grad;
    Eigen::Matrix<Real, D, D> H;
    for (int a = 0; a < D; ++a) {
        const Real pp = at(c + unit<D>(a)), pm = at(c - unit<D>(a));
        grad[a] = (pp - pm) / (2 * h);
        H(a, a) = (pp - 2 * p0 + pm) / (h * h);
        for (int b = a + 1; b < D; ++b) {
            const IVec<D> ea = unit<D>(a), eb = unit<D>(b);
            H(a, b) = H(b, a) = (at(c + ea + eb) - at(c + ea - eb) - at(c - ea + eb) + at(c - ea - eb)) / (4 * h * h);
        }
    }
    const Real g2 = grad.squaredNorm();
    if (g2 < 1e-12) return 0;
    const Real kappa = (g2 * H.trace() - grad.dot(H * grad)) / (g2 * std::sqrt(g2));
    return std::clamp(kappa, -1 / h, 1 / h);
}

// Every step's metrics list the crossings (the shape error, SPEC §9), rows in parallel in the
// serial order (ordered_lists), so whoever sums over them gets the same bits. Serial, it was 3 %
// of a 256^2 two-phase step.
template <int D> std::vector<Crossing<D>> interface_crossings(const CellField<D>& phi) {
    const GridShape<D>& g = phi.shape;
    const int nx = g.res[0];
    std::array<Index, D> stride{};
    for (int a = 0; a < D; ++a) stride[size_t(a)] = GridShape<D>::stride(g.res, a);
    return ordered_lists<Crossing<D>>(g.n_cells() / nx, [&](Index row, std::vector<Crossing<D>>& xs) {
        IVec<D> c = GridShape<D>::unflat(g.res, row * nx);
        for (int x = 0; x < nx; ++x) {
            c[0] = x;
            const Index i = row * nx + x;
            for (int a = 0; a < D; ++a) {
                if (c[a] + 1 >= g.res[a]) continue;
                const Index j = i + stride[size_t(a)];
                if ((phi[i] < 0) == (phi[j] < 0)) continue;
                const Real theta = phi[i] / (phi[i] - phi[j]);
                xs.push_back({c, a, theta, g.cell_center(c) + theta * g.h * unit<D>(a).template cast<Real>()});
            }
        }
    });
}

#define AQ_INSTANTIATE(D)                                                    \
    template void reinitialize<D>(CellField<D>&, int, bool, Real);           \
    template void extend_distance<D>(CellField<D>&, const std::vector<char>&, int); \
    template Vec<D> gradient<D>(const CellField<D>&, const IVec<D>&);        \
    template Real curvature<D>(const CellField<D>&, const IVec<D>&);         \
    template std::vector<Crossing<D>> interface_crossings<D>(const CellField<D>&);
AQ_INSTANTIATE(2)
AQ_INSTANTIATE(3)
#undef AQ_INSTANTIATE

}  // namespace aq
