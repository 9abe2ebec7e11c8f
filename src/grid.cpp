// The MAC grid (see grid.h).
#include "grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace aq {

template <int D>
GridShape<D>::GridShape(const IVec<D>& res_, Real h_, const Vec<D>& origin_) : res(res_), h(h_), origin(origin_) {}

template <int D> Real GridShape<D>::cell_volume() const {
    Real v = 1;
    for (int a = 0; a < D; ++a) v *= h;
    return v;
}

// Axis by axis (the box is separable). Along x, each marked cell of a row marks its 2r + 1
// neighbours (most rows have no marked cell: a memchr finds that). Along an outer axis, a line's
// cells are taken a row of x at a time, contiguous in memory: a count per x of the marked cells
// in the window of 2r + 1 rows around the current one moves by one row per step (its new row
// added, its oldest taken off), so a pass costs three byte operations a cell for any radius, and
// those vectorize. The rows of x are cut into chunks to give the threads work (in 3D the z pass
// is one block of lines). At 136^3 this took the redistancing's band (r = 8) from 7-13 ms to 1.
template <int D> std::vector<char> dilate_box(const IVec<D>& res, const std::vector<char>& mask, int r) {
    r = std::clamp(r, 0, res.maxCoeff());  // a radius beyond the grid reaches all of it
    const Index n = Index(mask.size());
    std::vector<char> out(mask.size()), tmp;
    const char* src = mask.data();
    char* dst = out.data();
    Index stride = 1;
    for (int a = 0; a < D; ++a) {
        const int m = res[a];
        const Index inner = stride, outer = n / (stride * m);  // cells below axis a, blocks above it
        if (a == 0) {
#pragma omp parallel for schedule(static)
            for (Index row = 0; row < outer; ++row) {
                const char* s = src + row * m;
                char* o = dst + row * m;
                std::memset(o, 0, size_t(m));
                int first = 0;
                while (first < m && !s[first]) ++first;
                int covered = 0;  // the cells before it are marked already: a dense row costs O(m)
                for (int x = first; x < m; ++x) {
                    if (!s[x]) continue;
                    const int lo = std::max({0, x - r, covered}), hi = std::min(m - 1, x + r);
                    if (hi >= lo) std::memset(o + lo, 1, size_t(hi - lo + 1));
                    covered = std::max(covered, hi + 1);
                }
            }
        } else {
            const Index k_chunk = std::clamp<Index>(inner / 8 / 64 * 64, 64, 4096);
            const Index chunks = (inner + k_chunk - 1) / k_chunk;
            const int window = std::min(r, m);
#pragma omp parallel for schedule(static)
            for (Index task = 0; task < outer * chunks; ++task) {
                const Index o = task / chunks, j0 = (task % chunks) * k_chunk, w = std::min(inner, j0 + k_chunk) - j0;
                const Index base = o * inner * m + j0;
                thread_local std::vector<std::uint32_t> count;  // at most min(2r + 1, m)
                count.assign(size_t(w), 0);
                std::uint32_t* cnt = count.data();
                for (int k = 0; k < window; ++k) {
                    const char* s = src + base + Index(k) * inner;
                    for (Index j = 0; j < w; ++j) cnt[j] += s[j];
                }
                for (int k = 0; k < m; ++k) {
                    if (k + r < m) {
                        const char* s = src + base + Index(k + r) * inner;
                        for (Index j = 0; j < w; ++j) cnt[j] += s[j];
                    }
                    if (k - r - 1 >= 0) {
                        const char* s = src + base + Index(k - r - 1) * inner;
                        for (Index j = 0; j < w; ++j) cnt[j] -= s[j];
                    }
                    char* d = dst + base + Index(k) * inner;
                    for (Index j = 0; j < w; ++j) d[j] = cnt[j] != 0;
                }
            }
        }
        // The next pass reads this one's output: the first into the returned array, then the
        // two arrays take turns (out is the result after an odd number of passes).
        if (a + 1 < D) {
            if (tmp.empty()) tmp.resize(mask.size());
            src = dst;
            dst = dst == out.data() ? tmp.data() : out.data();
        }
        stride *= m;
    }
    if (dst != out.data()) out.swap(tmp);
    return out;
}

template <int D> Real max_face_speed(const FaceField<D>& u) {
    Real m = 0;
    bool finite = true;
    for (int a = 0; a < D; ++a) {
        const std::vector<Real>& ua = u.u[size_t(a)];
#pragma omp parallel for reduction(max : m) reduction(&& : finite) schedule(static)
        for (Index i = 0; i < Index(ua.size()); ++i) {
            finite = finite && std::isfinite(ua[size_t(i)]);
            m = std::max(m, std::abs(ua[size_t(i)]));
        }
    }
    return finite ? m : std::numeric_limits<Real>::quiet_NaN();
}

CellField<2> axis_slice(const CellField<3>& f, int axis, int index) {
    const GridShape<3>& g = f.shape;
    const IVec<2> uv = slice_axes(axis);
    CellField<2> out(GridShape<2>(IVec<2>(g.res[uv[0]], g.res[uv[1]]), g.h, Vec<2>(g.origin[uv[0]], g.origin[uv[1]])));
    index = std::clamp(index, 0, g.res[axis] - 1);
    for_each_cell(out.shape, [&](const IVec<2>& c, Index i) {
        IVec<3> q;
        q[axis] = index;
        q[uv[0]] = c[0];
        q[uv[1]] = c[1];
        out[i] = f(q);
    });
    return out;
}

template struct GridShape<2>;
template struct GridShape<3>;
template std::vector<char> dilate_box<2>(const IVec<2>&, const std::vector<char>&, int);
template std::vector<char> dilate_box<3>(const IVec<3>&, const std::vector<char>&, int);
template Real max_face_speed<2>(const FaceField<2>&);
template Real max_face_speed<3>(const FaceField<3>&);

}  // namespace aq
