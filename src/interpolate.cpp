// Linear, clamped-cubic and smooth Hermite sampling (see interpolate.h).
#include "interpolate.h"

#include "sample_simd.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aq {

namespace {

// Splits a grid coordinate along an axis of r samples into a base index (clamped so that i and
// i + 1 are valid) and a fraction in [0, 1]. A non-finite coordinate (a diverged velocity) samples
// the first point instead of reading out of bounds; the step's finiteness check then reports the
// divergence. After the clamp x >= 0, so truncation is the floor (std::floor is a libm call on
// the baseline x86-64 target, and this is the hottest line of advection and particles).
inline void locate_axis(int r, Real g, int& i, Real& f) {
    const Real x = std::isfinite(g) ? std::clamp(g, Real(0), Real(r - 1)) : Real(0);
    i = std::min(int(x), std::max(r - 2, 0));
    f = r > 1 ? x - i : 0;
}

template <int D> void locate(const IVec<D>& res, const Vec<D>& g, IVec<D>& base, Vec<D>& frac) {
    for (int a = 0; a < D; ++a) locate_axis(res[a], g[a], base[a], frac[a]);
}

// The multilinear blend of the 2^D samples at d, with the strides to the upper neighbour along
// each axis and the fractions f: the corners written out, since this is the innermost operation of
// every back-trace and particle step (docs/performance.md). linear_at and sample_velocity share it,
// so both give the same bits.
template <int D> inline Real blend_corners(const Real* d, const Index* stride, const Real* f) {
    if constexpr (D == 2) {
        const Index sx = stride[0], sy = stride[1];
        return (1 - f[0]) * (1 - f[1]) * d[0] + f[0] * (1 - f[1]) * d[sx] + (1 - f[0]) * f[1] * d[sy] +
               f[0] * f[1] * d[sx + sy];
    } else {
        const Index sx = stride[0], sy = stride[1], sz = stride[2];
        const Real gx = 1 - f[0], gy = 1 - f[1], gz = 1 - f[2];
        return gz * (gy * (gx * d[0] + f[0] * d[sx]) + f[1] * (gx * d[sy] + f[0] * d[sx + sy])) +
               f[2] * (gy * (gx * d[sz] + f[0] * d[sx + sz]) + f[1] * (gx * d[sy + sz] + f[0] * d[sx + sy + sz]));
    }
}

// Multilinear interpolation of data (resolution res) at grid coordinates g.
template <int D> Real linear_at(const Real* data, const IVec<D>& res, const Real* g) {
    Index i0 = 0, s = 1, stride[D];
    Real f[D];
    for (int a = 0; a < D; ++a) {
        const int r = res[a];
        int i;
        locate_axis(r, g[a], i, f[a]);
        stride[a] = r > 1 ? s : 0;  // an axis of one sample has no upper neighbour
        i0 += Index(i) * s;
        s *= r;
    }
    return blend_corners<D>(data + i0, stride, f);
}

// Catmull-Rom weights of the samples at -1, 0, 1, 2 for a fraction t in [0, 1].
inline void catmull_rom_weights(Real t, Real w[4]) {
    const Real t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t + 2 * t2 - t3);
    w[1] = 0.5 * (2 - 5 * t2 + 3 * t3);
    w[2] = 0.5 * (t + 4 * t2 - 3 * t3);
    w[3] = 0.5 * (t3 - t2);
}

}  // namespace

template <int D> Real sample_linear(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>& g) {
    Real gc[D];
    for (int a = 0; a < D; ++a) gc[a] = g[a];
    return linear_at<D>(data.data(), res, gc);
}

