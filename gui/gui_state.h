// What the window keeps between frames: the scene being edited (the parameter structs the panels
// bind to), view settings, the sketch canvases and export settings. Simulation state lives in
// SimWorker's Session; this is only what the user is editing and looking at.
#pragma once
#include "scene.h"
#include "sim_worker.h"
#include "camera3d.h"
#include "sketch_canvas.h"
#include "view_image.h"

#include <future>
#include <optional>
#include <string>
#include <vector>

namespace aq::gui {

enum class Brush { Off, Target, Source };

struct SketchState {
    sim2d::SketchCanvas target{512, 512}, source{512, 512};
    bool target_painted = false;       // the target canvas replaces the scene's target (live)
    bool source_painted = false;       // the source canvas replaces the scene's source (at Reset)
    Brush brush = Brush::Off;
    bool brush_chosen = false;         // the Sketch tab sets the target brush the first time it opens
    bool eraser = false;
    float radius_px = 10;              // canvas pixels
    std::string image_path;            // Load image
    std::string save_path = "sketch.png";
    unsigned sent_revision = 0;        // the target canvas revision the worker has
    double last_sent = 0;              // s, wall clock of the last SDF job
    std::future<std::optional<CellField<2>>> job;  // the target SDF being computed
    unsigned generation = 0;           // increases when the canvases are replaced or forgotten
    unsigned job_generation = 0;       // the generation `job` was started for (older results are dropped)
    unsigned reset_revision = 0;       // the target canvas revision the last Reset built in
    bool stroke_active = false;
    Vec<2> last_point = Vec<2>::Zero(); // canvas pixels of the previous mouse sample
};

// The 3D view's camera and what it shows (gui/viewport3d.h).
struct View3DState {
    Camera3D camera;
    bool fitted = false;               // the camera has been fitted to this scene's domain
    bool target = true;                // the target, translucent
    bool jump = true;                  // the surface coloured by J
    SliceRequest slice;                // the slice plane (field None: no slice) and particles
    std::string camera_text;           // --camera, applied after the first fit
};

// The Morph tab (gui/panel_morph.cpp): keyframes, the morph computed off the window's thread, and
// the frame shown in the view.
struct MorphResultView {
    int dim = 2;
    std::vector<SimplexMesh<2>> frames2;
    std::vector<SimplexMesh<3>> frames3;
    std::vector<float> error_pct, linear_error_pct;  // per frame, against the goal volume
    int rounds = 0;
    double ms_round = 0;
    std::string error;                               // why it failed ("" : it did not)
};
struct MorphState {
    std::vector<std::string> keys{"", ""};
    int inbetweens = 30;
    int method = 0;                    // 0 volume, 1 linear
    int max_rounds = 6;                // re-linearization rounds at most
    std::future<MorphResultView> job;
    std::optional<MorphResultView> result;
    bool show = false;                 // the morph frame replaces the liquid in the view
    bool play = false;
    int frame = 0;
    double last_advance = 0;           // s, ImGui time of the last frame step while playing
    unsigned generation = 0;           // increases with every result (the 3D view re-uploads)
};


// The Sketch tab's "Target mesh" picker of a 3D scene.
struct MeshPick {
    std::string path = "meshes/spot.obj";
    int fit = 0;                       // 0 contain, 1 none
    float margin = 0.1f;
};

struct ExportState {
    std::string dir = "out/gui";
    int every = 1;
    bool clean = true;                 // the PNGs `aquaform run` writes (Session::write_frame)
    bool window = false;               // the whole window
    bool running = false;
    int window_written = 0;
};

// Rolling plots of the last steps' metrics (SPEC §9).
struct PlotHistory {
    std::vector<StepMetrics> steps;
    size_t seen = 0;                   // how many of the worker's steps are in `steps`
    unsigned session = 0;
    int window = 400;                  // steps shown
};

struct GuiState {
    app::SceneConfig scene;            // being edited; Reset builds the simulation from it
    std::string scene_path;            // the file field of Open / Save
    std::string loaded_path;           // what Reload reads: the scene last opened or saved ("" : the demo)
    bool needs_reset = false;          // an edit that only a Reset applies (resolution, model, ...)
    bool live_dirty = false;           // a live parameter changed: send live_params(scene) to the worker
    ViewOptions view;
    View3DState view3;
    SketchState sketch;
    MeshPick mesh_pick;
    MorphState morph;
    ExportState exports;
    PlotHistory plots;
    float speed = 0;                   // simulated s per wall s; 0: as fast as it goes
    std::string message;               // the status line (errors in red)
    bool message_is_error = false;
    bool reset_requested = false;      // panels ask; the main loop acts (R, the Reset button)
    bool awaiting_build = false;       // a Reset was sent; needs_reset clears once it has built
    bool reload_requested = false;

    void say(const std::string& text, bool error = false) {
        message = text;
        message_is_error = error;
    }
};

// The snapshot the view draws: the simulation's, or with the Morph tab's frame in place of the
// liquid when it is shown (3D: the frames in their own box; 2D: `outline` gets the polyline).
Snapshot shown_snapshot(const GuiState& s, const Snapshot& snap, std::vector<Vec<2>>& outline);

// The live part of a scene's parameters (what SimWorker::set_live takes).
LiveParams live_params(const app::SceneConfig& scene);

// The edited scene with the painted canvases as sketch items, saved as DIR/STEM_target.png and
// DIR/STEM_source.png (DIR created), validated by the scene parser as a file would be: Reset
// builds from it and Save writes it. InputError when a canvas is empty or a value is invalid.
app::SceneConfig scene_with_sketches(const GuiState& s, const std::string& dir, const std::string& stem);

// New empty canvases with the domain's aspect, about 512 pixels along the longer side.
void fit_canvases(GuiState& s);

}  // namespace aq::gui
