// The MAC grid (see grid.h).
#include "grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aq {

template <int D>
GridShape<D>::GridShape(const IVec<D>& res_, Real h_, const Vec<D>& origin_) : res(res_), h(h_), origin(origin_) {}

template <int D> Real GridShape<D>::cell_volume() const {
    Real v = 1;
    for (int a = 0; a < D; ++a) v *= h;
    return v;
}

// Axis by axis (the box is separable): along each line of the axis, a forward and a backward scan
// find every cell's distance to the nearest marked cell on the line, so a pass costs the same
// for any radius (a max filter reads 2r + 1 cells a cell). The lines of an axis above x are
// taken a row of x at a time, so the passes run over contiguous memory, in chunks of the row
// small enough to give the threads work: in 2D the y pass is one block of lines, and whole rows
// of 512 made it one task (serial, a third of a millisecond a step at 512^2). A chunk is at
// least 64 cells (a cache line of the mask) so that two threads never write one line.
template <int D> std::vector<char> dilate_box(const IVec<D>& res, const std::vector<char>& mask, int r) {
    std::vector<char> cur(mask), out(mask.size());
    Index stride = 1;
    for (int a = 0; a < D; ++a) {
        const int m = res[a];
        const Index inner = stride, outer = Index(mask.size()) / (stride * m);  // cells below axis a, blocks above it
        const Index k_chunk = std::clamp<Index>(inner / 8 / 64 * 64, 64, 512);
        const Index chunks = (inner + k_chunk - 1) / k_chunk;
#pragma omp parallel for schedule(static)
        for (Index task = 0; task < outer * chunks; ++task) {
            const Index o = task / chunks, j0 = (task % chunks) * k_chunk, j1 = std::min(inner, j0 + k_chunk);
            const Index base = o * inner * m;
            thread_local std::vector<int> last;
            last.assign(size_t(j1 - j0), std::numeric_limits<int>::min() / 2);
            for (int k = 0; k < m; ++k) {
                const Index row = base + Index(k) * inner;
                for (Index j = j0; j < j1; ++j) {
                    if (cur[size_t(row + j)]) last[size_t(j - j0)] = k;
                    out[size_t(row + j)] = k - last[size_t(j - j0)] <= r;
                }
            }
            last.assign(size_t(j1 - j0), std::numeric_limits<int>::max() / 2);
            for (int k = m - 1; k >= 0; --k) {
                const Index row = base + Index(k) * inner;
                for (Index j = j0; j < j1; ++j) {
                    if (cur[size_t(row + j)]) last[size_t(j - j0)] = k;
                    out[size_t(row + j)] = out[size_t(row + j)] || last[size_t(j - j0)] - k <= r;
                }
            }
        }
        cur.swap(out);
        stride *= m;
    }
    return cur;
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

template struct GridShape<2>;
template struct GridShape<3>;
template std::vector<char> dilate_box<2>(const IVec<2>&, const std::vector<char>&, int);
template std::vector<char> dilate_box<3>(const IVec<3>&, const std::vector<char>&, int);
template Real max_face_speed<2>(const FaceField<2>&);
template Real max_face_speed<3>(const FaceField<3>&);

}  // namespace aq
