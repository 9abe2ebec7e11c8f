// Scene files (app/scene.h): defaults, round trip, --set overrides, one-line validation messages, memory budget.
#include "demo_scene.h"
#include "json_reader.h"
#include "output.h"
#include "scene.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace aq::app;
using aq::ControlMethod;
using aq::InsideLaw;
using aq::MatchVolume;

namespace {

const std::string k_sphere = R"("source": {"sphere": {"center": [0.5, 0.5], "radius": 0.1}})";

SceneConfig parse_text(const std::string& text, const std::vector<std::string>& sets = {}) {
    return load_scene_text(text, "t", sets);
}

// The InputError message of a scene text, or "" when it parses.
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
    try {
        parse_text(text, sets);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Restores an environment variable when the test ends.
struct EnvGuard {
    std::string name;
    std::string old;
    bool had;
    EnvGuard(const std::string& n, const char* value) : name(n) {
        const char* o = std::getenv(n.c_str());
        had = o != nullptr;
        if (had) old = o;
        if (value) setenv(n.c_str(), value, 1); else unsetenv(n.c_str());
    }
    ~EnvGuard() {
        if (had) setenv(name.c_str(), old.c_str(), 1); else unsetenv(name.c_str());
    }
};

}  // namespace

TEST_CASE("scene: a scene with only a source gets every default") {
    const SceneConfig c = parse_text("{" + k_sphere + "}");
    CHECK(c.name == "t");
    CHECK(c.dim == 2);
    CHECK(c.res == std::vector<int>{256, 256});
    CHECK(c.size == std::vector<double>{1.0, 1.0});
    CHECK(c.time.frames == 120);
    CHECK(c.time.fps == 30);
    CHECK(c.d2.params.cfl == 1.0);  // not the 2.0 of INTERFACE.md's sample: docs/design.md, "Time step"
    CHECK(c.output.frames);
    CHECK_FALSE(c.output.masks);
    CHECK(c.output.every == 1);
    const auto& f = c.d2.params.fluid;
    CHECK(f.model == aq::FluidModel::FreeSurface);
    CHECK(f.rho_liquid == 1000);
    CHECK(f.rho_air == 1);
    CHECK(f.gravity == aq::Vec<2>(0, 0));
    CHECK(f.gfm == aq::GfmVariant::Variable);
    CHECK(c.d2.params.walls[0] == aq::WallType::FreeSlip);
    CHECK(c.control.method == ControlMethod::Jump);
    CHECK(c.control.k_out == 5000);
    CHECK_FALSE(c.control.j_max.has_value());
    CHECK_FALSE(c.control.damping.has_value());
    CHECK(c.control.match_volume == MatchVolume::Source);
    REQUIRE(c.d2.source.size() == 1);
    CHECK(c.d2.source[0].kind == aq::Shape<2>::Kind::Sphere);
    CHECK(c.d2.source[0].radius == 0.1);
    CHECK_FALSE(c.has_target());
    CHECK(c.cell_size() == doctest::Approx(1.0 / 256));
}

TEST_CASE("scene: a three-entry grid.res means 3D, and shapes read three coordinates") {
    const SceneConfig c = parse_text(R"({"grid": {"res": [8, 16, 8], "size": [0.5, 1, 0.5],
        "walls": {"x": "no_slip", "y": "open", "z": "free_slip"}},
        "source": [{"pool": {"height": 0.3}}, {"ellipsoid": {"center": [0.25, 0.2, 0.25], "radii": [0.1, 0.05, 0.1]},
                    "subtract": true}],
        "target": {"box": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]}}})");
    CHECK(c.dim == 3);
    CHECK(c.d3.params.walls[0] == aq::WallType::NoSlip);
    CHECK(c.d3.params.walls[1] == aq::WallType::Open);
    REQUIRE(c.d3.source.size() == 2);
    CHECK(c.d3.source[1].subtract);
    CHECK(c.d3.source[1].b == aq::Vec<3>(0.1, 0.05, 0.1));
    CHECK(c.has_target());
    const aq::GridShape<3> g = c.grid<3>();
    CHECK(g.res == aq::IVec<3>(8, 16, 8));
    CHECK(g.h == doctest::Approx(1.0 / 16));
}

