// `aquaform compare`: one scene, one run per control method, then a picture, IoU curves and a table
// of final metrics side by side (INTERFACE.md "Commands", SPEC §3 and §3.2).
#include "compare_command.h"

#include "json_reader.h"
#include "liquid_solver.h"
#include "demo_pictures.h"
#include "mesh_picture.h"
#include "metrics_reader.h"
#include "output.h"
#include "picture_strip.h"
#include "plot.h"
#include "scene.h"
#include "session.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace aq::app {

namespace {

namespace fs = std::filesystem;

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();
constexpr double k_settle_fraction = 0.95;  // "time to 95 % of the final IoU"
constexpr int k_gutter_px = 6;              // between the pictures of compare.png

std::string accepted_list() { return join(compare_method_names()); }

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

// CLI11 may hand over "jump,potential" as one entry or already split; accept both.
std::vector<std::string> checked_methods(const std::vector<std::string>& entries) {
    std::vector<std::string> methods;
    for (const std::string& entry : entries) {
        std::stringstream ss(entry);
        std::string word;
        bool any = false;
        while (std::getline(ss, word, ',')) {
            any = true;
            word = trim(word);
            if (word.empty())
                throw InputError("--methods '" + entry + "': an empty method name; give a comma-separated list of " +
                                 accepted_list());
            const auto& names = compare_method_names();
            if (std::find(names.begin(), names.end(), word) == names.end())
                throw InputError("--methods: unknown method '" + word + "'; accepted: " + accepted_list());
            if (std::find(methods.begin(), methods.end(), word) != methods.end())
                throw InputError("--methods: '" + word + "' is listed twice; each method runs once");
            methods.push_back(word);
        }
        if (!any || (!entry.empty() && entry.back() == ','))
            throw InputError("--methods '" + entry + "': an empty method name; give a comma-separated list of " +
                             accepted_list());
    }
    if (methods.empty()) throw InputError("--methods: no method given; accepted: " + accepted_list());
    return methods;
}

// Everything compare reports about one run, read back from the run's own files so that the table
// says exactly what DIR/<method>/summary.json and metrics.csv say.
struct MethodResult {
    std::string method;
    std::string dir;
    bool completed = false;
    bool diverged = false;
    bool interrupted = false;
    int diverged_step = 0;
    int frames = 0;                  // output frames written
    std::vector<double> t, iou, kinetic;
    double iou_final = k_nan, iou_best = k_nan, t_settle = k_nan;
    double volume_error_pct = k_nan, shape_error = k_nan, ke_ratio = k_nan;
    double ms_per_step = k_nan, control_cost_pct = k_nan;

