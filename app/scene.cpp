// Scene files: validation with defaults (INTERFACE.md "Scene files"), the resolved dump, the memory check.
#include "scene.h"

#include "json_reader.h"
#include "scene_meshes.h"
#include "scene_pictures.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace aq::app {
namespace {

const std::vector<std::string> k_top_keys = {"dim",     "name",         "grid",    "fluid", "source", "target",
                                             "control", "control_mesh", "tracker", "waves", "time",   "output",
                                             "level_set", "pressure"};
const std::vector<std::string> k_axes = {"x", "y", "z"};

const std::vector<std::pair<std::string, FluidModel>> k_models = {
    {"free_surface", FluidModel::FreeSurface}, {"two_phase", FluidModel::TwoPhase}, {"kinematic", FluidModel::Kinematic}};
const std::vector<std::pair<std::string, GfmVariant>> k_gfms = {
    {"variable", GfmVariant::Variable}, {"classic", GfmVariant::Classic}, {"modified", GfmVariant::Modified}};
const std::vector<std::pair<std::string, WallType>> k_walls = {
    {"free_slip", WallType::FreeSlip}, {"no_slip", WallType::NoSlip}, {"open", WallType::Open}};
const std::vector<std::pair<std::string, KinematicField>> k_fields = {
    {"rotation", KinematicField::Rotation}, {"deformation", KinematicField::Deformation}};
const std::vector<std::pair<std::string, ControlMethod>> k_methods = {{"jump", ControlMethod::Jump},
                                                                      {"potential", ControlMethod::Potential},
                                                                      {"feedback", ControlMethod::Feedback},
                                                                      {"none", ControlMethod::None}};
const std::vector<std::pair<std::string, ControlPhase>> k_phases = {{"liquid", ControlPhase::Liquid},
                                                                    {"air", ControlPhase::Air}};
const std::vector<std::pair<std::string, InsideLaw>> k_laws = {{"linear", InsideLaw::Linear},
                                                               {"negative_tension", InsideLaw::NegativeTension}};

const std::vector<std::string> k_kinds = {"box", "sphere", "ellipsoid", "pool"};
const std::vector<std::string> k_picture_kinds = {"image", "text", "sketch"};

template <int D> Vec<D> to_vec(const std::vector<double>& v) {
    Vec<D> x;
    for (int a = 0; a < D; ++a) x[a] = v[size_t(a)];
    return x;
}
template <int D> Json vec_json(const Vec<D>& x) {
    Json j = Json::array();
    for (int a = 0; a < D; ++a) j.push_back(x[a]);
    return j;
}
template <int D> bool all_positive(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return x > 0; });
}

