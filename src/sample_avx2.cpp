// AVX2 multilinear sampling (see sample_avx2.h). Every line mirrors interpolate.cpp's locate_axis,
// blend_corners and sample_velocity, lane by lane: plain multiplies and adds in the same order
// (no FMA, which would round differently), the same clamps, the same truncation.
#include "sample_avx2.h"

#include <limits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define AQ_HAVE_AVX2_PATH 1
#endif

namespace aq {

#ifdef AQ_HAVE_AVX2_PATH

namespace {

#define AQ_AVX2 __attribute__((target("avx2")))

// locate_axis for four coordinates g along an axis of r samples: base index i and fraction f.
// std::clamp(g, 0, r - 1) is max(0, min(r - 1, g)) with the operands in this order (maxpd and
// minpd return their second operand on ties, as std::clamp returns g), and a non-finite g
// samples the first point.
AQ_AVX2 inline void locate4(int r, __m256d g, __m128i& i, __m256d& f) {
    const __m256d zero = _mm256_setzero_pd();
    const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
    const __m256d finite =
        _mm256_cmp_pd(_mm256_and_pd(g, abs_mask), _mm256_set1_pd(std::numeric_limits<double>::infinity()), _CMP_LT_OQ);
    __m256d x = _mm256_max_pd(zero, _mm256_min_pd(_mm256_set1_pd(double(r - 1)), g));
    x = _mm256_blendv_pd(zero, x, finite);
    i = _mm_min_epi32(_mm256_cvttpd_epi32(x), _mm_set1_epi32(r - 2 > 0 ? r - 2 : 0));
    f = r > 1 ? _mm256_sub_pd(x, _mm256_cvtepi32_pd(i)) : zero;
}

AQ_AVX2 inline __m256d mul(__m256d a, __m256d b) { return _mm256_mul_pd(a, b); }
AQ_AVX2 inline __m256d add(__m256d a, __m256d b) { return _mm256_add_pd(a, b); }

// The four points' samples at offset o from their base indices i0.
struct Corners {
    const double* data;
    __m128i i0;
    // The masked form with every lane on: the plain one starts from an undefined register, which
    // GCC 12 reports as uninitialized.
    AQ_AVX2 __m256d operator()(Index o) const {
        const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
        return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), data, _mm_add_epi32(i0, _mm_set1_epi32(int(o))), all, 8);
    }
};

// The four points' samples at offsets o and o + 1 from their base indices, as two vectors: each
// point's pair is one 16-byte load, and the four pairs are transposed. Along axis 0 the corners of
// a cell are neighbours in memory; 16 such loads cost less than the 8 gathers they replace.
struct Pairs {
    const double* data;
    int i[4];
    AQ_AVX2 void operator()(Index o, __m256d& lo, __m256d& hi) const {
        const __m256d a = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(data + i[0] + o)), _mm_loadu_pd(data + i[2] + o), 1);
        const __m256d b = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(data + i[1] + o)), _mm_loadu_pd(data + i[3] + o), 1);
        lo = _mm256_unpacklo_pd(a, b);
        hi = _mm256_unpackhi_pd(a, b);
    }
};

// blend_corners for four points whose axis-0 stride is 1, the corners loaded in pairs (Pairs).
template <int D> AQ_AVX2 inline __m256d blend4_pairs(const Index* s, const __m256d* f, const Pairs& d) {
    const __m256d one = _mm256_set1_pd(1);
    __m256d c00, c01, c10, c11;  // the corners at offsets 0, sx; sy, sx + sy
    d(0, c00, c01);
    d(s[1], c10, c11);
    if constexpr (D == 2) {
        const __m256d g0 = _mm256_sub_pd(one, f[0]), g1 = _mm256_sub_pd(one, f[1]);
        return add(add(add(mul(mul(g0, g1), c00), mul(mul(f[0], g1), c01)), mul(mul(g0, f[1]), c10)),
                   mul(mul(f[0], f[1]), c11));
    } else {
        __m256d e00, e01, e10, e11;  // the same, at sz further
        d(s[2], e00, e01);
        d(s[1] + s[2], e10, e11);
        const __m256d gx = _mm256_sub_pd(one, f[0]), gy = _mm256_sub_pd(one, f[1]), gz = _mm256_sub_pd(one, f[2]);
        const __m256d lower = add(mul(gy, add(mul(gx, c00), mul(f[0], c01))), mul(f[1], add(mul(gx, c10), mul(f[0], c11))));
        const __m256d upper = add(mul(gy, add(mul(gx, e00), mul(f[0], e01))), mul(f[1], add(mul(gx, e10), mul(f[0], e11))));
        return add(mul(gz, lower), mul(f[2], upper));
    }
}

// blend_corners for four points: d(o) gathers the corner at offset o from each point's base.
template <int D> AQ_AVX2 inline __m256d blend4(const Index* s, const __m256d* f, const Corners& d) {
    const __m256d one = _mm256_set1_pd(1);
    if constexpr (D == 2) {
        const __m256d g0 = _mm256_sub_pd(one, f[0]), g1 = _mm256_sub_pd(one, f[1]);
        return add(add(add(mul(mul(g0, g1), d(0)), mul(mul(f[0], g1), d(s[0]))), mul(mul(g0, f[1]), d(s[1]))),
                   mul(mul(f[0], f[1]), d(s[0] + s[1])));
    } else {
        const __m256d gx = _mm256_sub_pd(one, f[0]), gy = _mm256_sub_pd(one, f[1]), gz = _mm256_sub_pd(one, f[2]);
        const Index sx = s[0], sy = s[1], sz = s[2];
        const __m256d lower = add(mul(gy, add(mul(gx, d(0)), mul(f[0], d(sx)))), mul(f[1], add(mul(gx, d(sy)), mul(f[0], d(sx + sy)))));
        const __m256d upper = add(mul(gy, add(mul(gx, d(sz)), mul(f[0], d(sx + sz)))),
                                  mul(f[1], add(mul(gx, d(sy + sz)), mul(f[0], d(sx + sy + sz)))));
        return add(mul(gz, lower), mul(f[2], upper));
    }
}

