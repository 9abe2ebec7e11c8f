// Large arrays on transparent huge pages (docs/performance.md): the pressure system's and the
// solvers' arrays are tens to hundreds of MB in 3D, and a stencil walking three planes of them at
// once misses the TLB on 4 KB pages. Linux gives 2 MB pages to a region advised before its first
// touch (THP "madvise" mode, this machine's default); elsewhere the advice is a no-op.
#pragma once
#include "types.h"

#include <cstddef>
#include <vector>

namespace aq {

// Advises the 2 MB-aligned part of [p, p + bytes) to use huge pages; false if it could not.
bool advise_huge_pages(void* p, std::size_t bytes);

// v.assign(n, value), with fresh storage of a large array advised before its pages are first
// touched, and touched by all threads (OpenMP) so that each thread's part is local.
template <class T> void assign_large(std::vector<T>& v, std::size_t n, T value) {
    constexpr std::size_t k_large = std::size_t(4) << 20;  // bytes; smaller arrays stay as they are
    if (v.capacity() < n && n * sizeof(T) >= k_large) {
        std::vector<T> fresh;
        fresh.reserve(n);
        advise_huge_pages(fresh.data(), n * sizeof(T));
        v.swap(fresh);
    }
    v.resize(n);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < Index(n); ++i) v[std::size_t(i)] = value;
}

}  // namespace aq
