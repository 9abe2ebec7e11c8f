// Semi-Lagrangian advection (see advect.h).
#include "advect.h"

#include "big_array.h"
#include "interpolate.h"
#include "ordered_sum.h"
#include "row_spans.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aq {

template <int D> Vec<D> trace_back(const FaceField<D>& u, const Vec<D>& x, Real dt) {
    const Vec<D> mid = x - 0.5 * dt * sample_velocity(u, x);
    return x - dt * sample_velocity(u, mid);
}

namespace {

// The midpoint rule from a point whose velocity v0 is known exactly.
template <int D> Vec<D> trace_back_from(const FaceField<D>& u, const Vec<D>& x, const Vec<D>& v0, Real dt) {
    return x - dt * sample_velocity(u, Vec<D>(x - 0.5 * dt * v0));
}

// The velocity lookups below index the face arrays with plain integers: an IVec copied with one
// coordinate changed per lookup made the processor wait on its store (docs/performance.md).

// What sample_velocity gives at a cell centre, without the interpolation: the mean of the two
// faces along each axis.
template <int D> Vec<D> velocity_at_cell(const FaceField<D>& u, const IVec<D>& c) {
    const IVec<D>& res = u.shape.res;
    Vec<D> v;
    for (int a = 0; a < D; ++a) {
        Index i = 0, s = 1, step = 0;  // face (a, c) in the array of axis a, and its stride along a
        for (int k = 0; k < D; ++k) {
            if (k == a) step = s;
            i += Index(c[k]) * s;
            s *= res[k] + (k == a);
        }
        v[a] = 0.5 * (u.u[size_t(a)][size_t(i)] + u.u[size_t(a)][size_t(i + step)]);
    }
    return v;
}

// What sample_velocity gives at the centre of face (a, c): its own value along a, and along each
// other axis b the mean of the four b-faces around it (two at a domain side, where the
// interpolation clamps).
template <int D> Vec<D> velocity_at_face(const FaceField<D>& u, int a, const IVec<D>& c) {
    const IVec<D>& res = u.shape.res;
    Vec<D> v;
    for (int b = 0; b < D; ++b) {
        const std::vector<Real>& ub = u.u[size_t(b)];
        // In the array of axis b: the index of c without its coordinate along a, and the strides
        // along a and b.
        Index base = 0, s = 1, step_a = 0, step_b = 0;
        for (int k = 0; k < D; ++k) {
            if (k == a) step_a = s;
            if (k == b) step_b = s;
            if (k != a || b == a) base += Index(c[k]) * s;
            s *= res[k] + (k == b);
        }
        if (b == a) { v[b] = ub[size_t(base)]; continue; }
        const Index lo = base + Index(std::max(c[a] - 1, 0)) * step_a, hi = base + Index(std::min(c[a], res[a] - 1)) * step_a;
        v[b] = 0.25 * (ub[size_t(lo)] + ub[size_t(lo + step_b)] + ub[size_t(hi)] + ub[size_t(hi + step_b)]);
    }
    return v;
}

// Calls f(c, i, m) for runs of up to k_run consecutive points along axis 0 of a box of
// resolution r (c: the first point's coordinates, i its flat index), the rows in parallel. The
// back-traces of a run are independent, so each stage is done for the whole run before the next
// (midpoints, their velocities, the samples): the processor overlaps the samples' memory reads,
// as it cannot within one back-trace's chain (docs/performance.md).
constexpr int k_run = 32;
// The same for runs within [x0, x1) of each row only, range(row, c) giving them (c: the row's
// first point).
template <int D, class Range, class F> void for_each_run_within(const IVec<D>& r, Range&& range, F&& f) {
    const Index rows = GridShape<D>::count(r) / r[0];
#pragma omp parallel for schedule(static)
    for (Index row = 0; row < rows; ++row) {
        IVec<D> c = GridShape<D>::unflat(r, row * r[0]);  // the row's first point
        const auto [x0, x1] = range(row, static_cast<const IVec<D>&>(c));
        for (int x = x0; x < x1; x += k_run) {
            c[0] = x;
            f(c, row * r[0] + x, std::min(k_run, x1 - x));
        }
    }
}

template <int D, class F> void for_each_run(const IVec<D>& r, F&& f) {
    for_each_run_within<D>(r, [&](Index, const IVec<D>&) { return std::pair<int, int>{0, r[0]}; }, f);
}

// The cells that must be traced, per row along x (a range [lo, hi), empty: none), or nothing when
// every cell must be (a non-finite velocity). A cell need not be whose clamped cubic sample after a
// back-trace of dt is its own value, exactly: one whose box of radius R holds that one finite
// value, R covering the 4^D stencil around any departure point (the trace moves at most
// dt max|u| along each axis). Such a sample is clamped to the range of 2^D equal values, which is
// that value, so tracing it too gives the same bits: the ranges hold every cell within R of one
// that differs from a neighbour (or is not finite), and may hold more. phi is constant far from
// the interface, where the redistancing's narrow band clamps it (level_set.h): there this skips
// the trace. Each row's range of such cells, grown by R along x and then to the rows within R
// along the other axes (the ranges' hull): at 128^3 the mask of every cell and its dilation took
// about 10 ms of the dam break's step (docs/performance.md).
template <int D> std::vector<std::pair<int, int>> must_trace(const CellField<D>& q, const FaceField<D>& u, Real dt) {
    const GridShape<D>& g = q.shape;
    const Real reach = std::abs(dt) * max_face_speed(u) / g.h;  // cells, along each axis
    if (!(reach < 1e6)) return {};  // NaN too: a velocity that is not finite
    const int radius = int(std::ceil(reach * (1 + 1e-9) + 1e-9)) + 2;
    const int nx = g.res[0];
    const Index rows = g.n_cells() / nx;
    std::vector<std::pair<int, int>> range(size_t(rows), {0, 0});
#pragma omp parallel
    {
        const auto [r0, r1] = my_static_share(rows);
        for_rows<D>(g.res, r0, r1, [&](Index row, IVec<D> c) {
            const Index base = row * nx;
            auto differs = [&](int x) {
                const Index i = base + x;
                const Real v = q[i];
                if (!std::isfinite(v)) return true;
                if ((x > 0 && q[i - 1] != v) || (x + 1 < nx && q[i + 1] != v)) return true;
                for (int a = 1; a < D; ++a) {
                    const Index st = GridShape<D>::stride(g.res, a);
                    if ((c[a] > 0 && q[i - st] != v) || (c[a] + 1 < g.res[a] && q[i + st] != v)) return true;
                }
                return false;
            };
            int lo = 0, hi = nx;
            while (lo < nx && !differs(lo)) ++lo;
            while (hi > lo && !differs(hi - 1)) --hi;
            if (lo < hi) range[size_t(row)] = {std::max(0, lo - radius), std::min(nx, hi + radius)};
        });
    }
    // Along each other axis a, the hull of the ranges of the rows within the radius.
    Index stride = 1;  // rows between neighbours along a
    for (int a = 1; a < D; ++a) {
        const int m = g.res[a];
        const Index inner = stride, outer = rows / (stride * m);
        std::vector<std::pair<int, int>> grown(range.size(), {0, 0});
#pragma omp parallel for schedule(static)
        for (Index t = 0; t < outer * inner; ++t) {
            const Index o = t / inner, j = t % inner, base = o * inner * m + j;
            for (int k = 0; k < m; ++k) {
                int lo = nx, hi = 0;
                for (int l = std::max(0, k - radius); l <= std::min(m - 1, k + radius); ++l) {
                    const auto [rl, rh] = range[size_t(base + Index(l) * inner)];
                    if (rl >= rh) continue;
                    lo = std::min(lo, rl);
                    hi = std::max(hi, rh);
                }
                if (lo < hi) grown[size_t(base + Index(k) * inner)] = {lo, hi};
            }
        }
        range.swap(grown);
        stride *= m;
    }
    return range;
}

}  // namespace

