// SimWorker: the simulation thread behind the window (gui/sim_worker.h).
#include "sim_worker.h"

#include "air_pockets.h"
#include "level_set.h"
#include "marching_cubes.h"
#include "overlap.h"
#include "scene_fields.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace aq::gui {

namespace {

double now_s() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

constexpr double k_publish_interval = 0.02;  // s: the window redraws at most about this often anyway

}  // namespace

// The Session behind the window, whichever its dimension: what the worker's loop needs of it.
class SessionBox {
public:
    virtual ~SessionBox() = default;
    virtual bool finished() const = 0;
    virtual Real time() const = 0;
    virtual bool step() = 0;
    virtual int frame() const = 0;
    virtual const std::vector<StepMetrics>& metrics() const = 0;
    virtual const app::SceneConfig& scene() const = 0;
    virtual void write_frame(const std::string& dir, int n) const = 0;
    virtual void apply_live(const LiveParams& live) = 0;
    // 2D: a painted target, levelled to the controlled volume (InputError in 3D).
    virtual void set_painted_target(const CellField<2>& target) = 0;
    virtual void fill(Snapshot& snap, const SliceRequest& request) = 0;
};

namespace {

template <int D> class SessionOf final : public SessionBox {
public:
    explicit SessionOf(const app::SceneConfig& scene) : session_(scene) {}
    bool finished() const override { return session_.finished(); }
    Real time() const override { return session_.time(); }
    bool step() override { return session_.step(); }
    int frame() const override { return session_.frame(); }
    const std::vector<StepMetrics>& metrics() const override { return session_.metrics(); }
    const app::SceneConfig& scene() const override { return session_.scene(); }
    void write_frame(const std::string& dir, int n) const override { session_.write_frame(dir, n); }

    void apply_live(const LiveParams& live) override {
        LiquidSolver<D>& solver = session_.solver();
        // The model stays: a switch between free surface and two-phase needs a new Session.
        const FluidModel model = solver.params().fluid.model;
        if constexpr (D == 2) solver.params().fluid = live.fluid;
        else solver.params().fluid = live.fluid3;
        solver.params().fluid.model = model;
        // match_volume is applied once, at set-up; the phase decides what the target was
        // levelled for. Both need a new Session.
        const MatchVolume match = solver.params().control.match_volume;
        const ControlPhase phase = solver.params().control.phase;
        solver.params().control = live.control;
        solver.params().control.match_volume = match;
        solver.params().control.phase = phase;
    }

    void set_painted_target(const CellField<2>& target) override {
        if constexpr (D == 2) {
            LiquidSolver<2>& solver = session_.solver();
            // The controlled phase's volume now: the liquid, or in bubble mode the enclosed air.
            const Real volume = solver.bubble_mode() ? liquid_volume(pocket_field(solver.phi(), solver.pockets()))
                                                     : liquid_volume(solver.phi());
            const CellField<2> levelled = app::levelled_target(target, volume);
            // The metrics measure the shape the liquid can fill, the one the view outlines.
            solver.set_target(levelled);
            solver.set_control_target(levelled);
            session_.update_limits();  // the window's warnings describe the painted target
        } else {
            (void)target;
            throw app::InputError("a 3D scene's target comes from a mesh (the Sketch tab's Target mesh), not a painting");
        }
    }

    void fill(Snapshot& snap, const SliceRequest& request) override {
        const LiquidSolver<D>& s = session_.solver();
        snap.dim = D;
        if constexpr (D == 2) {
            const GridShape<2>& g = s.grid();
            snap.phi = s.phi();
            snap.pressure = s.pressure();
            snap.jump = s.interface_jump();
            if (const CellField<2>* target = s.control_target()) snap.target = *target;
            else if (const CellField<2>* metric_target = s.target()) snap.target = *metric_target;
            snap.velocity.resize(g.n_cells());
            const FaceField<2>& u = s.velocity();
            for_each_cell(g, [&](const IVec<2>& c, Index i) { snap.velocity[i] = cell_velocity(u, c); });
            snap.particles = s.particles().positions();
            snap.particle_signs.assign(s.particles().signs().begin(), s.particles().signs().end());
        } else {
            // The target's surface is made once a session: it does not move.
            const CellField<3>* target = s.control_target() ? s.control_target() : s.target();
            if (target && !target_surface_) target_surface_ = std::make_shared<SimplexMesh<3>>(sim3d::marching_cubes(*target));
            snap.view3 = extract_view3d(s, request, target_surface_);
        }
        snap.frame = session_.frame();
        snap.n_frames = session_.n_frames();
        snap.t = session_.time();
        snap.steps = s.steps();
        snap.control_active = s.control_active();
        snap.damping = s.damping_rate();
        snap.volume_ratio = session_.volume_ratio();
        snap.gravity_note = app::gravity_note(session_);
        snap.limits = session_.warnings();
        snap.limits_status = app::limits_status(session_.limits());
    }

private:
    app::Session<D> session_;
    std::shared_ptr<const SimplexMesh<3>> target_surface_;
};

}  // namespace

