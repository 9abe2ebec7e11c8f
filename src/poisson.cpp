// Assembly of the ghost-fluid pressure system (see poisson.h; SPEC.md §2).
#include "poisson.h"

#include "big_array.h"
#include "ordered_sum.h"
#include "row_spans.h"
#include "stencil_row.h"

#include <algorithm>
#include <cmath>

namespace aq {


// On the grid of the last assembly, only what that assembly wrote is cleared: a face's weight,
// jump and coupling are set only beside an unknown, a cell's diagonal, right side, couplings and
// component only at an unknown, so outside the last spans (and their faces: row_spans.h) every
// entry is zero already. unknown_ is written whole by each assembly. A free surface's air, 7/8
// of the dam break's cells at 128^3, is not touched twice a step.
template <int D> void PoissonSystem<D>::reset(const GridShape<D>& grid) {
    const size_t nc = size_t(grid.n_cells());
    const bool same_grid = grid.res == grid_.res && diag_.size() == nc && span_.size() == nc / size_t(grid.res[0]);
    grid_ = grid;
    if (same_grid) {
        clear_last_assembly();
    } else {
        for (int a = 0; a < D; ++a) {
            const size_t nf = size_t(grid.n_faces(a));
            assign_large(w_[a], nf, Real(0));
            assign_large(jump_[a], nf, Real(0));
            assign_large(couple_[a], nf, Real(0));
            assign_large(up_[a], nc, Real(0));
        }
        assign_large(diag_, nc, Real(0));
        assign_large(b_, nc, Real(0));
        assign_large(unknown_, nc, char(0));
        assign_large(component_, nc, -1);
    }
    if (singular_.size() == 1 && singular_[0].size() == nc) all_cells_.swap(singular_[0]);  // for the next such list
    singular_.clear();
    theta_clamps_ = 0;
}

template <int D> void PoissonSystem<D>::clear_last_assembly() {
    const GridShape<D>& g = grid_;
    const int nx = g.res[0];
#pragma omp parallel
    {
        const auto [r0, r1] = my_static_share(Index(span_.size()));
        for_rows<D>(g.res, r0, r1, [&](Index row, const IVec<D>&) {
            const auto [lo, hi] = span_[size_t(row)];
            for (Index i = row * nx + lo; i < row * nx + hi; ++i) {
                diag_[size_t(i)] = b_[size_t(i)] = 0;
                component_[size_t(i)] = -1;
                for (int a = 0; a < D; ++a) up_[size_t(a)][size_t(i)] = 0;
            }
        });
        for (int a = 0; a < D; ++a) {
            const IVec<D> fr = g.face_res(a);
            const auto [f0, f1] = my_static_share(GridShape<D>::count(fr) / fr[0]);
            for_rows<D>(fr, f0, f1, [&](Index row, const IVec<D>& c) {
                const auto [x0, x1] = face_row_range<D>(g.res, span_, a, row, c);
                for (Index f = row * fr[0] + x0; f < row * fr[0] + x1; ++f)
                    w_[size_t(a)][size_t(f)] = jump_[size_t(a)][size_t(f)] = couple_[size_t(a)][size_t(f)] = 0;
            });
        }
    }
}

template <int D>
void PoissonSystem<D>::assemble_free_surface(const CellField<D>& phi, const CellField<D>* J, const FaceField<D>& u_star,
                                             Real dt, Real rho_liquid, const std::array<WallType, D>& walls,
                                             Real min_theta) {
    const GridShape<D>& g = phi.shape;
    reset(g);
    const Real beta = 1 / rho_liquid, h = g.h;
    Index n_unk = 0;
#pragma omp parallel for reduction(+ : n_unk) schedule(static)
    for (Index i = 0; i < g.n_cells(); ++i) n_unk += (unknown_[size_t(i)] = phi[i] < 0);
    n_unknowns_ = n_unk;

    int clamps = 0;
    // The cells of a face by flat index (grid.h's face_cells): an IVec copied with one coordinate
    // changed stalls the loads that follow (docs/performance.md).
    auto J_of = [&](Index i) { return J ? (*J)[i] : Real(0); };
    // A liquid-liquid face's weight and coupling, divided out once: the same quotients, without
    // two divisions a face (a division is several times a multiplication's cost, and the
    // assembly's loops were bound by them).
    const Real w_in = beta / h, couple_in = -beta / (h * h);
    // A face with no liquid cell beside it keeps w = 0: each row of faces is looked at only where
    // it can touch the liquid (row_spans.h).
    const std::vector<std::pair<int, int>> liquid = cell_row_spans(phi, Real(0));
    for (int a = 0; a < D; ++a) {
        for_each_face_near<D>(g.res, liquid, a, [&](const IVec<D>& c_hi, Index f) {
            Index lo, hi;
            bool lo_in, hi_in;
            face_cells<D>(g.res, a, c_hi, lo, hi, lo_in, hi_in);
            if (!lo_in || !hi_in) {
                // A domain side: a Neumann wall (w = 0), or open air at p = 0 on the face itself.
                if (walls[a] != WallType::Open) return;
                const Index c = lo_in ? lo : hi;
                if (phi[c] >= 0) return;
                w_[a][size_t(f)] = beta / (0.5 * h);
                jump_[a][size_t(f)] = (lo_in ? -1 : 1) * J_of(c);
                return;
            }
            const Real pl = phi[lo], ph = phi[hi];
            const bool l_liq = pl < 0, h_liq = ph < 0;
            if (!l_liq && !h_liq) return;  // air-air: the air velocity is extrapolated, not projected
            if (l_liq && h_liq) {
                w_[a][size_t(f)] = w_in;
                couple_[a][size_t(f)] = couple_in;
                return;
            }
            // One side liquid: the crossing sits at lo + theta h (theta = phi_i / (phi_i - phi_{i+1})).
            const Real theta = pl / (pl - ph);
            const Real J_G = (1 - theta) * J_of(lo) + theta * J_of(hi);
            Real dist = l_liq ? theta : 1 - theta;  // liquid centre to crossing, in cells
            if (dist < min_theta) {
                dist = min_theta;
#pragma omp atomic
                ++clamps;
            }
            const Real s = l_liq ? -1 : 1;  // s*J_G = p(hi side) - p(lo side) at the crossing
            w_[a][size_t(f)] = beta / (dist * h);
            jump_[a][size_t(f)] = s * J_G;
        });
    }
    theta_clamps_ = clamps;
    close_flagged_faces();
    finish(u_star, dt);
}

template <int D>
void PoissonSystem<D>::assemble_two_phase(const CellField<D>& phi, const CellField<D>* J, const FaceField<D>& u_star,
                                          Real dt, Real rho_liquid, Real rho_air, GfmVariant gfm,
                                          const CellField<D>* p_prev, const std::array<WallType, D>& walls) {
    const GridShape<D>& g = phi.shape;
    reset(g);
    const Real h = g.h, beta_l = 1 / rho_liquid, beta_a = 1 / rho_air;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < g.n_cells(); ++i) unknown_[size_t(i)] = 1;
    n_unknowns_ = g.n_cells();
    auto J_of = [&](Index i) { return J ? (*J)[i] : Real(0); };  // by flat index, as in assemble_free_surface
    auto beta_of = [&](bool liquid) { return liquid ? beta_l : beta_a; };
    // A face within one phase: its weight and coupling divided out once per phase (the same
    // quotients as below; see assemble_free_surface).
    const Real w_same[2] = {beta_a / h, beta_l / h}, couple_same[2] = {-w_same[0] / h, -w_same[1] / h};

