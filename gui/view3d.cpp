// The 3D view's data, taken from the solver (see view3d.h).
#include "view3d.h"

#include "interpolate.h"
#include "marching_cubes.h"

#include <algorithm>
#include <cmath>

namespace aq::gui {

namespace {
constexpr size_t k_max_particles = 40000;
}  // namespace

int slice_index(const IVec<3>& res, int axis, float position) {
    const int n = res[std::clamp(axis, 0, 2)];
    return std::clamp(int(std::floor(position * n)), 0, n - 1);
}

CellField<3> slice_source(const LiquidSolver<3>& solver, SliceField field) {
    const GridShape<3>& g = solver.grid();
    switch (field) {
    case SliceField::Pressure: return solver.pressure();
    case SliceField::Jump: return solver.interface_jump();
    case SliceField::TargetSdf:
        if (const CellField<3>* t = solver.control_target()) return *t;
        return CellField<3>();
    case SliceField::Speed: {
        CellField<3> speed(g, 0.0);
        const FaceField<3>& u = solver.velocity();
        for_each_cell(g, [&](const IVec<3>& c, Index i) { speed[i] = cell_velocity(u, c).norm(); });
        return speed;
    }
    case SliceField::None: break;
    }
    return CellField<3>();
}

View3D extract_view3d(const LiquidSolver<3>& solver, const SliceRequest& request,
                      std::shared_ptr<const SimplexMesh<3>> target) {
    const GridShape<3>& g = solver.grid();
    View3D v;
    v.res = g.res;
    v.h = g.h;
    v.domain = g.res.cast<Real>() * g.h;
    v.surface = sim3d::marching_cubes(solver.phi());
    // J where the surface crosses the grid: the field the projection reads at the crossings
    // (SPEC §2), sampled multilinearly at each vertex as the 2D view samples its segments.
    const CellField<3> jump = solver.interface_jump();
    v.surface_jump.resize(v.surface.vertices.size());
    for (size_t k = 0; k < v.surface.vertices.size(); ++k) v.surface_jump[k] = float(sample(jump, v.surface.vertices[k]));
    v.target = std::move(target);
    v.slice_request = request;
    v.slice_index = slice_index(g.res, request.axis, request.position);
    if (request.field != SliceField::None) {
        const CellField<3> f = slice_source(solver, request.field);
        if (!f.data.empty()) {
            v.slice = axis_slice(f, request.axis, v.slice_index);
            v.slice_phi = axis_slice(solver.phi(), request.axis, v.slice_index);
        }
    }
    if (request.particles) {
        // At most k_max_particles, evenly picked: a 64^3 run has hundreds of thousands, and the
        // window would spend its frames copying and drawing points it cannot tell apart.
        const auto& x = solver.particles().positions();
        const auto& sign = solver.particles().signs();
        const size_t every = std::max<size_t>(1, (x.size() + k_max_particles - 1) / k_max_particles);
        for (size_t i = 0; i < x.size(); i += every) {
            v.particles.push_back(x[i]);
            v.particle_signs.push_back(static_cast<signed char>(sign[i]));
        }
    }
    return v;
}

}  // namespace aq::gui