SimWorker::SimWorker(int threads) : threads_(threads) { thread_ = std::thread([this] { run(); }); }

SimWorker::~SimWorker() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void SimWorker::load(const app::SceneConfig& scene) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        pending_load_ = scene;
        status_.loading = true;
        playing_ = false;  // a new simulation starts paused (play() after load() plays it)
        step_request_ = false;
    }
    wake_.notify_all();
}

void SimWorker::play(bool on) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        playing_ = on;
    }
    wake_.notify_all();
}

void SimWorker::toggle_play() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        playing_ = !playing_ && !status_.finished;  // a finished run has nothing to play
    }
    wake_.notify_all();
}

void SimWorker::step_frame() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        playing_ = false;
        step_request_ = true;
    }
    wake_.notify_all();
}

void SimWorker::set_speed(double realtime_factor) {
    std::lock_guard<std::mutex> lock(mutex_);
    speed_ = realtime_factor;
}

void SimWorker::stop_at(int frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_at_ = frame;
}

void SimWorker::set_live(const LiveParams& p) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        pending_live_ = p;
    }
    wake_.notify_all();
}

void SimWorker::set_target(const CellField<2>& target) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        pending_target_ = target;
    }
    wake_.notify_all();
}

void SimWorker::set_view3d(const SliceRequest& request) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (request == slice_request_) return;
        slice_request_ = request;
        slice_changed_ = true;
    }
    wake_.notify_all();
}

void SimWorker::export_clean(const std::string& dir, int every) {
    std::lock_guard<std::mutex> lock(mutex_);
    export_dir_ = dir;
    export_every_ = std::max(1, every);
    status_.clean_export_dir = dir;
    status_.clean_frames_written = 0;
}

void SimWorker::hold_for_window(int every) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        hold_every_ = std::max(0, every);
        if (hold_every_ == 0) awaiting_capture_ = 0;
    }
    wake_.notify_all();
}

int SimWorker::frame_awaiting_capture() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return awaiting_capture_;
}

void SimWorker::window_captured(int frame) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (awaiting_capture_ == frame) awaiting_capture_ = 0;
    }
    wake_.notify_all();
}

bool SimWorker::snapshot(Snapshot& out) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (snapshot_.serial == 0 || snapshot_.serial == out.serial) return false;
    out = snapshot_;
    return true;
}

WorkerStatus SimWorker::status() const {
    std::lock_guard<std::mutex> lock(mutex_);
    WorkerStatus s = status_;
    s.playing = playing_;
    return s;
}

size_t SimWorker::metrics_since(size_t from, std::vector<StepMetrics>& out) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = from; i < history_.size(); ++i) out.push_back(history_[i]);
    return history_.size();
}

void SimWorker::fail(const std::string& what) {
    status_.error = what;
    ++status_.error_serial;
}

bool SimWorker::build(const app::SceneConfig& scene) {
    try {
        std::unique_ptr<SessionBox> session;
        if (scene.dim == 3) session = std::make_unique<SessionOf<3>>(scene);
        else session = std::make_unique<SessionOf<2>>(scene);
        session_ = std::move(session);
    } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        fail(std::string(status_.has_session ? "Reset failed, the simulation is unchanged: "
                                             : "the scene did not build: ") + e.what());
        status_.loading = false;
        return false;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        history_.clear();
        status_.error.clear();
        status_.step_ms = 0;
        ++status_.session;
        awaiting_capture_ = 0;
        status_.clean_frames_written = 0;
    }
    // The first snapshot lands before `loading` clears, so that a caller that waited for the
    // load finds one.
    publish(true);
    std::lock_guard<std::mutex> lock(mutex_);
    status_.loading = false;
    status_.has_session = true;
    return true;
}

// Copies what the viewport draws; at most every k_publish_interval unless forced, because the
// window cannot show more and the copy (with J and the cell velocities) is not free.
void SimWorker::publish(bool force) {
    const double t = now_s();
    if (!force && t - last_publish_ < k_publish_interval) return;
    last_publish_ = t;
    SliceRequest request;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        request = slice_request_;
        slice_changed_ = false;
    }
    Snapshot snap;
    session_->fill(snap, request);

    std::lock_guard<std::mutex> lock(mutex_);
    snap.serial = snapshot_.serial + 1;
    snapshot_ = std::move(snap);
    status_.frame = snapshot_.frame;
    status_.n_frames = snapshot_.n_frames;
    status_.t = snapshot_.t;
    status_.steps = snapshot_.steps;
    status_.finished = session_->finished();
}

