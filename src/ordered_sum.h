// Parallel sums and lists that give the same bits and order on every run (docs/performance.md).
#pragma once
#include "types.h"

#include <algorithm>
#include <array>
#include <utility>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace aq {

// The K sums over i in [0, n) of the terms that add(i, acc) adds to acc[0..K). Each thread sums
// its static share in order, and the shares are added in thread order. An OpenMP reduction adds
// the shares in the order the threads finish: with one or two threads that is the same (the
// first share is added to 0, and a + b = b + a), so these are its very bits, but with three or
// more the last bits changed from one run of a scene to the next.
template <int K, class F> std::array<Real, K> ordered_sums(Index n, F&& add) {
    std::array<Real, K> total{};
#ifdef _OPENMP
    std::vector<std::array<Real, K>> share(size_t(omp_get_max_threads()), std::array<Real, K>{});
#pragma omp parallel
    {
        std::array<Real, K> acc{};
#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) add(i, acc);
        share[size_t(omp_get_thread_num())] = acc;
    }
    for (const std::array<Real, K>& s : share)
        for (int k = 0; k < K; ++k) total[size_t(k)] += s[size_t(k)];
#else
    for (Index i = 0; i < n; ++i) add(i, total);
#endif
    return total;
}

// Thread t's share of [0, n) under `schedule(static)` without a chunk size, as libgomp splits
// it: one contiguous chunk a thread, in thread order, the first n % threads threads one
// iteration longer; so that a loop can run over its own share by hand (ordered_span_sums; the
// V-cycle and PCG checksums, odd sizes among them, are the same bits as with the omp for).
inline std::pair<Index, Index> static_share(Index n, int threads, int t) {
    const Index q = n / threads, r = n % threads;
    const Index lo = t * q + std::min<Index>(t, r);
    return {lo, lo + q + (t < r ? 1 : 0)};
}

// The calling thread's static_share of [0, n) in its team (all of it outside a parallel region).
inline std::pair<Index, Index> my_static_share(Index n) {
#ifdef _OPENMP
    return static_share(n, omp_get_num_threads(), omp_get_thread_num());
#else
    return {0, n};
#endif
}

// The same sums over the cells of the rows' spans only (rows of nx cells; row k's terms lie in
// [k nx + spans[k].first, k nx + spans[k].second)), for terms that are zero elsewhere: each thread
// takes its static share of [0, n) and skips the rest of it, so every share adds the same nonzero
// terms in the same order as ordered_sums (a sum that starts at +0 and skips zeros is unchanged),
// and the result has ordered_sums' bits. f(lo, hi, acc) adds the terms of cells [lo, hi).
template <int K, class F>
std::array<Real, K> ordered_span_sums(Index n, int nx, const std::vector<std::pair<int, int>>& spans, F&& add_range) {
    std::array<Real, K> total{};
    auto run = [&](Index lo, Index hi, std::array<Real, K>& acc) {
        if (lo >= hi) return;
        for (Index row = lo / nx; row <= (hi - 1) / nx; ++row) {
            const Index a = std::max(lo, row * nx + spans[size_t(row)].first);
            const Index b = std::min(hi, row * nx + spans[size_t(row)].second);
            if (a < b) add_range(a, b, acc);
        }
    };
#ifdef _OPENMP
    std::vector<std::array<Real, K>> share(size_t(omp_get_max_threads()), std::array<Real, K>{});
#pragma omp parallel
    {
        std::array<Real, K> acc{};
        const auto [lo, hi] = static_share(n, omp_get_num_threads(), omp_get_thread_num());
        run(lo, hi, acc);
        share[size_t(omp_get_thread_num())] = acc;
    }
    for (const std::array<Real, K>& s : share)
        for (int k = 0; k < K; ++k) total[size_t(k)] += s[size_t(k)];
#else
    run(0, n, total);
#endif
    return total;
}

// f(lo, hi) for the cells [lo, hi) of every row's span, the rows shared among the threads.
template <class F> void for_each_span(int nx, const std::vector<std::pair<int, int>>& spans, F&& f) {
#pragma omp parallel for schedule(static)
    for (Index row = 0; row < Index(spans.size()); ++row) {
        const auto [a, b] = spans[size_t(row)];
        if (a < b) f(row * nx + a, row * nx + b);
    }
}

// What append(i, list) appends for i = 0, 1, ..., n - 1, in that order: each thread appends those
// of its static share to a list of its own, and the lists are joined in thread order, so the
// result is the serial loop's on any number of threads.
template <class T, class F> std::vector<T> ordered_lists(Index n, F&& append) {
    std::vector<T> all;
#ifdef _OPENMP
    std::vector<std::vector<T>> part(static_cast<size_t>(omp_get_max_threads()));
#pragma omp parallel
    {
        const int t = omp_get_thread_num();
        const auto [lo, hi] = static_share(n, omp_get_num_threads(), t);
        for (Index i = lo; i < hi; ++i) append(i, part[size_t(t)]);
    }
    for (const std::vector<T>& p : part) all.insert(all.end(), p.begin(), p.end());
#else
    for (Index i = 0; i < n; ++i) append(i, all);
#endif
    return all;
}

}  // namespace aq