TEST_CASE("scene: the shipped scenes parse and survive the resolved round trip") {
    for (const char* name : {"dam_break_2d", "dam_break_3d", "drop_in_pool_2d", "zalesak_2d", "single_vortex_2d",
                             "casa_2d", "star_2d", "star_gravity_2d", "bubbles_heart_2d", "compare_2d", "sketch_2d", "dots_2d",
                             "spot_3d", "bunny_3d", "compare_3d", "drops_3d"}) {
        CAPTURE(name);
        const SceneConfig c = load_scene(std::string(AQ_SOURCE_DIR) + "/scenes/" + name + ".json");
        CHECK(c.name == name);
        const Json resolved = scene_to_json(c);
        const SceneConfig again = parse_scene(Json::parse(scene_to_string(c)), "resolved", "other");
        CHECK(scene_to_json(again) == resolved);
        CHECK(again.name == name);  // the resolved scene carries its name
    }
    const SceneConfig z = load_scene(std::string(AQ_SOURCE_DIR) + "/scenes/zalesak_2d.json");
    CHECK(z.d2.params.fluid.model == aq::FluidModel::Kinematic);
    CHECK(z.d2.params.fluid.velocity == aq::KinematicField::Rotation);
    REQUIRE(z.d2.source.size() == 2);
    CHECK(z.d2.source[1].kind == aq::Shape<2>::Kind::Box);
    CHECK(z.d2.source[1].subtract);
    CHECK(z.d2.source[1].b[0] - z.d2.source[1].a[0] == doctest::Approx(0.05));     // slot width
    CHECK(z.d2.source[1].b[1] - (0.75 - 0.15) == doctest::Approx(0.25));          // slot depth
    CHECK(z.time.frames / z.time.fps == doctest::Approx(z.d2.params.fluid.period));  // one turn
    const SceneConfig d = load_scene(std::string(AQ_SOURCE_DIR) + "/scenes/dam_break_2d.json");
    CHECK(d.d2.source[0].b == aq::Vec<2>(0.2, 0.4));  // Martin & Moyce: width a = 0.2 m, height 2a
    CHECK(d.d2.params.fluid.gravity == aq::Vec<2>(0, -9.81));
}

TEST_CASE("scene: the embedded demo scenes are the files in scenes/") {
    for (int dim : {2, 3}) {
        CAPTURE(dim);
        const std::string file = std::string(AQ_SOURCE_DIR) + (dim == 2 ? "/scenes/casa_2d.json" : "/scenes/spot_3d.json");
        CHECK(Json::parse(dim == 2 ? k_demo_scene_2d : k_demo_scene_3d) == Json::parse(read_text(file)));
        const SceneConfig c = load_scene_text(dim == 2 ? k_demo_scene_2d : k_demo_scene_3d,
                                              dim == 2 ? k_demo_name_2d : k_demo_name_3d, {},
                                              dim == 2 ? "." : std::string(AQ_SOURCE_DIR) + "/scenes");
        CHECK(scene_to_json(c) == scene_to_json(load_scene(file)));
    }
}

TEST_CASE("scene: --set overrides dotted paths before validation") {
    const std::string base = "{" + k_sphere + "}";
    const SceneConfig c = parse_text(base, {"grid.res=[64,64]", "control.method=potential", "control.k_out=40",
                                            "fluid.gravity=[0,-9.81]", "time.frames=3", "control.j_max=null",
                                            "control.match_volume=false", "source.sphere.radius=0.2"});
    CHECK(c.res == std::vector<int>{64, 64});
    CHECK(c.control.method == ControlMethod::Potential);  // a plain word is a string
    CHECK(c.control.k_out == 40);
    CHECK(c.d2.params.fluid.gravity[1] == doctest::Approx(-9.81));
    CHECK(c.time.frames == 3);
    CHECK(c.control.match_volume == MatchVolume::Off);
    CHECK(c.d2.source[0].radius == 0.2);
    // Numeric parts index lists.
    const SceneConfig z = parse_text(R"({"source": [{"pool": {"height": 0.2}}, {"sphere": {"center": [0.5, 0.5], "radius": 0.1}}]})",
                                     {"source.1.sphere.radius=0.05", "control.method=\"none\""});
    CHECK(z.d2.source[1].radius == 0.05);
    CHECK(z.control.method == ControlMethod::None);
    // Later overrides win; the validation names the key that --set broke.
    CHECK(contains(error_of(base, {"time.frames=3", "time.frames=-1"}), "time.frames"));
    CHECK(contains(error_of(base, {"grid.resolution=[8,8]"}), "unknown key 'grid.resolution'"));
    CHECK(contains(error_of(base, {"noequals"}), "KEY=VALUE"));
    CHECK(contains(error_of(base, {"a..b=1"}), "empty part"));
    CHECK(contains(error_of(base, {"source.sphere.radius.x=1"}), "not an object"));
    CHECK(contains(error_of(R"({"source": [{"pool": {"height": 0.2}}]})", {"source.4.pool.height=1"}), "list of 1"));
}