void SimWorker::run() {
#ifdef _OPENMP
    omp_set_num_threads(std::max(1, threads_));  // this thread's parallel regions only
#endif
    double play_wall = 0, play_sim = 0, last_speed = 0;
    bool was_playing = false;
    for (;;) {
        std::optional<app::SceneConfig> load;
        std::optional<LiveParams> live;
        std::optional<CellField<2>> target;
        bool step_now = false, slice_changed = false;
        double speed = 0;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            // Sleep while there is nothing to do: no command, paused (or finished, or holding for
            // the window's capture of the last frame).
            wake_.wait_for(lock, std::chrono::milliseconds(100), [&] {
                const bool can_step = session_ && !session_->finished() && awaiting_capture_ == 0;
                return quit_ || pending_load_ || pending_live_ || pending_target_ || slice_changed_ ||
                       (can_step && (playing_ || step_request_));
            });
            if (quit_) return;
            load.swap(pending_load_);
            live.swap(pending_live_);
            target.swap(pending_target_);
            slice_changed = slice_changed_;
            const bool can_step = session_ && !session_->finished() && awaiting_capture_ == 0;
            step_now = can_step && (playing_ || step_request_);
            speed = speed_;
            // Real time x speed is counted from when the play (or the speed) last changed; counted
            // from the start, slowing down would wait until the wall clock caught up.
            if ((playing_ && !was_playing) || speed != last_speed) {
                play_wall = now_s();
                play_sim = session_ ? session_->time() : 0;
            }
            was_playing = playing_;
            last_speed = speed;
        }
        if (load) {
            if (build(*load)) was_playing = false;  // the real-time clock starts again with the new session
            continue;  // commands of the old session die with it
        }
        if (!session_) continue;
        if (live) session_->apply_live(*live);
        // A target computed for the grid of an earlier session (a Reset changed the resolution
        // while it was being computed) is dropped; the window computes it again for this grid.
        if (target && (session_->scene().dim != 2 || target->shape.res != session_->scene().grid<2>().res)) target.reset();
        if (target) {
            try {
                session_->set_painted_target(*target);
            } catch (const std::exception& e) {
                std::lock_guard<std::mutex> lock(mutex_);
                fail(std::string("the painted target: ") + e.what());
            }
            publish(true);
        }
        if (slice_changed && !target) publish(true);  // the window's new slice, also while paused
        if (!step_now) continue;
        if (speed > 0) {
            // Ahead of real time x speed: wait instead of stepping (short sleeps keep commands snappy).
            const double ahead = (session_->time() - play_sim) / speed - (now_s() - play_wall);
            if (ahead > 0) {
                std::this_thread::sleep_for(std::chrono::duration<double>(std::min(ahead, 0.02)));
                continue;
            }
        }
        const double t0 = now_s();
        bool landed = false;
        try {
            landed = session_->step();
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mutex_);
            fail(std::string("the simulation failed at ") + e.what() + " (Reset or Reload)");
            playing_ = false;
            step_request_ = false;
            continue;
        }
        const double ms = 1000 * (now_s() - t0);
        std::string dir;
        int every = 1;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            const std::vector<StepMetrics>& all = session_->metrics();
            history_.insert(history_.end(), all.begin() + std::ptrdiff_t(history_.size()), all.end());
            status_.step_ms = ms;
            dir = export_dir_;
            every = export_every_;
        }
        if (!landed) {
            publish(false);
            continue;
        }
        const int frame = session_->frame();
        if (!dir.empty() && !session_->scene().output.frames) {
            std::lock_guard<std::mutex> lock(mutex_);
            fail("export stopped: this scene has output.frames off, so there are no clean frames to write "
                 "(tick window, or set output.frames in the scene)");
            export_dir_.clear();
            status_.clean_export_dir.clear();
            dir.clear();
        }
        if (!dir.empty() && frame % every == 0) {
            try {
                std::filesystem::create_directories(dir + "/frames");
                if (session_->scene().output.masks) std::filesystem::create_directories(dir + "/masks");
                session_->write_frame(dir, frame / every);
                std::lock_guard<std::mutex> lock(mutex_);
                ++status_.clean_frames_written;
            } catch (const std::exception& e) {
                std::lock_guard<std::mutex> lock(mutex_);
                fail(std::string("export stopped: ") + e.what());
                export_dir_.clear();
                status_.clean_export_dir.clear();
            }
        }
        publish(true);  // every landed frame is shown (and can be captured)
        std::lock_guard<std::mutex> lock(mutex_);
        step_request_ = false;
        if (hold_every_ > 0 && frame % hold_every_ == 0) awaiting_capture_ = frame;
        if ((stop_at_ > 0 && frame >= stop_at_) || session_->finished()) playing_ = false;
    }
}

}  // namespace aq::gui