template <int D>
SceneItem<D> parse_shape_item(const std::string& origin, const std::string& base_dir, const Json& item,
                              const std::string& path) {
    if (item.is_object()) {
        if (item.contains("mesh")) {
            for (const auto& other : k_kinds)
                if (item.contains(other))
                    throw InputError(origin + ": key '" + path + "': has both 'mesh' and '" + other +
                                     "'; use a list for several shapes");
            SceneItem<D> s;
            s.mesh = parse_mesh_item(origin, base_dir, item, path, s.subtract);
            return s;
        }
        for (const auto& kind : k_picture_kinds) {
            if (!item.contains(kind)) continue;
            if (D != 2)
                throw InputError(origin + ": key '" + path + "." + kind + "': " + kind +
                                 " items are 2D; in 3D use mesh, box, sphere, ellipsoid or pool");
            for (const auto& other : k_kinds)
                if (item.contains(other))
                    throw InputError(origin + ": key '" + path + "': has both '" + kind + "' and '" + other +
                                     "'; use a list for several shapes");
            SceneItem<D> s;
            s.picture = parse_picture(origin, base_dir, item, kind, path, s.subtract);
            return s;
        }
    }
    std::vector<std::string> known = k_kinds;
    known.push_back("subtract");
    const ObjectReader r(origin, item, path, known);
    std::vector<std::string> present;
    for (const auto& kind : k_kinds)
        if (item.contains(kind)) present.push_back(kind);
    if (present.size() != 1)
        throw InputError(origin + ": key '" + path + "' = " + brief(item) +
                         ": expected exactly one of box, sphere, ellipsoid, pool, mesh" + std::string(D == 2 ? ", image, text, sketch" : "") + " (plus \"subtract\"); "
                         "use a list for several shapes");
    SceneItem<D> s;
    s.subtract = r.boolean("subtract", false);
    const std::string& kind = present.front();
    const std::string sub = r.path_of(kind);
    if (kind == "box") {
        const ObjectReader b(origin, item[kind], sub, {"min", "max"});
        const auto lo = b.numbers("min", D), hi = b.numbers("max", D);
        for (int a = 0; a < D; ++a) b.require(lo[size_t(a)] < hi[size_t(a)], "max", "expected max > min on every axis");
        s.kind = Shape<D>::Kind::Box;
        s.a = to_vec<D>(lo);
        s.b = to_vec<D>(hi);
    } else if (kind == "sphere") {
        const ObjectReader b(origin, item[kind], sub, {"center", "radius"});
        s.kind = Shape<D>::Kind::Sphere;
        s.a = to_vec<D>(b.numbers("center", D));
        if (!b.has("radius")) b.fail("radius", "missing; expected a radius in metres > 0");
        s.radius = b.number("radius", 0);
        b.require(s.radius > 0, "radius", "expected a radius in metres > 0");
    } else if (kind == "ellipsoid") {
        const ObjectReader b(origin, item[kind], sub, {"center", "radii"});
        s.kind = Shape<D>::Kind::Ellipsoid;
        s.a = to_vec<D>(b.numbers("center", D));
        const auto radii = b.numbers("radii", D);
        b.require(all_positive<D>(radii), "radii", "expected radii in metres > 0");
        s.b = to_vec<D>(radii);
    } else {
        const ObjectReader b(origin, item[kind], sub, {"height"});
        s.kind = Shape<D>::Kind::Pool;
        if (!b.has("height")) b.fail("height", "missing; expected the pool's surface height y in metres > 0");
        s.height = b.number("height", 0);
        b.require(s.height > 0, "height", "expected the pool's surface height y in metres > 0");
    }
    return s;
}

template <int D>
std::vector<SceneItem<D>> parse_shapes(const std::string& origin, const std::string& base_dir, const Json& j,
                                       const std::string& path) {
    std::vector<SceneItem<D>> shapes;
    if (j.is_array()) {
        if (j.empty())
            throw InputError(origin + ": key '" + path + "' = []: expected a shape or a non-empty list of shapes");
        for (size_t i = 0; i < j.size(); ++i)
            shapes.push_back(parse_shape_item<D>(origin, base_dir, j[i], path + "[" + std::to_string(i) + "]"));
    } else {
        shapes.push_back(parse_shape_item<D>(origin, base_dir, j, path));
    }
    if (shapes.front().subtract)
        throw InputError(origin + ": key '" + path + (j.is_array() ? "[0]" : "") +
                         ".subtract': the first shape cannot be subtracted (there is nothing to cut it from)");
    return shapes;
}

template <int D> Json shape_json(const SceneItem<D>& s) {
    Json item;
    if (s.picture || s.mesh) {
        item = s.picture ? picture_json(*s.picture) : mesh_item_json(*s.mesh);
        if (s.subtract) item["subtract"] = true;
        return item;
    }
    using Kind = typename Shape<D>::Kind;
    switch (s.kind) {
    case Kind::Box: item["box"] = {{"min", vec_json<D>(s.a)}, {"max", vec_json<D>(s.b)}}; break;
    case Kind::Sphere: item["sphere"] = {{"center", vec_json<D>(s.a)}, {"radius", s.radius}}; break;
    case Kind::Ellipsoid: item["ellipsoid"] = {{"center", vec_json<D>(s.a)}, {"radii", vec_json<D>(s.b)}}; break;
    case Kind::Pool: item["pool"] = {{"height", s.height}}; break;
    }
    if (s.subtract) item["subtract"] = true;
    return item;
}

