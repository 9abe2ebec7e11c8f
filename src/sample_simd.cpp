// SIMD multilinear sampling (see sample_simd.h): the lane-count-free samplers of
// sample_simd_lanes.inc, compiled once for AVX2 (four doubles) and once for AVX-512 (eight),
// each inside its own target region, so that nothing else in the program is built for either
// and the processor is asked at run time which it has.
#include "sample_simd.h"

#include <limits>

// GCC only: clang defines __GNUC__ too but ignores `#pragma GCC target`, so it takes the scalar
// path (as the smoother's clones do, smooth_kernels.cpp).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#define AQ_HAVE_SIMD_PATHS 1
#endif

namespace aq {

#ifdef AQ_HAVE_SIMD_PATHS

#pragma GCC push_options
#pragma GCC target("avx2")
namespace lanes4 {

constexpr int N = 4;
using VD = __m256d;
using VI = __m128i;
inline VD set1(double v) { return _mm256_set1_pd(v); }
inline VD setzero() { return _mm256_setzero_pd(); }
inline VD add(VD a, VD b) { return _mm256_add_pd(a, b); }
inline VD sub(VD a, VD b) { return _mm256_sub_pd(a, b); }
inline VD mul(VD a, VD b) { return _mm256_mul_pd(a, b); }
inline VD vmin(VD a, VD b) { return _mm256_min_pd(a, b); }
inline VD vmax(VD a, VD b) { return _mm256_max_pd(a, b); }
// The points' coordinates one by one into the lanes. (A loop over the lanes through a buffer,
// which GCC 12 -O3 vectorizes, gave wrong lanes in the eight-lane velocities.)
template <int D> inline VD coordinate(const Vec<D>* x, int b) { return _mm256_set_pd(x[3][b], x[2][b], x[1][b], x[0][b]); }
inline void store(double* p, VD v) { _mm256_store_pd(p, v); }
inline void storeu(double* p, VD v) { _mm256_storeu_pd(p, v); }
// x where g is finite, 0 where it is not.
inline VD where_finite(VD g, VD x) {
    const VD abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
    const VD finite = _mm256_cmp_pd(_mm256_and_pd(g, abs_mask), set1(std::numeric_limits<double>::infinity()), _CMP_LT_OQ);
    return _mm256_blendv_pd(setzero(), x, finite);
}
inline VI cvtt(VD x) { return _mm256_cvttpd_epi32(x); }
inline VD cvt(VI i) { return _mm256_cvtepi32_pd(i); }
inline VI iset1(int v) { return _mm_set1_epi32(v); }
inline VI iadd(VI a, VI b) { return _mm_add_epi32(a, b); }
inline VI imul(VI a, VI b) { return _mm_mullo_epi32(a, b); }
inline VI imin(VI a, VI b) { return _mm_min_epi32(a, b); }
inline VI imax(VI a, VI b) { return _mm_max_epi32(a, b); }
inline VD neg(VD a) { return _mm256_xor_pd(a, set1(-0.0)); }
// a < b ? x : y, lane by lane.
inline VD select_lt(VD a, VD b, VD x, VD y) { return _mm256_blendv_pd(y, x, _mm256_cmp_pd(a, b, _CMP_LT_OQ)); }
inline void istore(int* p, VI i) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), i); }
// The masked form with every lane on: the plain one starts from an undefined register, which
// GCC 12 reports as uninitialized.
inline VD gather(const double* data, VI i) {
    const VD all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    return _mm256_mask_i32gather_pd(setzero(), data, i, all, 8);
}
// Points 0 and 2 in one register, 1 and 3 in the other; unpacking takes each pair's first
// (lo) and second (hi) values in point order.
inline void load_pairs(const double* data, const int* i, Index o, VD& lo, VD& hi) {
    const VD a = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(data + i[0] + o)), _mm_loadu_pd(data + i[2] + o), 1);
    const VD b = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(data + i[1] + o)), _mm_loadu_pd(data + i[3] + o), 1);
    lo = _mm256_unpacklo_pd(a, b);
    hi = _mm256_unpackhi_pd(a, b);
}

