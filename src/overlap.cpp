// Volumes and IoU by supersampling (see overlap.h).
#include "overlap.h"

#include "interpolate.h"
#include "ordered_sum.h"
#include "row_spans.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aq {

namespace {

// -1 if phi is negative at every cell of the box [lo, hi], 1 if it is not negative at any of
// them, 0 otherwise. Negative counts only if finite and far from underflow: a weight times -inf
// at a clamped side is NaN, and a weight times a subnormal can round to -0, either of which the
// samples would not count as inside.
template <int D> int box_sign(const CellField<D>& phi, const IVec<D>& lo, const IVec<D>& hi) {
    int n_neg = 0, n_not = 0, n = 0;
    for_each_in_box<D>(lo, hi, [&](const IVec<D>& q) {
        const Real v = phi(q);
        n_neg += std::isfinite(v) && v < -1e-290;
        n_not += !(v < 0);
        ++n;
    });
    return n_neg == n ? -1 : n_not == n ? 1 : 0;
}

// box_sign of the 3^D cells around c (clamped to the grid).
template <int D> int neighbourhood_sign(const CellField<D>& phi, const IVec<D>& c) {
    const GridShape<D>& g = phi.shape;
    IVec<D> lo, hi;
    for (int a = 0; a < D; ++a) {
        lo[a] = std::max(c[a] - 1, 0);
        hi[a] = std::min(c[a] + 1, g.res[a] - 1);
    }
    return box_sign(phi, lo, hi);
}

// The sub-samples of a cell (overlap: n_sub^D of them, n_sub = 4) fall in 2^D octants, and the
// samples of one octant interpolate the same 2^D cells: along each axis, the lower half's (at
// c - 3/8 and c - 1/8 cells in index space) the cells c - 1 and c, the upper half's c and c + 1,
// as locate_axis clamps them at the grid's sides. box_sign of those cells is each octant's sign,
// for the reason neighbourhood_sign's is the cell's: octant o's, bit a of o telling the upper half.
template <int D> void octant_signs(const CellField<D>& phi, const IVec<D>& c, int* sign) {
    const GridShape<D>& g = phi.shape;
    for (int o = 0; o < DimTraits<D>::n_corners; ++o) {
        IVec<D> lo, hi;
        for (int a = 0; a < D; ++a) {
            const int r = g.res[a];
            lo[a] = std::min(std::max(c[a] - 1 + ((o >> a) & 1), 0), std::max(r - 2, 0));  // locate_axis's base
            hi[a] = std::min(lo[a] + 1, r - 1);
        }
        sign[o] = box_sign(phi, lo, hi);
    }
}

// A cell's neighbourhood_sign and, when it is 0, its octant_signs. Away from the grid's sides
// (every index in [1, r - 2]) all those boxes lie in the 3^D cells around c, unclamped: their 3^D
// values are read once by flat offsets, and each box's sign comes from their flags, which is the
// same answer box_sign gives (every cell of the box negative, or none). At 128^3 the boxes'
// coordinate loops were most of the volume's cost.
template <int D> struct CellSigns {
    static constexpr int k_cells = D == 2 ? 9 : 27;
    Index offset[k_cells];                        // flat offsets of the 3^D cells, x fastest
    int octant_cell[DimTraits<D>::n_corners][DimTraits<D>::n_corners];  // each octant's 2^D of them
    explicit CellSigns(const IVec<D>& res) {
        for (int k = 0; k < k_cells; ++k) {
            Index off = 0, stride = 1;
            for (int a = 0, rest = k; a < D; ++a, rest /= 3) {
                off += (rest % 3 - 1) * stride;
                stride *= res[a];
            }
            offset[k] = off;
        }
        for (int o = 0; o < DimTraits<D>::n_corners; ++o)
            for (int m = 0; m < DimTraits<D>::n_corners; ++m) {
                int k = 0, place = 1;
                for (int a = 0; a < D; ++a, place *= 3) k += (((o >> a) & 1) + ((m >> a) & 1)) * place;
                octant_cell[o][m] = k;
            }
    }
    // cell: the neighbourhood's sign; octant: the octants' (only when cell is 0).
    void operator()(const CellField<D>& phi, const IVec<D>& c, Index i, int& cell, int* octant) const {
        const GridShape<D>& g = phi.shape;
        bool interior = true;
        for (int a = 0; a < D; ++a) interior = interior && c[a] >= 1 && c[a] <= g.res[a] - 2;
        if (!interior) {
            cell = neighbourhood_sign(phi, c);
            if (cell == 0) octant_signs(phi, c, octant);
            return;
        }
        bool neg[k_cells], not_neg[k_cells];
        bool all_neg = true, all_not = true;
        for (int k = 0; k < k_cells; ++k) {
            const Real v = phi[i + offset[k]];
            neg[k] = std::isfinite(v) && v < -1e-290;  // box_sign's tests
            not_neg[k] = !(v < 0);
            all_neg = all_neg && neg[k];
            all_not = all_not && not_neg[k];
        }
        cell = all_neg ? -1 : all_not ? 1 : 0;
        if (cell != 0) return;
        for (int o = 0; o < DimTraits<D>::n_corners; ++o) {
            bool on = true, off = true;
            for (int m = 0; m < DimTraits<D>::n_corners; ++m) {
                on = on && neg[octant_cell[o][m]];
                off = off && not_neg[octant_cell[o][m]];
            }
            octant[o] = on ? -1 : off ? 1 : 0;
        }
    }
};

// The samples of the octants of sign 0 (sign: octant_signs) are interpolated, the others take
// their octant's sign: inside[k] for sample k of x.
template <int D, int N> void sample_signs(const CellField<D>& phi, int cell_sign, const int* sign, const Vec<D>* x,
                                          const int* octant, bool* inside) {
    if (cell_sign != 0) {
        for (int k = 0; k < N; ++k) inside[k] = cell_sign < 0;
        return;
    }
    Vec<D> xs[N];
    int n = 0;
    for (int k = 0; k < N; ++k)
        if (sign[octant[k]] == 0) xs[n++] = x[k];
    Real v[N];
    sample_cells(phi, xs, v, n);
    n = 0;
    for (int k = 0; k < N; ++k) {
        const int s = sign[octant[k]];
        inside[k] = s != 0 ? s < 0 : v[n++] < 0;
    }
}

}  // namespace