template <int D> Json shapes_json(const std::vector<SceneItem<D>>& shapes) {
    if (shapes.empty()) return nullptr;
    if (shapes.size() == 1) return shape_json<D>(shapes.front());
    Json list = Json::array();
    for (const auto& s : shapes) list.push_back(shape_json<D>(s));
    return list;
}

// The parts of the scene whose types depend on D: walls, fluid, shapes.
template <int D> void parse_dim_part(const ObjectReader& top, const Json& scene, SceneConfig& c) {
    const std::string& origin = top.origin();
    SceneDim<D>& part = c.part<D>();
    const Json empty = Json::object();

    const Json* grid = top.find("grid");
    const Json* walls = grid && grid->is_object() && grid->contains("walls") ? &(*grid)["walls"] : nullptr;
    if (walls && !walls->is_null()) {
        const ObjectReader w(origin, *walls, "grid.walls", std::vector<std::string>(k_axes.begin(), k_axes.begin() + D));
        for (int a = 0; a < D; ++a)
            part.params.walls[size_t(a)] =
                enum_of(w.choice(k_axes[size_t(a)], "free_slip", words_of(k_walls)), k_walls);
    }

    const Json* fluid_json = top.find("fluid");
    const ObjectReader f(origin, fluid_json ? *fluid_json : empty, "fluid",
                         {"model", "rho_liquid", "rho_air", "sigma", "mu_liquid", "mu_air", "gravity", "gfm", "velocity",
                          "period"});
    FluidParams<D>& fl = part.params.fluid;
    fl.model = enum_of(f.choice("model", "free_surface", words_of(k_models)), k_models);
    fl.rho_liquid = f.number("rho_liquid", fl.rho_liquid);
    f.require(fl.rho_liquid > 0, "rho_liquid", "expected a density in kg/m^3 > 0");
    fl.rho_air = f.number("rho_air", fl.rho_air);
    f.require(fl.rho_air >= 0, "rho_air", "expected a density in kg/m^3 >= 0");
    if (fl.model == FluidModel::TwoPhase) {
        // The GFM system stays solvable up to about 1e4:1 in double precision (SPEC §1: up to 1000:1).
        f.require(fl.rho_air > 0, "rho_air", "the two-phase model needs an air density in kg/m^3 > 0");
        const Real ratio = std::max(fl.rho_liquid / fl.rho_air, fl.rho_air / fl.rho_liquid);
        f.require(ratio <= 1e4, "rho_air",
                  "density ratio rho_liquid/rho_air of " + std::to_string(ratio) + " is beyond 1e4; expected 1e-4..1e4");
    }
    fl.sigma = f.number("sigma", fl.sigma);
    f.require(fl.sigma >= 0, "sigma", "expected a surface tension in N/m >= 0");
    fl.mu_liquid = f.number("mu_liquid", fl.mu_liquid);
    f.require(fl.mu_liquid >= 0, "mu_liquid", "expected a dynamic viscosity in Pa s >= 0");
    fl.mu_air = f.number("mu_air", fl.mu_air);
    f.require(fl.mu_air >= 0, "mu_air", "expected a dynamic viscosity in Pa s >= 0");
    fl.gravity = to_vec<D>(f.numbers("gravity", D, std::vector<double>(size_t(D), 0.0)));
    fl.gfm = enum_of(f.choice("gfm", "variable", words_of(k_gfms)), k_gfms);
    f.require(fl.gfm == GfmVariant::Variable || fl.model == FluidModel::TwoPhase, "gfm",
              "the GFM variants differ only in the two-phase model; use fluid.model \"two_phase\" or \"variable\"");
    if (fl.model == FluidModel::Kinematic)
        for (const char* key : {"sigma", "mu_liquid", "mu_air"})
            f.require(f.number(key, 0) == 0, key, "a prescribed (kinematic) flow has no forces; use 0 or remove it");
    if (fl.model == FluidModel::TwoPhase)
        for (int a = 0; a < D; ++a)
            f.require(part.params.walls[size_t(a)] != WallType::Open, "model",
                      "open sides (grid.walls) are not supported with \"two_phase\" yet: the air beyond would need "
                      "its hydrostatic pressure; make them \"free_slip\" or \"no_slip\"");
    const bool kinematic = fl.model == FluidModel::Kinematic;
    for (const char* key : {"velocity", "period"})
        f.require(kinematic || !f.has(key), key, "only used with fluid.model \"kinematic\"; remove it");
    fl.velocity = enum_of(f.choice("velocity", "rotation", words_of(k_fields)), k_fields);
    fl.period = f.number("period", fl.period);
    f.require(fl.period > 0, "period", "expected a period in seconds > 0");

    if (!top.has("source"))
        throw InputError(origin + ": key 'source' is missing; every scene needs a source, e.g. "
                                  "{\"box\": {\"min\": [0, 0], \"max\": [0.25, 0.5]}}");
    part.source = parse_shapes<D>(origin, c.base_dir, scene["source"], "source");
    if (top.has("target") && !scene["target"].is_null())
        part.target = parse_shapes<D>(origin, c.base_dir, scene["target"], "target");
}