#include "sample_simd_lanes.inc"

}  // namespace lanes4
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx2,avx512f,avx512dq")
namespace lanes8 {

constexpr int N = 8;
using VD = __m512d;
using VI = __m256i;
// GCC 12's plain forms of several AVX-512 intrinsics pass an undefined register through an
// all-ones mask, which it then reports as uninitialized: the masked forms with every lane on
// and a zero source are the same instructions.
constexpr __mmask8 all = 0xff;
inline VD set1(double v) { return _mm512_set1_pd(v); }
inline VD setzero() { return _mm512_setzero_pd(); }
inline VD add(VD a, VD b) { return _mm512_add_pd(a, b); }
inline VD sub(VD a, VD b) { return _mm512_sub_pd(a, b); }
inline VD mul(VD a, VD b) { return _mm512_mul_pd(a, b); }
inline VD vmin(VD a, VD b) { return _mm512_mask_min_pd(setzero(), all, a, b); }
inline VD vmax(VD a, VD b) { return _mm512_mask_max_pd(setzero(), all, a, b); }
template <int D> inline VD coordinate(const Vec<D>* x, int b) {
    return _mm512_set_pd(x[7][b], x[6][b], x[5][b], x[4][b], x[3][b], x[2][b], x[1][b], x[0][b]);
}
inline void store(double* p, VD v) { _mm512_store_pd(p, v); }
inline void storeu(double* p, VD v) { _mm512_storeu_pd(p, v); }
inline VD where_finite(VD g, VD x) {
    const VD abs_g = _mm512_castsi512_pd(_mm512_and_si512(_mm512_castpd_si512(g), _mm512_set1_epi64(0x7fffffffffffffffLL)));
    const __mmask8 finite = _mm512_cmp_pd_mask(abs_g, set1(std::numeric_limits<double>::infinity()), _CMP_LT_OQ);
    return _mm512_mask_blend_pd(finite, setzero(), x);
}
inline VI cvtt(VD x) { return _mm512_mask_cvttpd_epi32(_mm256_setzero_si256(), all, x); }
inline VD cvt(VI i) { return _mm512_mask_cvtepi32_pd(setzero(), all, i); }
inline VI iset1(int v) { return _mm256_set1_epi32(v); }
inline VI iadd(VI a, VI b) { return _mm256_add_epi32(a, b); }
inline VI imul(VI a, VI b) { return _mm256_mullo_epi32(a, b); }
inline VI imin(VI a, VI b) { return _mm256_min_epi32(a, b); }
inline VI imax(VI a, VI b) { return _mm256_max_epi32(a, b); }
inline VD neg(VD a) { return _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a), _mm512_castpd_si512(set1(-0.0)))); }
inline VD select_lt(VD a, VD b, VD x, VD y) { return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(a, b, _CMP_LT_OQ), y, x); }
inline void istore(int* p, VI i) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), i); }
inline VD gather(const double* data, VI i) { return _mm512_mask_i32gather_pd(setzero(), all, i, data, 8); }
// Points 0, 2, 4, 6 in the 128-bit lanes of one register, 1, 3, 5, 7 in the other; unpacking
// works lane by lane, which gives each pair's first and second values in point order.
inline void load_pairs(const double* data, const int* i, Index o, VD& lo, VD& hi) {
    VD a = _mm512_castpd128_pd512(_mm_loadu_pd(data + i[0] + o));  // the lane index is an immediate
    a = _mm512_insertf64x2(a, _mm_loadu_pd(data + i[2] + o), 1);
    a = _mm512_insertf64x2(a, _mm_loadu_pd(data + i[4] + o), 2);
    a = _mm512_insertf64x2(a, _mm_loadu_pd(data + i[6] + o), 3);
    VD b = _mm512_castpd128_pd512(_mm_loadu_pd(data + i[1] + o));
    b = _mm512_insertf64x2(b, _mm_loadu_pd(data + i[3] + o), 1);
    b = _mm512_insertf64x2(b, _mm_loadu_pd(data + i[5] + o), 2);
    b = _mm512_insertf64x2(b, _mm_loadu_pd(data + i[7] + o), 3);
    lo = _mm512_mask_unpacklo_pd(setzero(), all, a, b);
    hi = _mm512_mask_unpackhi_pd(setzero(), all, a, b);
}

