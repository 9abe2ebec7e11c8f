// A control shape on the grid (src/mesh_control.h; SPEC §5 steps 1-3), in both dimensions: the
// inside and its closed pockets, the staircase faces' fluxes against analytic motions, the
// regions a thin neck seals off, and the flux correction to each region's volume change.
#include "mesh_control.h"
#include "mesh_helpers.h"
#include "pcg.h"
#include "poisson.h"
#include "test_helpers.h"

#include <Eigen/Geometry>


using namespace aq;

namespace {

// A ball's mesh: 128 sides in 2D, 1280 triangles in 3D.
template <int D> SimplexMesh<D> ball(const Vec<D>& c, Real r) { return test::sphere_mesh<D>(c, r, D == 2 ? 128 : 3); }

template <int D> SimplexMesh<D> joined(const SimplexMesh<D>& a, const SimplexMesh<D>& b) {
    SimplexMesh<D> m = a;
    const int base = int(a.vertices.size());
    m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
    for (auto f : b.faces) {
        for (int& v : f) v += base;
        m.faces.push_back(f);
    }
    return m;
}

}  // namespace

TEST_CASE_TEMPLATE("mesh control: a translating ball's staircase carries no net flux; a rotating one is corrected to 1e-9", V,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = V::value;
    const int n = D == 2 ? 64 : 32;
    const GridShape<D> g = test::unit_grid<D>(n);
    const Vec<D> c = test::off_center<D>();
    const SimplexMesh<D> mesh = ball<D>(c, 0.27);
    const MeshQuery<D> q(mesh);
    // Translation: every vertex moves with the same velocity.
    Vec<D> vel;
    for (int a = 0; a < D; ++a) vel[a] = 0.3 - 0.2 * a;
    const ControlRaster<D> t = rasterize_control(q, std::vector<Vec<D>>(mesh.vertices.size(), vel), g);
    REQUIRE(t.n_regions == 1);
    std::vector<Real> scale;
    const std::vector<Real> ft = region_flux(t, g.h, &scale);
    MESSAGE("D = " << D << ": " << t.faces.size() << " control faces; translation's net flux " << ft[0] << " of "
                   << scale[0]);
    CHECK(std::abs(ft[0]) <= 1e-12 * scale[0]);
    // Inside cells: the ball's volume within the staircase's error.
    Index inside = 0;
    for (char x : t.inside.data) inside += x;
    const Real volume = inside * std::pow(g.h, D), exact = D == 2 ? M_PI * 0.27 * 0.27 : 4.0 / 3 * M_PI * std::pow(0.27, 3);
    CHECK(std::abs(volume / exact - 1) < (D == 2 ? 0.02 : 0.05));
    // Rotation about c: divergence free, but the staircase's sum is not zero; the correction makes it.
    std::vector<Vec<D>> spin(mesh.vertices.size());
    for (size_t i = 0; i < spin.size(); ++i) {
        const Vec<D> d = mesh.vertices[i] - c;
        Vec<D> w = Vec<D>::Zero();
        w[0] = -d[1];
        w[1] = d[0];
        spin[i] = 2.0 * w;
    }
    ControlRaster<D> rot = rasterize_control(q, spin, g);
    std::vector<Real> rscale;
    const Real before = region_flux(rot, g.h, &rscale)[0];
    correct_flux(rot, g.h, {0.0}, {1});
    const Real after = region_flux(rot, g.h)[0];
    MESSAGE("D = " << D << ": rotation's net flux " << before << " before, " << after << " after the correction, of " << rscale[0]);
    CHECK(std::abs(after) <= 1e-9 * rscale[0]);
}

TEST_CASE_TEMPLATE("mesh control: an expanding ball's corrected flux is its dV/dt; a closed air pocket is filled", V,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = V::value;
    const GridShape<D> g = test::unit_grid<D>(D == 2 ? 64 : 32);
    const Vec<D> c = test::off_center<D>();
    const Real R = 0.25, Rdot = 0.1;
    // The outer sphere and an inner one of opposite orientation: a hollow shell whose hollow is
    // an air pocket no path joins to the domain's edge, so it counts as inside.
    SimplexMesh<D> inner = ball<D>(c, 0.1);
    for (auto& f : inner.faces) std::swap(f[0], f[1]);
    const SimplexMesh<D> outer = ball<D>(c, R), shell = joined(outer, inner);
    std::vector<Vec<D>> grow(shell.vertices.size(), Vec<D>::Zero());
    for (size_t i = 0; i < outer.vertices.size(); ++i) grow[i] = Rdot / R * (outer.vertices[i] - c);
    ControlRaster<D> r = rasterize_control(MeshQuery<D>(shell), grow, g);
    REQUIRE(r.n_regions == 1);
    CHECK(r.inside(IVec<D>((c / g.h).template cast<int>())) == 1);  // the pocket is filled
    const Real Q = D == 2 ? 2 * M_PI * R * Rdot : 4 * M_PI * R * R * Rdot;
    std::vector<Real> scale;
    const Real before = region_flux(r, g.h, &scale)[0];
    correct_flux(r, g.h, {Q}, {1});
    const Real after = region_flux(r, g.h)[0];
    MESSAGE("D = " << D << ": expanding ball: dV/dt " << Q << ", the staircase's flux " << before << ", corrected " << after);
    CHECK(std::abs(before / Q - 1) < 0.1);  // the staircase already carries about the right flux
    CHECK(std::abs(after - Q) <= 1e-9 * scale[0]);
}

