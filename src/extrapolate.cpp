// Velocity extrapolation by fast sweeping of the normal-extension equation (see extrapolate.h).
#include "extrapolate.h"

#include "row_spans.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>

namespace aq {

namespace {

inline bool same_bits(Real p, Real q) {
    std::uint64_t a, b;
    std::memcpy(&a, &p, sizeof a);
    std::memcpy(&b, &q, sizeof b);
    return a == b;
}

// phi at face c of axis a: the mean of the two cells (the one cell at a domain side).
template <int D> inline Real phi_at_face(const CellField<D>& phi, int a, const IVec<D>& c) {
    Index lo, hi;
    bool has_lo, has_hi;
    face_cells<D>(phi.shape.res, a, c, lo, hi, has_lo, has_hi);
    return 0.5 * (phi[has_lo ? lo : hi] + phi[has_hi ? hi : lo]);
}

// An allocator whose resize leaves new elements of a trivial type uninitialized: FillRows' lists
// are written whole, in parallel, right after their resize, and value-initializing them first
// was a serial pass over about 25 MB an axis at 128^3 (docs/performance.md).
template <class T> struct UninitializedAllocator : std::allocator<T> {
    template <class U> struct rebind { using other = UninitializedAllocator<U>; };
    UninitializedAllocator() = default;
    template <class U> UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
    template <class U> void construct(U* p) noexcept { ::new (static_cast<void*>(p)) U; }
    template <class U, class... Args> void construct(U* p, Args&&... args) { ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...); }
};
template <class T> using ListOf = std::vector<T, UninitializedAllocator<T>>;

// The faces of one axis to fill (not given, phi below the band), in rows along x of the box
// that holds them: row r (flat over the box's other axes) has the faces start[r] .. start[r+1],
// ascending in x. phi does not change during the sweeps, and neither do the given faces, so each
// face keeps, along each axis b, the neighbours its update can take (nearer the liquid, and given
// or to be filled: the others are never known), the preferred first, with their weights; a given
// one with its value, one to fill by its place in this list (32 bits: a list of 2^31 faces would
// need hundreds of GB). A sweep reads only these lists and the known flags and values of the
// faces to fill, kept in list order, not the whole grid's: at 128^3 it was bound by those reads.
template <int D> struct FillRows {
    static constexpr std::int32_t k_none = -1, k_given = -2;
    IVec<D> lo, box;
    std::vector<Index> start;
    ListOf<Index> face;
    // Along axis b, slots 2b and 2b + 1: the neighbour (a place in this list, k_given, or k_none),
    // the weight phi_face - phi_neighbour, and a given neighbour's value.
    ListOf<std::array<std::int32_t, 2 * D>> cand;
    ListOf<std::array<Real, 2 * D>> weight, given_u;
    bool empty() const { return face.empty(); }
};

// The box of the points c of [lo, hi] (inclusive) for which take(c) holds, over them in parallel
// (one slab of the slowest axis a thread, each with its own box, merged after); lo > hi along
// some axis if there are none. take may also write to c's own entries.
template <int D, class Take> std::pair<IVec<D>, IVec<D>> box_where(const IVec<D>& lo, const IVec<D>& hi, Take&& take) {
    const int n_k = std::max(hi[D - 1] - lo[D - 1] + 1, 0);
    const IVec<D> none_lo = hi + IVec<D>::Ones(), none_hi = lo - IVec<D>::Ones();
    std::vector<IVec<D>> slab_lo(size_t(n_k), none_lo), slab_hi(size_t(n_k), none_hi);
    if ((hi.array() >= lo.array()).all())
        for_each_point<D>(IVec<D>(hi - lo + IVec<D>::Ones()), [&](const IVec<D>& q, Index) {
            const IVec<D> c = q + lo;
            if (!take(c)) return;
            IVec<D>& bl = slab_lo[size_t(q[D - 1])];
            IVec<D>& bh = slab_hi[size_t(q[D - 1])];
            bl = bl.cwiseMin(c);
            bh = bh.cwiseMax(c);
        });
    IVec<D> out_lo = none_lo, out_hi = none_hi;
    for (int k = 0; k < n_k; ++k) {
        out_lo = out_lo.cwiseMin(slab_lo[size_t(k)]);
        out_hi = out_hi.cwiseMax(slab_hi[size_t(k)]);
    }
    return {out_lo, out_hi};
}

template <int D> bool box_empty(const std::pair<IVec<D>, IVec<D>>& box) { return (box.second.array() < box.first.array()).any(); }

template <int D>
FillRows<D> fill_rows(const CellField<D>& phi, int a, const std::vector<char>& given, const std::vector<Real>& ua,
                      Real band, const std::pair<IVec<D>, IVec<D>>& near) {
    const GridShape<D>& g = phi.shape;
    const IVec<D> fr = g.face_res(a);
    std::vector<char> to_fill(given.size());
    FillRows<D> rows;
    if (box_empty(near)) return rows;
    // A face's phi is the mean of its cells', so a face to fill has a cell with phi < band: only
    // the faces of the box of those cells are looked at. The flags, and the box that holds them.
    IVec<D> scan_hi = near.second;
    scan_hi[a] += 1;
    const auto fill_box = box_where<D>(near.first, scan_hi, [&](const IVec<D>& c) {
        const Index i = GridShape<D>::flat(fr, c);
        if (given[size_t(i)] || !(phi_at_face(phi, a, c) < band)) return false;
        to_fill[size_t(i)] = 1;
        return true;
    });
    if (box_empty(fill_box)) return rows;  // nothing to fill along this axis
    rows.lo = fill_box.first;
    const IVec<D> hi = fill_box.second;
    rows.box = hi - rows.lo + IVec<D>::Ones();
    // The rows of the box are independent: count each row's faces, place the rows by a prefix
    // sum, then list them, then their neighbours, each in parallel.
    IVec<D> row_grid = rows.box;
    row_grid[0] = 1;
    const Index n_rows = GridShape<D>::count(row_grid);
    const int nx = rows.box[0];
    auto row_start_face = [&](const IVec<D>& rc) {  // flat face index of the row's first box face
        return GridShape<D>::flat(fr, IVec<D>(rc + rows.lo));
    };
    rows.start.assign(size_t(n_rows) + 1, 0);
    for_each_point<D>(row_grid, [&](const IVec<D>& rc, Index r) {
        const char* f = to_fill.data() + row_start_face(rc);
        Index n = 0;
        for (int x = 0; x < nx; ++x) n += f[x];
        rows.start[size_t(r) + 1] = n;
    });
    for (Index r = 0; r < n_rows; ++r) rows.start[size_t(r) + 1] += rows.start[size_t(r)];
    const size_t n_fill = size_t(rows.start.back());
    rows.face.resize(n_fill);
    rows.cand.resize(n_fill);
    rows.weight.resize(n_fill);
    rows.given_u.resize(n_fill);
    for_each_point<D>(row_grid, [&](const IVec<D>& rc, Index r) {
        Index k = rows.start[size_t(r)];
        const Index i0 = row_start_face(rc);
        for (int x = 0; x < nx; ++x)
            if (to_fill[size_t(i0 + x)]) rows.face[size_t(k++)] = i0 + x;
    });
    // The place in the list of face f (to fill) at box point n: a search of its row.
    auto place_of = [&](IVec<D> n, Index f) {
        n -= rows.lo;
        n[0] = 0;
        const Index r = GridShape<D>::flat(row_grid, n);
        const auto first = rows.face.begin() + rows.start[size_t(r)], last = rows.face.begin() + rows.start[size_t(r) + 1];
        return std::int32_t(std::lower_bound(first, last, f) - rows.face.begin());
    };
    for_each_point<D>(row_grid, [&](const IVec<D>& rc, Index r) {
        IVec<D> c = rc + rows.lo;
        const Index i0 = row_start_face(rc);
        for (Index k = rows.start[size_t(r)]; k < rows.start[size_t(r) + 1]; ++k) {
            c[0] = rows.lo[0] + int(rows.face[size_t(k)] - i0);
            const Real pi = phi_at_face(phi, a, c);
            for (int b = 0; b < D; ++b) {
                // The neighbours along b the update can take (strictly nearer the liquid, so never
                // a NaN, and ever known), the one of smaller phi first, the lower on a tie: the
                // one the update's upwinding would choose among the known ones.
                IVec<D> n[2];
                Index j[2] = {-1, -1};
                Real pj[2] = {0, 0};
                int m = 0;
                for (int s = 0; s < 2; ++s) {
                    n[m] = c;
                    n[m][b] += s == 0 ? -1 : 1;
                    if (n[m][b] < 0 || n[m][b] >= fr[b]) continue;
                    const Index f = GridShape<D>::flat(fr, n[m]);
                    const Real p = phi_at_face(phi, a, n[m]);
                    if (!(p < pi) || !(given[size_t(f)] || to_fill[size_t(f)])) continue;
                    j[m] = f;
                    pj[m++] = p;
                }
                if (m == 2 && pj[1] < pj[0]) {
                    std::swap(n[0], n[1]);
                    std::swap(j[0], j[1]);
                    std::swap(pj[0], pj[1]);
                }
                for (int t = 0; t < 2; ++t) {
                    const size_t slot = size_t(2 * b + t);
                    std::int32_t& cand = rows.cand[size_t(k)][slot];
                    rows.weight[size_t(k)][slot] = pi - pj[t];  // the update's w (unused for none)
                    rows.given_u[size_t(k)][slot] = 0;
                    if (t >= m) cand = FillRows<D>::k_none;
                    else if (given[size_t(j[t])]) {
                        cand = FillRows<D>::k_given;
                        rows.given_u[size_t(k)][slot] = ua[size_t(j[t])];
                    } else {
                        cand = place_of(n[t], j[t]);
                    }
                }
            }
        }
    });
    return rows;
}

}  // namespace

