// The GUI's headless parts (gui/sim_worker, gui/view_image, gui/gui_state): the simulation thread
// obeys its commands and a painted target drives the liquid, the view picture and the J overlay
// are geometrically right, and a scene with painted sketches round-trips through a file.
#include "gui_state.h"
#include "overlap.h"
#include "gui_test_helpers.h"
#include "sim_worker.h"
#include "view_image.h"

#include "frame_image.h"
#include "level_set.h"
#include "target_image.h"
#include "scene.h"
#include "test_helpers.h"

#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <thread>

using namespace aq;
using namespace aq::gui;

namespace {

// A 48^2 drop with no target, 60 frames.
app::SceneConfig drop_scene(bool with_target = false) {
    std::string text = R"({
  "dim": 2,
  "grid":   { "res": [48, 48] },
  "fluid":  { "gravity": [0, 0] },
  "source": { "sphere": { "center": [0.5, 0.5], "radius": 0.2 } },)";
    if (with_target) text += R"(
  "target": { "box": { "min": [0.3, 0.3], "max": [0.7, 0.7] } },)";
    text += R"(
  "time":   { "frames": 60, "fps": 30 }
})";
    return app::load_scene_text(text, "gui_drop");
}

using test::wait_for;

CellField<2> box_sdf_field(const GridShape<2>& g, Vec<2> lo, Vec<2> hi) {
    CellField<2> f(g);
    for_each_cell(g, [&](const IVec<2>& c, Index i) {
        const Vec<2> x = g.cell_center(c);
        const Vec<2> d = (lo - x).cwiseMax(x - hi);
        f[i] = d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    });
    return f;
}

}  // namespace

