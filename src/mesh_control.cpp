// A control shape on the grid (see mesh_control.h; SPEC §5 steps 1-3).
#include "mesh_control.h"

#include "mesh_sdf.h"
#include "shape_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace aq {

namespace {

// The barycentric weights of point p on face f (p on the face: the closest point).
template <int D> std::array<Real, D> barycentric(const SimplexMesh<D>& m, Index f, const Vec<D>& p) {
    const auto& face = m.faces[size_t(f)];
    std::array<Real, D> w{};
    if constexpr (D == 2) {
        const Vec<2> a = m.vertices[size_t(face[0])], b = m.vertices[size_t(face[1])];
        const Real ee = (b - a).squaredNorm();
        const Real t = ee > 0 ? std::clamp((p - a).dot(b - a) / ee, Real(0), Real(1)) : 0;
        w = {1 - t, t};
    } else {
        const Vec<3> a = m.vertices[size_t(face[0])], b = m.vertices[size_t(face[1])], c = m.vertices[size_t(face[2])];
        const Vec<3> v0 = b - a, v1 = c - a, v2 = p - a;
        const Real d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
        const Real den = d00 * d11 - d01 * d01;
        if (!(std::abs(den) > 0)) return {1.0 / 3, 1.0 / 3, 1.0 / 3};
        const Real v = (d11 * d20 - d01 * d21) / den, u = (d00 * d21 - d01 * d20) / den;
        w = {1 - v - u, v, u};
    }
    return w;
}

}  // namespace

template <int D>
ControlRaster<D> rasterize_control(const MeshQuery<D>& shape, const std::vector<Vec<D>>& vertex_velocity,
                                   const GridShape<D>& g) {
    const SimplexMesh<D>& mesh = shape.mesh();
    if (vertex_velocity.size() != mesh.vertices.size())
        throw std::invalid_argument("a control shape needs one velocity per vertex");
    const Index n = g.n_cells();
    ControlRaster<D> r;
    const CellField<D> phi = mesh_sdf(shape, g);
    r.inside = CellField<D, char>(g, 0);
    for (Index i = 0; i < n; ++i) r.inside[i] = phi[i] < 0;
    // Closed air pockets: the pieces of the outside that no cell on the domain's boundary holds.
    CellField<D> outside_first(g);
    for (Index i = 0; i < n; ++i) outside_first[i] = r.inside[i] ? 1 : -1;
    const Pieces air = inside_pieces(outside_first);
    std::vector<char> open(size_t(air.count), 0);
    // (Serial loops below: for_each_cell and for_each_face run in parallel.)
    for_each_in_box<D>(IVec<D>::Zero(), g.res - IVec<D>::Ones(), [&](const IVec<D>& c) {
        const Index i = g.index(c);
        const int p = air.labels[size_t(i)];
        if (p < 0) return;
        for (int a = 0; a < D; ++a)
            if (c[a] == 0 || c[a] == g.res[a] - 1) open[size_t(p)] = 1;
    });
    for (Index i = 0; i < n; ++i)
        if (air.labels[size_t(i)] >= 0 && !open[size_t(air.labels[size_t(i)])]) r.inside[i] = 1;
    // Regions: the inside's face-connected pieces.
    CellField<D> inside_first(g);
    for (Index i = 0; i < n; ++i) inside_first[i] = r.inside[i] ? -1 : 1;
    const Pieces pieces = inside_pieces(inside_first);
    r.region = CellField<D, int>(g, -1);
    r.n_regions = pieces.count;
    r.region_cells.assign(size_t(pieces.count), 0);
    for (Index i = 0; i < n; ++i)
        if (pieces.labels[size_t(i)] >= 0) {
            r.region[i] = pieces.labels[size_t(i)];
            ++r.region_cells[size_t(pieces.labels[size_t(i)])];
        }
    // Control faces and their velocities.
    for (int a = 0; a < D; ++a)
        for_each_in_box<D>(IVec<D>::Zero(), g.face_res(a) - IVec<D>::Ones(), [&](const IVec<D>& c) {
            if (c[a] == 0 || c[a] == g.res[a]) return;  // the domain's walls
            IVec<D> lo = c;
            lo[a] -= 1;
            const bool in_lo = r.inside(lo) != 0, in_hi = r.inside(c) != 0;
            if (in_lo == in_hi) return;
            ControlFace<D> f;
            f.axis = a;
            f.face = c;
            f.sign = in_lo ? 1 : -1;
            f.region = in_lo ? r.region(lo) : r.region(c);
            const auto hit = shape.closest(g.face_center(a, c));
            if (hit.face >= 0) {
                const auto w = barycentric(mesh, hit.face, hit.point);
                Vec<D> v = Vec<D>::Zero();
                for (int k = 0; k < D; ++k) v += w[size_t(k)] * vertex_velocity[size_t(mesh.faces[size_t(hit.face)][size_t(k)])];
                f.u = v[a];
            }
            r.faces.push_back(f);
        });
    return r;
}

template <int D> std::vector<Real> region_flux(const ControlRaster<D>& r, Real h, std::vector<Real>* magnitude) {
    const Real A = std::pow(h, D - 1);
    std::vector<Real> flux(size_t(r.n_regions), 0);
    if (magnitude) magnitude->assign(size_t(r.n_regions), 0);
    for (const ControlFace<D>& f : r.faces) {
        flux[size_t(f.region)] += f.sign * f.u * A;
        if (magnitude) (*magnitude)[size_t(f.region)] += std::abs(f.u) * A;
    }
    return flux;
}

template <int D>
void correct_flux(ControlRaster<D>& r, Real h, const std::vector<Real>& Q, const std::vector<char>& correct) {
    const Real A = std::pow(h, D - 1);
    const std::vector<Real> flux = region_flux(r, h);
    std::vector<Index> count(size_t(r.n_regions), 0);
    for (const ControlFace<D>& f : r.faces) ++count[size_t(f.region)];
    std::vector<Real> delta(size_t(r.n_regions), 0);
    for (int k = 0; k < r.n_regions; ++k)
        if (size_t(k) < correct.size() && correct[size_t(k)] && count[size_t(k)] > 0)
            delta[size_t(k)] = ((size_t(k) < Q.size() ? Q[size_t(k)] : 0) - flux[size_t(k)]) / (Real(count[size_t(k)]) * A);
    for (ControlFace<D>& f : r.faces) f.u += f.sign * delta[size_t(f.region)];
}

template ControlRaster<2> rasterize_control<2>(const MeshQuery<2>&, const std::vector<Vec<2>>&, const GridShape<2>&);
template ControlRaster<3> rasterize_control<3>(const MeshQuery<3>&, const std::vector<Vec<3>>&, const GridShape<3>&);
template std::vector<Real> region_flux<2>(const ControlRaster<2>&, Real, std::vector<Real>*);
template std::vector<Real> region_flux<3>(const ControlRaster<3>&, Real, std::vector<Real>*);
template void correct_flux<2>(ControlRaster<2>&, Real, const std::vector<Real>&, const std::vector<char>&);
template void correct_flux<3>(ControlRaster<3>&, Real, const std::vector<Real>&, const std::vector<char>&);

}  // namespace aq