template <int D>
void extrapolate_faces(FaceField<D>& u, const CellField<D>& phi, std::array<std::vector<char>, D>& valid, int n_layers) {
    // Why not breadth-first averaging of the valid neighbours: it mixes velocities from every
    // direction, so in a concave air corner (the neck of a drop merging with a pool, a crown's
    // root) the air gets the mean of two sheets that move apart, which the semi-Lagrangian
    // back-trace of phi then reads at the interface. Upwinding along grad(phi) takes each face's
    // value only from the faces nearer the liquid, in proportion to how much nearer they are:
    // the first-order discretisation of grad(u) . grad(phi) = 0 (Adalsteinsson & Sethian 1999).
    const GridShape<D>& g = u.shape;
    const Real band = n_layers * g.h;
    constexpr int n_rounds = 2;  // 2 rounds of 2^D sweeps, as for the distance (Zhao 2005)
    // The sweeps only ever change the faces to fill (not given, within the band), so each sweep
    // visits just them, in the order a sweep over every face would: rows in the sweep's order,
    // each row forwards or backwards. The same result as sweeping everything; the faces to fill
    // are a thin shell, where the box around them was a sixth of the domain or more.
    std::array<FillRows<D>, D> rows;
    // The box of the cells with phi < band.
    const auto near = box_where<D>(IVec<D>::Zero(), IVec<D>(g.res - IVec<D>::Ones()), [&](const IVec<D>& c) { return phi(c) < band; });
    for (int a = 0; a < D; ++a) rows[size_t(a)] = fill_rows(phi, a, valid[a], u.u[a], band, near);
    // The axes are independent (each reads and writes its own faces), so they run in parallel;
    // the sweeps within one stay serial and in order, and the result is the same on any count.
#pragma omp parallel for schedule(dynamic, 1)
    for (int a = 0; a < D; ++a) {
        const FillRows<D>& fill = rows[size_t(a)];
        if (fill.empty()) continue;
        // The faces' known flags and values during the sweeps, in list order (FillRows); none is
        // known before (it is not given), and a value is read only once known.
        const size_t n_fill = fill.face.size();
        std::vector<char> known(n_fill, 0);
        std::vector<Real> value(n_fill, 0);
        bool changed = true;  // by the last sweep: a face's value, or a face became known
        // Upwinding: along each axis the known neighbour of smaller phi, if nearer the liquid
        // than the face, weighted by how much nearer: the first known of its candidates.
        auto update = [&](Index k) -> bool {
            const std::array<std::int32_t, 2 * D>& cand = fill.cand[size_t(k)];
            Real sum_w = 0, sum_wu = 0;
            for (int b = 0; b < D; ++b)
                for (int t = 0; t < 2; ++t) {
                    const size_t slot = size_t(2 * b + t);
                    const std::int32_t j = cand[slot];
                    if (j == FillRows<D>::k_none) break;
                    if (j >= 0 && !known[size_t(j)]) continue;
                    const Real w = fill.weight[size_t(k)][slot];
                    sum_w += w;
                    sum_wu += w * (j >= 0 ? value[size_t(j)] : fill.given_u[size_t(k)][slot]);
                    break;
                }
            if (!(sum_w > 0)) return false;
            const Real v = sum_wu / sum_w;
            const bool change = !known[size_t(k)] || !same_bits(value[size_t(k)], v);
            value[size_t(k)] = v;
            known[size_t(k)] = 1;
            return change;
        };
        IVec<D> row_grid = fill.box;  // the box with its x axis collapsed
        row_grid[0] = 1;
        const Index n_rows = GridShape<D>::count(row_grid);
        // A sweep that changed nothing left a fixed point of every face's update: the sweeps still
        // to come would rewrite each face with its own bits, so they are skipped (the same result).
        // Row by row the same holds (the distance's sweeps do it too, level_set.cpp): a face's
        // candidates lie in its row and the rows next to it along the outer axes, so a row none of
        // whose faces, nor those rows', changed since the previous sweep is skipped.
        // row_changed[r] is the last sweep in which a face of row r changed, -1 before the first.
        std::vector<int> row_changed(size_t(n_rows), -1);
        Index row_stride[D];
        for (int b = 0; b < D; ++b) row_stride[b] = GridShape<D>::stride(row_grid, b);
        for (int round = 0, sweep = 0; round < n_rounds && changed; ++round) {
            for (int dirs = 0; dirs < DimTraits<D>::n_corners && changed; ++dirs, ++sweep) {
                changed = false;
                const bool x_down = dirs & 1;
                for_each_point_swept<D>(row_grid, dirs & ~1, [&](const IVec<D>& rc, Index r) {
                    const Index k0 = fill.start[size_t(r)], k1 = fill.start[size_t(r) + 1];
                    if (k0 == k1) return;
                    bool stale = row_changed[size_t(r)] >= sweep - 1;
                    for (int b = 1; b < D && !stale; ++b) {
                        if (rc[b] > 0 && row_changed[size_t(r - row_stride[b])] >= sweep - 1) stale = true;
                        if (rc[b] < row_grid[b] - 1 && row_changed[size_t(r + row_stride[b])] >= sweep - 1) stale = true;
                    }
                    if (!stale) return;
                    bool row_change = false;
                    for (Index t = 0; t < k1 - k0; ++t) row_change = update(x_down ? k1 - 1 - t : k0 + t) || row_change;
                    if (!row_change) return;
                    row_changed[size_t(r)] = sweep;
                    changed = true;
                });
            }
        }
        std::vector<char>& valid_a = valid[a];
        std::vector<Real>& ua = u.u[a];
        for (size_t k = 0; k < n_fill; ++k) {
            if (!known[k]) continue;  // never reached: the caller zeroes it
            ua[size_t(fill.face[k])] = value[k];
            valid_a[size_t(fill.face[k])] = 1;
        }
    }
}

