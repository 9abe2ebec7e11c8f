// The window and its main loop: GLFW + OpenGL 3.3 core + Dear ImGui; the simulation runs on the
// SimWorker's thread so the window stays responsive (issue #5).
#include "gui_app.h"

#include "demo_scene.h"
#include "panels.h"
#include "picture_strip.h"
#include "viewport.h"
#include "viewport3d.h"
#include "widgets.h"

#define GL_GLEXT_PROTOTYPES
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <opencv2/imgproc.hpp>

#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>

namespace aq::gui {

namespace {

constexpr int k_width = 1280, k_height = 800;  // INTERFACE.md
constexpr float k_side = 430;                  // side bar width, pixels
constexpr double k_frame_budget = 1.0 / 60;    // s: the window's frame cap, leaving the CPU to the simulation

std::string g_glfw_error;
void on_glfw_error(int, const char* text) { g_glfw_error = text ? text : "unknown"; }

double now_s() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// The whole framebuffer as 8-bit BGR, row 0 = top (GL's row 0 is the bottom).
cv::Mat read_window(GLFWwindow* window) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    cv::Mat rgba(h, w, CV_8UC4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
    cv::Mat flipped, bgr;
    cv::flip(rgba, flipped, 0);
    cv::cvtColor(flipped, bgr, cv::COLOR_RGBA2BGR);
    return bgr;
}

// Space, S and R, queued by a GLFW key callback: polling glfwGetKey once a frame misses a tap
// shorter than a frame. Dear ImGui's backend chains to this callback (installed before it).
struct KeyQueue {
    int toggle = 0, step = 0, reset = 0;
};
KeyQueue g_keys;
void on_key(GLFWwindow*, int key, int, int action, int mods) {
    if (action != GLFW_PRESS || mods != 0) return;
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantTextInput) return;
    if (key == GLFW_KEY_SPACE) ++g_keys.toggle;
    if (key == GLFW_KEY_S) ++g_keys.step;
    if (key == GLFW_KEY_R) ++g_keys.reset;
}

// SIGINT / SIGTERM close the window the normal way (the sketch folder is removed), then exit
// 130 / 143 as an interrupted run does (INTERFACE.md).
volatile std::sig_atomic_t g_signal = 0;
void on_signal(int sig) { g_signal = sig; }

void status_text(const char* text, const ImVec4& colour) {
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextWrapped("%s", text);
    ImGui::PopStyleColor();
}

// Frame rate while the simulation runs: the figure issue #5 asks for (>= 30 at 256^2).
struct FrameStats {
    int frames = 0;
    double seconds = 0;
    double worst_second = 1e9;         // fps of the slowest whole second
    int second_frames = 0;
    double second_start = 0;
    double work = 0;                   // s spent drawing (the rest of a frame is the cap's sleep)
    void add(double t, double dt, double busy) {
        ++frames;
        work += busy;
        seconds += dt;
        if (second_start == 0) second_start = t;
        ++second_frames;
        if (t - second_start >= 1) {
            worst_second = std::min(worst_second, second_frames / (t - second_start));
            second_frames = 0;
            second_start = t;
        }
    }
};

void view2d_toolbar(GuiState& s) {
    ImGui::Checkbox("target", &s.view.target_outline);
    tip("The target's outline (its zero level)");
    ImGui::SameLine();
    ImGui::Checkbox("J", &s.view.jump);
    tip("The interface coloured by the pressure jump J the projection applies there (Pa): the first paper's control");
    ImGui::SameLine();
    ImGui::Checkbox("arrows", &s.view.velocity);
    tip("Velocity arrows (longest: the 99th-percentile speed)");
    ImGui::SameLine();
    ImGui::Checkbox("particles", &s.view.particles);
    tip("The particle level set's particles (dark: liquid side, light: air side)");
    ImGui::SameLine();
    static const char* const fields[] = {"no field", "pressure", "target SDF", "speed"};
    int field = static_cast<int>(s.view.field);
    ImGui::SetNextItemWidth(110);
    if (ImGui::Combo("##field", &field, fields, 4)) s.view.field = static_cast<FieldOverlay>(field);
    tip("Field shown under the liquid: pressure (Pa), the target's signed distance (m, a line every 4 cells), speed (m/s)");
    ImGui::SameLine();
    if (ImGui::Button("Fit")) s.view.zoom = 1, s.view.pan_x = s.view.pan_y = 0;
    tip("Zoom and pan back to the whole domain (wheel zooms, right or middle drag pans)");
}

// 3D: the target, J on the surface, particles, a slice through a field (axis and position), Fit
// and preset views.
void view3d_toolbar(GuiState& s) {
    View3DState& v = s.view3;
    ImGui::Checkbox("target", &v.target);
    tip("The target, translucent orange");
    ImGui::SameLine();
    ImGui::Checkbox("J", &v.jump);
    tip("The liquid's surface coloured by the pressure jump J the projection applies there (Pa): the first paper's control");
    ImGui::SameLine();
    ImGui::Checkbox("particles", &v.slice.particles);
    tip("The particle level set's particles (dark: liquid side, light: air side)");
    ImGui::SameLine();
    static const char* const fields[] = {"no slice", "pressure", "J", "target SDF", "speed"};
    int field = static_cast<int>(v.slice.field);
    ImGui::SetNextItemWidth(100);
    if (ImGui::Combo("##slice", &field, fields, 5)) v.slice.field = static_cast<SliceField>(field);
    tip("A plane through a field: pressure (Pa), J (Pa), the target's signed distance (m), speed (m/s)");
    ImGui::SameLine();
    static const char* const axes[] = {"x", "y", "z"};
    ImGui::SetNextItemWidth(40);
    ImGui::Combo("##axis", &v.slice.axis, axes, 3);
    tip("The axis the slice is across");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    ImGui::SliderFloat("##at", &v.slice.position, 0, 1, "at %.2f");
    tip("Where along the axis, as a fraction of the domain");
    ImGui::SameLine();
    if (ImGui::Button("Fit")) v.fitted = false, v.camera_text.clear();
    tip("The whole domain in view from the current direction (F)");
    for (const char* preset : {"front", "side", "top", "corner"}) {
        ImGui::SameLine();
        if (ImGui::SmallButton(preset)) preset_view(preset, v.camera);
    }
}

void toolbar(GuiState& s, SimWorker& worker, const WorkerStatus& st, const Snapshot& snap, double fps) {
    if (ImGui::Button(st.playing ? "Pause" : st.finished ? "Done" : "Play", ImVec2(60, 0))) worker.toggle_play();
    tip(st.finished ? "The run has reached its last frame: Reset (R) to run it again, or raise frames in the Scene tab"
                    : "Run or pause the simulation (Space)");
    ImGui::SameLine();
    if (ImGui::Button("Step")) worker.step_frame();
    tip("Advance one frame (S)");
    ImGui::SameLine();
    if (ImGui::Button("Reset")) s.reset_requested = true;
    tip("Build the simulation again from the edited scene and the painted sketches (R)");
    ImGui::SameLine();
    if (ImGui::Button("Reload")) s.reload_requested = true;
    tip("Read the scene last opened or saved again (the demo if none), dropping the edits, and reset");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(150);
    if (ImGui::SliderFloat("##speed", &s.speed, 0, 2, s.speed == 0 ? "speed: max" : "speed %.2fx")) worker.set_speed(s.speed);
    tip("Simulated seconds per wall-clock second (0: as fast as the machine goes)");
    ImGui::SameLine();
    ImGui::Text("frame %d/%d  t %.2f s  %.0f ms/step  %.0f fps", st.frame, st.n_frames, st.t, st.step_ms, fps);

    if (snap.serial > 0 ? snap.dim == 3 : s.scene.dim == 3) view3d_toolbar(s);
    else view2d_toolbar(s);
    // Two lines are kept for the message, so that the picture does not jump when one wraps.
    ImGui::BeginChild("message", ImVec2(0, 2 * ImGui::GetTextLineHeightWithSpacing()), false,
                      ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoBackground);
    if (s.needs_reset) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.95f, 0.65f, 0.2f, 1));
        ImGui::TextUnformatted("Some edits apply at Reset:");
        ImGui::PopStyleColor();
        ImGui::SameLine();
        if (ImGui::SmallButton("Reset now")) s.reset_requested = true;
        ImGui::SameLine();
    }
    if (!s.message.empty()) {
        status_text(s.message.c_str(), s.message_is_error ? ImVec4(1, 0.4f, 0.35f, 1) : ImVec4(0.7f, 0.85f, 1, 1));
    } else if (st.finished) {
        status_text("finished: the run reached its last frame; Reset (R) runs it again", ImVec4(0.7f, 0.85f, 1, 1));
    } else if (!snap.limits_status.empty()) {
        // What the grid cannot hold of the target (pieces no liquid touches, parts under two
        // cells) in a few words; the whole lines are in the GFM jump tab.
        status_text(("warning: " + snap.limits_status + " (GFM jump tab)").c_str(), ImVec4(0.95f, 0.65f, 0.2f, 1));
    } else {
        ImGui::TextDisabled("Space play/pause, S step, R reset; paint in the Sketch tab");
    }
    ImGui::EndChild();
}