TEST_CASE("scene: every validation error is one line naming the key and what is accepted") {
    auto one_line = [](const std::string& e) { return !e.empty() && e.find('\n') == std::string::npos; };
    SUBCASE("unknown key lists the known keys of its level") {
        const std::string e = error_of(R"({"grid": {"ress": [8, 8]}, )" + k_sphere + "}");
        CHECK(one_line(e));
        CHECK(contains(e, "'grid.ress'"));
        CHECK(contains(e, "res, size, walls"));
        CHECK(contains(error_of("{\"fluid\": {\"viscosity\": 1}, " + k_sphere + "}"), "rho_liquid"));
        CHECK(contains(error_of("{\"colour\": 1, " + k_sphere + "}"), "dim, name, grid"));
    }
    SUBCASE("wrong type names the path and the expected type") {
        const std::string e = error_of(R"({"source": {"sphere": {"center": [0.5, 0.5], "radius": "big"}}})");
        CHECK(one_line(e));
        CHECK(contains(e, "'source.sphere.radius'"));
        CHECK(contains(e, "expected a number"));
        CHECK(contains(error_of("{\"output\": {\"masks\": 1}, " + k_sphere + "}"), "expected true or false"));
        CHECK(contains(error_of("{\"time\": {\"frames\": 2.5}, " + k_sphere + "}"), "expected an integer"));
        CHECK(contains(error_of("{\"fluid\": [], " + k_sphere + "}"), "expected an object"));
        CHECK(contains(error_of("{\"fluid\": {\"gravity\": [0, 1, 2]}, " + k_sphere + "}"), "array of 2 numbers"));
        CHECK(contains(error_of("{\"fluid\": {\"model\": \"water\"}, " + k_sphere + "}"), "\"free_surface\" | \"two_phase\""));
    }
    SUBCASE("invalid JSON reports line and column") {
        const std::string e = error_of("{\n  \"dim\": 2,\n  \"grid\": {\"res\": [8, 8],}\n}");
        CHECK(one_line(e));
        CHECK(contains(e, "line 3, column 26"));
    }
    SUBCASE("values out of range") {
        CHECK(contains(error_of("{\"grid\": {\"res\": [0, 8]}, " + k_sphere + "}"), "positive integers"));
        CHECK(contains(error_of("{\"grid\": {\"res\": [8, -8]}, " + k_sphere + "}"), "'grid.res'"));
        CHECK(contains(error_of("{\"grid\": {\"size\": [0, 1]}, " + k_sphere + "}"), "'grid.size'"));
        CHECK(contains(error_of("{\"grid\": {\"res\": [8, 16]}, " + k_sphere + "}"), "cubes"));
        CHECK(contains(error_of("{\"dim\": 3, \"grid\": {\"res\": [8, 8]}, " + k_sphere + "}"), "dim is 3"));
        CHECK(contains(error_of("{\"dim\": 4, " + k_sphere + "}"), "expected 2 or 3"));
        CHECK(contains(error_of("{\"fluid\": {\"rho_liquid\": -1000}, " + k_sphere + "}"), "'fluid.rho_liquid'"));
        CHECK(contains(error_of("{\"fluid\": {\"rho_air\": -1}, " + k_sphere + "}"), "'fluid.rho_air'"));
        CHECK(contains(error_of("{\"time\": {\"fps\": 0}, " + k_sphere + "}"), "'time.fps'"));
        CHECK(contains(error_of("{\"time\": {\"cfl\": -1}, " + k_sphere + "}"), "'time.cfl'"));
        CHECK(contains(error_of("{\"output\": {\"every\": 0}, " + k_sphere + "}"), "'output.every'"));
        CHECK(contains(error_of("{\"time\": {\"frames\": 2}, \"output\": {\"every\": 3}, " + k_sphere + "}"),
                       "no frame would be written"));
        CHECK(contains(error_of(R"({"source": {"sphere": {"center": [0.5, 0.5], "radius": 0}}})"), "radius"));
        CHECK(contains(error_of(R"({"source": {"box": {"min": [0.5, 0.5], "max": [0.4, 0.6]}}})"), "max > min"));
        CHECK(contains(error_of("{\"control\": {\"k_out\": -1}, " + k_sphere + "}"), "'control.k_out'"));
        CHECK(contains(error_of("{\"control\": {\"match_volume\": true}, " + k_sphere + "}"), "false"));
    }
    SUBCASE("shapes") {
        CHECK(contains(error_of("{}"), "'source' is missing"));
        CHECK(contains(error_of(R"({"source": []})"), "non-empty list"));
        CHECK(contains(error_of(R"({"source": {"sphere": {"center": [0.5, 0.5], "radius": 0.1}, "pool": {"height": 1}}})"),
                       "exactly one"));
        CHECK(contains(error_of(R"({"source": {"pool": {"height": 0.3}, "subtract": true}})"), "first shape"));
        CHECK(contains(error_of(R"({"source": [{"pool": {"height": 0.3}}, {"cube": 1}]})"), "'source[1].cube'"));
    }
    SUBCASE("fluid properties") {
        CHECK(error_of("{\"fluid\": {\"model\": \"two_phase\", \"sigma\": 0.07, \"mu_liquid\": 1e-3, \"mu_air\": 1.8e-5}, " +
                       k_sphere + "}") == "");
        CHECK(contains(error_of("{\"fluid\": {\"model\": \"two_phase\", \"rho_air\": 0}, " + k_sphere + "}"), "rho_air"));
        CHECK(contains(error_of("{\"fluid\": {\"model\": \"two_phase\", \"rho_air\": 0.01}, " + k_sphere + "}"), "beyond 1e4"));
        CHECK(contains(error_of("{\"fluid\": {\"sigma\": -1}, " + k_sphere + "}"), "'fluid.sigma'"));
        CHECK(contains(error_of("{\"fluid\": {\"mu_liquid\": -1}, " + k_sphere + "}"), "'fluid.mu_liquid'"));
        CHECK(contains(error_of("{\"fluid\": {\"gfm\": \"best\"}, " + k_sphere + "}"), "modified"));
    }
    SUBCASE("later issues say so") {
        CHECK(contains(error_of("{\"target\": {\"mesh\": \"spot.obj\"}, " + k_sphere + "}"), "'target.mesh'"));
        CHECK(contains(error_of("{\"tracker\": {\"enabled\": true}, " + k_sphere + "}"), "only null"));
        CHECK(contains(error_of("{\"fluid\": {\"velocity\": \"rotation\"}, " + k_sphere + "}"), "kinematic"));
        CHECK(error_of("{\"control_mesh\": null, \"tracker\": null, \"waves\": null, \"target\": null, " + k_sphere +
                       "}") == "");
    }
}

