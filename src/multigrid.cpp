// Multigrid V-cycle preconditioner (see multigrid.h).
#include "multigrid.h"

#include "multigrid_team.h"
#include "row_spans.h"
#include "stencil_row.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aq {

using namespace mg;

template <int D> MultigridPreconditioner<D>::MultigridPreconditioner(const MultigridOptions& options) : opt_(options) {}

// The set-up writes a level's coefficients only where its cells can be active (the rows' ranges
// in Level::written), and clears what the last one wrote first: everywhere else they are zero
// already, and a free surface's air (7/8 of the dam break's cells at 128^3) is not rewritten
// every step. The levels hold what writing every cell gave.
template <int D> void MultigridPreconditioner<D>::clear_written(Level& L) const {
    if (L.written.size() != size_t(L.n / L.res[0])) return;  // a fresh level: all zero
    for_each_in_row_ranges<D>(L.res, L.written, [&](const IVec<D>&, Index i) {
        L.diag[size_t(i)] = L.inv_diag[size_t(i)] = 0.f;
        L.active[size_t(i)] = L.anchored[size_t(i)] = 0;
        for (int a = 0; a < D; ++a) L.up[size_t(a)][size_t(i)] = 0.f;
    });
}

// The unknowns lie in the system's spans, and so do the couplings (zero but between two unknowns);
// all of them lie in the finest level's box (finest_box).
template <int D> void MultigridPreconditioner<D>::load_finest(const PoissonSystem<D>& A) {
    Level& L = levels_[0];
    clear_written(L);
    const int nx = L.res[0], ox = L.org[0];
    const Index rows = L.n / nx;
    L.written.assign(size_t(rows), {0, 0});
#pragma omp parallel for schedule(static)
    for (Index row = 0; row < rows; ++row) {
        const Index g0 = L.grid_start[size_t(row)];
        if (g0 < 0) continue;
        const auto [x0, x1] = A.spans()[size_t((g0 - ox) / L.full[0])];
        if (x0 >= x1) continue;
        L.written[size_t(row)] = {x0 - ox, x1 - ox};
        for (int x = x0; x < x1; ++x) {
            const size_t i = size_t(row * nx + x - ox), gi = size_t(g0 + x - ox);
            const bool unk = A.unknown()[gi] && A.diag()[gi] > 0;
            L.diag[i] = unk ? float(A.diag()[gi]) : 0.f;
            L.active[i] = unk;
            // Structural, from the assembly's own (double) analysis: no float test decides it below.
            L.anchored[i] = unk && A.null_component()[gi] < 0;
            for (int a = 0; a < D; ++a) L.up[size_t(a)][i] = float(A.up(a)[gi]);
        }
    }
}

