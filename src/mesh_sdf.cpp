// A mesh's signed distance on the grid (see mesh_sdf.h).
#include "mesh_sdf.h"

#include "level_set.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace aq {

namespace {

constexpr int k_sample_stride = 4;

// The range of cell indices whose centres lie in [lo, hi] along each axis, clamped to the grid.
template <int D> bool cell_range(const GridShape<D>& g, const Vec<D>& lo, const Vec<D>& hi, IVec<D>& c0, IVec<D>& c1) {
    for (int a = 0; a < D; ++a) {
        c0[a] = std::max(0, int(std::ceil((lo[a] - g.origin[a]) / g.h - 0.5)));
        c1[a] = std::min(g.res[a] - 1, int(std::floor((hi[a] - g.origin[a]) / g.h - 0.5)));
        if (c0[a] > c1[a]) return false;
    }
    return true;
}

// Labels the face-connected regions of the cells not in `band`; -1 in the band.
template <int D> std::vector<int> label_regions(const GridShape<D>& g, const std::vector<char>& band, int& n_regions) {
    const Index n = g.n_cells();
    std::vector<int> label(size_t(n), -1);
    std::vector<Index> queue;
    n_regions = 0;
    for (Index start = 0; start < n; ++start) {
        if (band[size_t(start)] || label[size_t(start)] >= 0) continue;
        const int id = n_regions++;
        label[size_t(start)] = id;
        queue.assign(1, start);
        for (size_t q = 0; q < queue.size(); ++q) {
            const IVec<D> c = g.coord(queue[q]);
            for (int a = 0; a < D; ++a)
                for (int s : {-1, 1}) {
                    IVec<D> nb = c;
                    nb[a] += s;
                    if (nb[a] < 0 || nb[a] >= g.res[a]) continue;
                    const Index j = g.index(nb);
                    if (band[size_t(j)] || label[size_t(j)] >= 0) continue;
                    label[size_t(j)] = id;
                    queue.push_back(j);
                }
        }
    }
    return label;
}

// The cells at every k_sample_stride-th index along each axis and at the last index: a coarse
// lattice whose boxes cover the grid.
template <int D> struct Lattice {
    std::array<std::vector<int>, D> at;  // lattice coordinates along each axis
    IVec<D> size;
    explicit Lattice(const IVec<D>& res) {
        for (int a = 0; a < D; ++a) {
            for (int x = 0; x < res[a]; x += k_sample_stride) at[size_t(a)].push_back(x);
            if (at[size_t(a)].back() != res[a] - 1) at[size_t(a)].push_back(res[a] - 1);
            size[a] = int(at[size_t(a)].size());
        }
    }
    Index n_points() const { return Index(size.template cast<Index>().prod()); }
    IVec<D> cell(Index k) const {
        IVec<D> c;
        for (int a = 0; a < D; ++a) {
            c[a] = at[size_t(a)][size_t(k % size[a])];
            k /= size[a];
        }
        return c;
    }
    // Calls f(lattice index) for the 2^D corners of the lattice box holding cell c.
    template <class F> void for_each_corner(const IVec<D>& c, F&& f) const {
        IVec<D> lo;
        for (int a = 0; a < D; ++a) lo[a] = std::min(c[a] / k_sample_stride, size[a] - 2 < 0 ? 0 : size[a] - 2);
        for (int corner = 0; corner < (1 << D); ++corner) {
            Index k = 0, stride = 1;
            for (int a = 0; a < D; ++a) {
                k += stride * std::min(lo[a] + ((corner >> a) & 1), size[a] - 1);
                stride *= size[a];
            }
            f(k);
        }
    }
};

}  // namespace

