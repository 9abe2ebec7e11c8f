// The volume-preserving morph (src/morph.h, SPEC §6): volume on every in-between frame against
// linear interpolation, the exact answers (translation, pins, velocities) in both dimensions, and
// the keyframes it refuses.
#include "cli_helpers.h"
#include "mesh_io.h"
#include "morph.h"
#include "morph_command.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <sstream>

using namespace aq;
using namespace aq::test::cli;

namespace {

std::string mesh_path(const char* name) { return std::string(AQ_SOURCE_DIR) + "/meshes/" + name; }

// A star-like polygon (closed, counter-clockwise) of n vertices about c.
SimplexMesh<2> star(int n = 60, Vec<2> c = Vec<2>(0.5, 0.5)) {
    SimplexMesh<2> m;
    for (int k = 0; k < n; ++k) {
        const Real t = 2 * M_PI * k / n, r = 0.25 * (1 + 0.3 * std::cos(5 * t));
        m.vertices.push_back(c + r * Vec<2>(std::cos(t), std::sin(t)));
        m.faces.push_back({k, (k + 1) % n});
    }
    return m;
}

template <int D> Real worst_linear_error(const std::vector<SimplexMesh<D>>& keys, int T, const std::vector<double>& goal) {
    const auto lin = morph_linear(keys, T);
    Real worst = 0;
    for (size_t f = 0; f < lin.size(); ++f) worst = std::max(worst, std::abs(lin[f].signed_volume() - goal[f]) / goal[f]);
    return worst;
}

template <int D> Real bbox_diagonal(const SimplexMesh<D>& m) {
    Vec<D> lo = m.vertices.front(), hi = lo;
    for (const auto& x : m.vertices) {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
    }
    return (hi - lo).norm();
}

template <int D> SimplexMesh<D> test_shape() {
    if constexpr (D == 2) return star();
    else return sim3d::load_mesh(mesh_path("spot.obj"));
}

}  // namespace

TEST_CASE("morph: Spot twisted 120 degrees and stretched 1.5x keeps its volume within 0.1 % on every frame (T = 30)") {
    const SimplexMesh<3> spot = sim3d::load_mesh(mesh_path("spot.obj"));
    app::Deformation d;
    d.twist_deg = 120;
    d.stretch = 1.5;
    const std::vector<SimplexMesh<3>> keys = {spot, app::deformed(spot, d)};
    CHECK(keys[1].signed_volume() == doctest::Approx(spot.signed_volume()).epsilon(1e-3));  // the deformation keeps it
    MorphOptions<3> o;
    o.inbetweens = 30;
    const MorphResult<3> r = morph_volume(keys, o);
    const Real linear = worst_linear_error(keys, 30, r.goal_volume);
    MESSAGE("twist 120 + stretch 1.5: worst volume error " << 100 * r.worst_error << " % after " << r.rounds
                                                           << " rounds; linear interpolation " << 100 * linear << " %");
    CHECK(r.frames.size() == 32u);
    CHECK(r.worst_error <= 1e-4);  // the solver's tolerance; the issue asks 0.1 %
    CHECK(r.rounds <= 3);
    CHECK(linear > 10 * r.worst_error);  // the reason for the morph
    CHECK(r.frames.front().vertices == keys[0].vertices);
    CHECK(r.frames.back().vertices == keys[1].vertices);
}

TEST_CASE("morph: Spot twisted 180 degrees as two gaps of 90 solved as one problem, within 0.1 %") {
    const SimplexMesh<3> spot = sim3d::load_mesh(mesh_path("spot.obj"));
    app::Deformation d90, d180;
    d90.twist_deg = 90;
    d180.twist_deg = 180;
    const std::vector<SimplexMesh<3>> keys = {spot, app::deformed(spot, d90), app::deformed(spot, d180)};
    MorphOptions<3> o;
    o.inbetweens = 15;
    const MorphResult<3> r = morph_volume(keys, o);
    const Real linear = worst_linear_error(keys, 15, r.goal_volume);
    MESSAGE("twist 180 in two gaps: worst volume error " << 100 * r.worst_error << " % after " << r.rounds
                                                         << " rounds; linear interpolation " << 100 * linear << " %");
    CHECK(r.frames.size() == 33u);
    CHECK(r.worst_error <= 1e-4);
    CHECK(linear > 10 * r.worst_error);
    CHECK(r.frames[16].vertices == keys[1].vertices);  // the middle keyframe is a frame
}

