// Issue #4's acceptance runs: the shipped 2D target scenes, run as a user runs them, reach their
// targets (SPEC.md §3, §9). Each figure is printed so that docs/control.md can quote it.
#include "scene.h"
#include "session.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <string>

using namespace aq;
using namespace aq::app;

namespace {

struct Outcome {
    Real iou = 0, iou_best = 0, ke_end = 0, ke_peak = 0, volume_error_pct = 0, control_pct = 0, volume_ratio = 0;
    size_t steps = 0;
};

Outcome run_scene_file(const std::string& name, const std::vector<std::string>& sets = {}) {
    const SceneConfig scene = load_scene(std::string(AQ_SOURCE_DIR) + "/scenes/" + name + ".json", sets);
    Session<2> session(scene);
    while (!session.finished()) session.step();
    Outcome o;
    Real ms_control = 0, ms_total = 0;
    for (const StepMetrics& m : session.metrics()) {
        o.ke_peak = std::max(o.ke_peak, m.kinetic_energy);
        o.iou_best = std::max(o.iou_best, m.iou_target);
        ms_control += m.ms_control;
        ms_total += m.ms_total;
    }
    const StepMetrics& last = session.metrics().back();
    o.iou = last.iou_target;
    o.ke_end = last.kinetic_energy;
    o.volume_error_pct = last.volume_error_pct;
    o.control_pct = 100 * ms_control / ms_total;
    o.volume_ratio = session.volume_ratio();
    o.steps = session.metrics().size();
    MESSAGE(name << ": IoU " << o.iou << " (best " << o.iou_best << "), kinetic energy at the end " << o.ke_end / o.ke_peak
                 << " of its peak, volume error " << o.volume_error_pct << " %, volume ratio " << o.volume_ratio << ", "
                 << o.steps << " steps, control " << o.control_pct << " % of the step time");
    return o;
}

}  // namespace

TEST_CASE("targets 2D: casa_2d, \"2007\" flows into \"CASA\" at 256^2 and comes to rest (IoU >= 0.92)") {
    const Outcome o = run_scene_file("casa_2d");
    CHECK(o.iou >= 0.92);
    CHECK(o.ke_end < 1e-3 * o.ke_peak);
    CHECK(o.volume_ratio == doctest::Approx(1).epsilon(1e-3));  // match_volume "source"
}

TEST_CASE("targets 2D: star_2d, sharp tips and concave corners from a disk (IoU >= 0.90)") {
    const Outcome o = run_scene_file("star_2d");
    CHECK(o.iou >= 0.90);
    CHECK(o.ke_end < 1e-3 * o.ke_peak);
}

TEST_CASE("targets 2D: sketch_2d, a disk flows into a painted brush stroke (IoU >= 0.9, at 128^2)") {
    // The GUI's sketch canvas paints such strokes (scripts/make_target_images.py draws this one
    // with the same brush); a saved sketch is read back as an image item with fit "fill".
    const Outcome o = run_scene_file("sketch_2d", {"grid.res=[128,128]"});
    CHECK(o.iou >= 0.90);
    CHECK(o.ke_end < 1e-3 * o.ke_peak);
    CHECK(std::abs(o.volume_error_pct) < 2);
}

TEST_CASE("targets 2D: star_gravity_2d, the star held under 9.81 m/s^2 with k from SPEC §3 (IoU >= 0.85)") {
    const Outcome o = run_scene_file("star_gravity_2d");
    CHECK(o.iou >= 0.85);
}

TEST_CASE("targets 2D: bubbles_heart_2d, air bubbles in a water tank gather into a heart (IoU(air) >= 0.8)") {
    const Outcome o = run_scene_file("bubbles_heart_2d");
    CHECK(o.iou >= 0.8);
}
