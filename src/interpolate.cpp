// Linear, clamped-cubic and smooth Hermite sampling (see interpolate.h).
#include "interpolate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aq {

namespace {

// Splits g into a base index (clamped so that base and base+1 are valid) and a fraction in [0,1].
template <int D> void locate(const IVec<D>& res, const Vec<D>& g, IVec<D>& base, Vec<D>& frac) {
    for (int a = 0; a < D; ++a) {
        // A non-finite coordinate (a diverged velocity) samples the first point instead of reading
        // out of bounds; the step's finiteness check then reports the divergence.
        // x >= 0 after the clamp, so truncation is the floor (std::floor is a libm call on the
        // baseline x86-64 target, and this is the hottest line of advection and particles).
        const Real x = std::isfinite(g[a]) ? std::clamp(g[a], Real(0), Real(res[a] - 1)) : Real(0);
        int i = std::min(int(x), std::max(res[a] - 2, 0));
        base[a] = i;
        frac[a] = res[a] > 1 ? x - i : 0;
    }
}

inline Real catmull_rom(Real p0, Real p1, Real p2, Real p3, Real t) {
    const Real t2 = t * t, t3 = t2 * t;
    return 0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t2 + (-p0 + 3 * p1 - 3 * p2 + p3) * t3);
}

}  // namespace

template <int D> Real sample_linear(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>& g) {
    IVec<D> base;
    Vec<D> frac;
    locate<D>(res, g, base, frac);
    // Corner k's flat index is the base's plus the strides of the axes whose bit is set (an axis
    // of one sample has no upper neighbour and a zero stride).
    const Index i0 = GridShape<D>::flat(res, base);
    Index stride[D];
    Index s = 1;
    for (int a = 0; a < D; ++a) {
        stride[a] = res[a] > 1 ? s : 0;
        s *= res[a];
    }
    Real sum = 0;
    for (int corner = 0; corner < DimTraits<D>::n_corners; ++corner) {
        Index i = i0;
        Real w = 1;
        for (int a = 0; a < D; ++a) {
            const bool up = (corner >> a) & 1;
            i += up ? stride[a] : 0;
            w *= up ? frac[a] : 1 - frac[a];
        }
        sum += w * data[size_t(i)];
    }
    return sum;
}

template <int D> Real sample_cubic(const std::vector<Real>& data, const IVec<D>& res, const Vec<D>& g) {
    IVec<D> base;
    Vec<D> frac;
    locate<D>(res, g, base, frac);
    // Reduce one axis at a time: 4^D samples -> 4^(D-1) -> ... -> 1.
    constexpr int n = D == 2 ? 16 : 64;
    Real vals[n];
    Real lo = std::numeric_limits<Real>::max(), hi = -lo;
    for (int k = 0; k < n; ++k) {
        IVec<D> c;
        int rest = k;
        bool inner = true;
        for (int a = 0; a < D; ++a) {
            const int o = rest % 4 - 1;
            rest /= 4;
            inner = inner && (o == 0 || o == 1);
            c[a] = std::clamp(base[a] + o, 0, res[a] - 1);
        }
        vals[k] = data[size_t(GridShape<D>::flat(res, c))];
        if (inner) { lo = std::min(lo, vals[k]); hi = std::max(hi, vals[k]); }
    }
    int m = n;
    for (int a = 0; a < D; ++a) {
        m /= 4;
        for (int k = 0; k < m; ++k)
            vals[k] = catmull_rom(vals[4 * k], vals[4 * k + 1], vals[4 * k + 2], vals[4 * k + 3], frac[a]);
    }
    return std::clamp(vals[0], lo, hi);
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

// The same as sample_face for each axis, with the grid coordinates computed once and the
// corner loop unrolled: the particles' RK3 and every back-trace call this, and it is most of
// the advection's time (docs/performance.md).
template <int D> Vec<D> sample_velocity(const FaceField<D>& u, const Vec<D>& x) {
    const GridShape<D>& g = u.shape;
    Real gx[D];
    const Real inv_h = 1 / g.h;
    for (int a = 0; a < D; ++a) gx[a] = (x[a] - g.origin[a]) * inv_h - 0.5;
    Vec<D> v;
    for (int a = 0; a < D; ++a) {
        Index i0 = 0, s = 1, stride[D];
        Real frac[D];
        for (int b = 0; b < D; ++b) {
            const int r = g.res[b] + (b == a);
            const Real y = b == a ? gx[b] + 0.5 : gx[b];
            const Real c = std::isfinite(y) ? std::clamp(y, Real(0), Real(r - 1)) : Real(0);
            const int i = std::min(int(c), std::max(r - 2, 0));
            frac[b] = r > 1 ? c - i : 0;
            stride[b] = r > 1 ? s : 0;
            i0 += Index(i) * s;
            s *= r;
        }
        const Real* d = u.u[a].data() + i0;
        if constexpr (D == 2) {
            const Real fx = frac[0], fy = frac[1];
            v[a] = (1 - fx) * (1 - fy) * d[0] + fx * (1 - fy) * d[stride[0]] + (1 - fx) * fy * d[stride[1]] +
                   fx * fy * d[stride[0] + stride[1]];
        } else {
            const Real fx = frac[0], fy = frac[1], fz = frac[2];
            const Index sx = stride[0], sy = stride[1], sz = stride[2];
            v[a] = (1 - fx) * (1 - fy) * (1 - fz) * d[0] + fx * (1 - fy) * (1 - fz) * d[sx] +
                   (1 - fx) * fy * (1 - fz) * d[sy] + fx * fy * (1 - fz) * d[sx + sy] + (1 - fx) * (1 - fy) * fz * d[sz] +
                   fx * (1 - fy) * fz * d[sx + sz] + (1 - fx) * fy * fz * d[sy + sz] + fx * fy * fz * d[sx + sy + sz];
        }
    }
    return v;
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
    template Vec<D> sample_velocity<D>(const FaceField<D>&, const Vec<D>&);
AQ_INSTANTIATE(2)
AQ_INSTANTIATE(3)
#undef AQ_INSTANTIATE

}  // namespace aq