TEST_CASE("gui worker: a new simulation is paused; Step advances one frame; Play runs to stop_at") {
    SimWorker w(1);
    w.load(drop_scene(true));
    WorkerStatus s = wait_for(w, [](const WorkerStatus& x) { return x.has_session && !x.loading; });
    REQUIRE(s.has_session);
    Snapshot first;
    CHECK(w.snapshot(first));  // a finished load has published its first state
    CHECK(first.frame == 0);
    CHECK(s.error.empty());
    CHECK(!s.playing);
    CHECK(s.frame == 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    CHECK(w.status().frame == 0);  // paused means paused

    w.step_frame();
    s = wait_for(w, [](const WorkerStatus& x) { return x.frame >= 1; });
    CHECK(s.frame == 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    CHECK(w.status().frame == 1);  // one frame only

    w.stop_at(5);
    w.play(true);
    s = wait_for(w, [](const WorkerStatus& x) { return x.frame >= 5 && !x.playing; });
    CHECK(s.frame == 5);
    CHECK(!s.playing);
    Snapshot snap;
    REQUIRE(w.snapshot(snap));
    CHECK(snap.frame == 5);
    CHECK(snap.phi.shape.res == IVec<2>(48, 48));
    CHECK(snap.velocity.size() == size_t(48 * 48));
    CHECK(snap.target.has_value());
    CHECK(snap.control_active);
    std::vector<StepMetrics> m;
    w.metrics_since(0, m);
    CHECK(m.size() == size_t(snap.steps));  // every step's metrics, in order
    for (size_t i = 0; i < m.size(); ++i) CHECK(m[i].step == Index(i + 1));
    CHECK(!w.snapshot(snap));  // nothing newer
}

TEST_CASE("gui worker: a scene that fails to build keeps the running simulation and says why") {
    SimWorker w(1);
    w.load(drop_scene());
    wait_for(w, [](const WorkerStatus& x) { return x.has_session && !x.loading; });
    const unsigned first = w.status().session;
    app::SceneConfig bad = drop_scene();
    bad.d2.source[0].a = Vec<2>(5, 5);  // outside the domain: no liquid
    w.load(bad);
    const WorkerStatus s = wait_for(w, [](const WorkerStatus& x) { return !x.loading; });
    CHECK(s.session == first);
    CHECK(s.has_session);
    MESSAGE("error: " << s.error);
    CHECK(s.error.find("source") != std::string::npos);
}

TEST_CASE("gui worker: a painted target set while running pulls the drop into it; method none leaves it") {
    // The live path of the sketch canvas: SimWorker::set_target levels the target to the liquid's
    // volume, so a drop of any size fills the painted square.
    SimWorker w(1);
    w.load(drop_scene(false));
    wait_for(w, [](const WorkerStatus& x) { return x.has_session && !x.loading; });
    Snapshot snap;
    REQUIRE(w.snapshot(snap));
    CHECK(!snap.control_active);
    const GridShape<2> g = snap.phi.shape;
    const CellField<2> square = box_sdf_field(g, Vec<2>(0.25, 0.25), Vec<2>(0.75, 0.75));  // larger than the drop
    w.set_target(square);
    w.stop_at(45);
    w.play(true);
    const WorkerStatus s = wait_for(w, [](const WorkerStatus& x) { return x.frame >= 45 && !x.playing; });
    REQUIRE(s.frame == 45);
    REQUIRE(w.snapshot(snap));
    CHECK(snap.control_active);
    REQUIRE(snap.target.has_value());
    // The control target is the square levelled to the drop's volume: same volume as the liquid.
    const Real v_liquid = liquid_volume(snap.phi), v_target = liquid_volume(*snap.target);
    CHECK(v_target == doctest::Approx(v_liquid).epsilon(0.03));
    const Real reached = iou(snap.phi, *snap.target);
    MESSAGE("IoU with the levelled painted square after 1.5 s: " << reached);
    CHECK(reached > 0.93);

    // Live parameters: with the method switched to none nothing pushes any more; the damping of
    // the control is gone too, but the velocity it left decays only through the solver.
    LiveParams live = live_params(drop_scene());
    live.control.method = ControlMethod::None;
    w.set_live(live);
    w.stop_at(50);
    w.play(true);
    wait_for(w, [](const WorkerStatus& x) { return x.frame >= 50 && !x.playing; });
    REQUIRE(w.snapshot(snap));
    CHECK(!snap.control_active);
}

TEST_CASE("gui view: the interface segments of a circle add up to its perimeter and carry the value exactly") {
    const GridShape<2> g(IVec<2>(64, 64), 1.0 / 64);
    CellField<2> phi(g), value(g);
    const Vec<2> c(0.51, 0.48);
    const Real r = 0.3;
    for_each_cell(g, [&](const IVec<2>& cell, Index i) {
        const Vec<2> x = g.cell_center(cell);
        phi[i] = (x - c).norm() - r;
        value[i] = 3 * x.x() - x.y();  // linear: interpolation along the edges is exact
    });
    const std::vector<ValueSegment> segs = interface_segments(phi, value);
    Real length = 0, worst = 0, off = 0;
    for (const ValueSegment& s : segs) {
        length += (s.b - s.a).norm();
        const Vec<2> mid = 0.5 * (s.a + s.b);
        worst = std::max(worst, std::abs(s.value - (3 * mid.x() - mid.y())));
        off = std::max(off, std::abs((s.a - c).norm() - r));
    }
    MESSAGE("segments " << segs.size() << ", length " << length << " vs " << 2 * M_PI * r << ", max |value error| " << worst
                        << ", max distance off the circle " << off / g.h << " cells");
    CHECK(length == doctest::Approx(2 * M_PI * r).epsilon(0.005));
    CHECK(worst < 1e-12);
    CHECK(off < 0.02 * g.h);
    // A field without an interface gives none.
    CellField<2> all_inside(g, -1.0);
    CHECK(interface_segments(all_inside, value).empty());
}

TEST_CASE("gui view: the picture has the frame's size and colours, and the colour maps span their ranges") {
    const GridShape<2> g(IVec<2>(64, 32), 1.0 / 64);
    Snapshot s;
    s.phi = CellField<2>(g);
    for_each_cell(g, [&](const IVec<2>& c, Index i) { s.phi[i] = g.cell_center(c).x() - 0.5; });  // left half liquid
    s.pressure = CellField<2>(g, 0.0);
    s.jump = CellField<2>(g, 0.0);
    s.velocity.assign(size_t(g.n_cells()), Vec<2>::Zero());
    const cv::Mat img = compose_view(s, ViewOptions{}, cv::Mat(), cv::Mat());
    const int ppc = view_pixels_per_cell(g);
    CHECK(ppc == 8);
    CHECK(img.cols == 64 * ppc);
    CHECK(img.rows == 32 * ppc);
    CHECK(img.type() == CV_8UC4);
    const cv::Vec4b liquid = img.at<cv::Vec4b>(100, 50), air = img.at<cv::Vec4b>(100, 450);
    CHECK(int(liquid[2]) > int(liquid[0]) + 80);  // RGBA: blue dominates in the liquid
    CHECK(int(air[0]) > 230);                    // the air is light
    // A painted target canvas: a strong orange outline along its edge and a light tint inside, so
    // that the liquid under it stays blue.
    cv::Mat canvas(32, 64, CV_32FC1, cv::Scalar(0));
    canvas(cv::Rect(0, 0, 24, 32)) = 1.0f;
    const cv::Mat tinted = compose_view(s, ViewOptions{}, canvas, cv::Mat());
    const cv::Vec4b under = tinted.at<cv::Vec4b>(100, 50), edge = tinted.at<cv::Vec4b>(100, 24 * ppc);
    CHECK(int(edge[0]) > int(edge[2]) + 60);       // the outline: red over blue
    CHECK(int(under[2]) > int(under[0]) + 40);     // the liquid under the paint keeps its blue
    CHECK(int(under[0]) > int(liquid[0]));         // with a tint of orange
    CHECK(tinted.at<cv::Vec4b>(100, 450) == air);  // unpainted air untouched

    CHECK(diverging_colour(1, 1) == std::array<unsigned char, 3>{202, 0, 32});
    CHECK(diverging_colour(-5, 1) == std::array<unsigned char, 3>{5, 113, 176});
    CHECK(diverging_colour(0, 1) == std::array<unsigned char, 3>{247, 247, 247});
    CHECK(jump_colour(0, 1) == std::array<unsigned char, 3>{150, 150, 150});
    CHECK(sequential_colour(2, 1) == std::array<unsigned char, 3>{255, 255, 150});
}

TEST_CASE("gui state: painted sketches become sketch items that a saved scene file reads back") {
    test::TempDir tmp("aq_gui");
    GuiState s;
    s.scene = drop_scene(true);
    fit_canvases(s);
    CHECK(s.sketch.target.width() == 512);
    // An empty painted target is refused with a message, not built.
    s.sketch.target_painted = true;
    CHECK_THROWS_AS(scene_with_sketches(s, tmp.path.string(), "x"), app::InputError);
    // A painted square on the right half.
    const Vec<2> size(1, 1);
    for (double y = 0.3; y <= 0.7; y += 0.01)
        s.sketch.target.stroke(s.sketch.target.pixel_of(Vec<2>(0.55, y), size),
                               s.sketch.target.pixel_of(Vec<2>(0.85, y), size), 4, sim2d::BrushTool::Paint);
    const app::SceneConfig scene = scene_with_sketches(s, tmp.path.string(), "x");
    REQUIRE(scene.d2.target.size() == 1);
    REQUIRE(scene.d2.target[0].picture.has_value());
    CHECK(std::filesystem::exists(tmp / "x_target.png"));
    const std::string file = tmp / "x.json";
    std::ofstream(file) << app::scene_to_string(scene);
    const app::SceneConfig back = app::load_scene(file);
    const CellField<2> phi_t = sim2d::image_sdf(back.d2.target[0].picture->image, back.grid<2>());
    const CellField<2> painted = *s.sketch.target.sdf(back.grid<2>());
    Real worst = 0;
    for (size_t i = 0; i < phi_t.data.size(); ++i)
        if (std::abs(painted.data[i]) < 3 * phi_t.shape.h) worst = std::max(worst, std::abs(phi_t.data[i] - painted.data[i]));
    MESSAGE("saved sketch vs canvas SDF near the edge: " << worst / phi_t.shape.h << " cells");
    CHECK(worst < 0.1 * phi_t.shape.h);
    // The square's interface spans x 0.55 - 4 px .. 0.85 + 4 px: check the middle is inside.
    CHECK(sim2d::sample_extrapolated(phi_t, Vec<2>(0.7, 0.5)).value < 0);
    CHECK(sim2d::sample_extrapolated(phi_t, Vec<2>(0.3, 0.5)).value > 0);
}