template <int D> AQ_AVX2 void velocities4(const FaceField<D>& u, const Vec<D>* x, Vec<D>* v) {
    const GridShape<D>& g = u.shape;
    const Real inv_h = 1 / g.h;
    __m128i ic[D], jf[D];
    __m256d fc[D], ff[D];
    for (int b = 0; b < D; ++b) {
        const __m256d xb = _mm256_set_pd(x[3][b], x[2][b], x[1][b], x[0][b]);
        const __m256d gc = _mm256_sub_pd(mul(_mm256_sub_pd(xb, _mm256_set1_pd(g.origin[b])), _mm256_set1_pd(inv_h)),
                                         _mm256_set1_pd(0.5));
        locate4(g.res[b], gc, ic[b], fc[b]);
        locate4(g.res[b] + 1, add(gc, _mm256_set1_pd(0.5)), jf[b], ff[b]);
    }
    for (int a = 0; a < D; ++a) {
        __m128i i0 = _mm_setzero_si128();
        Index s = 1, stride[D];
        __m256d f[D];
        for (int b = 0; b < D; ++b) {
            const int r = g.res[b] + (a == b);
            stride[b] = r > 1 ? s : 0;
            i0 = _mm_add_epi32(i0, _mm_mullo_epi32(a == b ? jf[b] : ic[b], _mm_set1_epi32(int(s))));
            f[b] = a == b ? ff[b] : fc[b];
            s *= r;
        }
        __m256d va;
        if (stride[0] == 1) {
            Pairs pairs{u.u[size_t(a)].data(), {}};
            _mm_storeu_si128(reinterpret_cast<__m128i*>(pairs.i), i0);
            va = blend4_pairs<D>(stride, f, pairs);
        } else {
            va = blend4<D>(stride, f, Corners{u.u[size_t(a)].data(), i0});
        }
        alignas(32) double out[4];
        _mm256_store_pd(out, va);
        for (int k = 0; k < 4; ++k) v[k][a] = out[k];
    }
}

// linear_at for four points at index-space coordinates g.
template <int D> AQ_AVX2 void linear4(const Real* data, const IVec<D>& res, const Vec<D>* g, Real* out) {
    __m128i i0 = _mm_setzero_si128();
    Index s = 1, stride[D];
    __m256d f[D];
    for (int a = 0; a < D; ++a) {
        const int r = res[a];
        __m128i i;
        locate4(r, _mm256_set_pd(g[3][a], g[2][a], g[1][a], g[0][a]), i, f[a]);
        stride[a] = r > 1 ? s : 0;
        i0 = _mm_add_epi32(i0, _mm_mullo_epi32(i, _mm_set1_epi32(int(s))));
        s *= r;
    }
    if (stride[0] == 1) {
        Pairs pairs{data, {}};
        _mm_storeu_si128(reinterpret_cast<__m128i*>(pairs.i), i0);
        _mm256_storeu_pd(out, blend4_pairs<D>(stride, f, pairs));
    } else {
        _mm256_storeu_pd(out, blend4<D>(stride, f, Corners{data, i0}));
    }
}

}  // namespace

bool linear_avx2_usable(Index n) {
    static const bool cpu = __builtin_cpu_supports("avx2");
    return cpu && n < Index(std::numeric_limits<int>::max());
}

template <int D> void linear_avx2(const Real* data, const IVec<D>& res, const Vec<D>* g, Real* out, Index n) {
    for (Index k = 0; k + 4 <= n; k += 4) linear4<D>(data, res, g + k, out + k);
}

template <int D> bool velocities_avx2_usable(const FaceField<D>& u) {
    static const bool cpu = __builtin_cpu_supports("avx2");
    if (!cpu) return false;
    for (int a = 0; a < D; ++a)
        if (u.shape.n_faces(a) >= Index(std::numeric_limits<int>::max())) return false;
    return true;
}

template <int D> void velocities_avx2(const FaceField<D>& u, const Vec<D>* x, Vec<D>* v, Index n) {
    for (Index k = 0; k + 4 <= n; k += 4) velocities4<D>(u, x + k, v + k);
}

#undef AQ_AVX2

#else  // no x86-64 GCC: the scalar path only

template <int D> bool velocities_avx2_usable(const FaceField<D>&) { return false; }
template <int D> void velocities_avx2(const FaceField<D>&, const Vec<D>*, Vec<D>*, Index) {}
bool linear_avx2_usable(Index) { return false; }
template <int D> void linear_avx2(const Real*, const IVec<D>&, const Vec<D>*, Real*, Index) {}

#endif

template bool velocities_avx2_usable<2>(const FaceField<2>&);
template bool velocities_avx2_usable<3>(const FaceField<3>&);
template void velocities_avx2<2>(const FaceField<2>&, const Vec<2>*, Vec<2>*, Index);
template void velocities_avx2<3>(const FaceField<3>&, const Vec<3>*, Vec<3>*, Index);
template void linear_avx2<2>(const Real*, const IVec<2>&, const Vec<2>*, Real*, Index);
template void linear_avx2<3>(const Real*, const IVec<3>&, const Vec<3>*, Real*, Index);

}  // namespace aq