TEST_CASE("morph: a 2D shape rotated 90 degrees and stretched keeps its area within 0.1 %") {
    const SimplexMesh<2> s = star();
    app::Deformation d;
    d.twist_deg = 90;  // in 2D: a rotation of the whole shape
    d.stretch = 1.6;
    const std::vector<SimplexMesh<2>> keys = {s, app::deformed(s, d)};
    CHECK(keys[1].signed_volume() == doctest::Approx(s.signed_volume()).epsilon(1e-9));
    MorphOptions<2> o;
    o.inbetweens = 30;
    const MorphResult<2> r = morph_volume(keys, o);
    const Real linear = worst_linear_error(keys, 30, r.goal_volume);
    MESSAGE("2D rotate 90 + stretch 1.6: worst area error " << 100 * r.worst_error << " % after " << r.rounds
                                                            << " rounds; linear interpolation " << 100 * linear << " %");
    CHECK(r.worst_error <= 1e-4);
    CHECK(r.rounds <= 3);
    CHECK(linear > 0.1);  // linear interpolation loses over 10 % of the area turning 90 degrees
}

TEST_CASE_TEMPLATE("morph: a translation is linear interpolation; a pinned vertex stays put; a prescribed velocity is met", V,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = V::value;
    const SimplexMesh<D> a = test_shape<D>();
    SimplexMesh<D> b = a;
    Vec<D> shift;
    for (int k = 0; k < D; ++k) shift[k] = 0.3 + 0.1 * k;
    for (auto& x : b.vertices) x += shift;
    const std::vector<SimplexMesh<D>> keys = {a, b};
    MorphOptions<D> o;
    o.inbetweens = 12;
    const MorphResult<D> r = morph_volume(keys, o);
    const auto lin = morph_linear(keys, 12);
    Real worst = 0;
    for (size_t f = 0; f < lin.size(); ++f)
        for (size_t i = 0; i < lin[f].vertices.size(); ++i) worst = std::max(worst, (r.frames[f].vertices[i] - lin[f].vertices[i]).norm());
    MESSAGE("D = " << D << ": translation, worst distance from linear interpolation " << worst / bbox_diagonal(a) << " of the diagonal");
    CHECK(worst <= 1e-10 * bbox_diagonal(a));

    // A rotation with vertex 0 pinned (it is on the keyframes' common centre line only in
    // position: both keyframes put it at the same place, so it must stay there).
    app::Deformation d;
    d.twist_deg = 60;
    SimplexMesh<D> c = app::deformed(a, d);
    const Vec<D> fixed = a.vertices[0];
    c.vertices[0] = fixed;
    MorphOptions<D> p;
    p.inbetweens = 10;
    p.pins = {0};
    // And vertex 3 moves by a given displacement from frame 4 to 5.
    MorphVelocity<D> v;
    v.frame = 4;
    v.vertex = 3;
    for (int k = 0; k < D; ++k) v.v[k] = 0.01 * (k + 1);
    p.velocities = {v};
    const MorphResult<D> q = morph_volume(std::vector<SimplexMesh<D>>{a, c}, p);
    Real moved = 0;
    for (const auto& f : q.frames) moved = std::max(moved, (f.vertices[0] - fixed).norm());
    const Vec<D> got = q.frames[5].vertices[3] - q.frames[4].vertices[3];
    MESSAGE("D = " << D << ": pinned vertex moved " << moved << ", velocity off by " << (got - v.v).norm()
                   << ", volume error " << 100 * q.worst_error << " %");
    CHECK(moved <= 1e-12);
    CHECK((got - v.v).norm() <= 1e-10);
    CHECK(q.worst_error <= 1e-4);
}

