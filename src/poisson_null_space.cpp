// The pressure system's constant null spaces (see poisson.h): the pure-Neumann components of the
// unknowns (a closed box full of liquid, a region a control shape seals off) found after each
// assembly, and their means removed from a vector.
#include "poisson.h"

#include "big_array.h"
#include "ordered_sum.h"
#include "row_spans.h"
#include "stencil_row.h"

#include <algorithm>
#include <cmath>

namespace aq {

// Every cell an unknown and every coupling inside the grid nonzero (the two-phase model, a closed
// box full of liquid): the cells are one component, which the union-find below would find by a
// serial pass over the grid.
template <int D> bool PoissonSystem<D>::one_connected_component() const {
    const GridShape<D>& g = grid_;
    if (n_unknowns_ != g.n_cells()) return false;  // some cell is not an unknown
    const int nx = g.res[0];
    const Index rows = g.n_cells() / nx;
    bool all = true;
#pragma omp parallel for reduction(&& : all) schedule(static)
    for (Index row = 0; row < rows; ++row) {
        const IVec<D> c = GridShape<D>::unflat(g.res, row * nx);  // the row's first cell
        const Index base = row * nx;
        bool ok = true;
        for (int x = 0; x < nx; ++x) ok = ok && unknown_[size_t(base + x)];
        for (int x = 0; x + 1 < nx; ++x) ok = ok && up_[0][size_t(base + x)] != 0;
        for (int a = 1; a < D; ++a)
            if (c[a] + 1 < g.res[a])
                for (int x = 0; x < nx; ++x) ok = ok && up_[size_t(a)][size_t(base + x)] != 0;
        all = all && ok;
    }
    return all;
}

template <int D> void PoissonSystem<D>::find_null_spaces() {
    // A component of unknowns is singular when no face ties it to a known pressure, i.e. its
    // diagonal equals the sum of its couplings everywhere. Components by union-find over the
    // couplings to the lower neighbours, in one sweep with the coordinates kept by an odometer
    // (a breadth-first search spent a division per cell on them: 50 ms at 128^3).
    const GridShape<D>& g = grid_;
    const Index n = g.n_cells();
    if (one_connected_component()) {
        // The same answer as the union-find's: singular (every cell in one list, in order) unless
        // some cell's diagonal exceeds its couplings.
        std::array<Index, D> stride{};
        for (int a = 0; a < D; ++a) stride[size_t(a)] = a == 0 ? 1 : stride[size_t(a - 1)] * g.res[a - 1];
        // Row by row, the coordinates from the row (a cell's from its flat index took two
        // 64-bit divisions an axis: about a millisecond of CPU a step at 512^2, perf).
        bool tied = false;
        const int nx = g.res[0];
#pragma omp parallel for reduction(|| : tied) schedule(static)
        for (Index row = 0; row < n / nx; ++row) {
            const IVec<D> c = GridShape<D>::unflat(g.res, row * nx);  // the row's first cell
            for (int x = 0; x < nx; ++x) {
                const Index i = row * nx + x;
                Real off = 0;
                for (int a = 0; a < D; ++a) {
                    const int ca = a == 0 ? x : c[a];
                    off -= up_[size_t(a)][size_t(i)];
                    if (ca > 0) off -= up_[size_t(a)][size_t(i - stride[size_t(a)])];
                }
                tied = tied || diag_[size_t(i)] > off * (1 + 1e-12);
            }
        }
        if (tied) return;
        // The list is kept from the last assembly (reset), where a list of every cell in cell
        // order is 0 .. n - 1 already: a fresh one, zeroed by one thread and faulted in afresh,
        // was about 0.25 ms of a 16 ms two-phase step at 256^2 (perf), the other thread waiting.
        singular_.resize(1);
        singular_[0].swap(all_cells_);
        std::vector<Index>& all = singular_[0];
        if (all.size() != size_t(n)) {
            assign_large(all, size_t(n), Index(0));
#pragma omp parallel for schedule(static)
            for (Index i = 0; i < n; ++i) all[size_t(i)] = i;
        }
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) component_[size_t(i)] = 0;
        return;
    }
    // The passes below visit each row's span of unknowns only (span_, set before this), without
    // the air of a free surface (7/8 of the dam break's cells at 128^3). The unions go in parallel,
    // each thread over its slabs (along the slowest axis), and then the couplings between the
    // threads' slabs: the components do not depend on the unions' order, nor do their roots, each
    // component's smallest cell (a union makes the smaller root the parent), so the result is the
    // one pass in cell order's (it took 10 ms of the dam break's 128^3 assembly, the other thread
    // waiting). The numbering goes in cell order, as before.
    const int nx = g.res[0];
    const Index rows = n / nx;
    const int slabs = g.res[D - 1];
    const Index rows_per_slab = rows / slabs;
    auto for_each_unknown = [&](Index row0, Index row1, auto&& f) {  // f(i, coordinates) in cell order
        for_rows<D>(g.res, row0, row1, [&](Index row, IVec<D> c) {
            const auto [lo, hi] = span_[size_t(row)];
            for (int x = lo; x < hi; ++x) {
                c[0] = x;
                if (unknown_[size_t(row * nx + x)]) f(row * nx + x, static_cast<const IVec<D>&>(c));
            }
        });
    };
    std::vector<Index>& parent = uf_parent_;  // scratch kept between assemblies (page faults)
    if (parent.size() != size_t(n)) assign_large(parent, size_t(n), Index(0));
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) parent[size_t(i)] = i;
    auto find = [&](Index i) {
        while (parent[size_t(i)] != i) {
            parent[size_t(i)] = parent[size_t(parent[size_t(i)])];  // path halving
            i = parent[size_t(i)];
        }
        return i;
    };
    auto unite = [&](Index i, Index j) {
        const Index ri = find(i), rj = find(j);
        if (ri != rj) parent[size_t(std::max(ri, rj))] = std::min(ri, rj);
    };
    std::array<Index, D> stride{};
    for (int a = 0; a < D; ++a) stride[size_t(a)] = a == 0 ? 1 : stride[size_t(a - 1)] * g.res[a - 1];
    std::vector<char>& tied = uf_tied_;  // the cell's diagonal exceeds its couplings
    assign_large(tied, size_t(n), char(0));
    std::vector<int> first_slab;  // of each thread's share after the first