template <int D> void dump_dim_part(const SceneConfig& c, Json& j) {
    const SceneDim<D>& part = c.part<D>();
    Json walls;
    for (int a = 0; a < D; ++a) walls[k_axes[size_t(a)]] = word_of(part.params.walls[size_t(a)], k_walls);
    j["grid"]["walls"] = walls;
    const FluidParams<D>& fl = part.params.fluid;
    Json f;
    f["model"] = word_of(fl.model, k_models);
    f["rho_liquid"] = fl.rho_liquid;
    f["rho_air"] = fl.rho_air;
    f["sigma"] = fl.sigma;
    f["mu_liquid"] = fl.mu_liquid;
    f["mu_air"] = fl.mu_air;
    f["gravity"] = vec_json<D>(fl.gravity);
    f["gfm"] = word_of(fl.gfm, k_gfms);
    if (fl.model == FluidModel::Kinematic) {
        f["velocity"] = word_of(fl.velocity, k_fields);
        f["period"] = fl.period;
    }
    j["fluid"] = f;
    j["source"] = shapes_json<D>(part.source);
    j["target"] = shapes_json<D>(part.target);
}

// After the fluid block: bubble mode depends on the fluid model.
void parse_control(const ObjectReader& top, SceneConfig& c) {
    const Json empty = Json::object();
    const Json* json = top.find("control");
    const ObjectReader r(top.origin(), json ? *json : empty, "control",
                         {"method", "phase", "k_out", "k_in", "inside_law", "sigma_c", "j_max", "ramp_time", "damping",
                          "match_volume", "k_ext", "k_s", "k_v"});
    ControlConfig& k = c.control;
    k.method = enum_of(r.choice("method", "jump", words_of(k_methods)), k_methods);
    k.phase = enum_of(r.choice("phase", "liquid", words_of(k_phases)), k_phases);
    // Bubble mode needs air with a velocity of its own, and volume matching cannot scale bubbles.
    const bool bubbles = k.phase == ControlPhase::Air;
    const FluidModel model = c.dim == 2 ? c.d2.params.fluid.model : c.d3.params.fluid.model;
    r.require(!bubbles || model == FluidModel::TwoPhase, "phase",
              "bubble mode (\"air\") controls enclosed air, which needs fluid.model \"two_phase\"");
    if (bubbles) k.match_volume = MatchVolume::Target;  // its default (SPEC §3 scales a liquid source only)
    k.inside_law = enum_of(r.choice("inside_law", "linear", words_of(k_laws)), k_laws);
    auto non_negative = [&r](const char* key, double& v) {
        v = r.number(key, v);
        r.require(v >= 0, key, "expected a number >= 0");
    };
    non_negative("k_out", k.k_out);
    non_negative("k_in", k.k_in);
    non_negative("sigma_c", k.sigma_c);
    non_negative("ramp_time", k.ramp_time);
    non_negative("k_ext", k.k_ext);
    non_negative("k_s", k.k_s);
    non_negative("k_v", k.k_v);
    if (r.has("j_max")) {
        const double v = r.number("j_max", 0);
        r.require(v > 0, "j_max", "expected a pressure clamp in Pa > 0, or null for none");
        k.j_max = v;
    }
    if (const Json* d = r.find("damping")) {
        if (!(d->is_string() && *d == "auto")) {
            r.require(d->is_number(), "damping", "expected \"auto\" or a rate in 1/s >= 0");
            const double v = r.number("damping", 0);
            r.require(v >= 0, "damping", "expected \"auto\" or a rate in 1/s >= 0");
            k.damping = v;
        }
    }
    if (const Json* m = r.find("match_volume")) {
        const std::string accepted = "expected \"source\", \"target\" or false";
        if (m->is_boolean()) {
            r.require(!m->get<bool>(), "match_volume", accepted);
            k.match_volume = MatchVolume::Off;
        } else {
            r.require(m->is_string() && (*m == "source" || *m == "target"), "match_volume", accepted);
            k.match_volume = *m == "source" ? MatchVolume::Source : MatchVolume::Target;
        }
        r.require(!bubbles || k.match_volume != MatchVolume::Source, "match_volume",
                  "\"source\" scales a liquid source; in bubble mode use \"target\" (the default there) or false");
    }
}

