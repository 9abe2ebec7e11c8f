// Velocity extrapolation by fast sweeping of the normal-extension equation (see extrapolate.h).
#include "extrapolate.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace aq {

namespace {

// phi at face c of axis a: the mean of the two cells (the one cell at a domain side).
template <int D> inline Real phi_at_face(const CellField<D>& phi, int a, const IVec<D>& c) {
    Index lo, hi;
    bool has_lo, has_hi;
    face_cells<D>(phi.shape.res, a, c, lo, hi, has_lo, has_hi);
    return 0.5 * (phi[has_lo ? lo : hi] + phi[has_hi ? hi : lo]);
}

// The faces of one axis to fill (not given, phi below the band), in rows along x of the box
// that holds them: row r (flat over the box's other axes) has the faces start[r] .. start[r+1],
// ascending in x. Each keeps its face index, its phi and its 2D neighbours' (index -1 beyond
// the domain): phi does not change during the sweeps, so it is read from the grid only once.
template <int D> struct FillRows {
    IVec<D> lo, box;
    std::vector<Index> start;
    std::vector<Index> face;
    std::vector<Real> phi;
    std::vector<std::array<Index, 2 * D>> nb;
    std::vector<std::array<Real, 2 * D>> nb_phi;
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
FillRows<D> fill_rows(const CellField<D>& phi, int a, const std::vector<char>& given, Real band,
                      const std::pair<IVec<D>, IVec<D>>& near) {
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
    // sum, then fill them, both in parallel.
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
    rows.phi.resize(n_fill);
    rows.nb.resize(n_fill);
    rows.nb_phi.resize(n_fill);
    for_each_point<D>(row_grid, [&](const IVec<D>& rc, Index r) {
        Index k = rows.start[size_t(r)];
        const Index i0 = row_start_face(rc);
        IVec<D> c = rc + rows.lo;
        for (int x = 0; x < nx; ++x) {
            if (!to_fill[size_t(i0 + x)]) continue;
            c[0] = rows.lo[0] + x;
            for (int b = 0; b < D; ++b)
                for (int s = 0; s < 2; ++s) {
                    IVec<D> n = c;
                    n[b] += s == 0 ? -1 : 1;
                    const bool in = n[b] >= 0 && n[b] < fr[b];
                    rows.nb[size_t(k)][size_t(2 * b + s)] = in ? GridShape<D>::flat(fr, n) : -1;
                    rows.nb_phi[size_t(k)][size_t(2 * b + s)] = in ? phi_at_face(phi, a, n) : 0;
                }
            rows.face[size_t(k)] = i0 + x;
            rows.phi[size_t(k)] = phi_at_face(phi, a, c);
            ++k;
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
    for (int a = 0; a < D; ++a) rows[size_t(a)] = fill_rows(phi, a, valid[a], band, near);
    // The axes are independent (each reads and writes its own faces), so they run in parallel;
    // the sweeps within one stay serial and in order, and the result is the same on any count.
#pragma omp parallel for schedule(dynamic, 1)
    for (int a = 0; a < D; ++a) {
        const FillRows<D>& fill = rows[size_t(a)];
        if (fill.empty()) continue;
        std::vector<char>& known = valid[a];
        std::vector<Real>& ua = u.u[a];
        // Upwind along each axis b: the known neighbour with the smaller phi, weighted by how
        // much nearer the liquid it is.
        auto update = [&](Index k) {
            const Real pi = fill.phi[size_t(k)];
            const std::array<Index, 2 * D>& nb = fill.nb[size_t(k)];
            const std::array<Real, 2 * D>& nb_phi = fill.nb_phi[size_t(k)];
            Real sum_w = 0, sum_wu = 0;
            for (int b = 0; b < D; ++b) {
                Real best = std::numeric_limits<Real>::max();
                Index j_best = -1;
                for (int s = 0; s < 2; ++s) {
                    const Index j = nb[size_t(2 * b + s)];
                    if (j < 0 || !known[size_t(j)]) continue;
                    if (nb_phi[size_t(2 * b + s)] < best) { best = nb_phi[size_t(2 * b + s)]; j_best = j; }
                }
                if (j_best < 0 || !(best < pi)) continue;
                const Real w = pi - best;
                sum_w += w;
                sum_wu += w * ua[size_t(j_best)];
            }
            if (sum_w > 0) {
                const Index i = fill.face[size_t(k)];
                ua[size_t(i)] = sum_wu / sum_w;
                known[size_t(i)] = 1;
            }
        };
        IVec<D> row_grid = fill.box;  // the box with its x axis collapsed
        row_grid[0] = 1;
        for (int round = 0; round < n_rounds; ++round) {
            for (int dirs = 0; dirs < DimTraits<D>::n_corners; ++dirs) {
                const bool x_down = dirs & 1;
                for_each_point_swept<D>(row_grid, dirs & ~1, [&](const IVec<D>&, Index r) {
                    const Index k0 = fill.start[size_t(r)], k1 = fill.start[size_t(r) + 1];
                    for (Index t = 0; t < k1 - k0; ++t) update(x_down ? k1 - 1 - t : k0 + t);
                });
            }
        }
    }
}

template <int D> std::array<std::vector<char>, D> liquid_faces(const CellField<D>& phi) {
    const GridShape<D>& g = phi.shape;
    std::array<std::vector<char>, D> valid;
    for (int a = 0; a < D; ++a) {
        valid[a].assign(size_t(g.n_faces(a)), 0);
        for_each_face(g, a, [&](const IVec<D>& c, Index i) {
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