TEST_CASE_TEMPLATE("mesh control: two balls are two sealed regions, each corrected to its own volume change", V,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = V::value;
    const GridShape<D> g = test::unit_grid<D>(D == 2 ? 64 : 32);
    // Two balls about two cells apart at 32 cells across: the control faces seal two regions.
    Vec<D> a = test::off_center<D>(0.28, 0.5, 0.5), b = test::off_center<D>(0.72, 0.5, 0.5);
    const SimplexMesh<D> two = joined(ball<D>(a, 0.19), ball<D>(b, 0.19));
    std::vector<Vec<D>> vel(two.vertices.size(), Vec<D>::Zero());
    const size_t half = two.vertices.size() / 2;
    for (size_t i = 0; i < two.vertices.size(); ++i) vel[i][1] = i < half ? 0.5 : -0.5;  // opposite motions
    for (size_t i = 0; i < half; ++i) vel[i] += 0.2 * (two.vertices[i] - a);  // the first also grows
    ControlRaster<D> r = rasterize_control(MeshQuery<D>(two), vel, g);
    REQUIRE(r.n_regions == 2);
    const int ka = r.region(IVec<D>((a / g.h).template cast<int>())), kb = r.region(IVec<D>((b / g.h).template cast<int>()));
    REQUIRE(ka >= 0);
    REQUIRE(kb >= 0);
    CHECK(ka != kb);
    const Real Q0 = 0.2 * D * (D == 2 ? M_PI * 0.19 * 0.19 : 4.0 / 3 * M_PI * std::pow(0.19, 3));  // div(0.2 x) = 0.2 D
    std::vector<Real> Q(2, 0.0);
    Q[size_t(ka)] = Q0;
    std::vector<Real> scale;
    region_flux(r, g.h, &scale);
    correct_flux(r, g.h, Q, {1, 1});
    const std::vector<Real> after = region_flux(r, g.h);
    MESSAGE("D = " << D << ": two regions' corrected fluxes " << after[size_t(ka)] << " (Q " << Q0 << ") and " << after[size_t(kb)]);
    CHECK(std::abs(after[size_t(ka)] - Q0) <= 1e-9 * scale[size_t(ka)]);
    CHECK(std::abs(after[size_t(kb)]) <= 1e-9 * scale[size_t(kb)]);
}

TEST_CASE_TEMPLATE("mesh control: as Neumann faces in the projection, a translating ball's inside moves with it (multigrid and MIC(0))", V,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = V::value;
    const int n = D == 2 ? 48 : 24;
    const GridShape<D> g = test::unit_grid<D>(n);
    const Vec<D> c = test::off_center<D>();
    const SimplexMesh<D> mesh = ball<D>(c, 0.25);
    Vec<D> vel;
    for (int a = 0; a < D; ++a) vel[a] = 0.4 - 0.3 * a;
    const ControlRaster<D> r = rasterize_control(MeshQuery<D>(mesh), std::vector<Vec<D>>(mesh.vertices.size(), vel), g);
    // The box full of liquid at rest; the control faces carry the shape's velocity.
    const CellField<D> phi(g, -1.0);
    FaceField<D> u(g);
    std::array<std::vector<char>, D> closed;
    for (int a = 0; a < D; ++a) closed[size_t(a)].assign(u.u[a].size(), 0);
    for (const ControlFace<D>& f : r.faces) {
        const Index i = g.face_index(f.axis, f.face);
        closed[size_t(f.axis)][size_t(i)] = 1;
        u.u[f.axis][size_t(i)] = f.u;
    }
    for (const PressureSolver kind : {PressureSolver::Multigrid, PressureSolver::Mic0}) {
        CAPTURE(int(kind));
        PoissonSystem<D> A;
        A.set_closed_faces(&closed);
        const Real dt = 0.01;
        A.assemble_free_surface(phi, nullptr, u, dt, 1000, {}, 1e-3);
        std::vector<Real> p(size_t(g.n_cells()), 0);
        PcgSolver<D> pcg(kind);
        const SolveResult res = pcg.solve(A, p, 1e-12, 2000);
        CHECK(res.converged);
        FaceField<D> v = u;
        A.update_velocity(p, dt, v);
        // Inside the shape (faces between two inside cells) the liquid moves as the shape does.
        Real worst = 0;
        for (int a = 0; a < D; ++a)
            for_each_face(g, a, [&](const IVec<D>& f, Index i) {
                if (f[a] == 0 || f[a] == g.res[a]) return;
                IVec<D> lo = f;
                lo[a] -= 1;
                if (r.inside(lo) && r.inside(f)) worst = std::max(worst, std::abs(v.u[a][size_t(i)] - vel[a]));
            });
        const Real div = A.max_divergence(v);
        const std::string name = kind == PressureSolver::Mic0 ? "MIC(0)" : "multigrid";
        MESSAGE("D = " << D << " " << name << ": " << res.iters
                       << " iterations; inside, |u - v_shape| at most " << worst << " m/s; max |div u| " << div << " 1/s");
        CHECK(worst <= 1e-8 * vel.norm());
        CHECK(div <= 1e-8 * vel.norm() / g.h);
        // The control faces kept their velocity.
        int changed = 0;
        for (const ControlFace<D>& f : r.faces) changed += v.u[f.axis][size_t(g.face_index(f.axis, f.face))] != f.u;
        CHECK(changed == 0);
    }
}