TEST_CASE("scene: image, sketch and text items, and bubble mode's rules") {
    const std::string star = std::string(AQ_SOURCE_DIR) + "/scenes/images/star.png";
    const SceneConfig c = parse_text(R"({"source": {"text": "2007", "font_scale": 0.8}, "target": {"image": ")" + star +
                                     R"(", "threshold": 100, "invert": false, "fit": "fill", "margin": 0}})");
    REQUIRE(c.d2.target.size() == 1);
    REQUIRE(c.d2.target[0].picture.has_value());
    CHECK(c.d2.target[0].picture->kind == PictureItem::Kind::Image);
    CHECK(c.d2.target[0].picture->image.threshold == 100.0);
    CHECK(c.d2.target[0].picture->image.place.fit == aq::sim2d::Fit::Fill);
    CHECK(c.d2.source[0].picture->text.text == "2007");
    CHECK(c.d2.source[0].picture->text.font_scale == 0.8);
    const SceneConfig again = parse_scene(Json::parse(scene_to_string(c)), "resolved", "other");
    CHECK(scene_to_json(again) == scene_to_json(c));  // the resolved scene keeps the absolute path
    // Relative paths resolve against the scene file's folder.
    const SceneConfig s = load_scene(std::string(AQ_SOURCE_DIR) + "/scenes/star_2d.json");
    CHECK(s.d2.target[0].picture->image.path == std::filesystem::path(star).lexically_normal().string());

    const SceneConfig k = parse_text(R"({"source": {"sketch": ")" + star + R"(", "invert": true}})");
    CHECK(k.d2.source[0].picture->kind == PictureItem::Kind::Sketch);  // a sketch is an image of strokes
    CHECK(k.d2.source[0].picture->image.invert);
    CHECK(contains(error_of(R"({"source": {"image": "no_such.png"}})"), "'source.image'"));
    CHECK(contains(error_of(R"({"source": {"image": "no_such.png"}})"), "not found"));
    CHECK(contains(error_of(R"({"source": {"image": ")" + star + R"(", "threshold": 300}})"), "0..255"));
    CHECK(contains(error_of(R"({"source": {"image": ")" + star + R"(", "threshold": "mean"}})"), "otsu"));
    CHECK(contains(error_of(R"({"source": {"image": ")" + star + R"(", "fit": "stretch"}})"), "contain"));
    CHECK(contains(error_of(R"({"source": {"text": ""}})"), "non-empty"));
    CHECK(contains(error_of(R"({"source": {"text": "A", "colour": 1}})"), "font_scale"));  // the known keys
    CHECK(contains(error_of(R"({"grid": {"res": [8, 8, 8]}, "source": {"text": "A"}})"), "2D"));
    CHECK(contains(error_of(R"({"source": {"text": "A", "box": {"min": [0, 0], "max": [1, 1]}}})"), "both"));
    // Bubble mode: two-phase only, and volume matching cannot scale bubbles.
    CHECK(contains(error_of("{\"control\": {\"phase\": \"air\"}, " + k_sphere + "}"), "two_phase"));
    const std::string tp = R"("fluid": {"model": "two_phase"}, )";
    CHECK(parse_text("{" + tp + R"("control": {"phase": "air"}, )" + k_sphere + "}").control.match_volume ==
          MatchVolume::Target);
    CHECK(contains(error_of("{" + tp + R"("control": {"phase": "air", "match_volume": "source"}, )" + k_sphere + "}"),
                   "bubble mode"));
}