template <int D> void advect_scalar(const CellField<D>& q, const FaceField<D>& u, Real dt, bool cubic, CellField<D>& q_new) {
    const GridShape<D>& g = q.shape;
    q_new.shape = g;
    q_new.data.resize(q.data.size());
    const std::vector<std::pair<int, int>> trace = cubic ? must_trace(q, u, dt) : std::vector<std::pair<int, int>>{};
    // trace_back_from's midpoint rule, a run at a time (for_each_run).
    for_each_run<D>(g.res, [&](IVec<D> c, Index i0, int m) {
        Vec<D> x[k_run], mid[k_run], v[k_run];
        std::fill_n(mid, k_run, Vec<D>::Zero());  // the first n are set below; GCC cannot tell
        Index cell[k_run];
        int n = 0;
        const int x_first = c[0];
        const auto [t_lo, t_hi] = trace.empty() ? std::pair<int, int>{0, g.res[0]} : trace[size_t(i0 / g.res[0])];
        for (int k = 0; k < m; ++k) {
            if (x_first + k < t_lo || x_first + k >= t_hi) {
                q_new[i0 + k] = q[i0 + k];  // what the clamped sample gives (must_trace)
                continue;
            }
            c[0] = x_first + k;
            x[n] = g.cell_center(c);
            mid[n] = x[n] - 0.5 * dt * velocity_at_cell(u, c);
            cell[n++] = i0 + k;
        }
        sample_velocities(u, mid, v, n);
        for (int k = 0; k < n; ++k) x[k] = x[k] - dt * v[k];  // the departure points
        if (cubic) {
            Real sampled[k_run];
            sample_cells_cubic(q, x, sampled, n);
            for (int k = 0; k < n; ++k) q_new[cell[k]] = sampled[k];
        } else
            sample_cells(q, x, q_new.data.data() + i0, m);  // every cell traced: n == m
    });
}

