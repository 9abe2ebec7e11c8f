// Scene files (INTERFACE.md "Scene files"): JSON -> validated, typed SceneConfig, and back.
#pragma once
#include "grid.h"
#include "params.h"
#include "shapes.h"
#include "target_image.h"

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace aq::app {

using Json = nlohmann::ordered_json;  // ordered so that the resolved scene.json reads like the input

// Bad input: a file, a scene key, a value (INTERFACE.md exit code 2). what() is one line.
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
    static constexpr int exit_code = 2;
};
// Out of resources: the grid would need more memory than allowed, or output cannot be written
// (exit code 3). what() is one line and gives the estimate.
struct ResourceError : std::runtime_error {
    using std::runtime_error::runtime_error;
    static constexpr int exit_code = 3;
};

// The "control" block: SPEC §3's parameters, owned by the solver's parameter structs.
using ControlConfig = ControlParams;

struct TimeConfig {
    int frames = 120;                  // the run lasts frames / fps seconds
    double fps = 30;                   // frames per second of simulated time
};

struct OutputConfig {
    bool frames = true;                // DIR/frames/%04d.png|.obj
    bool masks = false;                // DIR/masks/%04d.png (2D only)
    bool vdb = false;                  // DIR/frames/%04d.vdb, the level set for Blender and Houdini (3D only)
    int every = 1;                     // write every n-th frame; output frame n is at t = n every / fps
};

// A picture item of a source or target (2D; SPEC §4): turned into a signed distance by sim2d.
struct PictureItem {
    enum class Kind { Image, Text, Sketch };  // a sketch is an image of painted strokes
    Kind kind = Kind::Image;
    sim2d::ImageSpec image;            // image and sketch; the path is absolute once parsed
    sim2d::TextSpec text;
};

// A mesh item (SPEC §4): a triangle mesh file in 3D, closed OBJ polylines in 2D.
struct MeshItem {
    enum class Fit { Contain, None };  // contain: scaled and centred in the domain; none: metres as they are
    std::string path;                  // absolute once parsed
    Fit fit = Fit::Contain;
    double margin = 0.1;               // contain: a fraction of the domain on each side
};

// One item of a source or target list: an analytic shape, or (with `picture` or `mesh`) a
// picture or mesh whose Shape part carries only `subtract`.
template <int D> struct SceneItem : Shape<D> {
    std::optional<PictureItem> picture;
    std::optional<MeshItem> mesh;
};

// What depends on the dimension; only the part of SceneConfig::dim is filled.
template <int D> struct SceneDim {
    SolverParams<D> params;            // fluid, walls, cfl (the control is SceneConfig::control)
    std::vector<SceneItem<D>> source;  // never empty once parsed
    std::vector<SceneItem<D>> target;  // empty: no target
};

struct SceneConfig {
    std::string file;                  // where it came from, for messages ("<demo>" for embedded text)
    std::string base_dir;              // relative paths in the scene resolve against this
    std::string name;                  // default: the scene file's stem
    int dim = 2;
    std::vector<int> res;              // cells per axis, dim entries
    std::vector<double> size;          // metres per axis, dim entries
    ControlConfig control;
    TimeConfig time;
    OutputConfig output;
    SceneDim<2> d2;
    SceneDim<3> d3;

    template <int D> SceneDim<D>& part() {
        if constexpr (D == 2) return d2; else return d3;
    }
    template <int D> const SceneDim<D>& part() const {
        if constexpr (D == 2) return d2; else return d3;
    }
    bool has_target() const { return dim == 2 ? !d2.target.empty() : !d3.target.empty(); }
    // Cubic cells of h = size[0] / res[0], origin 0 (checked by the parser).
    template <int D> GridShape<D> grid() const;
    double cell_size() const { return size[0] / res[0]; }
};

// Reads a scene file; a missing file or invalid JSON (with line and column) is an InputError.
Json read_scene_file(const std::string& path);
// Parses JSON text; `origin` names it in messages.
Json parse_json_text(const std::string& text, const std::string& origin);

// Applies "--set KEY=VALUE" overrides: KEY a dotted path (numeric parts index lists), VALUE JSON,
// or a plain word read as a string. Objects on the path are created as needed.
void apply_overrides(Json& scene, const std::vector<std::string>& sets, const std::string& origin);

// Validates every key and fills in the defaults. `default_name` is used when there is no "name".
SceneConfig parse_scene(const Json& scene, const std::string& origin, const std::string& default_name,
                        const std::string& base_dir = ".");

// read_scene_file + apply_overrides + parse_scene, naming the scene after the file's stem.
SceneConfig load_scene(const std::string& path, const std::vector<std::string>& sets = {});
// The same for scene text (the embedded demo), named `name`; relative files resolve against base_dir.
SceneConfig load_scene_text(const std::string& text, const std::string& name,
                            const std::vector<std::string>& sets = {}, const std::string& base_dir = ".");

// Settings that are valid but known to misbehave, one line each, for the run to print as warnings.
std::vector<std::string> scene_warnings(const SceneConfig& scene);

// The resolved scene: every key with its value, so that parse_scene(scene_to_json(c)) == c.
Json scene_to_json(const SceneConfig& scene);
std::string scene_to_string(const SceneConfig& scene);  // pretty-printed, newline-terminated

// Pixels per cell of the 2D frame pictures: about 512 pixels across.
inline int pixels_per_cell(int nx) { return nx >= 512 ? 1 : 512 / nx; }

// Memory check, before anything is allocated: a conservative estimate for all solver fields
// against the budget (75 % of physical memory, or env AQ_MEMORY_BUDGET_MB).
constexpr double k_bytes_per_cell = 40 * sizeof(double);
double estimate_memory_bytes(const SceneConfig& scene);
double memory_budget_bytes();
void check_memory(const SceneConfig& scene);  // throws ResourceError with estimate and budget

}  // namespace aq::app