// Clamped Catmull-Rom: the tensor product of the 1D weights over the 4^D samples around g
// (indices clamped to the grid), then clamped to the range of the 2^D inner ones.
template <int D> Real sample_cubic(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>& g) {
    IVec<D> base;
    Vec<D> frac;
    locate<D>(res, g, base, frac);
    Index off[D][4];
    Real w[D][4];
    Index s = 1;
    for (int a = 0; a < D; ++a) {
        for (int t = 0; t < 4; ++t) off[a][t] = Index(std::clamp(base[a] + t - 1, 0, res[a] - 1)) * s;
        catmull_rom_weights(frac[a], w[a]);
        s *= res[a];
    }
    const Real* d = data.data();
    Real lo = std::numeric_limits<Real>::max(), hi = -lo, sum = 0;
    if constexpr (D == 2) {
        for (int t1 = 0; t1 < 4; ++t1) {
            Real row = 0;
            for (int t0 = 0; t0 < 4; ++t0) row += w[0][t0] * d[off[1][t1] + off[0][t0]];
            sum += w[1][t1] * row;
        }
        for (int t1 = 1; t1 < 3; ++t1)
            for (int t0 = 1; t0 < 3; ++t0) {
                const Real v = d[off[1][t1] + off[0][t0]];
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
    } else {
        for (int t2 = 0; t2 < 4; ++t2) {
            Real plane = 0;
            for (int t1 = 0; t1 < 4; ++t1) {
                const Index b = off[2][t2] + off[1][t1];
                Real row = 0;
                for (int t0 = 0; t0 < 4; ++t0) row += w[0][t0] * d[b + off[0][t0]];
                plane += w[1][t1] * row;
            }
            sum += w[2][t2] * plane;
        }
        for (int t2 = 1; t2 < 3; ++t2)
            for (int t1 = 1; t1 < 3; ++t1)
                for (int t0 = 1; t0 < 3; ++t0) {
                    const Real v = d[off[2][t2] + off[1][t1] + off[0][t0]];
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                }
    }
    return std::clamp(sum, lo, hi);
}

namespace {

// Tensor-product sample with W weights per axis at offsets 1 - W/2 .. W/2 from the base, and
// its index-space gradient; weights(t, w, dw) fills one axis's weights and their derivatives.
template <int D, int W, class Weights>
Real sample_tensor(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>& g, Vec<D>* grad_g, Weights weights) {
    IVec<D> base;
    Vec<D> frac;
    locate<D>(res, g, base, frac);
    Real w[D][W], dw[D][W];
    Index stride[D];
    Index s = 1;
    for (int a = 0; a < D; ++a) {
        weights(frac[a], w[a], dw[a]);
        // Outside the array the clamped coordinate does not move with g.
        const bool flat = !std::isfinite(g[a]) || g[a] < 0 || g[a] > res[a] - 1 || res[a] < 2;
        if (flat) std::fill(dw[a], dw[a] + W, Real(0));
        stride[a] = s;
        s *= res[a];
    }
    // Gather the W^D stencil (indices clamped at the array's edge), then contract one axis at a
    // time; the gradient's component a carries axis a's derivative weights instead.
    constexpr int n = D == 2 ? W * W : W * W * W;
    Real vals[n];
    bool inner = true;
    for (int a = 0; a < D; ++a) inner = inner && base[a] + 1 - W / 2 >= 0 && base[a] + W / 2 < res[a];
    if (inner) {
        Index i0 = 0;
        for (int a = 0; a < D; ++a) i0 += stride[a] * (base[a] + 1 - W / 2);
        int k = 0;
        if constexpr (D == 2) {
            for (int j = 0; j < W; ++j)
                for (int i = 0; i < W; ++i) vals[k++] = data[size_t(i0 + j * stride[1] + i)];
        } else {
            for (int l = 0; l < W; ++l)
                for (int j = 0; j < W; ++j)
                    for (int i = 0; i < W; ++i) vals[k++] = data[size_t(i0 + l * stride[2] + j * stride[1] + i)];
        }
    } else {
        for (int k = 0; k < n; ++k) {
            Index i = 0;
            int rest = k;
            for (int a = 0; a < D; ++a) {
                i += stride[a] * std::clamp(base[a] + rest % W + 1 - W / 2, 0, res[a] - 1);
                rest /= W;
            }
            vals[k] = data[size_t(i)];
        }
    }
    // part[0] is the value's partial contraction, part[1 + a] the gradient component a's.
    Real part[D + 1][n / W];
    int m = n / W;
    for (int k = 0; k < m; ++k) {
        Real v = 0, dv = 0;
        for (int j = 0; j < W; ++j) { v += w[0][j] * vals[W * k + j]; dv += dw[0][j] * vals[W * k + j]; }
        part[0][k] = v;
        part[1][k] = dv;
    }
    for (int a = 1; a < D; ++a) {
        m /= W;
        for (int k = 0; k < m; ++k) {
            Real grad_new = 0;
            for (int j = 0; j < W; ++j) grad_new += dw[a][j] * part[0][W * k + j];
            for (int c = 0; c <= a; ++c) {
                Real v = 0;
                for (int j = 0; j < W; ++j) v += w[a][j] * part[c][W * k + j];
                part[c][k] = v;
            }
            part[a + 1][k] = grad_new;
        }
    }
    if (grad_g) for (int a = 0; a < D; ++a) (*grad_g)[a] = part[a + 1][0];
    return part[0][0];
}

// Cubic Hermite on [0, 1] with node slopes from the fourth-order central difference
// (f_{-2} - 8 f_{-1} + 8 f_1 - f_2) / 12: weights of f_{-2} .. f_3 and their derivatives.
inline void hermite4_weights(Real t, Real w[6], Real dw[6]) {
    const Real t2 = t * t, t3 = t2 * t;
    const Real h00 = 2 * t3 - 3 * t2 + 1, h01 = -2 * t3 + 3 * t2, h10 = t3 - 2 * t2 + t, h11 = t3 - t2;
    const Real d00 = 6 * t2 - 6 * t, d01 = -6 * t2 + 6 * t, d10 = 3 * t2 - 4 * t + 1, d11 = 3 * t2 - 2 * t;
    const Real c = 1.0 / 12;
    // f(t) = h00 f_0 + h01 f_1 + h10 m_0 + h11 m_1 with m_0, m_1 the slopes at nodes 0 and 1.
    const Real hs[4] = {h00, h01, h10, h11}, ds[4] = {d00, d01, d10, d11};
    Real* out[2] = {w, dw};
    for (int q = 0; q < 2; ++q) {
        const Real* b = q == 0 ? hs : ds;
        out[q][0] = c * b[2];
        out[q][1] = -8 * c * b[2] + c * b[3];
        out[q][2] = b[0] - 8 * c * b[3];
        out[q][3] = b[1] + 8 * c * b[2];
        out[q][4] = -c * b[2] + 8 * c * b[3];
        out[q][5] = -c * b[3];
    }
}

}  // namespace

template <int D>
Real sample_hermite_smooth(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>& g, Vec<D>* grad_g) {
    return sample_tensor<D, 6>(data, res, g, grad_g, hermite4_weights);
}

template <int D> Vec<D> cell_coords(const GridShape<D>& grid, const Vec<D>& x) {
    return ((x - grid.origin) / grid.h).array() - 0.5;
}

template <int D> Vec<D> face_coords(const GridShape<D>& grid, int axis, const Vec<D>& x) {
    Vec<D> g = cell_coords(grid, x);
    g[axis] += 0.5;
    return g;
}

template <int D> Real sample(const CellField<D>& f, const Vec<D>& x) {
    return sample_linear<D>(f.data, f.shape.res, cell_coords(f.shape, x));
}

template <int D> Real sample_cubic(const CellField<D>& f, const Vec<D>& x) {
    return sample_cubic<D>(f.data, f.shape.res, cell_coords(f.shape, x));
}

template <int D> Real sample_hermite_smooth(const CellField<D>& f, const Vec<D>& x, Vec<D>* grad) {
    const Real value = sample_hermite_smooth<D>(f.data, f.shape.res, cell_coords(f.shape, x), grad);
    if (grad) *grad /= f.shape.h;
    return value;
}

template <int D> Real sample_face(const FaceField<D>& u, int axis, const Vec<D>& x) {
    return sample_linear<D>(u.u[axis], u.shape.face_res(axis), face_coords(u.shape, axis, x));
}

template <int D> Real sample_face_cubic(const FaceField<D>& u, int axis, const Vec<D>& x) {
    return sample_cubic<D>(u.u[axis], u.shape.face_res(axis), face_coords(u.shape, axis, x));
}

// sample_face for each axis (up to round-off: this multiplies by 1/h where face_coords divides
// by h). Along an axis b a component a != b samples at the cell-centred coordinate and a = b at
// the face coordinate (half a cell on), so each axis is located twice, not D times: 2D clamps
// and floors instead of D^2, with the bits of the D multilinear samples it replaced.
namespace {

// sample_velocity's body, inlined into both entry points so that they give the same bits.
template <int D> inline Vec<D> velocity_at(const FaceField<D>& u, const Vec<D>& x) {
    const GridShape<D>& g = u.shape;
    const Real inv_h = 1 / g.h;
    int ic[D], jf[D];
    Real fc[D], ff[D];
    for (int b = 0; b < D; ++b) {
        const Real gc = (x[b] - g.origin[b]) * inv_h - 0.5;
        locate_axis(g.res[b], gc, ic[b], fc[b]);
        locate_axis(g.res[b] + 1, gc + 0.5, jf[b], ff[b]);
    }
    Vec<D> v;
    for (int a = 0; a < D; ++a) {
        Index i0 = 0, s = 1, stride[D];
        Real f[D];
        for (int b = 0; b < D; ++b) {
            const int r = g.res[b] + (a == b);
            stride[b] = r > 1 ? s : 0;
            i0 += Index(a == b ? jf[b] : ic[b]) * s;
            f[b] = a == b ? ff[b] : fc[b];
            s *= r;
        }
        v[a] = blend_corners<D>(u.u[a].data() + i0, stride, f);
    }
    return v;
}

}  // namespace

template <int D> Vec<D> sample_velocity(const FaceField<D>& u, const Vec<D>& x) { return velocity_at(u, x); }

namespace {

// out[k] = linear_at(data, res, g[k]), eight or four at a time where the processor can (the same
// bits).
template <int D> void linear_batch(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>* g, Real* out, Index n) {
    Index k = linear_simd<D>(data.data(), Index(data.size()), res, g, out, n);
    for (; k < n; ++k) out[k] = sample_linear<D>(data, res, g[k]);
}

// The same for sample_cubic.
template <int D> void cubic_batch(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>* g, Real* out, Index n) {
    Index k = cubic_simd<D>(data.data(), Index(data.size()), res, g, out, n);
    for (; k < n; ++k) out[k] = sample_cubic<D>(data, res, g[k]);
}

constexpr Index k_batch = 64;  // points converted to grid coordinates at a time

// batch(g, out, m) for the points x, coords(x) taking each to its grid's coordinates, k_batch at
// a time.
template <int D, class Coords, class Batch> void in_batches(const Vec<D>* x, Real* out, Index n, Coords&& coords, Batch&& batch) {
    Vec<D> g[k_batch];
    for (Index k0 = 0; k0 < n; k0 += k_batch) {
        const Index m = std::min(k_batch, n - k0);
        for (Index k = 0; k < m; ++k) g[k] = coords(x[k0 + k]);
        batch(g, out + k0, m);
    }
}

}  // namespace

template <int D> void sample_cells(const CellField<D>& f, const Vec<D>* x, Real* out, Index n) {
    in_batches<D>(x, out, n, [&](const Vec<D>& p) { return cell_coords(f.shape, p); },
                  [&](const Vec<D>* g, Real* o, Index m) { linear_batch<D>(f.data, f.shape.res, g, o, m); });
}

template <int D> void sample_cells_cubic(const CellField<D>& f, const Vec<D>* x, Real* out, Index n) {
    in_batches<D>(x, out, n, [&](const Vec<D>& p) { return cell_coords(f.shape, p); },
                  [&](const Vec<D>* g, Real* o, Index m) { cubic_batch<D>(f.data, f.shape.res, g, o, m); });
}

template <int D> void sample_faces(const FaceField<D>& u, int axis, const Vec<D>* x, Real* out, Index n) {
    in_batches<D>(x, out, n, [&](const Vec<D>& p) { return face_coords(u.shape, axis, p); },
                  [&](const Vec<D>* g, Real* o, Index m) { linear_batch<D>(u.u[size_t(axis)], u.shape.face_res(axis), g, o, m); });
}

template <int D> void sample_velocities(const FaceField<D>& u, const Vec<D>* x, Vec<D>* v, Index n) {
    Index k = velocities_simd(u, x, v, n);  // eight or four at a time where the processor can (the same bits)
    for (; k < n; ++k) v[k] = velocity_at(u, x[k]);
}

#define AQ_INSTANTIATE(D)                                                                   \
    template Real sample_linear<D>(const std::vector<Real>&, const IVec<D>&, const Vec<D>&); \
    template Real sample_cubic<D>(const std::vector<Real>&, const IVec<D>&, const Vec<D>&);  \
    template Real sample_hermite_smooth<D>(const std::vector<Real>&, const IVec<D>&, const Vec<D>&, Vec<D>*); \
    template Real sample_hermite_smooth<D>(const CellField<D>&, const Vec<D>&, Vec<D>*);     \
    template Vec<D> cell_coords<D>(const GridShape<D>&, const Vec<D>&);                      \
    template Vec<D> face_coords<D>(const GridShape<D>&, int, const Vec<D>&);                 \
    template Real sample<D>(const CellField<D>&, const Vec<D>&);                             \
    template Real sample_cubic<D>(const CellField<D>&, const Vec<D>&);                       \
    template Real sample_face<D>(const FaceField<D>&, int, const Vec<D>&);                   \
    template Real sample_face_cubic<D>(const FaceField<D>&, int, const Vec<D>&);             \
    template Vec<D> sample_velocity<D>(const FaceField<D>&, const Vec<D>&);                \
    template void sample_velocities<D>(const FaceField<D>&, const Vec<D>*, Vec<D>*, Index);       \
    template void sample_cells<D>(const CellField<D>&, const Vec<D>*, Real*, Index);               \
    template void sample_faces<D>(const FaceField<D>&, int, const Vec<D>*, Real*, Index);          \
    template void sample_cells_cubic<D>(const CellField<D>&, const Vec<D>*, Real*, Index);
AQ_INSTANTIATE(2)
AQ_INSTANTIATE(3)
#undef AQ_INSTANTIATE

}  // namespace aq