// A_c = 1/2 P0^T A P0 (multigrid.h): coarse coupling = half the fine couplings across the coarse
// face; coarse diagonal = half of (the children's diagonals plus twice their internal couplings).
template <int D> void MultigridPreconditioner<D>::coarsen(const Level& f, Level& c) const {
    clear_written(c);
    // A coarse cell can be active only over an active child: per coarse row, the range over the
    // spans of its 2^(D-1) rows of children (f.span), halved.
    // The levels are boxes of their grids (Level::org, even): the children of c's block C are the
    // fine grid's 2 (C + c.org) + {0, 1}, less f.org in f's box, and may lie outside it (then they
    // are not active).
    const IVec<D> fres = f.res, forg = f.org, corg = c.org;
    const int cnx = c.res[0], fnx = fres[0];
    const Index c_rows = c.n / cnx;
    c.written.assign(size_t(c_rows), {0, 0});
#pragma omp parallel for schedule(static)
    for (Index R = 0; R < c_rows; ++R) {
        const IVec<D> C = GridShape<D>::unflat(c.res, R * cnx);
        int lo = fnx, hi = 0;
        for (int k = 0; k < (1 << (D - 1)); ++k) {
            IVec<D> q = IVec<D>::Zero();
            bool in = true;
            for (int a = 1; a < D; ++a) {
                q[a] = 2 * (C[a] + corg[a]) + ((k >> (a - 1)) & 1) - forg[a];
                in = in && q[a] >= 0 && q[a] < fres[a];
            }
            if (!in) continue;
            const auto [l, h] = f.span[size_t(GridShape<D>::flat(fres, q) / fnx)];
            if (l >= h) continue;
            lo = std::min(lo, l);
            hi = std::max(hi, h);
        }
        if (lo < hi) c.written[size_t(R)] = {(lo + forg[0]) / 2 - corg[0], (hi + forg[0] + 1) / 2 - corg[0]};
    }
    // A_c = 1/2 P0^T A P0 over those ranges.
    for_each_in_row_ranges<D>(c.res, c.written, [&](const IVec<D>& C, Index I) {
        double d = 0, d_children = 0;
        bool anchored = false;
        std::array<double, D> up{};
        for (int k = 0; k < DimTraits<D>::n_corners; ++k) {
            IVec<D> q;  // in f's box; its parity along each axis is the grid's (f.org is even)
            bool in = true;
            for (int a = 0; a < D; ++a) {
                q[a] = 2 * (C[a] + corg[a]) + ((k >> a) & 1) - forg[a];
                in = in && q[a] >= 0 && q[a] < fres[a];
            }
            if (!in) continue;
            Index i = 0;
            for (int a = 0; a < D; ++a) i += Index(q[a]) * f.stride[size_t(a)];
            if (!f.active[size_t(i)]) continue;
            d += f.diag[size_t(i)];
            d_children += f.diag[size_t(i)];
            anchored = anchored || f.anchored[size_t(i)];
            for (int a = 0; a < D; ++a) {
                const double k_up = f.up[size_t(a)][size_t(i)];
                if ((q[a] & 1) == 0) d += 2 * k_up;     // the sibling above is in the same block
                else up[size_t(a)] += k_up;              // the cell above is in the next block
            }
        }
        // A block of a pure-Neumann component that is tied to nothing outside is the whole
        // component, whose constant is the null space: its diagonal is zero but for the float
        // round-off of the cancellation (a few 1e-7 of its children's), and it takes no
        // correction rather than 1 / round-off. A block of an anchored component keeps any
        // positive diagonal.
        const bool act = anchored ? d > 0 : d > 1e-5 * d_children;
        c.anchored[size_t(I)] = act && anchored;
        c.diag[size_t(I)] = act ? float(0.5 * d) : 0.f;
        c.active[size_t(I)] = act;
        for (int a = 0; a < D; ++a) c.up[size_t(a)][size_t(I)] = act ? float(0.5 * up[size_t(a)]) : 0.f;
    });
    // A coupling to an inactive block (no unknown below it) is zero already: its fine couplings
    // all joined unknowns. Make the pairs symmetric in the flags too.
    for_each_in_row_ranges<D>(c.res, c.written, [&](const IVec<D>& C, Index I) {
        for (int a = 0; a < D; ++a)
            if (C[a] + 1 < c.res[a] && !c.active[size_t(I + c.stride[size_t(a)])]) c.up[size_t(a)][size_t(I)] = 0;
    });
}

// Cells next to a Dirichlet face (the diagonal exceeds the couplings) or a coefficient jump (the
// couplings differ by more than 4x): where the coarse grid represents the error worst.
template <int D> void MultigridPreconditioner<D>::find_boundary(Level& L) const {
    // Rows in parallel, in the serial order (ordered_lists): the boundary sweeps' order.
    const int nx = L.res[0];
    L.boundary = ordered_lists<Index>(L.n / nx, [&](Index row, std::vector<Index>& mine) {
        for_each_active_in_row<D>(L.res, L.span[size_t(row)], L.active, row, [&](const IVec<D>& c, Index i) {
            float sum = 0, lo = std::numeric_limits<float>::max(), hi = 0;
            for (int a = 0; a < D; ++a) {
                const Index st = L.stride[size_t(a)];
                for (float k : {c[a] > 0 ? L.up[size_t(a)][size_t(i - st)] : 0.f, L.up[size_t(a)][size_t(i)]}) {
                    if (k == 0) continue;
                    sum -= k;
                    lo = std::min(lo, -k);
                    hi = std::max(hi, -k);
                }
            }
            const float d = L.diag[size_t(i)];
            if (d > 1.01f * sum || hi > 4 * lo) mine.push_back(i);
        });
    });
}

