// The SIMD samplers of sample_simd.cpp, written once for any lane count: this file is included
// inside a namespace that defines the lane count N, the vector types VD (N doubles) and VI (N
// 32-bit indices), and the operations below (coordinate<D>(x, b): coordinate b of the N points
// x), within that width's `#pragma GCC target` region.
// Every line mirrors interpolate.cpp's locate_axis, blend_corners and sample_velocity, lane by
// lane: plain multiplies and adds in the same order (no FMA, which would round differently), the
// same clamps, the same truncation.

// locate_axis for N coordinates g along an axis of r samples: base index i and fraction f.
// std::clamp(g, 0, r - 1) is max(0, min(r - 1, g)) with the operands in this order (the max and
// min instructions return their second operand on ties, as std::clamp returns g), and a
// non-finite g samples the first point.
inline void locate(int r, VD g, VI& i, VD& f) {
    const VD zero = setzero();
    const VD x = where_finite(g, vmax(zero, vmin(set1(double(r - 1)), g)));
    i = imin(cvtt(x), iset1(r - 2 > 0 ? r - 2 : 0));
    f = r > 1 ? sub(x, cvt(i)) : zero;
}

// The N points' samples at offset o from their base indices i0.
struct Corners {
    const double* data;
    VI i0;
    VD operator()(Index o) const { return gather(data, iadd(i0, iset1(int(o)))); }
};

// The N points' samples at offsets o and o + 1 from their base indices, as two vectors: each
// point's pair is one 16-byte load, and the pairs are transposed. Along axis 0 the corners of
// a cell are neighbours in memory; these loads cost less than the gathers they replace.
struct Pairs {
    const double* data;
    int i[N];
    void operator()(Index o, VD& lo, VD& hi) const { load_pairs(data, i, o, lo, hi); }
};

// blend_corners for N points whose axis-0 stride is 1, the corners loaded in pairs (Pairs).
template <int D> inline VD blend_pairs(const Index* s, const VD* f, const Pairs& d) {
    const VD one = set1(1);
    VD c00, c01, c10, c11;  // the corners at offsets 0, sx; sy, sx + sy
    d(0, c00, c01);
    d(s[1], c10, c11);
    if constexpr (D == 2) {
        const VD g0 = sub(one, f[0]), g1 = sub(one, f[1]);
        return add(add(add(mul(mul(g0, g1), c00), mul(mul(f[0], g1), c01)), mul(mul(g0, f[1]), c10)), mul(mul(f[0], f[1]), c11));
    } else {
        VD e00, e01, e10, e11;  // the same, at sz further
        d(s[2], e00, e01);
        d(s[1] + s[2], e10, e11);
        const VD gx = sub(one, f[0]), gy = sub(one, f[1]), gz = sub(one, f[2]);
        const VD lower = add(mul(gy, add(mul(gx, c00), mul(f[0], c01))), mul(f[1], add(mul(gx, c10), mul(f[0], c11))));
        const VD upper = add(mul(gy, add(mul(gx, e00), mul(f[0], e01))), mul(f[1], add(mul(gx, e10), mul(f[0], e11))));
        return add(mul(gz, lower), mul(f[2], upper));
    }
}

// blend_corners for N points: d(o) gathers the corner at offset o from each point's base.
template <int D> inline VD blend(const Index* s, const VD* f, const Corners& d) {
    const VD one = set1(1);
    if constexpr (D == 2) {
        const VD g0 = sub(one, f[0]), g1 = sub(one, f[1]);
        return add(add(add(mul(mul(g0, g1), d(0)), mul(mul(f[0], g1), d(s[0]))), mul(mul(g0, f[1]), d(s[1]))),
                   mul(mul(f[0], f[1]), d(s[0] + s[1])));
    } else {
        const VD gx = sub(one, f[0]), gy = sub(one, f[1]), gz = sub(one, f[2]);
        const Index sx = s[0], sy = s[1], sz = s[2];
        const VD lower = add(mul(gy, add(mul(gx, d(0)), mul(f[0], d(sx)))), mul(f[1], add(mul(gx, d(sy)), mul(f[0], d(sx + sy)))));
        const VD upper = add(mul(gy, add(mul(gx, d(sz)), mul(f[0], d(sx + sz)))),
                             mul(f[1], add(mul(gx, d(sy + sz)), mul(f[0], d(sx + sy + sz)))));
        return add(mul(gz, lower), mul(f[2], upper));
    }
}

// Chooses the corners' loads: pairs along x where its stride is 1, gathers otherwise.
template <int D> inline VD blend_any(const double* data, const Index* stride, const VD* f, VI i0) {
    if (stride[0] == 1) {
        Pairs pairs{data, {}};
        istore(pairs.i, i0);
        return blend_pairs<D>(stride, f, pairs);
    }
    return blend<D>(stride, f, Corners{data, i0});
}