#include "sample_simd_lanes.inc"

}  // namespace lanes8
#pragma GCC pop_options

namespace {

bool has_avx2() {
    static const bool yes = __builtin_cpu_supports("avx2");
    return yes;
}
bool has_avx512() {
    static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
    return yes;
}

// eight(k) for k = 0, 8, ... while 8 points are left and the processor has AVX-512, then
// four(k) while 4 are left and it has AVX2; the number of points done.
template <class Eight, class Four> Index by_lanes(Index n, int max_lanes, Eight&& eight, Four&& four) {
    Index k = 0;
    if (max_lanes >= 8 && has_avx512())
        for (; k + 8 <= n; k += 8) eight(k);
    if (max_lanes >= 4 && has_avx2())
        for (; k + 4 <= n; k += 4) four(k);
    return k;
}

}  // namespace

template <int D> Index velocities_simd(const FaceField<D>& u, const Vec<D>* x, Vec<D>* v, Index n, int max_lanes) {
    for (int a = 0; a < D; ++a)
        if (u.shape.n_faces(a) >= Index(std::numeric_limits<int>::max())) return 0;  // the 32-bit indices
    return by_lanes(
        n, max_lanes, [&](Index k) { lanes8::velocities<D>(u, x + k, v + k); }, [&](Index k) { lanes4::velocities<D>(u, x + k, v + k); });
}

template <int D>
Index linear_simd(const Real* data, Index size, const IVec<D>& res, const Vec<D>* g, Real* out, Index n, int max_lanes) {
    if (size >= Index(std::numeric_limits<int>::max())) return 0;
    return by_lanes(
        n, max_lanes, [&](Index k) { lanes8::linear<D>(data, res, g + k, out + k); },
        [&](Index k) { lanes4::linear<D>(data, res, g + k, out + k); });
}

template <int D>
Index cubic_simd(const Real* data, Index size, const IVec<D>& res, const Vec<D>* g, Real* out, Index n, int max_lanes) {
    if (size >= Index(std::numeric_limits<int>::max())) return 0;
    return by_lanes(
        n, max_lanes, [&](Index k) { lanes8::cubic<D>(data, res, g + k, out + k); },
        [&](Index k) { lanes4::cubic<D>(data, res, g + k, out + k); });
}

#else  // no x86-64 GCC: the scalar path only

template <int D> Index velocities_simd(const FaceField<D>&, const Vec<D>*, Vec<D>*, Index, int) { return 0; }
template <int D> Index linear_simd(const Real*, Index, const IVec<D>&, const Vec<D>*, Real*, Index, int) { return 0; }
template <int D> Index cubic_simd(const Real*, Index, const IVec<D>&, const Vec<D>*, Real*, Index, int) { return 0; }

#endif

template Index velocities_simd<2>(const FaceField<2>&, const Vec<2>*, Vec<2>*, Index, int);
template Index velocities_simd<3>(const FaceField<3>&, const Vec<3>*, Vec<3>*, Index, int);
template Index linear_simd<2>(const Real*, Index, const IVec<2>&, const Vec<2>*, Real*, Index, int);
template Index linear_simd<3>(const Real*, Index, const IVec<3>&, const Vec<3>*, Real*, Index, int);
template Index cubic_simd<2>(const Real*, Index, const IVec<2>&, const Vec<2>*, Real*, Index, int);
template Index cubic_simd<3>(const Real*, Index, const IVec<3>&, const Vec<3>*, Real*, Index, int);

}  // namespace aq
