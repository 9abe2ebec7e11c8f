// The multigrid smoother's schedule (multigrid_smooth.cpp): bands of slabs that hold equal work, and
// Gauss-Seidel half-sweeps done as a wavefront over the slabs of a band (docs/performance.md).
// A slab is the cells that share their coordinate along the slowest axis: a row in 2D, a plane in
// 3D.
#pragma once
#include <algorithm>
#include <vector>

namespace aq {

// Bands for `threads` threads, thread t's slabs [bands[t], bands[t + 1]), each about the same
// share of the work; prefix[k] is the work of slabs [0, k) (slabs + 1 entries).
inline std::vector<int> balanced_bands(const std::vector<double>& prefix, int threads) {
    const int slabs = int(prefix.size()) - 1;
    std::vector<int> bands(size_t(threads) + 1, 0);
    for (int t = 1; t < threads; ++t) {
        const double goal = prefix.back() * t / threads;
        const int k = int(std::lower_bound(prefix.begin(), prefix.end(), goal) - prefix.begin());
        bands[size_t(t)] = std::clamp(k, bands[size_t(t) - 1], slabs);
    }
    bands[size_t(threads)] = slabs;
    return bands;
}

// `half` half-sweeps h = 0, 1, ... of the calling thread's band [a, b) of `slabs`, called by every
// thread of the team with its own band (threads: the team's size; 1 for one thread alone);
// sweep(k, h) does half-sweep h on slab k, whose cells read only those of slabs k - 1..k + 1 as
// the previous half-sweep left them.
// Half-sweep h of slab k needs only half-sweep h - 1 of slabs k - 1..k + 1, so at step s a thread
// does half-sweep h of slab s - h for h = 0, 1, ... (h - 1 of slab s - h + 1 is then done, and
// nothing still has to read what h overwrites). The few slabs a wavefront holds stay in the
// cache, and the level is read from memory once for `depth` half-sweeps instead of once for each.
// Within its band, half-sweep h covers all but h slabs next to each neighbour's band (a
// trapezoid that needs nothing of the neighbours' bands but what they leave unwritten); after a
// barrier, each thread fills the triangle at its band's top border, half-sweep h on the 2h slabs
// around it. Every cell gets the same updates from the same values as sweep by sweep, so the
// result has the same bits on any number of threads. The half-sweeps go `depth` at a time, and
// every band must be at least 2 depth slabs wide.
template <class F> void wavefront_sweeps(int slabs, int a, int b, int threads, int half, int depth, F&& sweep) {
    const int lo_shrink = a > 0, hi_shrink = b < slabs;
    for (int h0 = 0; h0 < half; h0 += depth) {
        const int H = std::min(depth, half - h0);
        for (int s = a; s < b + H; ++s)
            for (int h = 0; h < H; ++h) {
                const int k = s - h;
                if (k >= a + h * lo_shrink && k < b - h * hi_shrink) sweep(k, h0 + h);
            }
        if (threads == 1) continue;
#pragma omp barrier
        if (hi_shrink)
            for (int h = 1; h < H; ++h)
                for (int k = b - h; k < b + h; ++k) sweep(k, h0 + h);
#pragma omp barrier
    }
}

}  // namespace aq
