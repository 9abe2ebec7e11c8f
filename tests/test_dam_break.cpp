// 2D dam break against Martin & Moyce (1952)'s surge-front positions (square column, n^2 = 2).
#include "liquid_solver.h"
#include "scene_fields.h"
#include "scene.h"
#include "plot.h"
#include "shapes.h"
#include "test_helpers.h"

#include <cmath>
#include <fstream>
#include <sstream>

using namespace aq;

namespace {

struct Point { Real T, Z; };

std::vector<Point> read_reference() {
    std::ifstream in(std::string(AQ_SOURCE_DIR) + "/tests/data/martin_moyce_1952.csv");
    REQUIRE(in.good());
    std::vector<Point> pts;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 'T') continue;
        Point p{};
        char comma = 0;
        std::istringstream(line) >> p.T >> comma >> p.Z;
        pts.push_back(p);
    }
    return pts;
}

// The leading edge along the floor: the rightmost crossing of phi in the bottom row of cells.
Real front_position(const CellField<2>& phi) {
    const GridShape<2>& g = phi.shape;
    Real front = 0;
    for (int i = 0; i + 1 < g.res[0]; ++i) {
        const Real a = phi(IVec<2>(i, 0)), b = phi(IVec<2>(i + 1, 0));
        if (a < 0 && b >= 0) front = g.cell_center(IVec<2>(i, 0))[0] + g.h * a / (a - b);
    }
    if (phi(IVec<2>(g.res[0] - 1, 0)) < 0) front = g.size()[0];
    return front;
}

}  // namespace

TEST_CASE("2D dam break front follows Martin & Moyce (1952), n^2 = 2") {
    // The shipped scene: a column of width a = 0.2 m and height 2a against the left wall, as in
    // the experiment (a = 0.2 m keeps the last measured station, Z = 4.11, inside the 1 m tank).
    const app::SceneConfig scene = app::load_scene(std::string(AQ_SOURCE_DIR) + "/scenes/dam_break_2d.json");
    const GridShape<2> g = scene.grid<2>();
    const Real a = 0.2, g_acc = -scene.part<2>().params.fluid.gravity[1];
    REQUIRE(g_acc == doctest::Approx(9.81));
    LiquidSolver<2> solver(g, scene.part<2>().params);
    solver.set_liquid(app::items_sdf<2>(scene, scene.part<2>().source, "source"));
    REQUIRE(solver.initial_volume() == doctest::Approx(2 * a * a).epsilon(0.01));

    const std::vector<Point> ref = read_reference();
    REQUIRE(ref.size() >= 10);
    const Real t_scale = std::sqrt(2 * g_acc / a);  // T = t sqrt(2 g / a)
    const Real t_end = 1.05 * ref.back().T / t_scale;
    std::vector<double> sim_T{0}, sim_Z{1};
    while (solver.time() < t_end) {
        solver.step(std::min(solver.max_dt(), 0.002));
        sim_T.push_back(solver.time() * t_scale);
        sim_Z.push_back(front_position(solver.phi()) / a);
    }
    // Compare at the measured instants (the simulated front interpolated in time).
    Real sum_sq = 0, worst = 0, sum_rel = 0;
    std::vector<double> dev;
    for (const Point& p : ref) {
        size_t k = 1;
        while (k + 1 < sim_T.size() && sim_T[k] < p.T) ++k;
        const Real w = (p.T - sim_T[k - 1]) / (sim_T[k] - sim_T[k - 1]);
        const Real z = (1 - w) * sim_Z[k - 1] + w * sim_Z[k];
        dev.push_back(z - p.Z);
        sum_sq += (z - p.Z) * (z - p.Z);
        worst = std::max(worst, std::abs(z - p.Z));
        sum_rel += std::abs(z - p.Z) / p.Z;
    }
    const Real rms = std::sqrt(sum_sq / ref.size()), mean_rel = sum_rel / ref.size();
    MESSAGE("dam break vs Martin & Moyce: RMS deviation " << rms << " a, max " << worst << " a, mean relative "
                                                          << 100 * mean_rel << " %");

    // The figure for docs/ (written next to the test binary).
    std::vector<double> ref_T, ref_Z;
    for (const Point& p : ref) { ref_T.push_back(p.T); ref_Z.push_back(p.Z); }
    sim2d::PlotSpec spec;
    spec.title = "Dam break front: aquaform 128^2 vs Martin & Moyce 1952";
    spec.x_label = "T = t sqrt(2g/a)";
    spec.y_label = "Z = z / a";
    sim2d::PlotSeries sim{"aquaform (free surface, GFM)", sim_T, sim_Z, sim2d::plot_color(0)};
    sim2d::PlotSeries exp{"Martin & Moyce 1952", ref_T, ref_Z, sim2d::plot_color(1)};
    exp.markers_only = true;
    sim2d::write_line_plot("dam_break_front.png", spec, {sim, exp});
    std::ofstream csv("dam_break_front.csv");
    csv << "T,Z_sim\n";
    for (size_t i = 0; i < sim_T.size(); ++i) csv << sim_T[i] << "," << sim_Z[i] << "\n";

    // Inviscid simulations run ahead of the experiment (the gate lifts in finite time and the
    // bed has friction), by about 10 % in the literature; we hold the front within 15 %.
    CHECK(mean_rel < 0.15);
    CHECK(worst < 0.6);
}