    for (int a = 0; a < D; ++a) {
        const IVec<D> fr = g.face_res(a);
        const Index st = GridShape<D>::stride(g.res, a);
        for_each_point<D>(fr, [&](const IVec<D>& c_hi, Index f) {
            Index lo, hi;
            bool lo_in, hi_in;
            face_cells<D>(g.res, a, c_hi, lo, hi, lo_in, hi_in);
            Real& w = w_[a][size_t(f)];
            Real& jump = jump_[a][size_t(f)];
            if (!lo_in || !hi_in) {
                // Closed side: Neumann (w = 0). Open side: air at p = 0 on the face itself; a liquid
                // cell there meets the air at the face, so its jump applies across it.
                if (walls[a] != WallType::Open) return;
                const Index c = lo_in ? lo : hi;
                const bool liquid = phi[c] < 0;
                w = beta_of(liquid) / (0.5 * h);
                if (liquid) jump = (lo_in ? -1 : 1) * J_of(c);
                return;
            }
            const Real pl = phi[lo], ph = phi[hi];
            const bool l_liq = pl < 0, h_liq = ph < 0;
            if (l_liq == h_liq) {
                w = w_same[l_liq];
                couple_[a][size_t(f)] = couple_same[l_liq];
                return;
            } else {
                // The crossing sits at lo + theta h; s*J_G is p(hi side) - p(lo side) there.
                const Real theta = pl / (pl - ph);
                const Real J_G = (1 - theta) * J_of(lo) + theta * J_of(hi);
                const Real s = l_liq ? -1 : 1;
                const Real b_lo = beta_of(l_liq), b_hi = beta_of(h_liq);
                jump = s * J_G;
                switch (gfm) {
                case GfmVariant::Variable:  // beta_hat: continuity of beta p_x across the crossing
                    w = b_lo * b_hi / (theta * b_hi + (1 - theta) * b_lo) / h;
                    break;
                case GfmVariant::Classic:   // eqs. (8)-(9): one face density, the mean of the two
                    w = 2 / ((1 / b_lo + 1 / b_hi) * h);
                    break;
                case GfmVariant::Modified: {
                    // Eqs. (12)-(13): the ghost value also carries the jump of p_x. In 1D, with
                    // slopes a_L, a_H on the two sides, p_H - p_L = a_L theta h + a_H (1-theta) h
                    // and Delta* = (a_H - a_L) h, so p_H - p_L - (1-theta) Delta* = a_L h and
                    // p_H - p_L + theta Delta* = a_H h: each side's flux is exact once p* is. It is
                    // a fixed-point iteration in time, though, and at 1000:1 it diverges unless p*
                    // is already exact (docs/validation.md).
                    Real delta = 0;
                    const Index lo2 = lo - st, hi2 = hi + st;  // the next cells out along a
                    if (p_prev && c_hi[a] - 2 >= 0 && c_hi[a] + 1 < g.res[a] && (phi[lo2] < 0) == l_liq && (phi[hi2] < 0) == h_liq)
                        delta = ((*p_prev)[hi2] - (*p_prev)[hi]) - ((*p_prev)[lo] - (*p_prev)[lo2]);
                    // The face velocity belongs to the phase at the face centre (x_lo + h/2).
                    if (theta >= 0.5) { w = b_lo / h; jump += (1 - theta) * delta; }
                    else { w = b_hi / h; jump -= theta * delta; }
                    break;
                }
                }
            }
            couple_[a][size_t(f)] = -w / h;
        });
    }
    close_flagged_faces();
    finish(u_star, dt);
}

