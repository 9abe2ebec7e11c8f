// Velocity extrapolation by fast sweeping of the normal-extension equation (see extrapolate.h).
#include "extrapolate.h"

#include <algorithm>
#include <limits>

namespace aq {

namespace {

// phi at the faces of one axis: the mean of the two cells (the one cell at a domain side).
template <int D> std::vector<Real> phi_at_faces(const CellField<D>& phi, int a) {
    const GridShape<D>& g = phi.shape;
    std::vector<Real> pf(static_cast<size_t>(g.n_faces(a)));
    for_each_face(g, a, [&](const IVec<D>& c, Index i) {
        IVec<D> lo = c, hi = c;
        lo[a] = std::max(c[a] - 1, 0);
        hi[a] = std::min(c[a], g.res[a] - 1);
        pf[size_t(i)] = 0.5 * (phi(lo) + phi(hi));
    });
    return pf;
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
    // The axes are independent (each reads and writes its own faces), so they run in parallel;
    // the sweeps within one stay serial and in order, and the result is the same on any count.
#pragma omp parallel for schedule(dynamic, 1)
    for (int a = 0; a < D; ++a) {
        const IVec<D> fr = g.face_res(a);
        const std::vector<Real> pf = phi_at_faces(phi, a);
        const std::vector<char> given = valid[a];
        std::vector<char>& known = valid[a];
        std::vector<Real>& ua = u.u[a];
        // The sweeps only ever change the faces to fill (not given, within the band), so they run
        // over the box that holds those: the same result as sweeping everything, at a fraction
        // of the cost where the liquid fills part of the domain (the 3D dam break: a sixth).
        IVec<D> box_lo = fr, box_hi = IVec<D>::Constant(-1);
        for_each_point_swept<D>(fr, 0, [&](const IVec<D>& c, Index i) {
            if (given[size_t(i)] || !(pf[size_t(i)] < band)) return;
            box_lo = box_lo.cwiseMin(c);
            box_hi = box_hi.cwiseMax(c);
        });
        if ((box_hi.array() < box_lo.array()).any()) continue;  // nothing to fill along this axis
        const IVec<D> box = box_hi - box_lo + IVec<D>::Ones();
        for (int round = 0; round < n_rounds; ++round) {
            for (int dirs = 0; dirs < DimTraits<D>::n_corners; ++dirs) {
                for_each_point_swept<D>(box, dirs, [&](const IVec<D>& cb, Index) {
                    const IVec<D> c = cb + box_lo;
                    const Index i = GridShape<D>::flat(fr, c);
                    if (given[size_t(i)] || !(pf[size_t(i)] < band)) return;
                    Real sum_w = 0, sum_wu = 0;
                    for (int b = 0; b < D; ++b) {
                        // Upwind neighbour along b: the known one with the smaller phi.
                        Real best = std::numeric_limits<Real>::max();
                        Index j_best = -1;
                        for (int s = -1; s <= 1; s += 2) {
                            IVec<D> nb = c;
                            nb[b] += s;
                            if (nb[b] < 0 || nb[b] >= fr[b]) continue;
                            const Index j = GridShape<D>::flat(fr, nb);
                            if (known[size_t(j)] && pf[size_t(j)] < best) { best = pf[size_t(j)]; j_best = j; }
                        }
                        if (j_best < 0 || !(best < pf[size_t(i)])) continue;
                        const Real w = pf[size_t(i)] - best;
                        sum_w += w;
                        sum_wu += w * ua[size_t(j_best)];
                    }
                    if (sum_w > 0) { ua[size_t(i)] = sum_wu / sum_w; known[size_t(i)] = 1; }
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
            IVec<D> lo = c;
            lo[a] -= 1;
            const bool l = g.inside(lo) && phi(lo) < 0;
            const bool r = g.inside(c) && phi(c) < 0;
            valid[a][size_t(i)] = l || r;
        });
    }
    return valid;
}

template void extrapolate_faces<2>(FaceField<2>&, const CellField<2>&, std::array<std::vector<char>, 2>&, int);
template void extrapolate_faces<3>(FaceField<3>&, const CellField<3>&, std::array<std::vector<char>, 3>&, int);
template std::array<std::vector<char>, 2> liquid_faces<2>(const CellField<2>&);
template std::array<std::vector<char>, 3> liquid_faces<3>(const CellField<3>&);

}  // namespace aq