Json control_json(const ControlConfig& k) {
    Json j;
    j["method"] = word_of(k.method, k_methods);
    j["phase"] = word_of(k.phase, k_phases);
    j["k_out"] = k.k_out;
    j["k_in"] = k.k_in;
    j["inside_law"] = word_of(k.inside_law, k_laws);
    j["sigma_c"] = k.sigma_c;
    j["j_max"] = k.j_max ? Json(*k.j_max) : Json(nullptr);
    j["ramp_time"] = k.ramp_time;
    j["damping"] = k.damping ? Json(*k.damping) : Json("auto");
    j["match_volume"] = k.match_volume == MatchVolume::Off      ? Json(false)
                        : k.match_volume == MatchVolume::Source ? Json("source")
                                                                : Json("target");
    j["k_ext"] = k.k_ext;
    j["k_s"] = k.k_s;
    j["k_v"] = k.k_v;
    return j;
}

void parse_grid(const ObjectReader& top, SceneConfig& c) {
    const Json empty = Json::object();
    const Json* json = top.find("grid");
    const ObjectReader g(top.origin(), json ? *json : empty, "grid", {"res", "size", "walls"});
    const std::string dim = std::to_string(c.dim);
    const std::string expected = "expected an array of " + dim + " positive integers (cells per axis)";
    constexpr double max_res = 1 << 30;
    if (const Json* r = g.find("res")) {
        if (!r->is_array()) g.fail("res", expected);
        if (int(r->size()) != c.dim) g.fail("res", "has " + std::to_string(r->size()) + " entries but dim is " + dim);
        for (const auto& e : *r) {
            if (!e.is_number() || e.get<double>() != std::floor(e.get<double>())) g.fail("res", expected);
            if (e.get<double>() <= 0) g.fail("res", expected);
            if (e.get<double>() > max_res) g.fail("res", "expected at most 2^30 cells per axis");
            c.res.push_back(int(e.get<double>()));
        }
    } else {
        c.res.assign(size_t(c.dim), c.dim == 2 ? 256 : 64);  // INTERFACE.md sample; 3D kept affordable
    }
    c.size = g.numbers("size", c.dim, std::vector<double>(size_t(c.dim), 1.0));
    g.require(std::all_of(c.size.begin(), c.size.end(), [](double s) { return s > 0; }), "size",
              "expected lengths in metres > 0");
    const double h = c.size[0] / c.res[0];
    for (int a = 1; a < c.dim; ++a)
        g.require(std::fabs(c.size[size_t(a)] / c.res[size_t(a)] - h) <= 1e-9 * h, "size",
                  "cells must be cubes: size[i] / res[i] must be the same on every axis");
}