// The painted target's SDF is computed off the window's thread (a 512^2 canvas on a 256^2 grid
// takes tens of ms) at most every 0.1 s while painting, and handed to the worker when done.
void update_painted_target(GuiState& s, SimWorker& worker, const Snapshot& snap) {
    SketchState& k = s.sketch;
    if (k.job.valid() && k.job.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        std::optional<CellField<2>> sdf;
        try {
            sdf = k.job.get();
        } catch (const std::exception& e) {
            s.say(std::string("the painted target: ") + e.what(), true);
            return;
        }
        if (k.job_generation != k.generation || !k.target_painted) {
            // The canvas was replaced or forgotten while this was computed.
        } else if (sdf) {
            worker.set_target(*sdf);
            if (s.message_is_error && s.message.rfind("the painted target", 0) == 0) s.say("");
        } else {
            s.say("the painted target covers every cell of the grid (or none): erase some of it", true);
        }
    }
    // An empty canvas (just cleared) keeps the last target until something is painted.
    if (!k.target_painted || k.job.valid() || k.target.revision() == k.sent_revision || snap.serial == 0 ||
        k.target.empty())
        return;
    const double t = now_s();
    if (k.stroke_active && t - k.last_sent < 0.1) return;
    sim2d::SketchCanvas copy = k.target;  // owns its pixels: strokes go on while it is computed
    const GridShape<2> grid = snap.phi.shape;
    k.job_generation = k.generation;
    k.job = std::async(std::launch::async, [copy = std::move(copy), grid]() { return copy.sdf(grid); });
    k.sent_revision = k.target.revision();
    k.last_sent = t;
}

