// Closest points, winding numbers and signed distances of meshes (src/mesh_query.h, mesh_sdf.h),
// against a sphere's analytic answers and the reference meshes' volumes (meshes/README.md).
#include "mesh_helpers.h"
#include "mesh_io.h"
#include "mesh_query.h"
#include "mesh_sdf.h"
#include "overlap.h"
#include "test_helpers.h"

#include <Eigen/Geometry>

#include <random>

using namespace aq;

namespace {

using test::sphere_mesh;

// How far the flat faces lie inside the sphere at most: r minus the nearest face plane's distance.
template <int D> Real chord_error(const SimplexMesh<D>& m, const Vec<D>& c, Real r) {
    Real e = 0;
    for (Index f = 0; f < m.n_faces(); ++f) e = std::max(e, r - (m.face_centroid(f) - c).dot(m.face_normal(f)));
    return e;
}

std::string mesh_path(const char* name) { return std::string(AQ_SOURCE_DIR) + "/meshes/" + name; }

// A grid of about n cells along the mesh's longest side, with 3 cells of margin around its box.
GridShape<3> grid_around(const MeshQuery<3>& q, int n) {
    const Vec<3> lo = q.box_min(), hi = q.box_max();
    const Real h = (hi - lo).maxCoeff() / n;
    const IVec<3> res = (((hi - lo) / h).array().ceil() + 6).cast<int>();
    return GridShape<3>(res, h, lo - Vec<3>::Constant(3 * h));
}

Real inside_volume(const CellField<3>& phi) { return liquid_volume(phi); }

}  // namespace

TEST_CASE_TEMPLATE("mesh_query: a sphere mesh's signed distance is the sphere's within half a cell plus the chord error",
                   V, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = V::value;
    const Vec<D> c = test::off_center<D>();
    const Real r = 0.3;
    const SimplexMesh<D> m = sphere_mesh<D>(c, r, D == 2 ? 96 : 4);
    const MeshQuery<D> q(m);
    const GridShape<D> g = test::unit_grid<D>(D == 2 ? 128 : 48);
    const CellField<D> phi = mesh_sdf(q, g);
    const Real chord = chord_error(m, c, r);
    Real worst_band = 0, worst_far = 0;
    test::for_each_point_serial<D>(g.res, [&](const IVec<D>& cell, Index i) {
        const Real exact = (g.cell_center(cell) - c).norm() - r;
        const Real err = std::abs(phi[i] - exact);
        if (std::abs(exact) < 3 * g.h) worst_band = std::max(worst_band, err);
        else worst_far = std::max(worst_far, err);
    });
    MESSAGE("D = " << D << ": worst error in the band " << worst_band / g.h << " h (chord " << chord / g.h
                   << " h), beyond it " << worst_far / g.h << " h");
    // The band is the distance to the flat faces, not to the sphere: off by about the chord.
    CHECK(worst_band <= 0.5 * g.h + chord);
    CHECK(worst_band <= 2 * chord);
    // Beyond it, fast sweeping's first-order error (a fraction of a cell out to the grid's edge).
    CHECK(worst_far <= 1.0 * g.h);
}

TEST_CASE_TEMPLATE("mesh_query: the winding number of a closed mesh is 1 inside and 0 outside to 1e-6", V,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = V::value;
    const Vec<D> c = test::off_center<D>();
    const Real r = 0.3;
    const MeshQuery<D> q(sphere_mesh<D>(c, r, D == 2 ? 96 : 3));
    std::mt19937 rng(7);
    std::uniform_real_distribution<Real> u(-1, 1);
    Real worst_in = 0, worst_out = 0;
    int n_in = 0, n_out = 0;
    for (int k = 0; k < 2000; ++k) {
        Vec<D> x;
        for (int a = 0; a < D; ++a) x[a] = c[a] + 0.7 * u(rng);
        const Real d = (x - c).norm();
        if (d < 0.9 * r) { worst_in = std::max(worst_in, std::abs(q.winding_number_exact(x) - 1)); ++n_in; }
        if (d > 1.1 * r) { worst_out = std::max(worst_out, std::abs(q.winding_number_exact(x))); ++n_out; }
    }
    MESSAGE("D = " << D << ": " << n_in << " inside, worst |w - 1| " << worst_in << "; " << n_out << " outside, worst |w| "
                   << worst_out);
    CHECK(n_in > 20);
    CHECK(worst_in < 1e-6);
    CHECK(worst_out < 1e-6);
}

