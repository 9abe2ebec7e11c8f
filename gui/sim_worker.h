// SimWorker: the GUI's simulation thread. It owns the Session; the window sends commands and reads
// snapshots (ARCHITECTURE.md: the GUI never owns simulation data, and CLI and GUI drive the same
// Session, so a scene stepped here gives the frames `aquaform run` writes).
#pragma once
#include "scene.h"
#include "session.h"
#include "step_metrics.h"
#include "view3d.h"

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace aq::gui {

// What the viewport draws, copied from the solver after a step. A 2D scene fills the fields; a 3D
// one fills view3 (its surfaces and slice) and leaves the 2D fields empty.
struct Snapshot {
    unsigned serial = 0;                    // increases with every copy; 0: nothing yet
    int dim = 2;
    View3D view3;                           // dim 3
    CellField<2> phi, pressure, jump;       // m, Pa, Pa (jump: SPEC §2's J at the interface cells)
    std::optional<CellField<2>> target;     // what the control aims at (the levelled target)
    std::vector<Vec<2>> velocity;           // m/s at the cell centres
    std::vector<Vec<2>> particles;          // m: the particle level set's particles
    std::vector<signed char> particle_signs;
    int frame = 0, n_frames = 0;
    Real t = 0;
    Index steps = 0;
    bool control_active = false;
    Real damping = 0;                       // 1/s in use
    double volume_ratio = 0;                // controlled / target volume after match_volume
    std::string gravity_note;               // app::gravity_note: the gain that holds the shape
    std::vector<std::string> limits;        // app::Session::warnings: what the grid cannot hold of the target
    std::string limits_status;              // the same in a few words, for the status line
};

// The solver parameters that change without a reset: applied between two steps.
struct LiveParams {
    FluidParams<2> fluid;                   // 2D scenes
    FluidParams<3> fluid3;                  // 3D scenes
    ControlParams control;
};

struct WorkerStatus {
    bool has_session = false, playing = false, loading = false, finished = false;
    std::string error;                      // the last failure (a scene that did not build, a divergence)
    unsigned error_serial = 0;              // increases with every failure, so the window shows each once
    unsigned session = 0;
    int frame = 0, n_frames = 0;
    Real t = 0;
    Index steps = 0;
    double step_ms = 0;                     // wall time of the last step
    std::string clean_export_dir;           // where clean frames go ("" = not exporting)
    int clean_frames_written = 0;
};

class SessionBox;  // the worker's Session, 2D or 3D (sim_worker.cpp)

class SimWorker {
public:
    // threads: OpenMP threads of the simulation (the window's thread needs a core too).
    explicit SimWorker(int threads);
    ~SimWorker();
    SimWorker(const SimWorker&) = delete;
    SimWorker& operator=(const SimWorker&) = delete;

    // Builds a new Session from the scene on the worker thread and pauses. If it fails, the old
    // session stays and status().error says why.
    void load(const app::SceneConfig& scene);
    void play(bool on);
    void toggle_play();
    void step_frame();                      // advance one frame, then pause
    void set_speed(double realtime_factor); // simulated s per wall s; 0: as fast as it goes
    void stop_at(int frame);                // pause when this frame has landed (0: never)
    void set_live(const LiveParams& p);
    // A painted target replaces the control and metrics target at once, shifted to the level that
    // encloses the liquid's current volume (match_volume "target"), so the liquid can fill it.
    void set_target(const CellField<2>& target);
    // 3D: the slice (field, axis, position) and whether particles are copied into the snapshots.
    void set_view3d(const SliceRequest& request);
    // Clean frames: Session::write_frame into DIR/frames every `every` landed frames ("" stops).
    void export_clean(const std::string& dir, int every);
    // Window frames: after each landed frame that is a multiple of `every`, the worker waits until
    // window_captured(frame) is called, so that the window sequence has no gaps (0: off).
    void hold_for_window(int every);
    int frame_awaiting_capture() const;     // 0: none
    void window_captured(int frame);

    // Copies the newest snapshot into out when it is newer than out.serial.
    bool snapshot(Snapshot& out) const;
    WorkerStatus status() const;
    // Appends the metrics of the steps after `from` (counted over the current session) to out.
    size_t metrics_since(size_t from, std::vector<StepMetrics>& out) const;

private:
    void run();
    void publish(bool force);
    void fail(const std::string& what);     // records an error (under mutex_)
    bool build(const app::SceneConfig& scene);

    int threads_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    bool quit_ = false;

    // Commands (under mutex_).
    std::optional<app::SceneConfig> pending_load_;
    std::optional<LiveParams> pending_live_;
    std::optional<CellField<2>> pending_target_;
    SliceRequest slice_request_;
    bool slice_changed_ = false;
    bool playing_ = false;
    bool step_request_ = false;
    double speed_ = 0;
    int stop_at_ = 0;
    std::string export_dir_;
    int export_every_ = 1;
    int hold_every_ = 0;
    int awaiting_capture_ = 0;

    // State (session_ only on the worker thread; the rest under mutex_).
    std::unique_ptr<SessionBox> session_;
    Snapshot snapshot_;
    WorkerStatus status_;
    std::vector<StepMetrics> history_;
    double last_publish_ = 0;
    std::thread thread_;                    // last: it starts in the constructor and reads the members above
};

}  // namespace aq::gui
