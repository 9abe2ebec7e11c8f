// strip.png and iou.png of `aquaform demo` (demo_pictures.h).
#include "demo_pictures.h"

#include "mesh_io.h"
#include "mesh_picture.h"
#include "metrics_reader.h"
#include "picture_strip.h"
#include "plot.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace aq::app {

namespace {

namespace fs = std::filesystem;

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();
constexpr int k_strip_frame_px = 256;   // width of each frame in strip.png
constexpr int k_strip_gap_px = 8;       // white between them

struct Frame {
    int n = 0;  // frames/NNNN.png or NNNN.obj
    std::string path;
    double t = k_nan;
};

// frames/NNNN.png (2D) or NNNN.obj (3D), by number; hidden temporaries (".0001.tmp.png") do not match.
std::vector<Frame> list_frames(const std::string& dir) {
    const std::string folder = dir + "/frames";
    std::error_code ec;
    if (!fs::is_directory(folder, ec))
        throw std::runtime_error("demo pictures: no frames folder '" + folder + "'");
    std::vector<Frame> frames;
    for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
        const std::string name = e.path().filename().string();
        if (name.size() != 8 || (name.substr(4) != ".png" && name.substr(4) != ".obj") ||
            !std::all_of(name.begin(), name.begin() + 4, [](unsigned char c) { return std::isdigit(c); }))
            continue;
        frames.push_back(Frame{std::stoi(name.substr(0, 4)), e.path().string(), k_nan});
    }
    if (ec) throw std::runtime_error("demo pictures: cannot list '" + folder + "': " + ec.message());
    if (frames.empty()) throw std::runtime_error("demo pictures: no frames (NNNN.png or NNNN.obj) in '" + folder + "'");
    std::sort(frames.begin(), frames.end(), [](const Frame& a, const Frame& b) { return a.n < b.n; });
    return frames;
}

// Output frame n is written when frame n * every of the run lands, at t = n * every / fps
// (scene.json has both). Without a readable scene.json the frames are taken to cover the metrics
// evenly, the last one at the last row's time.
void set_frame_times(std::vector<Frame>& frames, const std::string& dir, const MetricsColumns& metrics) {
    double seconds_per_frame = k_nan;
    std::ifstream in(dir + "/scene.json", std::ios::binary);
    if (in) {
        std::stringstream ss;
        ss << in.rdbuf();
        const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
        if (!j.is_discarded() && j.is_object()) {
            const auto time = j.find("time");
            const auto output = j.find("output");
            double fps = k_nan, every = 1;
            if (time != j.end() && time->is_object() && time->contains("fps") && (*time)["fps"].is_number())
                fps = (*time)["fps"].get<double>();
            if (output != j.end() && output->is_object() && output->contains("every") && (*output)["every"].is_number())
                every = (*output)["every"].get<double>();
            if (fps > 0 && every >= 1) seconds_per_frame = every / fps;
        }
    }
    if (!std::isfinite(seconds_per_frame)) {
        double t_last = k_nan;
        for (double t : metrics.t)
            if (std::isfinite(t)) t_last = t;
        seconds_per_frame = std::isfinite(t_last) && t_last > 0 ? t_last / frames.back().n : 0.0;
    }
    for (Frame& f : frames) f.t = f.n * seconds_per_frame;
}

std::string time_text(double t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", std::abs(t) < 0.095 ? 2 : 1, t);
    return buf;
}

// The first frame, the ones nearest `times`, the last; each at most once, in time order.
std::vector<size_t> strip_frames(const std::vector<Frame>& frames, const std::vector<double>& times) {
    std::vector<size_t> picked = {0};
    for (double target : times) {
        size_t best = 0;
        for (size_t k = 1; k < frames.size(); ++k)
            if (std::abs(frames[k].t - target) < std::abs(frames[best].t - target)) best = k;
        picked.push_back(best);
    }
    picked.push_back(frames.size() - 1);
    std::sort(picked.begin(), picked.end());
    picked.erase(std::unique(picked.begin(), picked.end()), picked.end());
    return picked;
}

// The domain's size from scene.json's grid.size (3D pictures frame it); (1, 1, 1) without one.
Vec<3> scene_domain(const std::string& dir) {
    Vec<3> size = Vec<3>::Ones();
    std::ifstream in(dir + "/scene.json", std::ios::binary);
    if (!in) return size;
    std::stringstream ss;
    ss << in.rdbuf();
    const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("grid") || !j["grid"].is_object()) return size;
    const nlohmann::json& g = j["grid"];
    if (g.contains("size") && g["size"].is_array() && g["size"].size() == 3)
        for (int a = 0; a < 3; ++a)
            if (g["size"][size_t(a)].is_number()) size[a] = g["size"][size_t(a)].get<double>();
    return size;
}

// A frame as a picture: the PNG itself (2D), or the OBJ drawn from the fixed camera with the
// run's target.obj over it when there is one (3D).
cv::Mat frame_picture(const Frame& f, const std::string& dir) {
    if (fs::path(f.path).extension() == ".png") return cv::imread(f.path, cv::IMREAD_COLOR);
    return run_mesh_picture(f.path, dir, scene_domain(dir));
}