template <int D> void PoissonSystem<D>::close_flagged_faces() {
    if (!closed_) return;
    for (int a = 0; a < D; ++a) {
        const std::vector<char>& flag = (*closed_)[size_t(a)];
        for (size_t f = 0; f < flag.size() && f < w_[a].size(); ++f)
            if (flag[f]) w_[a][f] = couple_[a][f] = jump_[a][f] = 0;
    }
}

template <int D> void PoissonSystem<D>::finish(const FaceField<D>& u_star, Real dt) {
    const GridShape<D>& g = grid_;
    const Real h = g.h;
    std::array<IVec<D>, D> fres;
    std::array<Index, D> fstride;
    for (int a = 0; a < D; ++a) {
        fres[size_t(a)] = g.face_res(a);
        fstride[size_t(a)] = GridShape<D>::stride(fres[size_t(a)], a);
    }
    // Each row's unknowns lie in span_[row]: the loops below and apply() look only there.
    const int nx = g.res[0];
    span_ = row_ranges(g.n_cells(), nx, [&](Index i) { return unknown_[size_t(i)] != 0; });
    // Diagonal and right-hand side: (1/h) sum_f w_f (p_i - p_nb) = -div(u*)/dt - (1/h)(sum_lo w j - sum_hi w j).
    // The scale of b's terms (rhs_scale: PCG's test for a right side that is round-off) is a
    // magnitude, so it sums before it divides and multiplies by the reciprocals: four divisions
    // a cell fewer in 2D, six in 3D, than term by term (they were most of this loop's time).
    // Its maximum over the unknowns is taken as they go (max is exact in any order). A cell's
    // couplings with the cells above are its faces' above (zero but between two unknowns, so
    // outside the spans they stay as reset left them).
    const Real inv_hdt = 1 / (h * dt), inv_h = 1 / h;
    Real scale_max = 0;
#pragma omp parallel reduction(max : scale_max)
    {
        const auto [r0, r1] = my_static_share(Index(span_.size()));
        for_rows<D>(g.res, r0, r1, [&](Index row, IVec<D> c) {
            const auto [lo, hi] = span_[size_t(row)];
            for (int x = lo; x < hi; ++x) {
                c[0] = x;
                const Index i = row * nx + x;
                for (int a = 0; a < D; ++a)
                    up_[size_t(a)][size_t(i)] =
                        c[a] + 1 < g.res[a] ? couple_[a][size_t(GridShape<D>::flat(fres[size_t(a)], c) + fstride[size_t(a)])] : 0;
                if (!unknown_[size_t(i)]) continue;
                Real d = 0, div = 0, jt = 0, mag_u = 0, mag_j = 0;
                for (int a = 0; a < D; ++a) {
                    const Index f_lo = GridShape<D>::flat(fres[size_t(a)], c), f_hi = f_lo + fstride[size_t(a)];
                    d += w_[a][size_t(f_lo)] + w_[a][size_t(f_hi)];
                    div += u_star.u[a][size_t(f_hi)] - u_star.u[a][size_t(f_lo)];
                    jt += w_[a][size_t(f_hi)] * jump_[a][size_t(f_hi)] - w_[a][size_t(f_lo)] * jump_[a][size_t(f_lo)];
                    mag_u += std::abs(u_star.u[a][size_t(f_hi)]) + std::abs(u_star.u[a][size_t(f_lo)]);
                    mag_j += std::abs(w_[a][size_t(f_hi)] * jump_[a][size_t(f_hi)]) + std::abs(w_[a][size_t(f_lo)] * jump_[a][size_t(f_lo)]);
                }
                scale_max = std::max(scale_max, mag_u * inv_hdt + mag_j * inv_h);
                diag_[size_t(i)] = d / h;
                b_[size_t(i)] = -div / (h * dt) - jt / h;
            }
        });
    }
    b_scale_ = scale_max;
    find_null_spaces();
    project_null_space(b_);  // a pure-Neumann component's right-hand side must sum to zero
}


