// The 3D mesh target runs: a liquid sphere flows into Spot through the first paper's pressure
// jump (SPEC.md §3, §4), run as a user runs scenes/spot_3d.json.
#include "scene.h"
#include "session.h"

#include "test_helpers.h"

#include <doctest/doctest.h>

#include <string>

using namespace aq;
using namespace aq::app;

TEST_CASE("targets 3D: a liquid sphere flows into Spot at 96^3 (no gravity): IoU >= 0.92 after 2 s, volume within 2 %") {
    const SceneConfig scene = load_scene(std::string(AQ_SOURCE_DIR) + "/scenes/spot_3d.json");
    REQUIRE(scene.res == std::vector<int>{96, 96, 96});
    Session<3> session(scene);
    CHECK(session.warnings().empty());  // Spot is closed and the grid holds it
    const Real volume0 = test::inside_measure(session.solver().phi());
    while (!session.finished()) session.step();
    const StepMetrics& first = session.metrics().front();
    const StepMetrics& last = session.metrics().back();
    const Real cell_iou = test::cell_iou(session.solver().phi(), *session.solver().target());
    const Real test_volume_pct = 100 * (test::inside_measure(session.solver().phi()) - volume0) / volume0;
    MESSAGE("spot_3d: IoU " << first.iou_target << " -> " << last.iou_target << " (cells " << cell_iou << "), volume error "
                            << last.volume_error_pct << " % (test's " << test_volume_pct << " %), "
                            << session.metrics().size() << " steps");
    CHECK(first.iou_target < 0.4);  // the sphere is not the cow
    CHECK(last.iou_target >= 0.92);  // measured 0.937 (the goal: 0.85)
    CHECK(cell_iou >= 0.92);
    CHECK(std::abs(last.volume_error_pct) <= 2.0);  // measured -0.94 %
    CHECK(std::abs(test_volume_pct) <= 2.0);
}