std::string format_bytes(double bytes) {
    const char* units[] = {"B", "KB", "MB", "GB", "TB", "PB"};
    int u = 0;
    while (bytes >= 1024 && u < 5) { bytes /= 1024; ++u; }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f %s", bytes, units[u]);
    return buf;
}

}  // namespace

template <int D> GridShape<D> SceneConfig::grid() const {
    IVec<D> r;
    for (int a = 0; a < D; ++a) r[a] = res[size_t(a)];
    return GridShape<D>(r, cell_size());
}
template GridShape<2> SceneConfig::grid<2>() const;
template GridShape<3> SceneConfig::grid<3>() const;

namespace {

// "level_set": the interface tracker's switches (SPEC §1 steps 2-3; docs/design.md says why the
// defaults are what they are).
template <int D>
void set_level_set(SolverParams<D>& p, bool particles, int reinit_every, bool high_order, const std::string& advection) {
    p.particles.enabled = particles;
    p.level_set.high_order = high_order;
    p.level_set.reinit_every = reinit_every;
    p.level_set.cubic_advection = advection == "cubic";
    p.level_set.maccormack = advection == "maccormack";
}

void parse_level_set(const ObjectReader& top, SceneConfig& c) {
    const Json empty = Json::object();
    const Json* ls = top.find("level_set");
    const ObjectReader r(c.file, ls ? *ls : empty, "level_set", {"particles", "reinit_every", "high_order", "advection"});
    const SolverParams<2> defaults;
    const bool particles = r.boolean("particles", defaults.particles.enabled);
    const int reinit = r.integer("reinit_every", defaults.level_set.reinit_every);
    r.require(reinit >= 1, "reinit_every", "expected a number of steps >= 1");
    const bool high_order = r.boolean("high_order", defaults.level_set.high_order);
    const std::string advection = r.choice("advection", "cubic", {"cubic", "linear", "maccormack"});
    set_level_set(c.d2.params, particles, reinit, high_order, advection);
    set_level_set(c.d3.params, particles, reinit, high_order, advection);
}

// "pressure": the projection's linear solver (docs/performance.md). MIC(0) is the baseline the
// multigrid is measured against, selectable so that a class can watch the iteration counts.
void parse_pressure(const ObjectReader& top, SceneConfig& c) {
    const Json empty = Json::object();
    const Json* pr = top.find("pressure");
    const ObjectReader r(c.file, pr ? *pr : empty, "pressure", {"solver", "tol"});
    const PressureParams defaults;
    const std::string solver = r.choice("solver", "multigrid", {"multigrid", "mic0"});
    const double tol = r.number("tol", defaults.tol);
    r.require(tol > 0 && tol < 1, "tol", "expected a relative residual in (0, 1), such as 1e-6");
    for (PressureParams* p : {&c.d2.params.pressure, &c.d3.params.pressure}) {
        p->solver = solver == "mic0" ? PressureSolver::Mic0 : PressureSolver::Multigrid;
        p->tol = tol;
    }
}

Json pressure_json(const PressureParams& p) {
    return {{"solver", p.solver == PressureSolver::Mic0 ? "mic0" : "multigrid"}, {"tol", p.tol}};
}

Json level_set_json(const SolverParams<2>& p) {
    const LevelSetParams& l = p.level_set;
    return {{"particles", p.particles.enabled}, {"reinit_every", l.reinit_every}, {"high_order", l.high_order},
            {"advection", l.maccormack ? "maccormack" : l.cubic_advection ? "cubic" : "linear"}};
}

}  // namespace

