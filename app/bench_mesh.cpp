// The bench's mesh distance case (see bench_mesh.h).
#include "bench_mesh.h"

#include "mesh_io.h"
#include "mesh_query.h"
#include "mesh_sdf.h"
#include "morph.h"
#include "morph_command.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

namespace aq::app {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

bool run_morph_case(const std::string& mesh_file, nlohmann::json& out) {
    const SimplexMesh<3> base = subdivided(sim3d::load_mesh(mesh_file));
    Deformation d;
    d.twist_deg = 120;
    d.stretch = 1.5;
    const std::vector<SimplexMesh<3>> keys = {base, deformed(base, d)};
    MorphOptions<3> o;
    o.inbetweens = 30;
    const auto t0 = Clock::now();
    const MorphResult<3> r = morph_volume(keys, o);
    const double ms_all = ms_since(t0);
    const auto t1 = Clock::now();
    const std::vector<SimplexMesh<3>> lin = morph_linear(keys, 30);
    const double ms_linear = ms_since(t1);
    double linear_error = 0;
    for (size_t f = 0; f < lin.size(); ++f)
        linear_error = std::max(linear_error, std::abs(lin[f].signed_volume() / r.goal_volume[f] - 1));
    double ms_round = 0;
    for (double m : r.ms_rounds) ms_round += m;
    ms_round /= std::max<size_t>(1, r.ms_rounds.size());
    out["model"] = "morph";
    out["ms_per_step"] = nullptr;  // not a step case
    out["vertices"] = base.n_vertices();
    out["unknowns"] = base.n_vertices() * 3 * 30;
    out["rounds"] = r.rounds;
    out["ms_per_round"] = ms_round;
    out["ms_rounds"] = r.ms_rounds;
    out["ms_total"] = ms_all;
    out["worst_error_pct"] = 100 * r.worst_error;
    out["baselines"] = {{"linear_interpolation", {{"ms", ms_linear}, {"worst_error_pct", 100 * linear_error}}}};
    std::fprintf(stderr, "  %lld vertices x 3 x 30 frames = %lld unknowns: %d rounds, %.0f ms a round (%.0f ms in all, set-up "
                         "included); volume error %.2g %% (linear interpolation: %.3g %%)\n",
                 (long long)base.n_vertices(), (long long)base.n_vertices() * 90, r.rounds, ms_round, ms_all,
                 100 * r.worst_error, 100 * linear_error);
    return r.worst_error < 1e-3;
}

bool run_mesh_sdf_case(const std::string& mesh_file, int res, nlohmann::json& out) {
    const auto t0 = Clock::now();
    const SimplexMesh<3> mesh = sim3d::load_mesh(mesh_file);
    const double ms_load = ms_since(t0);
    const auto t1 = Clock::now();
    const MeshQuery<3> query(mesh);
    const double ms_tree = ms_since(t1);
    const Vec<3> lo = query.box_min(), hi = query.box_max();
    const Real h = (hi - lo).maxCoeff() / res;
    const IVec<3> cells = (((hi - lo) / h).array().ceil().cast<int>() + 6).max(1);
    const GridShape<3> grid(cells, h, lo - Vec<3>::Constant(3 * h));
    const auto t2 = Clock::now();
    const CellField<3> phi = mesh_sdf(query, grid);
    const double ms_sdf = ms_since(t2);
    Index band = 0;
    for (Real v : phi.data) band += std::abs(v) < 3 * h;

    // Per point: the hierarchy against the sums over every face.
    std::mt19937 rng(5);
    std::uniform_real_distribution<Real> u(0, 1);
    std::vector<Vec<3>> points(2000);
    for (auto& x : points)
        for (int a = 0; a < 3; ++a) x[a] = lo[a] - 0.1 * (hi[a] - lo[a]) + 1.2 * (hi[a] - lo[a]) * u(rng);
    std::vector<MeshQuery<3>> faces;  // each face alone: the brute-force closest point
    faces.reserve(mesh.faces.size());
    for (const auto& f : mesh.faces) {
        SimplexMesh<3> one;
        for (int v : f) one.vertices.push_back(mesh.vertices[size_t(v)]);
        one.faces.push_back({0, 1, 2});
        faces.emplace_back(one);
    }
    Real sink = 0, worst_closest = 0, worst_winding = 0;
    auto t = Clock::now();
    std::vector<Real> fast_d, fast_w;
    for (const auto& x : points) fast_d.push_back(query.closest(x).distance);
    const double us_closest = 1000 * ms_since(t) / points.size();
    t = Clock::now();
    for (size_t k = 0; k < points.size(); ++k) {
        Real best = std::numeric_limits<Real>::infinity();
        for (const auto& one : faces) best = std::min(best, one.closest(points[k]).distance);
        worst_closest = std::max(worst_closest, std::abs(best - fast_d[k]));
    }
    const double us_closest_brute = 1000 * ms_since(t) / points.size();
    t = Clock::now();
    for (const auto& x : points) fast_w.push_back(query.winding_number(x));
    const double us_winding = 1000 * ms_since(t) / points.size();
    t = Clock::now();
    for (size_t k = 0; k < points.size(); ++k) {
        const Real w = query.winding_number_exact(points[k]);
        worst_winding = std::max(worst_winding, std::abs(w - fast_w[k]));
        sink += w;
    }
    const double us_winding_exact = 1000 * ms_since(t) / points.size();

    out["model"] = "mesh_sdf";
    out["faces"] = mesh.faces.size();
    out["cells"] = grid.n_cells();
    out["band_cells"] = band;
    out["ms_load"] = ms_load;
    out["ms_tree"] = ms_tree;
    out["ms_sdf"] = ms_sdf;
    out["ms_per_step"] = nullptr;  // not a step case
    out["closest_us"] = us_closest;
    out["winding_us"] = us_winding;
    out["baselines"] = {{"closest_every_face_us", us_closest_brute}, {"winding_exact_sum_us", us_winding_exact}};
    out["worst_closest_difference"] = worst_closest;
    out["worst_winding_difference"] = worst_winding;
    std::fprintf(stderr,
                 "  %zu faces, %lld cells (%lld in the band): mesh_sdf %.0f ms (load %.0f, tree %.0f); per point closest %.2f us "
                 "(every face %.0f us), winding %.2f us (exact sum %.0f us)%s\n",
                 mesh.faces.size(), (long long)grid.n_cells(), (long long)band, ms_sdf, ms_load, ms_tree, us_closest,
                 us_closest_brute, us_winding, us_winding_exact, sink == 1e300 ? " " : "");
    return worst_closest < 1e-12 && worst_winding < 1e-3;
}

}  // namespace aq::app
