// Session<D> and the headless run: substeps that land on frames, outputs, progress, interruption.
#include "session.h"

#include "frame_image.h"
#include "grid_limits.h"
#include "json_reader.h"
#include "marching_cubes.h"
#include "vdb_io.h"
#include "obj_io.h"
#include "output.h"
#include "scene_fields.h"
#include "shapes.h"

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <sstream>

namespace aq::app {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A frame whose remaining time is below this has landed: a step of 1e-9 s would only add noise.
constexpr Real k_land_tolerance = 1e-9;

const SceneConfig& checked(const SceneConfig& scene) {
    check_memory(scene);  // before the solver allocates its fields
    return scene;
}

// The solver's parameters: the dimension's part of the scene with its control block.
template <int D> SolverParams<D> solver_params(const SceneConfig& scene) {
    SolverParams<D> p = scene.part<D>().params;
    p.control = scene.control;
    return p;
}

std::string format_time(double t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", t);
    return buf;
}

}  // namespace

template <int D>
Session<D>::Session(const SceneConfig& scene)
    : scene_(checked(scene)), solver_(scene_.grid<D>(), solver_params<D>(scene_)) {
    const auto t0 = Clock::now();
    ControlSetup<D> setup = control_setup<D>(scene_);
    mesh_warnings_ = setup.warnings;
    if (setup.target) {  // first: the control decides how the liquid's distances are computed
        solver_.set_target(*setup.target);
        solver_.set_control_target(*setup.control_target);
        volume_ratio_ = setup.volume_ratio();
    }
    solver_.set_liquid(setup.liquid);
    update_limits();
    solver_.set_velocity(FaceField<D>(scene_.grid<D>()));
    ms_setup_ = 1000 * seconds_since(t0);
}

// What the grid cannot hold of the target, said before the run (docs/control.md). In bubble mode
// the controlled phase is the air, whose pieces the liquid's say nothing of.
template <int D> void Session<D>::update_limits() {
    limits_ = ShapeLimits();
    warnings_ = mesh_warnings_;
    const CellField<D>* target = solver_.control_target();
    if (!target || scene_.control.method == ControlMethod::None) return;
    const bool air = scene_.control.phase == ControlPhase::Air;
    limits_ = shape_limits<D>(*target, air ? nullptr : &solver_.phi());
    for (const std::string& w : limit_warnings(limits_, scene_.file + ": target")) warnings_.push_back(w);
}

template <int D> bool Session<D>::step() {
    if (finished()) return false;
    const Real t_end = frame_end_time(frame_ + 1);
    const Real left = t_end - t_;
    if (left < k_land_tolerance) {
        t_ = t_end;
        ++frame_;
        return true;
    }
    const Index n = solver_.steps() + 1;
    const Real dt_max = solver_.max_dt();
    // A stable step a million times shorter than the frame means the velocity has blown up; fail
    // with a message instead of creeping towards the frame for hours.
    const Real frame_length = t_end - frame_end_time(frame_);
    if (!(dt_max > 1e-6 * frame_length))
        throw SimulationError("step " + std::to_string(n) + " (t = " + format_time(t_) + " s): the stable time step is " +
                              format_time(dt_max) + " s, under a millionth of a frame: the velocity diverged");
    Real dt = dt_max;
    if (left <= dt_max) dt = left;
    else if (left < 2 * dt_max) dt = 0.5 * left;
    StepMetrics m;
    try {
        m = solver_.step(dt);
    } catch (const SimulationError& e) {
        throw SimulationError("step " + std::to_string(n) + " (t = " + format_time(t_) + " s, dt = " + format_time(dt) +
                              " s): " + e.what());
    }
    // A last guard: whatever the solver checks, NaN must not reach the outputs unnoticed.
    if (!std::isfinite(m.volume) || !std::isfinite(m.kinetic_energy))
        throw SimulationError("step " + std::to_string(n) + " (t = " + format_time(t_) +
                              " s): the state is not finite (volume " + format_time(m.volume) + ", kinetic energy " +
                              format_time(m.kinetic_energy) + ")");
    metrics_.push_back(m);
    if (dt == left) {
        t_ = t_end;
        ++frame_;
        return true;
    }
    t_ += dt;
    return false;
}

template <int D> int Session<D>::output_index() const {
    const int every = scene_.output.every;
    return frame_ > 0 && frame_ % every == 0 ? frame_ / every : 0;
}