template <int D> Overlap overlap(const CellField<D>& phi, const CellField<D>* phi_target) {
    const GridShape<D>& g = phi.shape;
    const Real near = g.h * std::sqrt(Real(D));  // beyond this a cell cannot be cut by the interface
    constexpr int n_sub = 4;
    constexpr int n_samples = D == 2 ? 16 : 64;
    const Real cell = g.cell_volume();
    // A cell adds to the volumes only where phi or phiT is below `near` (inside, or cut): the
    // sums go over each row's range of those cells (ordered_span_sums: the same bits as a sum
    // over every cell, which adds +0 elsewhere), with the sums in registers within a range.
    const int nx = g.res[0];
    std::vector<std::pair<int, int>> spans = cell_row_spans(phi, near);
    if (phi_target) {
        const std::vector<std::pair<int, int>> tb = cell_row_spans(*phi_target, near);
        for (size_t r = 0; r < spans.size(); ++r) {
            auto& [lo, hi] = spans[r];
            if (tb[r].first >= tb[r].second) continue;
            if (lo >= hi) { spans[r] = tb[r]; continue; }
            lo = std::min(lo, tb[r].first);
            hi = std::max(hi, tb[r].second);
        }
    }
    const CellSigns<D> signs(g.res);
    // The samples' offsets from a cell's lower corner, and their octants: the same in every cell.
    std::array<Vec<D>, n_samples> sub_offset;
    std::array<int, n_samples> sub_octant;
    for (int k = 0; k < n_samples; ++k) {
        sub_octant[size_t(k)] = 0;
        for (int a = 0, rest = k; a < D; ++a, rest /= n_sub) {
            sub_offset[size_t(k)][a] = (rest % n_sub + 0.5) * g.h / n_sub;
            sub_octant[size_t(k)] |= (rest % n_sub >= n_sub / 2) << a;
        }
    }
    // The volumes of phi < 0, of phiT < 0 and of both.
    const std::array<Real, 3> vol = ordered_span_sums<3>(g.n_cells(), nx, spans, [&](Index i0, Index i1, std::array<Real, 3>& acc) {
        Real v0 = acc[0], v1 = acc[1], v2 = acc[2];
        IVec<D> c = g.coord(i0);  // a division per axis, once a range; then along x
        for (Index i = i0; i < i1; ++i, ++c[0]) {
            const Real pa = phi[i], pb = phi_target ? (*phi_target)[i] : std::numeric_limits<Real>::infinity();
            if (std::abs(pa) >= near && std::abs(pb) >= near) {
                const bool ia = pa < 0, ib = pb < 0;
                v0 += ia * cell; v1 += ib * cell; v2 += (ia && ib) * cell;
                continue;
            }
            const Vec<D> lo = g.cell_center(c).array() - 0.5 * g.h;
            // A field whose 3^D cells around c (the corners of every sample's interpolation) are
            // all of one sign has that sign at every sample: a combination with non-negative
            // weights of negative values is negative, of non-negative ones is not. Only the others
            // are sampled.
            int sa, sb = 1, octant_a[DimTraits<D>::n_corners], octant_b[DimTraits<D>::n_corners];
            signs(phi, c, i, sa, octant_a);
            if (phi_target) signs(*phi_target, c, i, sb, octant_b);
            int na = 0, nb = 0, nab = 0;
            if (sa != 0 && sb != 0) {  // both of one sign: every sample has it
                na = sa < 0 ? n_samples : 0;
                nb = sb < 0 ? n_samples : 0;
                nab = sa < 0 && sb < 0 ? n_samples : 0;
            } else {
                // The samples of a field that is not of one sign, as one batch (interpolate.h:
                // the same bits as sample(), eight or four at a time with AVX-512 or AVX2), and
                // within a cell of sign 0 only those of its octants of sign 0 (sample_signs).
                Vec<D> x[n_samples];
                for (int k = 0; k < n_samples; ++k) x[k] = lo + sub_offset[size_t(k)];
                const int* octant = sub_octant.data();
                bool ia[n_samples], ib[n_samples];
                sample_signs<D, n_samples>(phi, sa, octant_a, x, octant, ia);
                if (phi_target) sample_signs<D, n_samples>(*phi_target, sb, octant_b, x, octant, ib);
                else std::fill_n(ib, n_samples, false);
                for (int k = 0; k < n_samples; ++k) {
                    na += ia[k]; nb += ib[k]; nab += ia[k] && ib[k];
                }
            }
            v0 += cell * na / n_samples; v1 += cell * nb / n_samples; v2 += cell * nab / n_samples;
        }
        acc = {v0, v1, v2};
    });
    return {vol[0], vol[1], vol[2]};
}

template <int D> Real liquid_volume(const CellField<D>& phi) { return overlap<D>(phi, nullptr).a; }
template <int D> Real iou(const CellField<D>& phi, const CellField<D>& phi_target) { return overlap<D>(phi, &phi_target).iou(); }

#define AQ_INSTANTIATE(D)                                                  \
    template Overlap overlap<D>(const CellField<D>&, const CellField<D>*); \
    template Real liquid_volume<D>(const CellField<D>&);                   \
    template Real iou<D>(const CellField<D>&, const CellField<D>&);
AQ_INSTANTIATE(2)
AQ_INSTANTIATE(3)
#undef AQ_INSTANTIATE

}  // namespace aq
