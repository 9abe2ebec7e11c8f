// The 3D view's headless parts: the camera maths (gui/camera3d), the slice picking and the
// hand-over of surface, J, target and slice from the simulation thread (gui/view3d, sim_worker),
// in the default 3D scene and a mesh-target scene, and a 3D Export giving `aquaform run`'s frames.
#include "camera3d.h"
#include "cli_helpers.h"
#include "gui_state.h"
#include "gui_test_helpers.h"
#include "sim_worker.h"
#include "view3d.h"

#include "scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <filesystem>
#include <thread>

using namespace aq;
using namespace aq::gui;
using namespace aq::test::cli;

namespace {

using test::wait_for;

// Where a world point lands in normalized device coordinates.
glm::vec3 ndc(const Camera3D& c, const glm::vec3& p, float aspect = 1) {
    const glm::vec4 q = c.projection(aspect) * c.view() * glm::vec4(p, 1);
    return glm::vec3(q) / q.w;
}

app::SceneConfig spot_scene(int n) {
    return app::load_scene(std::string(AQ_SOURCE_DIR) + "/scenes/spot_3d.json",
                           {"grid.res=[" + std::to_string(n) + "," + std::to_string(n) + "," + std::to_string(n) + "]"});
}

}  // namespace

TEST_CASE("gui 3D camera: fit frames the domain, orbit keeps the distance, pan moves the target, zoom the distance") {
    Camera3D c;
    c.fit(Vec<3>(1, 1, 1));
    CHECK(c.target.x == doctest::Approx(0.5f));
    // Fitted: every corner of the box is inside the picture, none far inside the edge.
    float extent = 0;
    for (int k = 0; k < 8; ++k) {
        const glm::vec3 p = ndc(c, glm::vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
        CHECK(std::abs(p.x) < 1);
        CHECK(std::abs(p.y) < 1);
        CHECK(p.z > -1);
        CHECK(p.z < 1);
        extent = std::max({extent, std::abs(p.x), std::abs(p.y)});
    }
    CHECK(extent > 0.5f);
    // The target projects to the centre; the eye is `distance` from it, at the angles asked.
    CHECK(std::abs(ndc(c, c.target).x) < 1e-5f);
    CHECK(glm::length(c.eye() - c.target) == doctest::Approx(c.distance));
    const float d = c.distance;
    c.orbit(100, -50);
    CHECK(c.azimuth_deg == doctest::Approx(35 - 40));
    CHECK(c.elevation_deg == doctest::Approx(22 - 20));
    CHECK(glm::length(c.eye() - c.target) == doctest::Approx(d));
    c.orbit(0, 1000);
    CHECK(c.elevation_deg == doctest::Approx(89));  // never over the pole
    // Pan: the point that was under the centre moves with the pointer, by its share of the view.
    Camera3D p;
    p.fit(Vec<3>(1, 1, 1));
    const glm::vec3 before = p.target;
    p.pan(50, 0, 500);
    const glm::vec3 moved = ndc(p, before);
    CHECK(moved.x * 250 == doctest::Approx(50).epsilon(0.02));  // 50 px right of the centre of a 500 px view
    CHECK(std::abs(moved.y) < 1e-4f);
    p.zoom(2);
    CHECK(p.distance == doctest::Approx(d * 0.88f * 0.88f).epsilon(1e-4));
    // Presets and --camera.
    CHECK(preset_view("top", p));
    CHECK(p.elevation_deg == 89);
    CHECK_FALSE(preset_view("under", p));
    Camera3D q;
    CHECK(parse_camera("200,30,2.5", q));
    CHECK(q.azimuth_deg == 200);
    CHECK(q.distance == 2.5f);
    CHECK(parse_camera("10,-5", q));
    CHECK(q.distance == 2.5f);  // kept
    for (const char* bad : {"", "10", "10,95", "1,2,-3", "a,b", "1,2,3,4", "1,2,3x"}) {
        CAPTURE(bad);
        CHECK_FALSE(parse_camera(bad, q));
    }
}

TEST_CASE("gui 3D view: slices pick the plane nearest the position and read the field across it") {
    const IVec<3> res(8, 12, 16);
    CHECK(slice_index(res, 0, 0.0f) == 0);
    CHECK(slice_index(res, 0, 1.0f) == 7);
    CHECK(slice_index(res, 2, 0.5f) == 8);
    CHECK(slice_index(res, 1, 0.26f) == 3);
    const GridShape<3> g(res, 0.1);
    CellField<3> f(g);
    for_each_cell(g, [&](const IVec<3>& c, Index i) { f[i] = 100 * c.x() + 10 * c.y() + c.z(); });
    for (int axis = 0; axis < 3; ++axis) {
        CAPTURE(axis);
        const CellField<2> s = axis_slice(f, axis, 3);
        const IVec<2> uv = slice_axes(axis);
        CHECK(s.shape.res == IVec<2>(res[uv[0]], res[uv[1]]));
        bool all = true;
        for_each_cell(s.shape, [&](const IVec<2>& c, Index i) {
            IVec<3> q;
            q[axis] = 3;
            q[uv[0]] = c[0];
            q[uv[1]] = c[1];
            all = all && s[i] == f(q);
        });
        CHECK(all);
    }
    // y stays up: across z the slice is (x, y), across x it is (z, y).
    CHECK(slice_axes(2) == IVec<2>(0, 1));
    CHECK(slice_axes(0) == IVec<2>(2, 1));
    CHECK(slice_axes(1) == IVec<2>(0, 2));
}

TEST_CASE("gui 3D worker: the default 3D scene and a mesh target hand over a closed surface, J, the target and the slice") {
    // The dam break (no target) and Spot (a mesh target) at small sizes.
    const app::SceneConfig dam = app::load_scene(std::string(AQ_SOURCE_DIR) + "/scenes/dam_break_3d.json",
                                                 {"grid.res=[24,24,24]"});
    for (const app::SceneConfig& scene : {dam, spot_scene(32)}) {
        CAPTURE(scene.name);
        SimWorker w(1);
        SliceRequest req;
        req.field = SliceField::Pressure;
        req.axis = 2;
        req.position = 0.5f;
        w.set_view3d(req);
        w.load(scene);
        REQUIRE(wait_for(w, [](const WorkerStatus& x) { return x.has_session && !x.loading; }).has_session);
        w.stop_at(3);
        w.play(true);
        wait_for(w, [](const WorkerStatus& x) { return x.frame >= 3 && !x.playing; });
        Snapshot snap;
        REQUIRE(w.snapshot(snap));
        CHECK(snap.dim == 3);
        CHECK(snap.phi.data.empty());  // the 2D fields are not filled
        const View3D& v = snap.view3;
        CHECK(v.res == IVec<3>::Constant(scene.res[0]));
        CHECK(v.domain.x() == doctest::Approx(1.0));
        REQUIRE(v.surface.n_faces() > 100);
        CHECK(check(v.surface).closed);
        CHECK(v.surface.signed_volume() > 0);
        CHECK(v.surface_jump.size() == v.surface.vertices.size());
        CHECK(v.slice.shape.res == IVec<2>(scene.res[0], scene.res[1]));
        CHECK(v.slice_index == scene.res[2] / 2);
        CHECK(v.particles.empty());  // not asked for
        const bool has_target = scene.has_target();
        CHECK(bool(v.target) == has_target);
        Real jmax = 0;
        for (float j : v.surface_jump) jmax = std::max(jmax, Real(std::abs(j)));
        if (has_target) {
            CHECK(check(*v.target).closed);
            // Spot's surface as the grid holds it: its volume is the target's (match_volume scaled the liquid to it).
            CHECK(v.target->signed_volume() == doctest::Approx(v.surface.signed_volume()).epsilon(0.1));
            CHECK(jmax > 1);  // the jump acts on the surface (Pa)
        } else {
            CHECK(jmax == 0);  // no control, no surface tension: no jump
        }
        // A new slice request is published while paused: J across x, with the particles.
        req.field = SliceField::Jump;
        req.axis = 0;
        req.position = 0.25f;
        req.particles = true;
        w.set_view3d(req);
        const auto t0 = std::chrono::steady_clock::now();
        Snapshot again = snap;
        while (!(w.snapshot(again) && again.view3.slice_request == req) &&
               std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        CHECK(again.view3.slice_request == req);
        CHECK(again.view3.slice_index == scene.res[0] / 4);
        CHECK(again.view3.slice.shape.res == IVec<2>(scene.res[2], scene.res[1]));
        CHECK(!again.view3.particles.empty());
        CHECK(again.frame == 3);  // paused means paused
    }
}

TEST_CASE("gui 3D worker: Export writes the OBJ frames `aquaform run` writes") {
    const test::TempDir tmp("gui3d_export");
    const app::SceneConfig scene = spot_scene(24);
    SimWorker w(1);
    w.load(scene);
    REQUIRE(wait_for(w, [](const WorkerStatus& x) { return x.has_session && !x.loading; }).has_session);
    w.export_clean(tmp / "gui", 1);
    w.stop_at(3);
    w.play(true);
    const WorkerStatus s = wait_for(w, [](const WorkerStatus& x) { return x.frame >= 3 && !x.playing; });
    CHECK(s.clean_frames_written == 3);
    REQUIRE(run_exe(tmp, "run " + quote(std::string(AQ_SOURCE_DIR) + "/scenes/spot_3d.json") +
                             " --set 'grid.res=[24,24,24]' --frames 3 --threads 1 --quiet --out " + quote(tmp / "run"))
                .code == 0);
    for (const char* f : {"0001.obj", "0002.obj", "0003.obj"}) {
        CAPTURE(f);
        const std::string a = read_text(tmp / ("gui/frames/" + std::string(f)));
        CHECK(!a.empty());
        CHECK(a == read_text(tmp / ("run/frames/" + std::string(f))));
    }
}

TEST_CASE("gui morph: the Morph tab's frame replaces the liquid in the view (3D in its own box, 2D as an outline)") {
    GuiState s;
    Snapshot snap;
    snap.serial = 7;
    snap.dim = 3;
    snap.view3.surface.vertices = {Vec<3>(0, 0, 0)};
    std::vector<Vec<2>> outline;
    CHECK(shown_snapshot(s, snap, outline).serial == 7);  // nothing shown: the simulation's
    MorphResultView r;
    r.dim = 3;
    SimplexMesh<3> tet;
    tet.vertices = {Vec<3>(-1, -1, -1), Vec<3>(1, -1, -1), Vec<3>(-1, 1, -1), Vec<3>(-1, -1, 1)};
    tet.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    SimplexMesh<3> moved = tet;
    for (auto& x : moved.vertices) x += Vec<3>(2, 0, 0);
    r.frames3 = {tet, moved};
    r.error_pct = r.linear_error_pct = {0, 0};
    s.morph.result = r;
    s.morph.show = true;
    s.morph.frame = 1;
    const Snapshot shown = shown_snapshot(s, snap, outline);
    CHECK(shown.serial != snap.serial);
    CHECK(shown.view3.surface.n_faces() == 4);
    // The frames' common box, from x = -1 to 3, becomes the view's domain with a margin.
    CHECK(shown.view3.domain.x() > 4);
    Real lo = 1e9;
    for (const auto& x : shown.view3.surface.vertices) lo = std::min(lo, x.x());
    CHECK(lo > 2);  // frame 1 sits in the right half of the box
    CHECK(outline.empty());
    // 2D: the outline's segments, the snapshot untouched.
    MorphResultView r2;
    r2.dim = 2;
    SimplexMesh<2> sq;
    sq.vertices = {Vec<2>(0.2, 0.2), Vec<2>(0.8, 0.2), Vec<2>(0.8, 0.8), Vec<2>(0.2, 0.8)};
    sq.faces = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
    r2.frames2 = {sq, sq};
    s.morph.result = r2;
    snap.dim = 2;
    const Snapshot shown2 = shown_snapshot(s, snap, outline);
    CHECK(shown2.serial == snap.serial);
    CHECK(outline.size() == 8u);
}