template <int D> void Session<D>::write_frame(const std::string& dir, int n) const {
    if constexpr (D == 2) {
        const std::string name = frame_file_name(n, "png");
        if (scene_.output.frames)
            sim2d::write_frame_png(dir + "/frames/" + name, solver_.phi(), solver_.target(),
                                   pixels_per_cell(scene_.res[0]));
        if (scene_.output.masks) sim2d::write_mask_png(dir + "/masks/" + name, solver_.phi());
    } else {
        if (scene_.output.frames)
            sim3d::write_obj(dir + "/frames/" + frame_file_name(n, "obj"), sim3d::marching_cubes(solver_.phi()));
        if (scene_.output.vdb) sim3d::write_vdb(dir + "/frames/" + frame_file_name(n, "vdb"), solver_.phi());
    }
}

template <int D> void Session<D>::write_final(const std::string& dir) const {
    if constexpr (D == 2)
        sim2d::write_mask_png(dir + "/final_liquid.png", solver_.phi());
    else
        sim3d::write_obj(dir + "/final_liquid.obj", sim3d::marching_cubes(solver_.phi()));
}

// 3D: the target's surface as the grid holds it, DIR/target.obj, for pictures and viewers.
template <int D> void Session<D>::write_start(const std::string& dir) const {
    if constexpr (D == 3)
        if (const CellField<D>* target = solver_.target()) sim3d::write_obj(dir + "/target.obj", sim3d::marching_cubes(*target));
}

template class Session<2>;
template class Session<3>;

// SPEC §3: under gravity the controlled surface sags by about rho g H / k over a target H tall;
// k >= 2 rho g H / h holds it within half a cell. Says so when the scene's gain is below that.
template <int D> std::string gravity_note(const Session<D>& session) {
    const LiquidSolver<D>& solver = session.solver();
    const ControlParams& c = solver.params().control;
    const Real g = solver.params().fluid.gravity.norm();
    if (!solver.control_active() || c.method != ControlMethod::Jump || !(g > 0) || !solver.target()) return "";
    const CellField<D>& target = *solver.target();
    int axis = 0;
    solver.params().fluid.gravity.cwiseAbs().maxCoeff(&axis);
    Real lo = std::numeric_limits<Real>::infinity(), hi = -lo;
    for (Index i = 0; i < target.shape.n_cells(); ++i)
        if (target[i] < 0) {
            const Real y = target.shape.cell_center(target.shape.coord(i))[axis];
            lo = std::min(lo, y);
            hi = std::max(hi, y);
        }
    const Real H = hi - lo + target.shape.h, h = target.shape.h, rho = solver.params().fluid.rho_liquid;
    const Real k = std::min(c.k_out, c.k_in), need = 2 * rho * g * H / h;
    if (k >= need) return "";
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "under gravity the surface sags about rho g H / k = %.3g m (%.1f cells) over the target's %.2f m; "
                  "k_out = k_in >= %.3g Pa/m holds it within half a cell (SPEC §3)",
                  rho * g * H / k, rho * g * H / (k * h), H, need);
    return buf;
}

template std::string gravity_note<2>(const Session<2>&);
template std::string gravity_note<3>(const Session<3>&);

namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

// SIGINT / SIGTERM ask the run to stop after the current step; a second one kills at once
// (SA_RESETHAND), for a step that takes too long.
class SignalGuard {
public:
    SignalGuard() {
        g_signal = 0;
        struct sigaction sa {};
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;
        sigaction(SIGINT, &sa, &old_int_);
        sigaction(SIGTERM, &sa, &old_term_);
    }
    ~SignalGuard() {
        sigaction(SIGINT, &old_int_, nullptr);
        sigaction(SIGTERM, &old_term_, nullptr);
    }
    SignalGuard(const SignalGuard&) = delete;
    SignalGuard& operator=(const SignalGuard&) = delete;
    int signal() const { return int(g_signal); }

private:
    struct sigaction old_int_ {};
    struct sigaction old_term_ {};
};

// The one-line progress display, redrawn with \r at most ten times a second.
class Progress {
public:
    explicit Progress(bool enabled) : enabled_(enabled) {}
    void update(int frame, int n_frames, double t, double step_ms, double eta_s, bool force) {
        if (!enabled_) return;
        const auto now = Clock::now();
        if (!force && shown_ && now - last_ < std::chrono::milliseconds(100)) return;
        last_ = now;
        shown_ = true;
        char buf[160];
        std::snprintf(buf, sizeof buf, "\rframe %d/%d  t %.3f s  step %.1f ms  ETA %s   ", frame, n_frames, t,
                      step_ms, eta(eta_s).c_str());
        std::fputs(buf, stdout);
        std::fflush(stdout);
    }
    void finish() {
        if (enabled_ && shown_) std::fputs("\n", stdout);
        shown_ = false;
    }

private:
    static std::string eta(double s) {
        if (!std::isfinite(s) || s < 0) return "--";
        char buf[32];
        const long total = long(std::lround(s));
        std::snprintf(buf, sizeof buf, "%ld:%02ld", total / 60, total % 60);
        return buf;
    }
    bool enabled_;
    bool shown_ = false;
    Clock::time_point last_{};
};

