// Parallel sums that give the same bits on every run (docs/performance.md).
#pragma once
#include "types.h"

#include <array>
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

}  // namespace aq