const char* panel_titles() {
    static std::string list;
    if (list.empty())
        for (const Panel& p : panels()) list += (list.empty() ? "\"" : ", \"") + std::string(p.title) + "\"";
    return list.c_str();
}

app::SceneConfig initial_scene(const GuiOptions& o) {
    app::SceneConfig scene = o.scene_path.empty() ? app::load_scene_text(app::k_demo_scene_2d, app::k_demo_name_2d)
                                                  : app::load_scene(o.scene_path);
    return scene;
}

}  // namespace

void apply_overlays(const std::vector<std::string>& words, ViewOptions& v, View3DState& v3) {
    if (words.empty()) return;
    v = ViewOptions{};
    v.target_outline = v.jump = false;
    v3.target = v3.jump = false;
    for (const std::string& w : words) {
        if (w == "target") v.target_outline = v3.target = true;
        else if (w == "J" || w == "j") v.jump = v3.jump = true;
        else if (w == "arrows") v.velocity = true;
        else if (w == "particles") v.particles = v3.slice.particles = true;
        else if (w == "pressure") v.field = FieldOverlay::Pressure, v3.slice.field = SliceField::Pressure;
        else if (w == "sdf") v.field = FieldOverlay::TargetSdf, v3.slice.field = SliceField::TargetSdf;
        else if (w == "speed") v.field = FieldOverlay::Speed, v3.slice.field = SliceField::Speed;
        else
            throw app::InputError("--overlays: unknown overlay \"" + w +
                                  "\"; expected target, J, arrows, particles, pressure, sdf or speed");
    }
}