#pragma omp parallel
    {
        const auto [k0, k1] = my_static_share(Index(slabs));
        // Unions within the share only: its trees stay in its cells.
        for_each_unknown(k0 * rows_per_slab, k1 * rows_per_slab, [&](Index i, const IVec<D>& c) {
            Real off = 0;
            for (int a = 0; a < D; ++a) {
                const Index st = stride[size_t(a)];
                const Real k_up = up_[size_t(a)][size_t(i)];
                off -= k_up;
                if (c[a] > 0) {
                    const Real k_lo = up_[size_t(a)][size_t(i - st)];
                    off -= k_lo;
                    if (k_lo != 0 && (a < D - 1 || c[a] > k0)) unite(i, i - st);
                }
            }
            tied[size_t(i)] = diag_[size_t(i)] > off * (1 + 1e-12);
        });
#pragma omp critical
        if (k0 > 0 && k0 < k1) first_slab.push_back(int(k0));
    }
    for (const int k : first_slab)  // the couplings between the shares
        for_each_unknown(k * rows_per_slab, (k + 1) * rows_per_slab, [&](Index i, const IVec<D>&) {
            const Index st = stride[size_t(D - 1)];
            if (up_[size_t(D - 1)][size_t(i - st)] != 0) unite(i, i - st);
        });
    // Every unknown's root, read in parallel (no thread writes the trees now), and the number of
    // components.
    std::vector<Index>& root = uf_root_;
    if (root.size() != size_t(n)) assign_large(root, size_t(n), Index(0));
    Index n_components = 0;
#pragma omp parallel reduction(+ : n_components)
    {
        const auto [r0, r1] = my_static_share(rows);
        for_each_unknown(r0, r1, [&](Index i, const IVec<D>&) {
            Index r = i;
            while (parent[size_t(r)] != r) r = parent[size_t(r)];
            root[size_t(i)] = r;
            n_components += r == i;
        });
    }
    // A component is anchored when any of its cells is tied. Usually all are (a free surface's
    // liquid touches its air), and there is nothing to number.
    std::vector<char>& anchored = uf_anchored_;
    assign_large(anchored, size_t(n), char(0));
#pragma omp parallel
    {
        const auto [r0, r1] = my_static_share(rows);
        for_each_unknown(r0, r1, [&](Index i, const IVec<D>&) {
            if (!tied[size_t(i)]) return;
#pragma omp atomic write
            anchored[size_t(root[size_t(i)])] = 1;
        });
    }
    Index n_anchored = 0;
#pragma omp parallel reduction(+ : n_anchored)
    {
        const auto [r0, r1] = my_static_share(rows);
        for_each_unknown(r0, r1, [&](Index i, const IVec<D>&) { n_anchored += root[size_t(i)] == i && anchored[size_t(i)]; });
    }
    if (n_anchored == n_components) return;
    // Roots are each component's smallest cell, so numbering the singular ones in cell order
    // lists them as before.
    std::vector<int>& slot = uf_slot_;
    assign_large(slot, size_t(n), -1);
    for_each_unknown(0, rows, [&](Index i, const IVec<D>&) {
        const Index r = root[size_t(i)];
        if (anchored[size_t(r)]) return;
        if (slot[size_t(r)] < 0) {
            slot[size_t(r)] = int(singular_.size());
            singular_.emplace_back();
        }
        component_[size_t(i)] = slot[size_t(r)];
        singular_[size_t(slot[size_t(r)])].push_back(i);
    });
}

template <int D> void PoissonSystem<D>::project_null_space(std::vector<Real>& x) const {
    // One component of every cell (its list is then 0 .. n - 1): the same, over contiguous cells,
    // in parallel (ordered_sum.h).
    if (singular_.size() == 1 && singular_[0].size() == x.size()) {
        const Index n = Index(x.size());
        const Real mean = ordered_sums<1>(n, [&](Index i, std::array<Real, 1>& s) { s[0] += x[size_t(i)]; })[0] / Real(n);
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) x[size_t(i)] -= mean;
        return;
    }
    for (const std::vector<Index>& cells : singular_) {
        Real mean = 0;
        for (Index i : cells) mean += x[size_t(i)];
        mean /= Real(cells.size());
        for (Index i : cells) x[size_t(i)] -= mean;
    }
}

#define AQ_INSTANTIATE(D)                                                   \
    template bool PoissonSystem<D>::one_connected_component() const;        \
    template void PoissonSystem<D>::find_null_spaces();                     \
    template void PoissonSystem<D>::project_null_space(std::vector<Real>&) const;
AQ_INSTANTIATE(2)
AQ_INSTANTIATE(3)
#undef AQ_INSTANTIATE

}  // namespace aq