// The coarsest matrix S, sparse, for a sparse Cholesky factorization (a 16^2 level's dense one
// took 0.9 ms of each 2D two-phase set-up; docs/performance.md). A pure-Neumann component (no cell
// tied to a known pressure) is singular, its null space the constants: its first cell is pinned
// (its row and column dropped, its diagonal kept), and the solve projects the right side and the
// answer of that component to mean zero, so the coarse solve is S's pseudo-inverse there,
// (I - J) S_pinned^-1 (I - J), a symmetric positive semi-definite operator as CG needs.
template <int D> void MultigridPreconditioner<D>::factor_coarsest() {
    const Level& L = levels_.back();
    coarse_cells_.clear();
    coarse_free_.clear();
    std::vector<int> slot(size_t(L.n), -1);
    for (Index i = 0; i < L.n; ++i)
        if (L.active[size_t(i)]) { slot[size_t(i)] = int(coarse_cells_.size()); coarse_cells_.push_back(i); }
    const int m = int(coarse_cells_.size());
    // The components, by a search over the couplings.
    std::vector<std::vector<std::pair<int, double>>> nbr(static_cast<size_t>(m));
    for (int k = 0; k < m; ++k) {
        const Index i = coarse_cells_[size_t(k)];
        for (int a = 0; a < D; ++a) {
            const float c = L.up[size_t(a)][size_t(i)];
            if (c == 0) continue;
            const int j = slot[size_t(i + L.stride[size_t(a)])];
            nbr[size_t(k)].push_back({j, c});
            nbr[size_t(j)].push_back({k, c});
        }
    }
    std::vector<char> pinned(size_t(m), 0), seen(size_t(m), 0);
    for (int s0 = 0; s0 < m; ++s0) {
        if (seen[size_t(s0)]) continue;
        std::vector<int> comp{s0};
        seen[size_t(s0)] = 1;
        bool anchored = false;
        for (size_t q = 0; q < comp.size(); ++q) {
            const int k = comp[q];
            if (L.anchored[size_t(coarse_cells_[size_t(k)])]) anchored = true;
            for (const auto& [j, c] : nbr[size_t(k)])
                if (!seen[size_t(j)]) { seen[size_t(j)] = 1; comp.push_back(j); }
        }
        if (anchored) continue;
        pinned[size_t(comp[0])] = 1;
        coarse_free_.push_back(std::move(comp));
    }
    // Float coefficients can leave a nearly singular block indefinite by round-off: shift the
    // diagonal a little, then more; any SPD coarse solve keeps the V-cycle a valid preconditioner.
    auto factor = [&](double diag_scale, bool jacobi) {
        std::vector<Eigen::Triplet<double>> t;
        t.reserve(size_t(m) * (2 * D + 1));
        for (int k = 0; k < m; ++k) {
            t.emplace_back(k, k, double(L.diag[size_t(coarse_cells_[size_t(k)])]) * diag_scale);
            if (jacobi || pinned[size_t(k)]) continue;
            for (const auto& [j, c] : nbr[size_t(k)])
                if (!pinned[size_t(j)]) t.emplace_back(k, j, c);
        }
        Eigen::SparseMatrix<double> S(m, m);
        S.setFromTriplets(t.begin(), t.end());
        coarse_llt_.compute(S);
        return coarse_llt_.info() == Eigen::Success;
    };
    if (factor(1, false)) return;
    for (double shift : {1e-5, 1e-3, 1e-1})
        if (factor(1 + shift, false)) return;
    factor(1, true);  // not seen: a Jacobi step instead of an exact solve
}

template <int D> void MultigridPreconditioner<D>::setup(const PoissonSystem<D>& A) {
    place_levels(A);
    load_finest(A);
    for (size_t l = 0; l < levels_.size(); ++l) {
        Level& L = levels_[l];
        find_spans(L);
        for_each_in_row_ranges<D>(L.res, L.span, [&](const IVec<D>&, Index i) {  // inactive cells keep 0 (clear_written)
            L.inv_diag[size_t(i)] = L.active[size_t(i)] ? 1.f / L.diag[size_t(i)] : 0.f;
        });
        if (l + 1 < levels_.size()) coarsen(L, levels_[l + 1]);  // over this level's spans
    }
    for (Level& L : levels_) {
        find_boundary(L);  // within the spans
        interpolation_weights(L);
    }
    factor_coarsest();
}

// The active cells of each row lie in [span.first, span.second) (an empty span: none), so the
// kernels skip the air of a free surface.
template <int D> void MultigridPreconditioner<D>::find_spans(Level& L) const {
    const int nx = L.res[0];
    const Index rows = L.n / nx;
    std::vector<std::pair<int, int>> old(size_t(rows), {0, 0});
    if (L.span.size() == size_t(rows)) old.swap(L.span);
    L.span = row_ranges(L.n, nx, [&](Index i) { return L.active[size_t(i)] != 0; });
    find_bands(L);
    // x and r are zero outside the spans from here on (the kernels write only inside them): the
    // last set-up's spans, where they wrote, are cleared with the new ones.
#pragma omp parallel for schedule(static)
    for (Index row = 0; row < rows; ++row)
        for (const auto& [lo, hi] : {old[size_t(row)], L.span[size_t(row)]})
            for (Index i = row * nx + lo; i < row * nx + hi; ++i) L.x[size_t(i)] = L.r[size_t(i)] = 0.f;
}