    std::string status() const {
        if (diverged) return "diverged at step " + std::to_string(diverged_step);
        if (interrupted) return "interrupted";
        return completed ? "completed" : "not run";
    }
};

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void read_metrics(MethodResult& r) {
    MetricsColumns m = read_metrics_csv(r.dir + "/metrics.csv");
    r.t = std::move(m.t);
    r.iou = std::move(m.iou_target);
    r.kinetic = std::move(m.kinetic_energy);
}

double number_at(const Json& j, const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : k_nan;
}

void read_summary(MethodResult& r) {
    const std::string path = r.dir + "/summary.json";
    if (!fs::exists(path)) return;
    const Json j = Json::parse(read_text(path), nullptr, false);
    if (j.is_discarded() || !j.is_object()) return;
    r.iou_final = number_at(j, "iou_target");
    r.volume_error_pct = number_at(j, "volume_error_pct");
    r.shape_error = number_at(j, "shape_error");
    r.ms_per_step = number_at(j, "ms_per_step");
    r.control_cost_pct = number_at(j, "control_cost_pct");
    if (const double f = number_at(j, "frames"); std::isfinite(f)) r.frames = int(f);
    // A step that throws never reaches the metrics, so the failing step is the one after the last
    // recorded: exact whichever part of the solver gave up, with no message parsing.
    if (const double s = number_at(j, "steps"); std::isfinite(s)) r.diverged_step = int(s) + 1;
}

// Best, settling time and the kinetic-energy ratio from the per-step rows.
void derive(MethodResult& r) {
    double best = -1;
    for (double v : r.iou)
        if (std::isfinite(v)) best = std::max(best, v);
    if (best >= 0) r.iou_best = best;
    // Settling time: the first time after which IoU stays at or above 95 % of its final value. A
    // first crossing alone would credit a method that sweeps through the target and sloshes on.
    if (std::isfinite(r.iou_final) && r.iou_final > 0 && !r.iou.empty()) {
        const double threshold = k_settle_fraction * r.iou_final;
        size_t k = r.iou.size();
        while (k > 0 && std::isfinite(r.iou[k - 1]) && r.iou[k - 1] >= threshold) --k;
        if (k < r.iou.size()) r.t_settle = r.t[k];
    }
    if (r.t.empty()) {  // failed before its first step: summary.json's zeros measured nothing
        r.volume_error_pct = r.control_cost_pct = k_nan;
        return;
    }
    double peak = 0;
    for (double e : r.kinetic)
        if (std::isfinite(e)) peak = std::max(peak, e);
    if (!r.kinetic.empty() && std::isfinite(r.kinetic.back()))
        r.ke_ratio = peak > 0 ? r.kinetic.back() / peak : 0.0;  // never moved: at rest
}

// run_scene always prints its one-line summary; compare --quiet promises the table alone on stdout,
// so that line goes to /dev/null while a run is quiet. Warnings stay on stderr.
class StdoutSilencer {
public:
    explicit StdoutSilencer(bool active) {
        if (!active) return;
        std::fflush(stdout);
        saved_ = dup(STDOUT_FILENO);
        const int null_fd = open("/dev/null", O_WRONLY);
        if (saved_ < 0 || null_fd < 0 || dup2(null_fd, STDOUT_FILENO) < 0) {
            if (null_fd >= 0) close(null_fd);
            if (saved_ >= 0) close(saved_);
            saved_ = -1;  // cannot silence: the extra line is harmless
            return;
        }
        close(null_fd);
    }
    ~StdoutSilencer() {
        if (saved_ < 0) return;
        std::fflush(stdout);
        dup2(saved_, STDOUT_FILENO);
        close(saved_);
    }
    StdoutSilencer(const StdoutSilencer&) = delete;
    StdoutSilencer& operator=(const StdoutSilencer&) = delete;

private:
    int saved_ = -1;
};

std::string fixed(double v, int digits) {
    if (!std::isfinite(v)) return "";
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}
std::string general(double v) {
    if (!std::isfinite(v)) return "";
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.9g", v);  // enough to reproduce summary.json's value
    return buf;
}
std::string cell(double v, int digits) {
    const std::string s = fixed(v, digits);
    return s.empty() ? "-" : s;
}

const char* const k_csv_header =
    "method,iou_final,iou_best,t_iou95_s,volume_error_pct,shape_error,ke_final_over_peak,ms_per_step,"
    "control_cost_pct,status";

std::string compare_csv(const std::vector<MethodResult>& results) {
    std::string text = std::string(k_csv_header) + "\n";
    for (const MethodResult& r : results) {
        text += r.method;
        for (double v : {r.iou_final, r.iou_best, r.t_settle, r.volume_error_pct, r.shape_error, r.ke_ratio,
                         r.ms_per_step, r.control_cost_pct})
            text += "," + general(v);
        text += "," + r.status() + "\n";
    }
    return text;
}

std::string markdown_table(const std::vector<MethodResult>& results) {
    std::string t =
        "| method | IoU final | IoU best | t to 95 % IoU [s] | volume error [%] | shape error [cells] | "
        "KE final/peak | ms/step | control cost [%] | status |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
    for (const MethodResult& r : results)
        t += "| " + r.method + " | " + cell(r.iou_final, 3) + " | " + cell(r.iou_best, 3) + " | " +
             cell(r.t_settle, 3) + " | " + cell(r.volume_error_pct, 2) + " | " + cell(r.shape_error, 2) + " | " +
             cell(r.ke_ratio, 3) + " | " + cell(r.ms_per_step, 2) + " | " + cell(r.control_cost_pct, 1) + " | " +
             r.status() + " |\n";
    return t;
}

// A sentence from the numbers only: the methods are compared, nothing is assumed about a winner.
std::string outcome_line(const std::vector<MethodResult>& results) {
    const MethodResult* hi = nullptr;
    const MethodResult* lo = nullptr;
    for (const MethodResult& r : results) {
        if (!std::isfinite(r.iou_final)) continue;
        if (!hi || r.iou_final > hi->iou_final) hi = &r;
        if (!lo || r.iou_final < lo->iou_final) lo = &r;
    }
    if (!hi) return "No run reached a measured IoU.";
    if (hi == lo) return "Final IoU: " + fixed(hi->iou_final, 3) + " (" + hi->method + ").";
    if (hi->iou_final - lo->iou_final < 0.005)
        return "All methods end within 0.005 IoU of each other (" + fixed(lo->iou_final, 3) + " to " +
               fixed(hi->iou_final, 3) + "): at this length and resolution the table does not separate them.";
    return "Highest final IoU: " + hi->method + " (" + fixed(hi->iou_final, 3) + "); lowest: " + lo->method + " (" +
           fixed(lo->iou_final, 3) + ").";
}

std::string compare_md(const SceneConfig& scene, const std::vector<MethodResult>& results, const std::string& table,
                       bool picture, bool plot, const std::string& note) {
    std::string res;
    for (size_t a = 0; a < scene.res.size(); ++a) res += (a ? "x" : "") + std::to_string(scene.res[a]);
    char when[96];
    std::snprintf(when, sizeof when, "%d frames at %g fps (%.3g s)", scene.time.frames, scene.time.fps,
                  scene.time.frames / scene.time.fps);
    std::string md = "# compare: " + scene.name + "\n\n";
    md += "Scene `" + scene.file + "`, " + std::to_string(scene.dim) + "D, grid " + res + ", " + when +
          "; one run per control method (`control.method`), otherwise identical.\n\n";
    md += table + "\n";
    md += outcome_line(results) + "\n\n";
    md += "What to look for: the jump control (SPEC §3) both pushes liquid out of the air and pulls it into the "
          "target, so watch the concave corners and thin parts in compare.png; the potential field "
          "(SPEC §3.2) only pushes from outside the target, and the feedback force also brakes the liquid "
          "(its k_v term). In iou.png, a curve that overshoots and oscillates is sloshing; KE final/peak near 0 "
          "means the liquid has come to rest, near 1 that it is still moving. `t to 95 % IoU` is the first "
          "time after which IoU stays at or above 95 % of its final value; `control cost` is the share of each "
          "step spent on the control.\n\n";
    md += "Files: " + std::string(picture ? "compare.png (final frames), " : "") +
          (plot ? "iou.png (IoU against time), " : "") +
          "compare.csv (this table), <method>/ (each run's frames, metrics.csv and summary.json).\n";
    if (!note.empty()) md += "\n" + note + "\n";
    return md;
}

void write_png(const std::string& path, const cv::Mat& image) {
    try {
        sim2d::write_png_atomic(path, image);
    } catch (const std::runtime_error& e) {
        throw ResourceError(e.what());  // as write_text_atomic: output that cannot be written
    }
}

// The last frame a run wrote, or its final mask when frames were off, or a grey card saying why
// there is none; always w x h BGR.
cv::Mat final_picture(const MethodResult& r, int w, int h) {
    cv::Mat img;
    // summary.json counts output frames also when output.frames is off, so look before reading.
    const std::string frame = r.dir + "/frames/" + frame_file_name(std::max(1, r.frames), "png");
    if (r.frames > 0 && fs::is_regular_file(frame)) img = cv::imread(frame, cv::IMREAD_COLOR);
    // A diverged run writes no final mask, and one left over from an earlier run would lie.
    if (img.empty() && r.completed) {
        const std::string final_mask = r.dir + "/final_liquid.png";
        const cv::Mat mask = fs::is_regular_file(final_mask) ? cv::imread(final_mask, cv::IMREAD_GRAYSCALE) : cv::Mat();
        if (!mask.empty()) {
            cv::Mat big;
            cv::resize(mask, big, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
            img = cv::Mat(h, w, CV_8UC3, cv::Scalar(248, 246, 244));
            img.setTo(cv::Scalar(204, 122, 52), big > 127);  // the frames' air and water colours (BGR)
        }
    }
    if (img.empty()) {
        img = cv::Mat(h, w, CV_8UC3, cv::Scalar(200, 200, 200));
        const double scale = std::max(0.4, w / 700.0);
        const int thickness = std::max(1, int(std::lround(2 * scale)));
        int baseline = 0;
        const cv::Size size = cv::getTextSize("no frame", cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
        cv::putText(img, "no frame", cv::Point((w - size.width) / 2, (h + size.height) / 2), cv::FONT_HERSHEY_SIMPLEX,
                    scale, cv::Scalar(60, 60, 60), thickness, cv::LINE_AA);
    }
    if (img.cols != w || img.rows != h) cv::resize(img, img, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    return img;
}

// 3D: the run's final surface drawn from the fixed camera with its target.obj over it
// (sim3d/mesh_picture.h), or the grey card when the run left none.
cv::Mat final_picture_3d(const MethodResult& r, const SceneConfig& scene) {
    const sim3d::MeshView view;  // its picture size
    const std::string liquid = r.dir + "/final_liquid.obj";
    if (!r.completed || !fs::is_regular_file(liquid)) return final_picture(MethodResult{}, view.width, view.height);
    try {
        return run_mesh_picture(liquid, r.dir, Vec<3>(scene.size[0], scene.size[1], scene.size[2]));
    } catch (const std::runtime_error&) {
        return final_picture(MethodResult{}, view.width, view.height);
    }
}

void write_compare_png(const std::string& path, const SceneConfig& scene, const std::vector<MethodResult>& results) {
    const int ppc = pixels_per_cell(scene.res[0]);
    const int w = scene.res[0] * ppc, h = scene.res[1] * ppc;  // the frames' size (write_frame_png)
    std::vector<cv::Mat> parts;
    for (const MethodResult& r : results) {
        std::string text = r.method;
        if (r.diverged || r.interrupted) text += ": " + r.status();
        else if (std::isfinite(r.iou_final)) text += "  IoU " + fixed(r.iou_final, 3);
        const cv::Mat picture = scene.dim == 3 ? final_picture_3d(r, scene) : final_picture(r, w, h);
        parts.push_back(sim2d::labelled(picture, text, r.diverged || r.interrupted));
    }
    // Strips differ in height when a label was shrunk: side_by_side pads them at the top.
    write_png(path, sim2d::side_by_side(parts, k_gutter_px));
}

// Returns false when no run has a finite IoU to draw (every one failed before its first step).
bool write_iou_plot(const std::string& path, const SceneConfig& scene, const std::vector<MethodResult>& results) {
    std::vector<sim2d::PlotSeries> series;
    for (size_t i = 0; i < results.size(); ++i) {
        const MethodResult& r = results[i];
        bool any = false;
        for (size_t k = 0; k < r.t.size(); ++k) any = any || (std::isfinite(r.t[k]) && std::isfinite(r.iou[k]));
        if (!any) continue;
        sim2d::PlotSeries s;
        s.label = r.method + (r.diverged ? " (diverged)" : r.interrupted ? " (interrupted)" : "");
        s.x = r.t;
        s.y = r.iou;
        s.color = sim2d::plot_color(int(i));  // by position in --methods, so colours do not shift
        series.push_back(std::move(s));
    }
    if (series.empty()) return false;
    sim2d::PlotSpec spec;
    spec.title = "IoU with the target: " + scene.name;
    spec.x_label = "t [s]";
    spec.y_label = "IoU";
    spec.x_range = sim2d::PlotRange{0.0, scene.time.frames / scene.time.fps};
    spec.y_range = sim2d::PlotRange{0.0, 1.0};
    spec.legend = sim2d::LegendCorner::lower_right;  // IoU curves rise towards the upper right
    sim2d::write_line_plot(path, spec, series);
    return true;
}

}  // namespace

const std::vector<std::string>& compare_method_names() {
    static const std::vector<std::string> names = {"jump", "potential", "feedback", "none"};
    return names;
}

int run_compare(const CompareOptions& options) {
    const std::vector<std::string> methods = checked_methods(options.methods);
    std::vector<std::string> sets = options.sets;
    if (options.frames > 0) sets.push_back("time.frames=" + std::to_string(options.frames));

    // Every run's scene is loaded before the first one starts, so a bad --set fails with nothing written.
    const SceneConfig base = load_scene(options.scene_path, sets);
    if (!base.has_target())
        throw InputError(options.scene_path + ": compare needs a target: the scene has no 'target', so no control "
                                              "method would act; add one (e.g. \"target\": {\"text\": \"CASA\"})");
    std::vector<SceneConfig> scenes;
    for (const std::string& m : methods) {
        std::vector<std::string> s = sets;
        s.push_back("control.method=\"" + m + "\"");  // last, so it wins over a --set of the same key
        scenes.push_back(load_scene(options.scene_path, s));
    }

    const std::string dir = options.out.empty() ? "out/" + base.name + "_compare" : options.out;
    const bool progress = !options.quiet && isatty(STDOUT_FILENO);
    std::vector<MethodResult> results;
    std::vector<std::string> failures;  // "method: why", for the one stderr line at the end
    int code = 0;
    for (size_t i = 0; i < methods.size(); ++i) {
        MethodResult r;
        r.method = methods[i];
        r.dir = dir + "/" + methods[i];
        if (!options.quiet) {
            std::printf("compare: [%zu/%zu] %s -> %s\n", i + 1, methods.size(), r.method.c_str(), r.dir.c_str());
            std::fflush(stdout);
        }
        int run_code = 0;
        try {
            StdoutSilencer silence(options.quiet);
            run_code = run_scene(scenes[i], RunOptions{r.dir, progress, options.quiet});
        } catch (const SimulationError& e) {
            // One method blowing up is a result of the comparison, not the end of it.
            r.diverged = true;
            failures.push_back(r.method + ": " + e.what());
            if (!options.quiet) std::printf("compare: %s diverged: %s; going on\n", r.method.c_str(), e.what());
            code = 1;
        }
        r.completed = run_code == 0 && !r.diverged;
        r.interrupted = run_code != 0;
        read_summary(r);
        read_metrics(r);
        derive(r);
        results.push_back(std::move(r));
        if (run_code != 0) {  // SIGINT / SIGTERM: the user wants to stop; tabulate what ran
            code = run_code;
            break;
        }
    }

    make_dirs(dir);
    const bool picture = true;
    std::string note;
    write_compare_png(dir + "/compare.png", base, results);
    if (base.dim == 3) note = "3D scene: the pictures draw each method's final_liquid.obj over the target.";
    const bool plot = write_iou_plot(dir + "/iou.png", base, results);
    if (!plot) note += std::string(note.empty() ? "" : " ") + "No run recorded a step, so there is no iou.png.";
    const std::string table = markdown_table(results);
    write_text_atomic(dir + "/compare.csv", compare_csv(results));
    write_text_atomic(dir + "/compare.md", compare_md(base, results, table, picture, plot, note));

    std::fputs(table.c_str(), stdout);
    if (!options.quiet) {
        std::printf("%s\n", outcome_line(results).c_str());
        if (!note.empty()) std::printf("compare: %s\n", note.c_str());
        std::printf("compare: written %s/compare.md, compare.csv%s%s\n", dir.c_str(), picture ? ", compare.png" : "",
                    plot ? ", iou.png" : "");
    }
    std::fflush(stdout);
    // INTERFACE.md: a failure is one line on stderr, however many methods diverged.
    if (!failures.empty())
        std::fprintf(stderr, "aquaform: error: compare: the simulation diverged for %s; compare went on and wrote the "
                             "table of every method to %s/compare.md\n",
                     join(failures, "; ").c_str(), dir.c_str());
    return code;
}

}  // namespace aq::app
