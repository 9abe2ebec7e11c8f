// The ghost-fluid pressure system div(beta grad p) = div(u*)/dt with [p] = J (SPEC.md §2).
//
// Every face f between a low cell L and a high cell H along an axis carries a weight w_f and a
// jump term j_f so that the projected face velocity is u_f <- u_f - dt * w_f * (p_H - p_L - j_f).
// Walls (and, later, Neumann control faces) have w_f = 0 and a prescribed velocity. Cells that
// are not unknowns hold p = 0 (the free-surface air), so the ghost-fluid Dirichlet condition is a
// face of weight beta_l / (theta h) whose air side is zero and whose j_f = s * J_G. The matrix
// A_ii = sum_f w_f / h, A_ij = -w_f / h is symmetric positive (semi)definite; pure-Neumann
// components (no Dirichlet face) carry a constant null space that the solver projects out.
#pragma once
#include "grid.h"
#include "params.h"

#include <utility>
#include <vector>

namespace aq {

template <int D> class PoissonSystem {
public:
    // Free-surface model (Gibou et al. 2002, Enright et al. 2003): unknowns are the liquid cells
    // (phi < 0); J is the pressure jump p_liquid - p_air at cell centres (nullptr: zero).
    // The right-hand side is built from u_star and dt.
    void assemble_free_surface(const CellField<D>& phi, const CellField<D>* J, const FaceField<D>& u_star, Real dt,
                               Real rho_liquid, const std::array<WallType, D>& walls, Real min_theta);
    // Two-phase model: every cell is an unknown, liquid (phi < 0) with rho_liquid and air with
    // rho_air; a face the interface crosses gets the weight and jump of the chosen GFM variant
    // (SPEC §2: variable = Liu, Fedkiw, Kang 2000; classic and modified = the first paper's
    // eqs. (8)-(9) and (12)-(13)). p_prev is the previous step's pressure, used by `modified` only.
    void assemble_two_phase(const CellField<D>& phi, const CellField<D>* J, const FaceField<D>& u_star, Real dt,
                            Real rho_liquid, Real rho_air, GfmVariant gfm, const CellField<D>* p_prev,
                            const std::array<WallType, D>& walls);

    // Neumann control faces (SPEC §5 step 4): faces flagged here (one char a face per axis, the
    // grids' face layout; nullptr: none) get w = 0 in the next assemblies, so they keep the
    // velocity the caller put in u_star there (the control shape's, mesh_control.h) and their
    // known flux enters the right-hand side. A region they seal off with no free surface in it
    // becomes a pure-Neumann component (its own constant null space). The flags must outlive
    // the assemblies.
    void set_closed_faces(const std::array<std::vector<char>, D>* closed) { closed_ = closed; }

    // y = A x over all cells (zero where not an unknown).
    void apply(const std::vector<Real>& x, std::vector<Real>& y) const;
    // The same inside the rows' spans only, y (of the grid's size) left as it is outside them: for
    // a y that is zero there already, A x without rewriting the zeros (7/8 of the dam break's
    // cells at 128^3), as the CG iterations' applies are after the first.
    void apply_in_spans(const std::vector<Real>& x, std::vector<Real>& y) const;
    // Cells inside the rows' spans of unknowns: the cells apply() computes (it only zeroes the rest).
    Index span_cells() const;
    const std::vector<std::pair<int, int>>& spans() const { return span_; }
    // Removes the mean of x over each pure-Neumann component (the constant null space).
    void project_null_space(std::vector<Real>& x) const;
    // u <- u - dt w (p_H - p_L - j) on every face of nonzero weight.
    // (In the two-phase model that is every face but the closed walls.)
    void update_velocity(const std::vector<Real>& p, Real dt, FaceField<D>& u) const;
    // max |div u| over the unknown cells, 1/s.
    Real max_divergence(const FaceField<D>& u) const;

    const GridShape<D>& grid() const { return grid_; }
    const std::vector<Real>& rhs() const { return b_; }
    // Size of the terms that make up the right-hand side: a b below 1e-13 of it is round-off.
    Real rhs_scale() const { return b_scale_; }
    const std::vector<Real>& diag() const { return diag_; }
    const std::vector<char>& unknown() const { return unknown_; }
    // Per cell: the pure-Neumann component it belongs to (an index into singular_components()),
    // or -1 (tied to a known pressure, or not an unknown).
    const std::vector<int>& null_component() const { return component_; }
    // Off-diagonal coupling of cell c with c + e_a (zero unless both are unknowns): A_{c,c+e_a}.
    Real off_diag(int axis, Index face) const { return couple_[axis][size_t(face)]; }
    // The same couplings indexed by cell: up(a)[i] = A_{i, i+e_a} (zero at the top side).
    const std::vector<Real>& up(int axis) const { return up_[size_t(axis)]; }
    Index n_unknowns() const { return n_unknowns_; }
    int theta_clamps() const { return theta_clamps_; }
    // The cells of each pure-Neumann component (constant null space).
    const std::vector<std::vector<Index>>& singular_components() const { return singular_; }

private:
    void reset(const GridShape<D>& grid);
    void close_flagged_faces();
    void clear_last_assembly();
    void apply_rows(const std::vector<Real>& x, std::vector<Real>& y, bool zero_rest) const;
    void finish(const FaceField<D>& u_star, Real dt);
    void find_null_spaces();
    bool one_connected_component() const;

    GridShape<D> grid_;
    std::array<std::vector<Real>, D> w_, jump_, couple_;  // per face
    std::array<std::vector<Real>, D> up_;                 // per cell: couple_ of the face above
    std::vector<Real> diag_, b_;                           // per cell
    std::vector<char> unknown_;                            // per cell
    std::vector<std::pair<int, int>> span_;                // per row along x: the range holding its unknowns
    std::vector<int> component_;                           // per cell: index into singular_, or -1
    std::vector<std::vector<Index>> singular_;             // cells of each pure-Neumann component
    // Scratch of finish() and find_null_spaces(), kept so that a step allocates nothing large.
    std::vector<Index> uf_parent_, uf_root_;
    std::vector<char> uf_tied_, uf_anchored_;
    std::vector<int> uf_slot_;
    std::vector<Index> all_cells_;  // the storage of a one-component list 0 .. n - 1, between assemblies
    const std::array<std::vector<char>, D>* closed_ = nullptr;
    Real b_scale_ = 0;
    Index n_unknowns_ = 0;
    int theta_clamps_ = 0;
};

}  // namespace aq