template <int D> void MultigridPreconditioner<D>::residual(const Level& L) const {
    const int nx = L.res[0];
    band_rows<D>(L.res, L.bands, L.solo, [&](Index row, const IVec<D>& c) {
        const auto [lo, hi] = L.span[size_t(row)];
        if (lo >= hi) return;
        const Index base = row * nx;
        float* r = L.r.data() + base;
        neighbour_sum_row<float, D>(L.up, L.stride, L.res, c, base, lo, hi, L.x.data(), r);
        const float* b = L.b.data() + base;
        const float* d = L.diag.data() + base;
        const float* x = L.x.data() + base;
        for (int i = lo; i < hi; ++i) r[i] = b[i] - r[i] - d[i] * x[i];  // 0 where inactive: b, x, d and couplings are
    });
}

// The interpolation weight of the far block along each axis, per fine cell (multigrid.h): 1/4, the
// (bi/tri)linear weight, scaled down by how much weaker the cell's tie to its neighbour in the far
// block is than its tie to its sibling. Air next to liquid at 1000:1 then takes its own block's
// correction, as its pressure is nearly constant and hardly tied to the liquid's.
template <int D> void MultigridPreconditioner<D>::interpolation_weights(Level& L) const {
    // Only the active cells' weights are read (prolong_add and restrict_to skip the others): the
    // rows' spans, in parallel.
    const int nx = L.res[0];
    const Index rows = L.n / nx;
#pragma omp parallel for schedule(static)
    for (Index row = 0; row < rows; ++row)
        for_each_active_in_row<D>(L.res, L.span[size_t(row)], L.active, row, [&](const IVec<D>& q, Index i) {
            for (int a = 0; a < D; ++a) {
                float w = 0.25f;
                if (opt_.operator_weights) {
                    const Index st = L.stride[size_t(a)];
                    const bool odd = q[a] & 1;
                    // The sibling is the other cell of the block along a; the far neighbour the one beyond.
                    const int sib = odd ? q[a] - 1 : q[a] + 1, far = odd ? q[a] + 1 : q[a] - 1;
                    auto tie = [&](int other) -> float {
                        if (other < 0 || other >= L.res[a]) return 0.f;
                        return -(other > q[a] ? L.up[size_t(a)][size_t(i)] : L.up[size_t(a)][size_t(i - st)]);
                    };
                    const float t_sib = tie(sib), t_far = tie(far);
                    if (t_sib > 0) w = 0.25f * std::min(1.f, t_far / t_sib);
                }
                L.wfar[size_t(a)][size_t(i)] = w;
            }
        });
}

namespace {

// Where a fine row's cells interpolate from (prolong_add) and restrict to (restrict_to): the 2^(D-1)
// coarse rows of the corners along the other axes (own block or far block along each; the far one
// clamped to the own one at a side), as flat indices of their first cell, corner k's row at
// rows[k >> 1] with bit a - 1 of k >> 1 telling far along axis a. The cells of the row add the
// coarse index along x.
// Fine cell g of its grid along an axis: its own coarse block and the far one it interpolates
// from (clamped to the own one at the coarse grid's side; cn blocks), in the coarse grid.
inline std::pair<int, int> coarse_pair(int g, int cn) {
    const int own = g / 2;
    int nb = own + ((g & 1) ? 1 : -1);
    if (nb < 0 || nb >= cn) nb = own;
    return {own, nb};
}

template <int D> struct CoarseRows {
    std::array<Index, (1 << (D - 1))> rows{};
    // q: the fine row's first cell in its level's box (origin forg in its grid); the coarse level's
    // box has origin corg and size cres in its grid of size cfull.
    CoarseRows(const IVec<D>& q, const IVec<D>& forg, const IVec<D>& corg, const IVec<D>& cfull,
               const std::array<Index, D>& cstride) {
        for (int k = 0; k < (1 << (D - 1)); ++k) {
            Index I = 0;
            for (int a = 1; a < D; ++a) {
                const auto [own, nb] = coarse_pair(q[a] + forg[a], cfull[a]);
                I += Index((((k >> (a - 1)) & 1) ? nb : own) - corg[a]) * cstride[size_t(a)];
            }
            rows[size_t(k)] = I;
        }
    }
};

// Cell x of a fine row (forg: its box's origin along x in its grid): its own and far coarse
// block along x (the far one clamped at the grid's side; cnx blocks), in the coarse box (corg).
inline std::pair<int, int> coarse_x(int x, int forg, int corg, int cnx) {
    const auto [own, nb] = coarse_pair(x + forg, cnx);
    return {own - corg, nb - corg};
}

}  // namespace