template <int D> CellField<D> mesh_sdf(const MeshQuery<D>& query, const GridShape<D>& grid, Real band_cells) {
    const Index n = grid.n_cells();
    const Real band = band_cells * grid.h;
    const SimplexMesh<D>& mesh = query.mesh();
    CellField<D> phi(grid, 0.0);
    std::vector<char> fixed(size_t(n), 0);

    // The cells near some face's box: the candidates for an exact distance.
    std::vector<char> candidate(size_t(n), 0);
    for (const auto& face : mesh.faces) {
        Vec<D> lo = mesh.vertices[size_t(face[0])], hi = lo;
        for (int v : face) {
            lo = lo.cwiseMin(mesh.vertices[size_t(v)]);
            hi = hi.cwiseMax(mesh.vertices[size_t(v)]);
        }
        IVec<D> c0, c1;
        if (!cell_range<D>(grid, lo - Vec<D>::Constant(band), hi + Vec<D>::Constant(band), c0, c1)) continue;
        for_each_in_box<D>(c0, c1, [&](const IVec<D>& c) { candidate[size_t(grid.index(c))] = 1; });
    }
    std::vector<Index> near;
    for (Index i = 0; i < n; ++i)
        if (candidate[size_t(i)]) near.push_back(i);
    auto inside = [&](const Vec<D>& x) { return std::abs(query.winding_number(x)) > 0.5; };
#pragma omp parallel for schedule(dynamic, 64)
    for (Index k = 0; k < Index(near.size()); ++k) {
        const Index i = near[size_t(k)];
        const Vec<D> x = grid.cell_center(grid.coord(i));
        const auto hit = query.closest(x, band);
        if (hit.face < 0) continue;
        fixed[size_t(i)] = 1;
        phi[i] = inside(x) ? -hit.distance : hit.distance;
    }

    // The sign of the rest, region by region, from |w| on a lattice of every 4th cell (and the
    // last cell of each axis): a region whose lattice points all agree takes their sign (a region
    // with none, its first cell's); in one where they disagree (a hole wider than the band joins
    // inside and outside), a cell takes the sign its lattice box's 2^D corners agree on when they
    // are clearly to one side of 1/2, and its own w otherwise.
    const Lattice<D> lattice(grid.res);
    std::vector<Real> w_lattice(size_t(lattice.n_points()));
#pragma omp parallel for schedule(dynamic, 64)
    for (Index k = 0; k < lattice.n_points(); ++k)
        w_lattice[size_t(k)] = std::abs(query.winding_number(grid.cell_center(lattice.cell(k))));
    int n_regions = 0;
    const std::vector<int> label = label_regions(grid, fixed, n_regions);
    std::vector<char> verdict(size_t(n_regions), 0);  // per region: 1 all outside, 2 all inside, 3 mixed
    for (Index k = 0; k < lattice.n_points(); ++k) {
        const int r = label[size_t(grid.index(lattice.cell(k)))];
        if (r >= 0) verdict[size_t(r)] |= w_lattice[size_t(k)] > 0.5 ? 2 : 1;
    }
    for (Index i = 0; i < n; ++i) {
        const int r = label[size_t(i)];
        if (r >= 0 && !verdict[size_t(r)]) verdict[size_t(r)] = inside(grid.cell_center(grid.coord(i))) ? 2 : 1;
    }
#pragma omp parallel for schedule(dynamic, 256)
    for (Index i = 0; i < n; ++i) {
        const int r = label[size_t(i)];
        if (r < 0) continue;
        bool in = verdict[size_t(r)] == 2;
        if (verdict[size_t(r)] == 3) {
            const IVec<D> c = grid.coord(i);
            Real lo = 1e300, hi = -1e300;
            lattice.for_each_corner(c, [&](Index k) {
                lo = std::min(lo, w_lattice[size_t(k)]);
                hi = std::max(hi, w_lattice[size_t(k)]);
            });
            in = hi < 0.3 ? false : lo > 0.7 ? true : inside(grid.cell_center(c));
        }
        phi[i] = in ? -1 : 1;
    }

    if (std::any_of(fixed.begin(), fixed.end(), [](char f) { return f != 0; })) {
        extend_distance(phi, fixed);
    } else {  // the mesh is nowhere near a cell centre: exact distances everywhere
#pragma omp parallel for schedule(dynamic, 256)
        for (Index i = 0; i < n; ++i) {
            const auto hit = query.closest(grid.cell_center(grid.coord(i)));
            const Real d = hit.face < 0 ? std::numeric_limits<Real>::max() / 4 : hit.distance;
            phi[i] = phi[i] < 0 ? -d : d;
        }
    }
    return phi;
}

template CellField<2> mesh_sdf<2>(const MeshQuery<2>&, const GridShape<2>&, Real);
template CellField<3> mesh_sdf<3>(const MeshQuery<3>&, const GridShape<3>&, Real);

}  // namespace aq