// Row by row along x with the cell-indexed couplings, over each row's span of unknowns (zeros
// outside it), without a test per cell: a non-unknown has a zero diagonal and zero couplings.
// The stencil apply the solvers' cost is counted in (docs/performance.md).
template <int D> void PoissonSystem<D>::apply(const std::vector<Real>& x, std::vector<Real>& y) const {
    y.resize(x.size());
    apply_rows(x, y, true);
}

template <int D> void PoissonSystem<D>::apply_in_spans(const std::vector<Real>& x, std::vector<Real>& y) const {
    apply_rows(x, y, false);
}

template <int D> void PoissonSystem<D>::apply_rows(const std::vector<Real>& x, std::vector<Real>& y, bool zero_rest) const {
    const GridShape<D>& g = grid_;
    const int nx = g.res[0];
    std::array<Index, D> stride{};
    for (int a = 0; a < D; ++a) stride[size_t(a)] = a == 0 ? 1 : stride[size_t(a - 1)] * g.res[a - 1];
    const Index rows = Index(span_.size());
#pragma omp parallel
    {
        const auto [r0, r1] = my_static_share(rows);
        for_rows<D>(g.res, r0, r1, [&](Index row, const IVec<D>& c) {
            const Index base = row * nx;
            const auto [lo, hi] = span_[size_t(row)];
            Real* yr = y.data() + base;
            if (zero_rest) {
                std::fill(yr, yr + lo, Real(0));
                std::fill(yr + std::max(lo, hi), yr + nx, Real(0));
            }
            if (lo >= hi) return;
            neighbour_sum_row<Real, D>(up_, stride, g.res, c, base, lo, hi, x.data(), yr);
            const Real* d = diag_.data() + base;
            const Real* xr = x.data() + base;
            for (int i = lo; i < hi; ++i) yr[i] += d[i] * xr[i];
        });
    }
}

template <int D> Index PoissonSystem<D>::span_cells() const {
    Index n = 0;
    for (const auto& [lo, hi] : span_) n += std::max(0, hi - lo);
    return n;
}