// r_c = P^T r_f, as a scatter: each active fine cell adds its residual, times the weights
// prolong_add gives it, to the 2^D coarse cells it interpolates from. A fine cell of coarse slab
// K (along the slowest axis) writes to slabs K - 1..K + 1, so the slabs run in three rounds
// (K mod 3), each in parallel; every coarse cell then sums its terms in the same order whatever
// the thread count. The fine cells go row by row, within each row's span (r is zero outside).
template <int D> void MultigridPreconditioner<D>::restrict_to(const Level& f, const Level& c) const {
    team_zero(c.b, f.solo);
    constexpr int top = D - 1;
    const int slabs = c.res[top], nx = f.res[0];
    const Index rows_per_slab = f.stride[size_t(top)] / nx;  // fine rows in one fine slab
    float* cb = c.b.data();
    // The rounds go by the grid's slab K (not the box's), so that the terms keep their order
    // wherever the box lies.
    const int k_first = c.org[top], k_end = c.org[top] + slabs;
    for (int round = 0; round < 3; ++round) {
        team_for((k_end - round + 2) / 3, f.solo, [&](Index m) {
            const int K = round + 3 * int(m);
            if (K < k_first) return;
            // The fine slabs 2K, 2K + 1 of the grid, in f's box (Level::org).
            const int k0 = std::clamp(2 * K - f.org[top], 0, f.res[top]), k1 = std::clamp(2 * K + 2 - f.org[top], 0, f.res[top]);
            const Index first = Index(k0) * rows_per_slab, last = Index(k1) * rows_per_slab;
            for_rows<D>(f.res, first, last, [&](Index row, const IVec<D>& q) {
                const auto [lo, hi] = f.span[size_t(row)];
                if (lo >= hi) return;
                const Index base = row * nx;
                const CoarseRows<D> cr(q, f.org, c.org, c.full, c.stride);
                for (int x = lo; x < hi; ++x) {
                    const Index i = base + x;
                    const float r = f.r[size_t(i)];
                    if (r == 0 || !f.active[size_t(i)]) continue;
                    const auto [own0, nb0] = coarse_x(x, f.org[0], c.org[0], c.full[0]);
                    float w_own[D], w_far[D];
                    for (int a = 0; a < D; ++a) {
                        w_far[a] = f.wfar[size_t(a)][size_t(i)];
                        w_own[a] = 1 - w_far[a];
                    }
                    for (int k = 0; k < DimTraits<D>::n_corners; ++k) {
                        float w = r;
                        for (int a = 0; a < D; ++a) w *= ((k >> a) & 1) ? w_far[a] : w_own[a];
                        cb[cr.rows[size_t(k >> 1)] + ((k & 1) ? nb0 : own0)] += w;
                    }
                }
            });
        });
    }
    // Inactive coarse cells carry no unknown (prolong_add reads x = 0 there): their b stays 0.
    team_for(c.n, f.solo, [&](Index I) {
        if (!c.active[size_t(I)]) c.b[size_t(I)] = 0;
    });
}

// x_f += P x_c: each fine cell interpolates the 2^D coarse cells around it (zero where inactive),
// 1 - w_far and w_far along each axis; row by row, within each row's span (the active cells).
template <int D> void MultigridPreconditioner<D>::prolong_add(const Level& c, const Level& f) const {
    const int nx = f.res[0];
    const float* xc = c.x.data();
    band_rows<D>(f.res, f.bands, f.solo, [&](Index row, const IVec<D>& q) {
        const auto [lo, hi] = f.span[size_t(row)];
        if (lo >= hi) return;
        const CoarseRows<D> cr(q, f.org, c.org, c.full, c.stride);
        const Index base = row * nx;
        for (int x = lo; x < hi; ++x) {
            const Index i = base + x;
            if (!f.active[size_t(i)]) continue;
            const auto [own0, nb0] = coarse_x(x, f.org[0], c.org[0], c.full[0]);
            float wf[D];
            for (int a = 0; a < D; ++a) wf[a] = f.wfar[size_t(a)][size_t(i)];
            float s = 0;
            for (int k = 0; k < DimTraits<D>::n_corners; ++k) {
                float w = 1;
                for (int a = 0; a < D; ++a) w *= ((k >> a) & 1) ? wf[a] : 1 - wf[a];
                s += w * xc[cr.rows[size_t(k >> 1)] + ((k & 1) ? nb0 : own0)];  // inactive coarse cells hold x = 0
            }
            f.x[size_t(i)] += s;
        }
    });
}