template <int D> void velocities(const FaceField<D>& u, const Vec<D>* x, Vec<D>* v) {
    const GridShape<D>& g = u.shape;
    const Real inv_h = 1 / g.h;
    VI ic[D], jf[D];
    VD fc[D], ff[D];
    for (int b = 0; b < D; ++b) {
        const VD gc = sub(mul(sub(coordinate<D>(x, b), set1(g.origin[b])), set1(inv_h)), set1(0.5));
        locate(g.res[b], gc, ic[b], fc[b]);
        locate(g.res[b] + 1, add(gc, set1(0.5)), jf[b], ff[b]);
    }
    for (int a = 0; a < D; ++a) {
        VI i0 = iset1(0);
        Index s = 1, stride[D];
        VD f[D];
        for (int b = 0; b < D; ++b) {
            const int r = g.res[b] + (a == b);
            stride[b] = r > 1 ? s : 0;
            i0 = iadd(i0, imul(a == b ? jf[b] : ic[b], iset1(int(s))));
            f[b] = a == b ? ff[b] : fc[b];
            s *= r;
        }
        alignas(64) double out[N];
        store(out, blend_any<D>(u.u[size_t(a)].data(), stride, f, i0));
        for (int k = 0; k < N; ++k) v[k][a] = out[k];
    }
}

// linear_at for N points at index-space coordinates g.
template <int D> void linear(const Real* data, const IVec<D>& res, const Vec<D>* g, Real* out) {
    VI i0 = iset1(0);
    Index s = 1, stride[D];
    VD f[D];
    for (int a = 0; a < D; ++a) {
        const int r = res[a];
        VI i;
        locate(r, coordinate<D>(g, a), i, f[a]);
        stride[a] = r > 1 ? s : 0;
        i0 = iadd(i0, imul(i, iset1(int(s))));
        s *= r;
    }
    storeu(out, blend_any<D>(data, stride, f, i0));
}

// catmull_rom_weights for N fractions t, the same expressions in the same order.
inline void catmull_rom(VD t, VD w[4]) {
    const VD t2 = mul(t, t), t3 = mul(t2, t), half = set1(0.5), two = set1(2), three = set1(3);
    w[0] = mul(half, sub(add(neg(t), mul(two, t2)), t3));
    w[1] = mul(half, add(sub(two, mul(set1(5), t2)), mul(three, t3)));
    w[2] = mul(half, sub(add(t, mul(set1(4), t2)), mul(three, t3)));
    w[3] = mul(half, sub(t3, t2));
}

// sample_cubic for N points at index-space coordinates g: the 4^D samples gathered in the scalar
// loops' order, each sum started from +0 as there, the range of the 2^D inner ones taken in the
// same order (which matters only for the sign of a zero), then std::clamp's choice.
template <int D> void cubic(const Real* data, const IVec<D>& res, const Vec<D>* g, Real* out) {
    VI off[D][4];
    VD w[D][4];
    Index s = 1;
    for (int a = 0; a < D; ++a) {
        const int r = res[a];
        VI base;
        VD frac;
        locate(r, coordinate<D>(g, a), base, frac);
        for (int t = 0; t < 4; ++t) off[a][t] = imul(imax(imin(iadd(base, iset1(t - 1)), iset1(r - 1)), iset1(0)), iset1(int(s)));
        catmull_rom(frac, w[a]);
        s *= r;
    }
    VD lo = set1(std::numeric_limits<Real>::max()), hi = set1(-std::numeric_limits<Real>::max()), sum = setzero();
    auto range = [&](VD v) {
        lo = vmin(v, lo);  // std::min(lo, v) is v < lo ? v : lo, which the min instruction gives with v first
        hi = vmax(v, hi);
    };
    if constexpr (D == 2) {
        for (int t1 = 0; t1 < 4; ++t1) {
            VD row = setzero();
            for (int t0 = 0; t0 < 4; ++t0) row = add(row, mul(w[0][t0], gather(data, iadd(off[1][t1], off[0][t0]))));
            sum = add(sum, mul(w[1][t1], row));
        }
        for (int t1 = 1; t1 < 3; ++t1)
            for (int t0 = 1; t0 < 3; ++t0) range(gather(data, iadd(off[1][t1], off[0][t0])));
    } else {
        for (int t2 = 0; t2 < 4; ++t2) {
            VD plane = setzero();
            for (int t1 = 0; t1 < 4; ++t1) {
                const VI b = iadd(off[2][t2], off[1][t1]);
                VD row = setzero();
                for (int t0 = 0; t0 < 4; ++t0) row = add(row, mul(w[0][t0], gather(data, iadd(b, off[0][t0]))));
                plane = add(plane, mul(w[1][t1], row));
            }
            sum = add(sum, mul(w[2][t2], plane));
        }
        for (int t2 = 1; t2 < 3; ++t2)
            for (int t1 = 1; t1 < 3; ++t1)
                for (int t0 = 1; t0 < 3; ++t0) range(gather(data, iadd(iadd(off[2][t2], off[1][t1]), off[0][t0])));
    }
    // std::clamp(sum, lo, hi): sum < lo ? lo : hi < sum ? hi : sum.
    storeu(out, select_lt(sum, lo, lo, select_lt(hi, sum, hi, sum)));
}