SceneConfig parse_scene(const Json& scene, const std::string& origin, const std::string& default_name,
                        const std::string& base_dir) {
    const ObjectReader top(origin, scene, "", k_top_keys);
    SceneConfig c;
    c.file = origin;
    c.base_dir = base_dir;
    c.name = top.string("name", default_name);
    top.require(!c.name.empty() && c.name.find('/') == std::string::npos && c.name != "." && c.name != "..", "name",
                "expected a non-empty name without '/' (it names the output folder)");

    // Without "dim", a three-entry grid.res means 3D.
    int res_len = 0;
    if (const Json* g = top.find("grid"); g && g->is_object() && g->contains("res") && (*g)["res"].is_array())
        res_len = int((*g)["res"].size());
    c.dim = top.integer("dim", res_len == 3 ? 3 : 2);
    top.require(c.dim == 2 || c.dim == 3, "dim", "expected 2 or 3");

    parse_grid(top, c);
    if (c.dim == 2) parse_dim_part<2>(top, scene, c); else parse_dim_part<3>(top, scene, c);
    parse_control(top, c);
    for (const char* later : {"control_mesh", "tracker", "waves"})
        top.require(!top.has(later), later, "not supported yet (it comes with a later issue); only null is accepted");

    const Json empty = Json::object();
    const Json* time = top.find("time");
    const ObjectReader t(origin, time ? *time : empty, "time", {"frames", "fps", "cfl"});
    c.time.frames = t.integer("frames", c.time.frames);
    t.require(c.time.frames >= 1, "frames", "expected a number of frames >= 1");
    c.time.fps = t.number("fps", c.time.fps);
    t.require(c.time.fps > 0, "fps", "expected frames per second > 0");
    const double cfl = t.number("cfl", SolverParams<2>{}.cfl);
    t.require(cfl > 0, "cfl", "expected a CFL number > 0 (1 to 3 is usual)");
    c.d2.params.cfl = c.d3.params.cfl = cfl;

    parse_level_set(top, c);
    parse_pressure(top, c);

    const Json* output = top.find("output");
    const ObjectReader o(origin, output ? *output : empty, "output", {"frames", "masks", "vdb", "every"});
    c.output.frames = o.boolean("frames", c.output.frames);
    c.output.masks = o.boolean("masks", c.output.masks);
    o.require(!c.output.masks || c.dim == 2, "masks", "masks are written in 2D only; use false in 3D");
    c.output.vdb = o.boolean("vdb", c.output.vdb);
    o.require(!c.output.vdb || c.dim == 3, "vdb", "OpenVDB level sets are written in 3D only; use false in 2D");
    c.output.every = o.integer("every", c.output.every);
    o.require(c.output.every >= 1, "every", "expected an integer >= 1");
    o.require(c.output.every <= c.time.frames, "every",
              "is more than time.frames = " + std::to_string(c.time.frames) + ", so no frame would be written");
    return c;
}

Json scene_to_json(const SceneConfig& c) {
    Json j;
    j["dim"] = c.dim;
    j["name"] = c.name;
    j["grid"] = {{"res", c.res}, {"size", c.size}};
    if (c.dim == 2) dump_dim_part<2>(c, j); else dump_dim_part<3>(c, j);
    j["control"] = control_json(c.control);
    j["control_mesh"] = nullptr;
    j["tracker"] = nullptr;
    j["waves"] = nullptr;
    j["time"] = {{"frames", c.time.frames}, {"fps", c.time.fps}, {"cfl", c.dim == 2 ? c.d2.params.cfl : c.d3.params.cfl}};
    j["level_set"] = level_set_json(c.d2.params);
    j["pressure"] = pressure_json(c.d2.params.pressure);
    j["output"] = {{"frames", c.output.frames}, {"masks", c.output.masks}, {"vdb", c.output.vdb}, {"every", c.output.every}};
    return j;
}

std::string scene_to_string(const SceneConfig& scene) { return dump_pretty(scene_to_json(scene)); }

SceneConfig load_scene(const std::string& path, const std::vector<std::string>& sets) {
    Json json = read_scene_file(path);
    apply_overrides(json, sets, path);
    const std::filesystem::path p(path);
    const std::string base = p.has_parent_path() ? p.parent_path().string() : ".";
    return parse_scene(json, path, p.stem().string(), base);
}

SceneConfig load_scene_text(const std::string& text, const std::string& name, const std::vector<std::string>& sets,
                            const std::string& base_dir) {
    const std::string origin = "<built-in scene " + name + ">";
    Json json = parse_json_text(text, origin);
    apply_overrides(json, sets, origin);
    return parse_scene(json, origin, name, base_dir);
}