template <int D> void MultigridPreconditioner<D>::solve_coarsest(const Level& L) const {
    team_single(L.solo, [&] { solve_coarsest_serial(L); });
}

template <int D> void MultigridPreconditioner<D>::solve_coarsest_serial(const Level& L) const {
    const Eigen::Index m = Eigen::Index(coarse_cells_.size());
    Eigen::VectorXd rhs(m);
    for (Eigen::Index k = 0; k < m; ++k) rhs[k] = L.b[size_t(coarse_cells_[size_t(k)])];
    auto remove_means = [&](Eigen::VectorXd& v) {  // of the pure-Neumann components
        for (const std::vector<int>& comp : coarse_free_) {
            double mean = 0;
            for (int k : comp) mean += v[k];
            mean /= double(comp.size());
            for (int k : comp) v[k] -= mean;
        }
    };
    remove_means(rhs);
    for (const std::vector<int>& comp : coarse_free_) rhs[comp[0]] = 0;  // the pinned cell's row is its diagonal alone
    Eigen::VectorXd y = coarse_llt_.solve(rhs);
    remove_means(y);
    std::fill(L.x.begin(), L.x.end(), 0.f);
    for (Eigen::Index k = 0; k < m; ++k) L.x[size_t(coarse_cells_[size_t(k)])] = float(y[k]);
}

template <int D> void MultigridPreconditioner<D>::vcycle(size_t l) const {
    const Level& L = levels_[l];
    if (l + 1 == levels_.size()) { solve_coarsest(L); return; }
    team_span_zero(L.x, L.span, L.res[0], L.solo);  // zero outside the spans already (find_spans)
    const int sweeps = l == 0 ? opt_.pre_sweeps : opt_.coarse_sweeps;
    smooth_sweeps(L, 0, 2 * sweeps);  // red-black, `sweeps` times
    smooth_boundary(L, true);
    residual(L);
    restrict_to(L, levels_[l + 1]);
    // The first level too small to share goes to one thread, with all the levels below it.
    if (!L.solo && levels_[l + 1].solo) team_single(false, [&] { vcycle(l + 1); });
    else vcycle(l + 1);
    prolong_add(levels_[l + 1], L);
    smooth_boundary(L, false);
    smooth_sweeps(L, 1, 2 * sweeps);  // black-red: the adjoint
}

template <int D> void MultigridPreconditioner<D>::apply(const std::vector<Real>& r, std::vector<Real>& z) const {
    const Level& L = levels_[0];
    z.resize(size_t(GridShape<D>::count(L.full)));
    // One parallel region for the whole V-cycle: the kernels share their loops within it.
#pragma omp parallel if (!L.solo)
    {
        // Within the spans only: b is not read outside them, and z is zero there (x is).
        // The level is a box of the grid (Level::org): box cell i of a row is the grid's g + i.
        auto grid_offset = [&](Index row) { return L.grid_start[size_t(row)] - row * L.res[0]; };
        for_each_row<D>(L.res, L.solo, [&](Index row, const IVec<D>&) {
            const auto [lo, hi] = L.span[size_t(row)];
            if (lo >= hi) return;
            const Index g = grid_offset(row);
            for (Index i = row * L.res[0] + lo; i < row * L.res[0] + hi; ++i)
                L.b[size_t(i)] = L.active[size_t(i)] ? float(r[size_t(g + i)]) : 0.f;
        });
        vcycle(0);
        for_each_row<D>(L.res, L.solo, [&](Index row, const IVec<D>&) {
            const auto [lo, hi] = L.span[size_t(row)];
            if (lo >= hi) return;
            const Index g = grid_offset(row);
            for (Index i = row * L.res[0] + lo; i < row * L.res[0] + hi; ++i) z[size_t(g + i)] = L.x[size_t(i)];
        });
    }
}

template class MultigridPreconditioner<2>;
template class MultigridPreconditioner<3>;

}  // namespace aq