void write_strip(const std::string& path, const std::vector<Frame>& frames, const MetricsColumns& metrics,
                 const std::vector<double>& times) {
    const std::string dir = fs::path(path).parent_path().string();
    std::vector<cv::Mat> parts;
    for (size_t k : strip_frames(frames, times)) {
        const Frame& f = frames[k];
        cv::Mat img = frame_picture(f, dir.empty() ? "." : dir);
        if (img.empty()) throw std::runtime_error("demo pictures: cannot read the frame '" + f.path + "'");
        const int h = std::max(1, int(std::lround(double(img.rows) * k_strip_frame_px / img.cols)));
        cv::resize(img, img, cv::Size(k_strip_frame_px, h), 0, 0,
                   img.cols > k_strip_frame_px ? cv::INTER_AREA : cv::INTER_LINEAR);
        std::string text = "t = " + time_text(f.t) + " s";
        const int row = nearest_row(metrics.t, f.t);
        if (row >= 0 && std::isfinite(metrics.iou_target[size_t(row)])) {
            char iou[32];
            std::snprintf(iou, sizeof iou, "   IoU %.2f", metrics.iou_target[size_t(row)]);
            text += iou;
        }
        parts.push_back(sim2d::labelled(img, text));
    }
    sim2d::write_png_atomic(path, sim2d::side_by_side(parts, k_strip_gap_px));
}

// Returns false (and writes nothing) when the run has no IoU: it had no target.
bool write_iou(const std::string& path, const std::vector<Frame>& frames, const MetricsColumns& metrics,
               const std::string& title, double goal_iou) {
    double t_end = frames.back().t;
    bool any = false;
    for (size_t k = 0; k < metrics.t.size(); ++k) {
        if (!std::isfinite(metrics.t[k])) continue;
        t_end = std::isfinite(t_end) ? std::max(t_end, metrics.t[k]) : metrics.t[k];
        any = any || std::isfinite(metrics.iou_target[k]);
    }
    if (!any) return false;
    if (!(t_end > 0)) t_end = 1;

    sim2d::PlotSeries iou;
    iou.label = "IoU";
    iou.x = metrics.t;
    iou.y = metrics.iou_target;
    iou.color = sim2d::plot_color(0);
    // The goal as dashes: NaN between the pairs of points breaks the line.
    sim2d::PlotSeries goal;
    char goal_label[32];
    std::snprintf(goal_label, sizeof goal_label, "goal %.2f", goal_iou);
    goal.label = goal_label;
    goal.color = sim2d::plot_color(3);
    constexpr int dashes = 40;
    const double d = t_end / (2 * dashes - 1);
    for (int k = 0; k < dashes; ++k) {
        goal.x.insert(goal.x.end(), {2 * k * d, (2 * k + 1) * d, k_nan});
        goal.y.insert(goal.y.end(), {goal_iou, goal_iou, k_nan});
    }

    sim2d::PlotSpec spec;
    spec.title = title;
    spec.x_label = "t [s]";
    spec.y_label = "IoU";
    spec.x_range = sim2d::PlotRange{0.0, t_end};
    spec.y_range = sim2d::PlotRange{0.0, 1.0};
    spec.legend = sim2d::LegendCorner::lower_right;  // the curve rises towards the upper right
    std::vector<sim2d::PlotSeries> series{iou};
    if (goal_iou > 0) series.push_back(goal);
    try {
        sim2d::write_line_plot(path, spec, series);
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(e.what());  // names path
    }
    return true;
}

}  // namespace

cv::Mat run_mesh_picture(const std::string& liquid_obj, const std::string& run_dir, const Vec<3>& domain) {
    sim3d::MeshView view;
    view.domain = domain;
    SimplexMesh<3> liquid, target;
    std::error_code ec;
    const std::string target_path = run_dir + "/target.obj";
    const bool has_target = fs::is_regular_file(target_path, ec);
    try {
        if (has_target) target = sim3d::load_mesh(target_path);
        // A run whose liquid is gone writes an OBJ without vertices: nothing to draw but the box.
        std::ifstream in(liquid_obj);
        if (!in) throw std::runtime_error("pictures: cannot read '" + liquid_obj + "'");
        std::string line;
        bool any = false;
        while (!any && std::getline(in, line)) any = line.rfind("v ", 0) == 0;
        if (any) liquid = sim3d::load_mesh(liquid_obj);
    } catch (const sim3d::MeshFileError& e) {
        throw std::runtime_error(std::string("pictures: ") + e.what());
    }
    return sim3d::render_meshes(liquid, has_target ? &target : nullptr, view);
}

bool write_demo_pictures(const std::string& dir, const std::string& title, double goal_iou,
                         const std::vector<double>& times) {
    const std::string metrics_path = dir + "/metrics.csv";
    std::error_code ec;
    if (!fs::is_regular_file(metrics_path, ec))
        throw std::runtime_error("demo pictures: no metrics file '" + metrics_path + "'");
    const MetricsColumns metrics = read_metrics_csv(metrics_path);
    if (metrics.t.empty()) throw std::runtime_error("demo pictures: '" + metrics_path + "' has no rows");
    std::vector<Frame> frames = list_frames(dir);
    set_frame_times(frames, dir, metrics);
    write_strip(dir + "/strip.png", frames, metrics, times);
    return write_iou(dir + "/iou.png", frames, metrics, title, goal_iou);
}

}  // namespace aq::app