TEST_CASE("morph: keyframes that cannot be morphed exit 2 with one line giving both counts or the fault") {
    const test::TempDir tmp("morph_bad");
    const std::string square = "v 0 0\nv 1 0\nv 1 1\nv 0 1\nl 1 2 3 4 1\n";
    write_text(tmp / "a.obj", square);
    write_text(tmp / "five.obj", "v 0 0\nv 1 0\nv 1 1\nv 0.5 1.5\nv 0 1\nl 1 2 3 4 5 1\n");
    write_text(tmp / "other.obj", "v 0 0\nv 1 0\nv 1 1\nv 0 1\nl 1 3 2 4 1\n");  // same counts, other order
    write_text(tmp / "open.obj", "v 0 0\nv 1 0\nv 1 1\nv 0 1\nl 1 2 3 4\nl 4 1\n");
    write_text(tmp / "open2.obj", "v 0 0\nv 1 0\nv 1 1\nv 0 1\nl 1 2\nl 2 3\nl 3 4\nl 4 2\n");
    write_text(tmp / "flat.obj", "v 0 0\nv 1 0\nv 2 0\nv 3 0\nl 1 2 3 4 1\n");
    const struct {
        const char* b;
        const char* says;
    } cases[] = {{"five.obj", "5 vertices"}, {"other.obj", "connectivity"}, {"open2.obj", "open"}, {"flat.obj", "zero area"}};
    for (const auto& c : cases) {
        CAPTURE(c.b);
        const Result r = run_exe(tmp, "morph " + quote(tmp / "a.obj") + " " + quote(tmp / c.b) + " --inbetweens 4 --out " + quote(tmp / "o"));
        CHECK(r.code == 2);
        CHECK(n_lines(r.err) == 1);
        CHECK(contains(r.err, c.says));
        INFO(r.err);
    }
    const Result counts = run_exe(tmp, "morph " + quote(tmp / "a.obj") + " " + quote(tmp / "five.obj") + " --inbetweens 4");
    CHECK(contains(counts.err, "4 vertices"));  // both counts
    // A good pair: frames and volume.csv with both methods' columns.
    write_text(tmp / "b.obj", "v 1 0\nv 2 0\nv 2 1\nv 1 1\nl 1 2 3 4 1\n");
    const Result ok = run_exe(tmp, "morph " + quote(tmp / "a.obj") + " " + quote(tmp / "b.obj") + " --inbetweens 4 --out " + quote(tmp / "good"));
    CHECK(ok.code == 0);
    CHECK(std::filesystem::is_regular_file(tmp / "good/0005.obj"));
    CHECK(contains(read_text(tmp / "good/volume.csv"), "frame,volume,goal,error_pct,linear_volume,linear_error_pct"));
    CHECK(n_lines(read_text(tmp / "good/volume.csv")) == 7);
}

