// Session<D>: a scene, its solver and its outputs; the CLI runs it headless, the GUI steps the same one.
#pragma once
#include "grid_limits.h"
#include "liquid_solver.h"
#include "scene.h"
#include "step_metrics.h"

#include <string>
#include <vector>

namespace aq::app {

template <int D> class Session {
public:
    // Checks the memory budget, then builds the solver and the initial state (liquid from the
    // source shapes, velocity zero, optional target). Writes nothing. InputError when the source
    // (or target) holds no liquid inside the domain, ResourceError beyond the memory budget.
    explicit Session(const SceneConfig& scene);

    const SceneConfig& scene() const { return scene_; }
    LiquidSolver<D>& solver() { return solver_; }
    const LiquidSolver<D>& solver() const { return solver_; }

    int n_frames() const { return scene_.time.frames; }
    int frame() const { return frame_; }          // frames landed so far
    bool finished() const { return frame_ >= n_frames(); }
    Real time() const { return t_; }              // s; exactly n / fps once frame n has landed
    Real end_time() const { return frame_end_time(n_frames()); }
    Real frame_end_time(int n) const { return Real(n) / scene_.time.fps; }

    // One substep towards the end of the current frame: dt = min(max_dt, time left), with the last
    // two substeps of a frame split evenly rather than ending on a sliver. Returns true when the
    // frame has landed. Throws SimulationError whose message names the step.
    bool step();
    // Output frame number of the frame that just landed (INTERFACE.md: t = n every / fps), or 0
    // when output.every skips it.
    int output_index() const;

    const std::vector<StepMetrics>& metrics() const { return metrics_; }
    double ms_setup() const { return ms_setup_; }
    // Controlled volume over target volume after control.match_volume (SPEC §3); 0 without a target.
    double volume_ratio() const { return volume_ratio_; }
    // What the grid cannot hold of the target (grid_limits.h): its pieces, the source's, how many
    // the liquid touches, its thin parts; and the warning lines they make (none when it holds all).
    const ShapeLimits& limits() const { return limits_; }
    const std::vector<std::string>& warnings() const { return warnings_; }
    // Measures them again against the solver's control target and liquid now (a target painted
    // in the window replaces the scene's).
    void update_limits();

    // DIR/frames/NNNN.png|.obj (output.frames) and DIR/masks/NNNN.png (output.masks) of the current
    // state; the folders must exist. Throws std::runtime_error when a file cannot be written.
    void write_frame(const std::string& dir, int n) const;
    // DIR/final_liquid.png (mask) or DIR/final_liquid.obj.
    void write_start(const std::string& dir) const;
    void write_final(const std::string& dir) const;

private:
    SceneConfig scene_;
    LiquidSolver<D> solver_;
    std::vector<StepMetrics> metrics_;
    int frame_ = 0;
    Real t_ = 0;
    double ms_setup_ = 0;
    double volume_ratio_ = 0;
    ShapeLimits limits_;
    std::vector<std::string> warnings_;
    std::vector<std::string> mesh_warnings_;  // about the scene's mesh files, said once
};

// SPEC §3 under gravity: when the jump gain is below 2 rho g H / h, one line saying how far the
// surface sags and which k holds the target within half a cell; "" otherwise.
template <int D> std::string gravity_note(const Session<D>& session);

struct RunOptions {
    std::string out_dir;     // created with its parents
    bool progress = false;   // the \r progress line (stdout is a terminal and not --quiet)
    bool quiet = false;      // only warnings and the final summary
};

// Runs a scene headless into options.out_dir (INTERFACE.md "Output folder") and returns the exit
// code: 0, or 130 / 143 after SIGINT / SIGTERM (metrics and summary so far are written).
// InputError / ResourceError are thrown before anything is written; SimulationError is rethrown
// after metrics.csv and summary.json of the steps so far are written.
int run_scene(const SceneConfig& scene, const RunOptions& options);

}  // namespace aq::app