double estimate_memory_bytes(const SceneConfig& scene) {
    double cells = 1;
    for (int r : scene.res) cells *= r;
    double bytes = cells * k_bytes_per_cell;
    if (scene.dim == 2) {  // the RGB frame and its conversions
        const double ppc = pixels_per_cell(scene.res[0]);
        bytes += 2 * 3 * cells * ppc * ppc;
    }
    return bytes;
}

double memory_budget_bytes() {
    if (const char* env = std::getenv("AQ_MEMORY_BUDGET_MB")) {
        char* end = nullptr;
        const double mb = std::strtod(env, &end);
        if (end == env || *end != '\0' || !(mb > 0) || !std::isfinite(mb))
            throw InputError(std::string("AQ_MEMORY_BUDGET_MB='") + env + "': expected a positive number of megabytes");
        return mb * 1024 * 1024;
    }
    double physical = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE));
    // In a container the cgroup limit, not the machine, is what an allocation runs into.
    std::ifstream cg("/sys/fs/cgroup/memory.max");
    std::string limit;
    if (cg >> limit && limit != "max") {
        const double v = std::strtod(limit.c_str(), nullptr);
        if (v > 0) physical = std::min(physical, v);
    }
    return 0.75 * physical;
}

void check_memory(const SceneConfig& scene) {
    const double need = estimate_memory_bytes(scene), budget = memory_budget_bytes();
    if (need <= budget) return;
    double cells = 1;
    for (int r : scene.res) cells *= r;
    std::string res;
    for (size_t a = 0; a < scene.res.size(); ++a) res += (a ? " x " : "") + std::to_string(scene.res[a]);
    char n_cells[32];
    std::snprintf(n_cells, sizeof n_cells, "%.3g", cells);
    const bool from_env = std::getenv("AQ_MEMORY_BUDGET_MB") != nullptr;
    throw ResourceError(scene.file + ": grid.res " + res + " (" + n_cells + " cells) needs an estimated " +
                        format_bytes(need) + " (" + std::to_string(int(k_bytes_per_cell)) +
                        " bytes a cell), more than the memory budget of " + format_bytes(budget) +
                        (from_env ? " (AQ_MEMORY_BUDGET_MB)" : " (75 % of physical memory; set AQ_MEMORY_BUDGET_MB to change it)") +
                        "; use a coarser grid.res");
}

std::vector<std::string> scene_warnings(const SceneConfig& scene) {
    std::vector<std::string> w;
    const FluidParams<2>& f2 = scene.d2.params.fluid;
    const FluidParams<3>& f3 = scene.d3.params.fluid;
    const bool tp = scene.dim == 2 ? f2.model == FluidModel::TwoPhase : f3.model == FluidModel::TwoPhase;
    const GfmVariant gfm = scene.dim == 2 ? f2.gfm : f3.gfm;
    const Real ratio = scene.dim == 2 ? f2.rho_liquid / f2.rho_air : f3.rho_liquid / f3.rho_air;
    // Measured (docs/validation.md): at 1000:1 the modified variant diverges on a tilted still
    // water and on a static drop; it is kept for teaching, not as a default.
    if (tp && gfm == GfmVariant::Modified && std::max(ratio, 1 / ratio) > 10)
        w.push_back(scene.file + ": fluid.gfm \"modified\" at a density ratio of " + std::to_string(int(std::lround(ratio))) +
                    ":1 diverges when the interface is oblique or curved (docs/validation.md); \"variable\" is exact");
    // SPEC §1: the negative-tension law amplifies short waves; it is capped at |J| <= k_in h.
    if (scene.has_target() && scene.control.method == ControlMethod::Jump &&
        scene.control.inside_law == InsideLaw::NegativeTension)
        w.push_back(scene.file + ": control.inside_law \"negative_tension\" amplifies short surface waves; it is "
                                 "capped at |J| <= k_in h = " + std::to_string(scene.control.k_in * scene.cell_size()) +
                    " Pa and may leave a ragged surface; \"linear\" is the stable law");
    return w;
}

}  // namespace aq::app