TEST_CASE("mesh_query: the hierarchical winding number agrees with the exact sum to 1e-3 on 10^4 points (Spot, the open bunny, a polygon)") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<Real> u(0, 1);
    for (const char* name : {"spot.obj", "bunny_open.obj"}) {
        const MeshQuery<3> q(sim3d::load_mesh(mesh_path(name)));
        const Vec<3> lo = q.box_min(), hi = q.box_max(), span = hi - lo;
        Real worst = 0;
        for (int k = 0; k < 10000; ++k) {
            Vec<3> x;
            for (int a = 0; a < 3; ++a) x[a] = lo[a] - 0.25 * span[a] + 1.5 * span[a] * u(rng);
            worst = std::max(worst, std::abs(q.winding_number(x) - q.winding_number_exact(x)));
        }
        MESSAGE(std::string(name) << ": worst |fast - exact| " << worst);
        CHECK(worst < 1e-3);
    }
    const MeshQuery<2> q(sphere_mesh<2>(test::off_center<2>(), 0.3, 2000));
    Real worst = 0;
    for (int k = 0; k < 10000; ++k) {
        const Vec<2> x(u(rng), u(rng));
        worst = std::max(worst, std::abs(q.winding_number(x) - q.winding_number_exact(x)));
    }
    MESSAGE("2000-gon: worst |fast - exact| " << worst);
    CHECK(worst < 1e-3);
}

TEST_CASE("mesh_query: closest points agree with a search over every face") {
    const SimplexMesh<3> m = sim3d::load_mesh(mesh_path("spot.obj"));
    const MeshQuery<3> q(m);
    // Each face alone, as a query of one face: the brute force.
    std::vector<MeshQuery<3>> single;
    for (const auto& face : m.faces) {
        SimplexMesh<3> s;
        for (int v : face) s.vertices.push_back(m.vertices[size_t(v)]);
        s.faces.push_back({0, 1, 2});
        single.emplace_back(s);
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<Real> u(-1, 1);
    Real worst = 0, worst_point = 0;
    for (int k = 0; k < 100; ++k) {
        const Vec<3> x(u(rng), u(rng), u(rng));
        Real best = std::numeric_limits<Real>::infinity();
        for (const auto& one : single) best = std::min(best, one.closest(x).distance);
        const auto hit = q.closest(x);
        worst = std::max(worst, std::abs(hit.distance - best));
        worst_point = std::max(worst_point, std::abs((hit.point - x).norm() - hit.distance));
    }
    CHECK(worst < 1e-12);
    CHECK(worst_point < 1e-12);
}

TEST_CASE("mesh_sdf: Spot's inside volume at 96^3 is its mesh volume and the open bunny's 7.50e-4 (holes closed), within 0.5 %") {
    const SimplexMesh<3> spot = sim3d::load_mesh(mesh_path("spot.obj"));
    const MeshQuery<3> qs(spot);
    const Real v_spot = inside_volume(mesh_sdf(qs, grid_around(qs, 96)));
    const Real exact = spot.signed_volume();
    MESSAGE("Spot: inside " << v_spot << ", mesh " << exact << " (" << 100 * (v_spot / exact - 1) << " %)");
    CHECK(exact == doctest::Approx(0.718).epsilon(0.01));
    CHECK(std::abs(v_spot / exact - 1) < 0.005);  // measured -0.10 %

    const SimplexMesh<3> bunny = sim3d::load_mesh(mesh_path("bunny_open.obj"));
    CHECK(check(bunny).boundary_edges == 42);
    const MeshQuery<3> qb(bunny);
    const Real v_bunny = inside_volume(mesh_sdf(qb, grid_around(qb, 96)));
    MESSAGE("open bunny: inside " << v_bunny << " (" << 100 * (v_bunny / 7.50e-4 - 1) << " % from 7.50e-4)");
    CHECK(std::abs(v_bunny / 7.50e-4 - 1) < 0.005);  // measured -0.15 %
}