TEST_CASE("scene: control keys are kept with their documented values") {
    const SceneConfig c = parse_text("{\"control\": {\"method\": \"feedback\", \"inside_law\": \"negative_tension\", "
                                     "\"sigma_c\": 0.5, \"j_max\": 300, \"damping\": 4, \"match_volume\": \"target\", "
                                     "\"k_ext\": 10, \"k_s\": 20, \"k_v\": 3, \"ramp_time\": 0}, " + k_sphere + "}");
    CHECK(c.control.method == ControlMethod::Feedback);
    CHECK(c.control.inside_law == InsideLaw::NegativeTension);
    CHECK(c.control.j_max.value() == 300);
    CHECK(c.control.damping.value() == 4);
    CHECK(c.control.match_volume == MatchVolume::Target);
    CHECK(c.control.k_v == 3);
    const Json j = scene_to_json(c);
    CHECK(j["control"]["j_max"] == 300.0);
    CHECK(j["control"]["damping"] == 4.0);
    CHECK(j["control"]["match_volume"] == "target");
}

TEST_CASE("scene: the memory estimate is checked against the budget") {
    const SceneConfig big = parse_text("{\"grid\": {\"res\": [100000, 100000]}, " + k_sphere + "}");
    CHECK(estimate_memory_bytes(big) >= 1e10 * k_bytes_per_cell);
    {
        EnvGuard env("AQ_MEMORY_BUDGET_MB", nullptr);
        CHECK(memory_budget_bytes() > 0);
        CHECK_THROWS_AS(check_memory(big), ResourceError);
    }
    const SceneConfig small = parse_text("{\"grid\": {\"res\": [128, 128]}, " + k_sphere + "}");
    {
        EnvGuard env("AQ_MEMORY_BUDGET_MB", "1");
        CHECK(memory_budget_bytes() == 1024.0 * 1024.0);
        try {
            check_memory(small);
            FAIL("expected a ResourceError");
        } catch (const ResourceError& e) {
            CHECK(contains(e.what(), "needs an estimated"));
            CHECK(contains(e.what(), "AQ_MEMORY_BUDGET_MB"));
        }
    }
    {
        EnvGuard env("AQ_MEMORY_BUDGET_MB", "1000");
        CHECK_NOTHROW(check_memory(small));
    }
    {
        EnvGuard env("AQ_MEMORY_BUDGET_MB", "lots");
        CHECK_THROWS_AS(memory_budget_bytes(), InputError);
    }
}