template <int D> void advect_scalar_maccormack(const CellField<D>& q, const FaceField<D>& u, Real dt, CellField<D>& q_new) {
    const GridShape<D>& g = q.shape;
    CellField<D> fwd, back;
    advect_scalar(q, u, dt, false, fwd);
    advect_scalar(fwd, u, -dt, false, back);
    q_new = fwd;
    for_each_cell(g, [&](const IVec<D>& c, Index i) {
        const Vec<D> x0 = trace_back_from(u, g.cell_center(c), velocity_at_cell(u, c), dt);  // as advect_scalar's
        // Range of the 2^D samples around the departure point.
        const Vec<D> gx = cell_coords(g, x0);
        Real lo = std::numeric_limits<Real>::max(), hi = -lo;
        for (int k = 0; k < DimTraits<D>::n_corners; ++k) {
            IVec<D> n;
            for (int a = 0; a < D; ++a) n[a] = std::clamp(int(std::floor(gx[a])) + ((k >> a) & 1), 0, g.res[a] - 1);
            lo = std::min(lo, q(n));
            hi = std::max(hi, q(n));
        }
        q_new[i] = std::clamp(fwd[i] + 0.5 * (q[i] - back[i]), lo, hi);
    });
}

template <int D>
void advect_velocity(const FaceField<D>& u, Real dt, bool cubic, FaceField<D>& u_new, const CellField<D>* near_phi,
                     Real band) {
    const GridShape<D>& g = u.shape;
    u_new.shape = g;  // storage kept from an earlier call is reused (the faces not advected are 0)
    for (int a = 0; a < D; ++a) assign_large(u_new.u[a], size_t(g.n_faces(a)), Real(0));
    // Only the faces of each row that can be near the liquid are looked at (row_spans.h).
    const std::vector<std::pair<int, int>> spans = near_phi ? cell_row_spans(*near_phi, band) : std::vector<std::pair<int, int>>{};
    for (int a = 0; a < D; ++a) {
        const IVec<D> fr = g.face_res(a);
        auto range = [&](Index row, const IVec<D>& c) {
            return near_phi ? face_row_range<D>(g.res, spans, a, row, c) : std::pair<int, int>{0, fr[0]};
        };
        // trace_back_from's midpoint rule, a run at a time (for_each_run).
        for_each_run_within<D>(fr, range, [&](IVec<D> c, Index i0, int m) {
            Vec<D> x[k_run], mid[k_run], v[k_run];
            std::fill_n(mid, k_run, Vec<D>::Zero());  // the first n are set below; GCC cannot tell
            Index face[k_run];
            int n = 0;
            const int x_first = c[0];
            for (int k = 0; k < m; ++k) {
                c[0] = x_first + k;
                if (near_phi) {
                    Index lo, hi;
                    bool has_lo, has_hi;
                    face_cells<D>(g.res, a, c, lo, hi, has_lo, has_hi);
                    const std::vector<Real>& phi = near_phi->data;
                    const bool near = (has_hi && phi[size_t(hi)] < band) || (has_lo && phi[size_t(lo)] < band);
                    if (!near) continue;  // stays 0
                }
                x[n] = g.face_center(a, c);
                mid[n] = x[n] - 0.5 * dt * velocity_at_face(u, a, c);
                face[n++] = i0 + k;
            }
            sample_velocities(u, mid, v, n);
            for (int k = 0; k < n; ++k) x[k] = x[k] - dt * v[k];  // the departure points
            Real sampled[k_run];
            if (cubic)
                for (int k = 0; k < n; ++k) sampled[k] = sample_face_cubic(u, a, x[k]);
            else
                sample_faces(u, a, x, sampled, n);
            for (int k = 0; k < n; ++k) u_new.u[a][size_t(face[k])] = sampled[k];
        });
    }
}

#define AQ_INSTANTIATE(D)                                                                                          \
    template Vec<D> trace_back<D>(const FaceField<D>&, const Vec<D>&, Real);                                       \
    template void advect_scalar<D>(const CellField<D>&, const FaceField<D>&, Real, bool, CellField<D>&);           \
    template void advect_scalar_maccormack<D>(const CellField<D>&, const FaceField<D>&, Real, CellField<D>&); \
    template void advect_velocity<D>(const FaceField<D>&, Real, bool, FaceField<D>&, const CellField<D>*, Real);
AQ_INSTANTIATE(2)
AQ_INSTANTIATE(3)
#undef AQ_INSTANTIATE

}  // namespace aq