int run_gui(const GuiOptions& o) {
    app::SceneConfig scene = initial_scene(o);  // bad input fails before a window opens
    ViewOptions view_options;
    View3DState view3;
    apply_overlays(o.overlays, view_options, view3);
    if (!o.camera.empty()) {
        Camera3D check;
        if (!parse_camera(o.camera, check))
            throw app::InputError("--camera '" + o.camera + "': expected AZ,EL[,DIST]: azimuth and elevation in degrees "
                                  "(elevation within -89..89) and a distance in metres > 0, e.g. 35,22,2.5");
        view3.camera_text = o.camera;
    }
    if (!o.tab.empty() && std::none_of(panels().begin(), panels().end(), [&](const Panel& p) { return o.tab == p.title; }))
        throw app::InputError("--tab: no tab \"" + o.tab + "\"; expected one of " + panel_titles());

    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) {
        std::fprintf(stderr, "aquaform: error: the GUI needs a display (%s); run `aquaform demo` for the headless demo\n",
                     g_glfw_error.c_str());
        return 2;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
    GLFWwindow* window = glfwCreateWindow(k_width, k_height, "aquaform", nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "aquaform: error: no OpenGL 3.3 window (%s); run `aquaform demo` for the headless demo\n",
                     g_glfw_error.c_str());
        glfwTerminate();
        return 2;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(o.screenshot.empty() ? 1 : 0);

#ifdef _OPENMP
    // The window's thread composes pictures with one thread: an OpenMP team of two here spins on
    // the core the simulation thread needs (libgomp's busy-wait was 8 % of all samples in perf).
    omp_set_num_threads(1);
#endif
    glfwSetKeyCallback(window, on_key);  // before ImGui's backend, which chains to it
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");

    int code = 0;
    {
        GuiState s;
        s.scene = scene;
        s.view = view_options;
        s.view3 = view3;
        bool first_frame = true;
        s.scene_path = o.scene_path.empty() ? "my_scene.json" : o.scene_path;
        s.loaded_path = o.scene_path;
        fit_canvases(s);
        const std::string work_dir =
            (std::filesystem::temp_directory_path() / ("aquaform-gui-" + std::to_string(getpid()))).string();
        SimWorker worker(o.threads);
        worker.load(s.scene);
        const bool shooting = !o.screenshot.empty();
        if (shooting) {
            worker.stop_at(std::min(o.frames, s.scene.time.frames));
            worker.play(true);
        }
        Snapshot snap;
        ViewCache view;
        Viewport3D view3d;
        unsigned seen_error = 0, seen_session = 0;
        FrameStats stats;
        double last = now_s(), fps = 0;
        Index steps_at_start = -1;
        double sim_start = 0;

        while (!glfwWindowShouldClose(window)) {
            const double t_frame = now_s();
            glfwPollEvents();
            const WorkerStatus st = worker.status();
            worker.snapshot(snap);

            // Requests of the panels and keys, then what changed live.
            for (; g_keys.toggle > 0; --g_keys.toggle) worker.toggle_play();
            for (; g_keys.step > 0; --g_keys.step) worker.step_frame();
            if (g_keys.reset > 0) s.reset_requested = true;
            g_keys.reset = 0;
            if (g_signal) break;
            // What the worker reports: a failure once, a new simulation (clearing stale messages).
            if (st.error_serial != seen_error) {
                seen_error = st.error_serial;
                s.say(st.error, true);
                if (st.error.rfind("Reset failed", 0) == 0 || st.error.rfind("the scene did not build", 0) == 0)
                    s.awaiting_build = false;  // the build this Reset asked for failed
            }
            if (st.session != seen_session) {
                seen_session = st.session;
                if (s.awaiting_build) {
                    s.needs_reset = false;
                    s.awaiting_build = false;
                    s.say("");
                }
                // A Reset built the painted target into the scene; a job still computing it for
                // the old grid is dropped by the worker (its grid does not match).
                s.sketch.sent_revision = s.sketch.reset_revision;  // strokes after the Reset go live
                if (s.exports.running && s.exports.window) worker.hold_for_window(s.exports.every);
            }
            if (s.reload_requested) {
                s.reload_requested = false;
                try {
                    GuiOptions again = o;
                    again.scene_path = s.loaded_path;
                    s.scene = initial_scene(again);
                                fit_canvases(s);
                    s.reset_requested = true;
                    s.say("reloaded " + (again.scene_path.empty() ? std::string("the demo scene") : again.scene_path));
                } catch (const std::exception& e) {
                    s.say(e.what(), true);
                }
            }
            if (s.reset_requested) {
                s.reset_requested = false;
                try {
                    s.sketch.reset_revision = s.sketch.target.revision();
                    worker.load(scene_with_sketches(s, work_dir, "sketch"));
                    s.awaiting_build = true;  // needs_reset clears once it has built
                    s.say("building the simulation ...");
                } catch (const std::exception& e) {
                    s.say(e.what(), true);
                }
            }
            if (s.live_dirty) {
                worker.set_live(live_params(s.scene));
                s.live_dirty = false;
            }
            update_painted_target(s, worker, snap);
            worker.set_view3d(s.view3.slice);

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            // No window backgrounds: glClear paints the same colour for free, while llvmpipe (Xvfb's
            // software GL) pays for every blended pixel; two full-window quads cost 10 ms a frame.
            const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                           ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                           ImGuiWindowFlags_NoBackground;
            ImGui::SetNextWindowPos(ImVec2(0, 0));
            ImGui::SetNextWindowSize(ImVec2(k_side, k_height));
            ImGui::Begin("aquaform", nullptr, fixed);
            PanelContext ctx{s, worker, snap, st};
            // The tab bar stays put; a tab's contents scroll under it when they are longer.
            if (ImGui::BeginTabBar("panels")) {
                for (const Panel& p : panels())
                    if (ImGui::BeginTabItem(p.title, nullptr,
                                            first_frame && o.tab == p.title ? ImGuiTabItemFlags_SetSelected : 0)) {
                        ImGui::BeginChild("tab", ImVec2(0, 420));
                        p.draw(ctx);
                        ImGui::EndChild();
                        ImGui::EndTabItem();
                    }
                ImGui::EndTabBar();
            }
            section("plots");
            plots_panel(ctx);
            ImGui::End();

            ImGui::SetNextWindowPos(ImVec2(k_side, 0));
            ImGui::SetNextWindowSize(ImVec2(k_width - k_side, k_height));
            ImGui::Begin("view", nullptr, fixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
            toolbar(s, worker, st, snap, fps);
            // A capture follows (a screenshot, a window frame): draw this very state.
            const bool exact = shooting || (s.exports.running && s.exports.window && worker.frame_awaiting_capture() > 0);
            std::vector<Vec<2>> outline;
            const Snapshot shown = shown_snapshot(s, snap, outline);
            if (shown.serial > 0 && shown.dim == 3) view3d.draw(s, shown);
            else draw_viewport(s, shown, view, exact, outline);
            ImGui::End();

            ImGui::Render();
            first_frame = false;
            int fw = 0, fh = 0;
            glfwGetFramebufferSize(window, &fw, &fh);
            glViewport(0, 0, fw, fh);
            const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
            glClearColor(bg.x, bg.y, bg.z, 1);
            glClear(GL_COLOR_BUFFER_BIT);
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

            // Window export: the frame the worker waits on has been drawn now.
            const int awaiting = worker.frame_awaiting_capture();
            if (s.exports.running && s.exports.window && awaiting > 0 && snap.frame == awaiting) {
                try {
                    const std::string dir = s.exports.dir + "/window";
                    std::filesystem::create_directories(dir);
                    char name[32];
                    std::snprintf(name, sizeof name, "/%04d.png", awaiting / std::max(1, s.exports.every));
                    sim2d::write_png_atomic(dir + name, read_window(window));
                    ++s.exports.window_written;
                } catch (const std::exception& e) {
                    s.say(std::string("window export stopped: ") + e.what(), true);
                    s.exports.window = false;
                    worker.hold_for_window(0);
                }
                worker.window_captured(awaiting);
            }
            // Screenshot mode: the frame asked for has landed and is drawn, or the run failed.
            if (shooting && !st.loading) {
                // A scene that did not build is bad input (2); a run that failed, 1.
                if (!st.error.empty() && (!st.has_session || !st.playing)) {
                    std::fprintf(stderr, "aquaform: error: %s\n", st.error.c_str());
                    code = st.has_session ? 1 : 2;
                    break;
                }
                const int want = std::min(o.frames, st.n_frames);
                if (snap.frame >= want && !st.playing) {
                    try {
                        sim2d::write_png_atomic(o.screenshot, read_window(window));
                    } catch (const std::exception& e) {
                        std::fprintf(stderr, "aquaform: error: %s\n", e.what());
                        code = 3;
                        break;
                    }
                    if (steps_at_start < 0) {  // the run ended before a window frame was counted
                        std::printf("aquaform gui: %s after %d frames (the run ended before the window drew a frame "
                                    "while simulating: no frame rate to report)\n",
                                    o.screenshot.c_str(), snap.frame);
                    } else {
                        const double sim_s = now_s() - sim_start;
                        const double fps_mean = stats.seconds > 0 ? stats.frames / stats.seconds : 0.0;
                        const Index steps = snap.steps - steps_at_start;
                        std::printf("aquaform gui: %s after %d frames; %d window frames in %.1f s while simulating: "
                                    "%.1f fps (slowest whole second %.1f fps, %.1f ms of work a frame); %lld steps, "
                                    "%.1f ms a step of wall time\n",
                                    o.screenshot.c_str(), snap.frame, stats.frames, stats.seconds, fps_mean,
                                    stats.worst_second < 1e8 ? stats.worst_second : fps_mean,
                                    stats.frames ? 1000 * stats.work / stats.frames : 0.0, static_cast<long long>(steps),
                                    steps > 0 ? 1000 * sim_s / double(steps) : 0.0);
                    }
                    break;
                }
            }
            glfwSwapBuffers(window);

            const double t_end = now_s();
            const double busy = t_end - t_frame;
            if (k_frame_budget > t_end - t_frame)
                std::this_thread::sleep_for(std::chrono::duration<double>(k_frame_budget - (t_end - t_frame)));
            const double t_now = now_s();
            const double dt = t_now - last;
            last = t_now;
            fps = fps == 0 ? 1 / dt : 0.9 * fps + 0.1 / dt;
            if (st.playing && st.has_session && !st.loading) {
                if (steps_at_start < 0) {
                    steps_at_start = snap.steps;
                    sim_start = t_now;
                }
                stats.add(t_now, dt, busy);
            }
        }
        if (s.sketch.job.valid()) s.sketch.job.wait();
        std::error_code ignored;
        std::filesystem::remove_all(work_dir, ignored);
    }
    if (g_signal) code = 128 + g_signal;
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return code;
}

}  // namespace aq::gui