template <int D> int run_dim(const SceneConfig& scene, const RunOptions& options) {
    const auto t_start = Clock::now();
    Session<D> session(scene);  // everything is validated and allocated before the first file
    for (const std::string& w : session.warnings()) std::fprintf(stderr, "aquaform: warning: %s\n", w.c_str());
    const std::string& dir = options.out_dir;
    make_dirs(dir);
    if (scene.output.frames || scene.output.vdb) make_dirs(dir + "/frames");
    if (scene.output.masks) make_dirs(dir + "/masks");
    write_text_atomic(dir + "/scene.json", scene_to_string(scene));
    session.write_start(dir);

    RunInfo info;
    info.name = scene.name;
    info.dim = D;
    info.has_target = scene.has_target();
    info.initial_volume = session.solver().initial_volume();
    info.ms_setup = session.ms_setup();
    info.volume_ratio = session.volume_ratio();
    info.damping = session.solver().damping_rate();
    auto write_record = [&]() {
        info.sim_time = session.time();
        info.wall_s = seconds_since(t_start);
        write_text_atomic(dir + "/metrics.csv", metrics_csv(session.metrics()));
        write_text_atomic(dir + "/summary.json", dump_pretty(summary_json(session.metrics(), info)));
    };

    if (!options.quiet)
        if (const std::string note = gravity_note(session); !note.empty()) std::printf("aquaform: note: %s\n", note.c_str());

    SignalGuard signals;
    Progress progress(options.progress && !options.quiet);
    const auto t_loop = Clock::now();
    try {
        while (!session.finished() && !signals.signal()) {
            if (!session.step()) {
                const auto& m = session.metrics().back();
                const double done = session.time() / session.end_time();
                const double eta = done > 0 ? seconds_since(t_loop) * (1 - done) / done : -1;
                progress.update(session.frame() + 1, session.n_frames(), session.time(), m.ms_total, eta, false);
                continue;
            }
            if (const int n = session.output_index()) {
                session.write_frame(dir, n);
                ++info.frames;
            }
            // Rewritten whole at each frame, so the record is never half a file and never far behind.
            write_text_atomic(dir + "/metrics.csv", metrics_csv(session.metrics()));
            const double done = session.time() / session.end_time();
            const double eta = seconds_since(t_loop) * (1 - done) / done;
            const double step_ms = session.metrics().empty() ? 0 : session.metrics().back().ms_total;
            progress.update(session.frame(), session.n_frames(), session.time(), step_ms, eta, true);
        }
    } catch (const SimulationError& e) {
        progress.finish();
        info.status = RunStatus::Failed;
        info.message = e.what();
        write_record();
        throw;
    } catch (const std::exception& e) {
        // A frame that cannot be written (a full disk, a folder made read-only): keep what exists,
        // record why, and pass the error on unchanged (exit 1; 3 stays the memory budget's).
        progress.finish();
        info.status = RunStatus::Failed;
        info.message = e.what();
        try { write_record(); } catch (const std::exception&) {}
        throw;
    }
    progress.finish();

    if (const int sig = signals.signal()) {
        info.status = RunStatus::Interrupted;
        info.message = sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM";
        write_record();
        std::fprintf(stderr, "aquaform: %s at t = %.4g s after %zu steps; metrics.csv and summary.json written to %s\n",
                     info.message.c_str(), session.time(), session.metrics().size(), dir.c_str());
        return 128 + sig;
    }
    session.write_final(dir);
    write_record();

    const auto& rows = session.metrics();
    double ms_steps = 0;
    for (const auto& m : rows) ms_steps += m.ms_total;
    const double ms_per_step = ms_steps / double(std::max<size_t>(1, rows.size()));
    std::ostringstream line;
    line.precision(3);
    line << "aquaform: " << scene.name << ": " << info.frames << (info.frames == 1 ? " frame, " : " frames, ")
         << rows.size() << (rows.size() == 1 ? " step in " : " steps in ") << info.wall_s << " s (" << ms_per_step << " ms a step)";
    if (!rows.empty()) line << ", volume error " << rows.back().volume_error_pct << " %";
    if (info.has_target && !rows.empty() && std::isfinite(rows.back().iou_target))
        line << ", IoU " << rows.back().iou_target;
    line << "; output in " << dir;
    std::printf("%s\n", line.str().c_str());
    return 0;
}

}  // namespace

int run_scene(const SceneConfig& scene, const RunOptions& options) {
    for (const std::string& w : scene_warnings(scene)) std::fprintf(stderr, "aquaform: warning: %s\n", w.c_str());
    return scene.dim == 2 ? run_dim<2>(scene, options) : run_dim<3>(scene, options);
}

}  // namespace aq::app
