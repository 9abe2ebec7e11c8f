// Geometric multigrid V-cycle as a CG preconditioner for the ghost-fluid pressure system
// (McAdams, Sifakis, Teran 2010, "A parallel multigrid Poisson solver for fluids simulation on
// large grids"; docs/performance.md).
//
// Levels are cell grids of half the resolution. A coarse operator is half the Galerkin product
// with piecewise-constant aggregation, A_c = 1/2 P0^T A P0: each coarse coupling is half the sum
// of the fine couplings across the coarse face, and the coarse diagonal keeps whatever ties a
// block to the outside (GFM Dirichlet faces, the two-phase density jump), so every system the
// solver assembles (free surface, two-phase at 1000:1, pure Neumann) is carried down consistently,
// and a constant null space stays one. For the Laplacian it equals 2^D times the rediscretized
// operator, which is what the cell-centred (bi/tri)linear transfers P (prolongation) and P^T
// (restriction) expect; P's weights are scaled by the couplings (interpolation_weights), so that
// air next to liquid at 1000:1 takes its own block's correction. Smoothing is red-black Gauss-Seidel, symmetric (red-black before the
// coarse correction, black-red after), with extra sweeps on the cells next to a Dirichlet face or
// a coefficient jump; the coarsest level is solved exactly by a sparse Cholesky factorization, so
// the V-cycle is a fixed symmetric positive operator, as CG needs.
//
// The hierarchy is stored in float (its result only preconditions; CG runs in double) and is
// reused across solves: set-up re-coarsens the coefficients into the same storage while the
// levels' boxes stay the same. Each level holds a box of its grid, the finest the unknowns'
// bounding box (place_levels), so that a free surface's rows are the liquid's, next to each other
// in memory.
#pragma once
#include "pcg.h"

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <array>
#include <utility>
#include <vector>

namespace aq {

struct MultigridOptions {
    // Symmetric red-black Gauss-Seidel sweeps before / after the coarse correction, on the finest
    // level and on the coarser ones (which cost 1/4 or 1/8 as much per sweep). Chosen by time to
    // a solution (docs/performance.md): 4 finest sweeps instead of 2 take bub2d_256 from 22
    // iterations to 14 in less time; 8 coarse ones save another iteration on the free surface.
    int pre_sweeps = 4;
    int coarse_sweeps = 8;
    int boundary_sweeps = 2;   // extra sweeps on the cells next to a Dirichlet face or coefficient jump
    int coarsest_cells = 256;  // a level with at most this many cells is solved exactly
    bool operator_weights = true;  // interpolation weights from the couplings (false: plain bilinear)
    Index solo_cells = 4096;       // a level with at most this many cells runs on one thread (multigrid.cpp)
    bool wavefront = true;         // the sweeps as a wavefront over the slabs (false: one half-sweep at a time; same bits)
};

template <int D> class MultigridPreconditioner final : public Preconditioner<D> {
public:
    explicit MultigridPreconditioner(const MultigridOptions& options = {});
    void setup(const PoissonSystem<D>& A) override;
    void apply(const std::vector<Real>& r, std::vector<Real>& z) const override;

    int levels() const { return int(levels_.size()); }

private:
    struct Level {
        // A level holds a box of its grid (place_levels): its cells c are the grid's c + org, and
        // full is the grid's size.
        IVec<D> org = IVec<D>::Zero(), full = IVec<D>::Zero();
        IVec<D> res = IVec<D>::Zero();
        Index n = 0;
        bool solo = false;                     // run by one thread (at most solo_cells cells)
        std::array<Index, D> stride{};
        std::vector<float> diag, inv_diag;
        std::array<std::vector<float>, D> up;  // coupling of cell c with c + e_a, stored at c (0 at the top side)
        std::array<std::vector<float>, D> wfar; // per cell: interpolation weight of the far block along a
        std::vector<char> active;              // an unknown with a positive diagonal
        std::vector<char> anchored;            // in a component tied to a known pressure (not pure Neumann)
        std::vector<Index> boundary;           // cells that get the extra sweeps
        std::vector<std::pair<int, int>> span; // per row (along x): the range that holds its active cells
        std::vector<std::pair<int, int>> written; // per row: where the last set-up wrote the coefficients (none: empty)
        std::vector<int> bands;                // thread t's slabs: [bands[t], bands[t + 1]) (find_bands)
        std::vector<Index> grid_start;         // finest level: per row, the grid's flat index of its first
                                               // cell (-1 past the grid's far side; place_levels)
        mutable std::vector<float> x, b, r;
    };

    void build_levels(const IVec<D>& res0);
    static std::pair<IVec<D>, IVec<D>> finest_box(const PoissonSystem<D>& A);
    void place_levels(const PoissonSystem<D>& A);
    static void allocate(Level& L, const IVec<D>& res);
    void load_finest(const PoissonSystem<D>& A);
    void clear_written(Level& L) const;
    void coarsen(const Level& f, Level& c) const;
    void find_boundary(Level& L) const;
    void interpolation_weights(Level& L) const;
    void find_spans(Level& L) const;
    void find_bands(Level& L) const;
    void factor_coarsest();
    void smooth_row(const Level& L, Index row, const IVec<D>& c, int color) const;
    void smooth(const Level& L, int color) const;
    void smooth_slab(const Level& L, int k, int color) const;
    void smooth_sweeps(const Level& L, int color, int half) const;
    void smooth_boundary(const Level& L, bool forward) const;
    void smooth_boundary_serial(const Level& L, bool forward) const;
    void residual(const Level& L) const;
    void restrict_to(const Level& f, const Level& c) const;
    void prolong_add(const Level& c, const Level& f) const;
    void solve_coarsest(const Level& L) const;
    void solve_coarsest_serial(const Level& L) const;
    void vcycle(size_t l) const;

    MultigridOptions opt_;
    std::vector<Level> levels_;
    // The coarsest level: its active cells, numbered, and the sparse factorization of its matrix
    // with one cell of each pure-Neumann component pinned, so that it is definite; the solve
    // works with those components' mean-free parts (factor_coarsest).
    std::vector<Index> coarse_cells_;
    std::vector<std::vector<int>> coarse_free_;  // the pure-Neumann components (numbers; the first pinned)
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> coarse_llt_;
};

}  // namespace aq