TEST_CASE("scene output: metrics.csv columns and empty NaN fields, summary keys") {
    CHECK(std::string(k_metrics_header) ==
          "step,t,dt,volume,volume_error_pct,iou_target,shape_error,max_div,cg_iters,cg_residual,kinetic_energy,"
          "ms_advect,ms_reinit,ms_control,ms_solve,ms_tracker,ms_total,theta_clamps,max_speed");
    aq::StepMetrics m;
    m.step = 7;
    m.t = 0.5;
    m.dt = 0.01;
    m.volume = 0.125;
    m.cg_iters = 12;
    m.ms_total = 3.5;
    const std::string row = metrics_csv_row(m);
    CHECK(row.substr(0, 16) == "7,0.5,0.01,0.125");
    CHECK(contains(row, ",0,,,"));  // volume_error_pct, then the NaN iou_target and shape_error
    std::vector<std::string> fields;
    std::stringstream ss(row);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    CHECK(fields.size() == 19);
    CHECK(fields[8] == "12");

    RunInfo info;
    info.name = "x";
    const Json s = summary_json({m, m}, info);
    for (const char* key : {"iou_target", "volume_error_pct", "steps", "frames", "wall_s", "ms_per_step",
                            "control_cost_pct", "max_div", "mean_cg_iters", "version", "ms_setup", "ms_totals"})
        CHECK_MESSAGE(s.contains(key), key);
    CHECK(s["iou_target"].is_null());
    CHECK(s["steps"] == 2);
    CHECK(s["ms_per_step"] == doctest::Approx(3.5));
    CHECK(s["ms_totals"]["total"] == doctest::Approx(7.0));
    m.iou_target = 0.9;
    info.has_target = true;
    CHECK(summary_json({m}, info)["iou_target"] == doctest::Approx(0.9));
}

TEST_CASE("scene: level_set switches the particle level set, the reinitialization interval and the advection") {
    const SceneConfig d = parse_text("{" + k_sphere + "}");
    CHECK(d.d2.params.particles.enabled);
    CHECK(d.d2.params.level_set.reinit_every == aq::LevelSetParams{}.reinit_every);
    CHECK(d.d2.params.cfl == aq::SolverParams<2>{}.cfl);  // the scene's default is the solver's
    const SceneConfig c = parse_text("{" + k_sphere + R"(, "level_set": {"particles": false, "reinit_every": 1, "advection": "maccormack"}})");
    CHECK_FALSE(c.d2.params.particles.enabled);
    CHECK(c.d2.params.level_set.reinit_every == 1);
    CHECK(c.d2.params.level_set.maccormack);
    const SceneConfig again = parse_scene(Json::parse(scene_to_string(c)), "resolved", "other");
    CHECK(scene_to_json(again) == scene_to_json(c));
    CHECK(error_of("{" + k_sphere + R"(, "level_set": {"reinit_every": 0}})").find("reinit_every") != std::string::npos);
    CHECK(error_of("{" + k_sphere + R"(, "level_set": {"advection": "spline"}})").find("maccormack") != std::string::npos);
    CHECK(error_of("{" + k_sphere + R"(, "level_set": {"particle": true}})").find("particles") != std::string::npos);
}

TEST_CASE("scene: \"pressure\" chooses the solver (multigrid by default, mic0) and its tolerance") {
    const SceneConfig d = parse_text("{" + k_sphere + "}");
    CHECK(d.d2.params.pressure.solver == aq::PressureSolver::Multigrid);
    CHECK(d.d2.params.pressure.tol == 1e-6);
    const SceneConfig c = parse_text("{" + k_sphere + R"(, "pressure": {"solver": "mic0", "tol": 1e-8}})");
    CHECK(c.d2.params.pressure.solver == aq::PressureSolver::Mic0);
    CHECK(c.d3.params.pressure.solver == aq::PressureSolver::Mic0);
    CHECK(c.d2.params.pressure.tol == 1e-8);
    CHECK(scene_to_json(c)["pressure"]["solver"] == "mic0");
    const std::string bad = error_of("{" + k_sphere + R"(, "pressure": {"solver": "jacobi"}})");
    CHECK(bad.find("multigrid") != std::string::npos);
    CHECK(bad.find("mic0") != std::string::npos);
    CHECK(error_of("{" + k_sphere + R"(, "pressure": {"tol": 2}})").find("tol") != std::string::npos);
}