TEST_CASE("morph: aquaform keyframes makes deformed copies with the same connectivity that morph back within 0.01 %") {
    const test::TempDir tmp("keyframes");
    const std::string flower = std::string(AQ_SOURCE_DIR) + "/meshes/flower_2d.obj";
    REQUIRE(run_exe(tmp, "keyframes " + quote(flower) + " --out " + quote(tmp / "kf") + " --twist 90 --squash 1.5").code == 0);
    const SimplexMesh<2> a = sim3d::load_polylines(tmp / "kf/key0.obj"), b = sim3d::load_polylines(tmp / "kf/key1.obj");
    CHECK(a.faces == b.faces);
    CHECK(b.signed_volume() == doctest::Approx(a.signed_volume()).epsilon(1e-6));  // stretch and rotation keep the area
    const Result m = run_exe(tmp, "morph " + quote(tmp / "kf/key0.obj") + " " + quote(tmp / "kf/key1.obj") + " --inbetweens 20 --out " +
                                      quote(tmp / "m"));
    REQUIRE(m.code == 0);
    CHECK(contains(m.out, "3 rounds"));
    CHECK(std::filesystem::file_size(tmp / "m/strip.png") > 5000);
    CHECK(std::filesystem::file_size(tmp / "m/volume.png") > 5000);
    // Every frame's error from volume.csv (column 4), within the solver's tolerance.
    std::istringstream csv(read_text(tmp / "m/volume.csv"));
    std::string line;
    std::getline(csv, line);
    double worst = 0;
    int rows = 0;
    while (std::getline(csv, line)) {
        std::istringstream row(line);
        std::string cell;
        for (int k = 0; k < 4; ++k) std::getline(row, cell, ',');
        worst = std::max(worst, std::abs(std::stod(cell)));
        ++rows;
    }
    CHECK(rows == 22);
    CHECK(worst <= 0.01);  // %
    const Result missing = run_exe(tmp, "keyframes " + quote(tmp / "none.obj") + " --out " + quote(tmp / "x"));
    CHECK(missing.code == 2);
    CHECK(contains(missing.err, "none.obj"));
}

TEST_CASE("morph: two pictures become matched 2D keyframes (a disk and a square) that morph with their areas") {
    const test::TempDir tmp("kf_images");
    cv::Mat disk(256, 256, CV_8UC1, cv::Scalar(0)), square(256, 256, CV_8UC1, cv::Scalar(0));
    cv::circle(disk, cv::Point(128, 128), 60, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
    cv::rectangle(square, cv::Point(60, 80), cv::Point(199, 179), cv::Scalar(255), cv::FILLED);
    cv::imwrite(tmp / "disk.png", disk);
    cv::imwrite(tmp / "square.png", square);
    const Result r = run_exe(tmp, "keyframes --from-images " + quote(tmp / "disk.png") + " " + quote(tmp / "square.png") +
                                      " --vertices 160 --out " + quote(tmp / "kf"));
    REQUIRE(r.code == 0);
    const SimplexMesh<2> a = sim3d::load_polylines(tmp / "kf/key0.obj"), b = sim3d::load_polylines(tmp / "kf/key1.obj");
    CHECK(a.n_vertices() == 160);
    CHECK(b.n_vertices() == 160);
    CHECK(a.faces == b.faces);
    const Real px = 1.0 / 256;
    MESSAGE("disk area " << a.signed_volume() << " (the drawn disk's " << M_PI * 60 * 60 * px * px << "), square "
                         << b.signed_volume() << " (" << 140 * 100 * px * px << ")");
    CHECK(a.signed_volume() == doctest::Approx(M_PI * 60 * 60 * px * px).epsilon(0.02));
    CHECK(b.signed_volume() == doctest::Approx(140 * 100 * px * px).epsilon(0.03));
    // Matched: vertex 0 of each lies on the same side of its centroid.
    Vec<2> ca = Vec<2>::Zero(), cb = Vec<2>::Zero();
    for (int i = 0; i < 160; ++i) ca += a.vertices[size_t(i)] / 160, cb += b.vertices[size_t(i)] / 160;
    CHECK((a.vertices[0] - ca).normalized().dot((b.vertices[0] - cb).normalized()) > 0.8);
    MorphOptions<2> o;
    o.inbetweens = 20;
    const MorphResult<2> m = morph_volume(std::vector<SimplexMesh<2>>{a, b}, o);
    CHECK(m.worst_error <= 1e-4);
    const Result empty = run_exe(tmp, "keyframes --from-images " + quote(tmp / "disk.png") + " " + quote(tmp / "nothing.png"));
    CHECK(empty.code == 2);
}