// Each row of faces is tested only where it can touch a liquid cell (row_spans.h).
template <int D> std::array<std::vector<char>, D> liquid_faces(const CellField<D>& phi) {
    const GridShape<D>& g = phi.shape;
    const std::vector<std::pair<int, int>> spans = cell_row_spans(phi, Real(0));
    std::array<std::vector<char>, D> valid;
    for (int a = 0; a < D; ++a) {
        valid[a].assign(size_t(g.n_faces(a)), 0);
        for_each_face_near<D>(g.res, spans, a, [&](const IVec<D>& c, Index i) {
            Index lo, hi;
            bool has_lo, has_hi;
            face_cells<D>(g.res, a, c, lo, hi, has_lo, has_hi);
            valid[a][size_t(i)] = (has_lo && phi[lo] < 0) || (has_hi && phi[hi] < 0);
        });
    }
    return valid;
}

template void extrapolate_faces<2>(FaceField<2>&, const CellField<2>&, std::array<std::vector<char>, 2>&, int);
template void extrapolate_faces<3>(FaceField<3>&, const CellField<3>&, std::array<std::vector<char>, 3>&, int);
template std::array<std::vector<char>, 2> liquid_faces<2>(const CellField<2>&);
template std::array<std::vector<char>, 3> liquid_faces<3>(const CellField<3>&);

}  // namespace aq