// Only a face beside an unknown has a weight (both assemblies), so the faces are visited from the
// unknowns, row by row over the spans: each cell's lower face along each axis, and its upper
// face when the cell above is no unknown (or beyond the grid). Every such face once, by the
// thread of its row; the air of a free surface (7/8 of the dam break's faces at 128^3) is skipped.
template <int D> void PoissonSystem<D>::update_velocity(const std::vector<Real>& p, Real dt, FaceField<D>& u) const {
    const GridShape<D>& g = grid_;
    const int nx = g.res[0];
    std::array<IVec<D>, D> fres;
    std::array<Index, D> fstride, cstride;
    for (int a = 0; a < D; ++a) {
        fres[size_t(a)] = g.face_res(a);
        fstride[size_t(a)] = GridShape<D>::stride(fres[size_t(a)], a);
        cstride[size_t(a)] = GridShape<D>::stride(g.res, a);
    }
    auto update = [&](int a, Index f, Index lo, bool has_lo, Index hi, bool has_hi) {
        const Real w = w_[a][size_t(f)];
        if (w == 0) return;
        const Real p_hi = has_hi && unknown_[size_t(hi)] ? p[size_t(hi)] : 0;
        const Real p_lo = has_lo && unknown_[size_t(lo)] ? p[size_t(lo)] : 0;
        u.u[a][size_t(f)] -= dt * w * (p_hi - p_lo - jump_[a][size_t(f)]);
    };
#pragma omp parallel
    {
        const auto [r0, r1] = my_static_share(g.n_cells() / nx);
        for_rows<D>(g.res, r0, r1, [&](Index row, const IVec<D>& c) {
            const auto [lo, hi] = span_[size_t(row)];
            for (int a = 0; a < D; ++a) {
                const Index f0 = GridShape<D>::flat(fres[size_t(a)], c), st = cstride[size_t(a)];
                for (int x = lo; x < hi; ++x) {
                    const Index i = row * nx + x;
                    if (!unknown_[size_t(i)]) continue;
                    const int ca = a == 0 ? x : c[a];
                    update(a, f0 + x, i - st, ca > 0, i, true);  // the lower face
                    const bool above = ca + 1 < g.res[a];
                    if (!above || !unknown_[size_t(i + st)]) update(a, f0 + x + fstride[size_t(a)], i, true, i + st, above);
                }
            }
        });
    }
}

// Row by row over each row's span of unknowns (span_) with the faces' flat indices (a cell's
// coordinates from its flat index took 64-bit divisions), and the division by h once at the
// end: it is monotone, so the largest quotient is the largest |div| divided by h, the same bits.
template <int D> Real PoissonSystem<D>::max_divergence(const FaceField<D>& u) const {
    const GridShape<D>& g = grid_;
    const int nx = g.res[0];
    std::array<IVec<D>, D> fres;
    std::array<Index, D> fstride;
    for (int a = 0; a < D; ++a) {
        fres[size_t(a)] = g.face_res(a);
        fstride[size_t(a)] = GridShape<D>::stride(fres[size_t(a)], a);
    }
    Real m = 0;
#pragma omp parallel reduction(max : m)
    {
        const auto [r0, r1] = my_static_share(g.n_cells() / nx);
        for_rows<D>(g.res, r0, r1, [&](Index row, const IVec<D>& c) {
            std::array<Index, D> f0;  // the face below it along each axis; x adds 1 in every face grid
            for (int a = 0; a < D; ++a) f0[size_t(a)] = GridShape<D>::flat(fres[size_t(a)], c);
            const auto [lo, hi] = span_[size_t(row)];
            for (int x = lo; x < hi; ++x) {
                if (!unknown_[size_t(row * nx + x)]) continue;
                Real div = 0;
                for (int a = 0; a < D; ++a) {
                    const std::vector<Real>& ua = u.u[size_t(a)];
                    const Index f_lo = f0[size_t(a)] + x;
                    div += ua[size_t(f_lo + fstride[size_t(a)])] - ua[size_t(f_lo)];
                }
                m = std::max(m, std::abs(div));
            }
        });
    }
    return m / g.h;
}

template class PoissonSystem<2>;
template class PoissonSystem<3>;

}  // namespace aq
