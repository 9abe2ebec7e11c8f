// `aquaform demo`'s strip.png and iou.png (app/demo_pictures.h) on a fake run folder, and the
// metrics.csv reader they share with compare.
#include "demo_pictures.h"
#include "metrics_reader.h"

#include "test_helpers.h"

#include <doctest/doctest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using aq::test::TempDir;

constexpr int k_frames = 30;       // frames/0001.png .. 0030.png, 0.1 s apart (3 s)
constexpr int k_steps_per_frame = 3;
constexpr int k_frame_px = 64;

// Frame n is filled with a colour that encodes n, so the strip tells which frames it shows.
cv::Scalar frame_colour(int n) { return cv::Scalar(8 * n, 100, 200); }

// A run folder as `aquaform run` leaves it: frames, and metrics.csv with three steps a frame and
// IoU rising linearly from 0.3 to 0.9 over the 3 s.
void fake_run(const std::string& dir) {
    fs::create_directories(dir + "/frames");
    for (int n = 1; n <= k_frames; ++n) {
        char name[16];
        std::snprintf(name, sizeof name, "%04d.png", n);
        REQUIRE(cv::imwrite(dir + "/frames/" + name, cv::Mat(k_frame_px, k_frame_px, CV_8UC3, frame_colour(n))));
    }
    std::ofstream csv(dir + "/metrics.csv");
    csv << "step,t,dt,volume,volume_error_pct,iou_target,shape_error,max_div,cg_iters,cg_residual,kinetic_energy,"
           "ms_advect,ms_reinit,ms_control,ms_solve,ms_tracker,ms_total,theta_clamps,max_speed\n";
    const int steps = k_frames * k_steps_per_frame;
    const double dt = 0.1 / k_steps_per_frame;
    for (int s = 1; s <= steps; ++s) {
        const double t = s * dt;
        csv << s << "," << t << "," << dt << ",0.25,0.01," << 0.3 + 0.2 * t << ",0.5,1e-9,20,1e-10,"
            << (s == 5 ? std::string() : std::string("0.001")) << ",1,1,1,1,1,5,0,0.5\n";
    }
}

// The frame number shown in the strip's tile k (tiles of tile px and gaps of gap px), read from
// the colour in the middle of the tile's bottom row.
int shown_frame(const cv::Mat& strip, int k, int tile, int gap) {
    const cv::Vec3b c = strip.at<cv::Vec3b>(strip.rows - 2, k * (tile + gap) + tile / 2);
    return int(std::lround(c[0] / 8.0));
}

int count_near(const cv::Mat& img, const cv::Scalar& bgr, int tolerance) {
    int n = 0;
    for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x) {
            const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
            if (std::abs(p[0] - bgr[0]) <= tolerance && std::abs(p[1] - bgr[1]) <= tolerance &&
                std::abs(p[2] - bgr[2]) <= tolerance)
                ++n;
        }
    return n;
}

std::string runtime_error_of(const std::string& dir) {
    try {
        aq::app::write_demo_pictures(dir, "2007 -> CASA: IoU with the target", 0.92);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("demo pictures: strip.png shows five labelled frames and iou.png the IoU curve with the goal") {
    TempDir tmp;
    const std::string dir = tmp / "run";
    fake_run(dir);
    aq::app::write_demo_pictures(dir, "2007 -> CASA: IoU with the target", 0.92);

    const cv::Mat strip = cv::imread(dir + "/strip.png", cv::IMREAD_COLOR);
    REQUIRE(!strip.empty());
    const int tile = 256;
    CHECK(strip.cols >= 5 * tile);
    CHECK(strip.cols <= 5 * tile + 4 * 20);  // small gaps only
    CHECK(strip.rows > tile);                // the label strips
    CHECK(strip.rows < tile + 80);
    const int gap = (strip.cols - 5 * tile) / 4;
    // Without scene.json the frames are 0.1 s apart: the first, t = 0.3 s, 1 s, 2.5 s, the last.
    const int expected[] = {1, 3, 10, 25, 30};
    for (int k = 0; k < 5; ++k) CHECK(shown_frame(strip, k, tile, gap) == expected[k]);
    // Each label strip is white with dark text in it; the gaps are white.
    const cv::Mat label = strip(cv::Rect(0, 0, tile, strip.rows - tile));
    CHECK(count_near(label, cv::Scalar(255, 255, 255), 0) > int(label.total() / 2));
    CHECK(count_near(label, cv::Scalar(40, 40, 40), 60) > 20);
    if (gap > 0) CHECK(count_near(strip(cv::Rect(tile, 0, gap, strip.rows)), cv::Scalar(255, 255, 255), 0) ==
                       gap * strip.rows);

    const cv::Mat plot = cv::imread(dir + "/iou.png", cv::IMREAD_COLOR);
    REQUIRE(!plot.empty());
    CHECK(plot.cols == 800);
    CHECK(plot.rows == 500);
    CHECK(count_near(plot, cv::Scalar(180, 119, 31), 30) > 200);  // the IoU curve (tab10 blue)
    CHECK(count_near(plot, cv::Scalar(40, 39, 214), 30) > 200);   // the goal line (tab10 red)
    for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename().string()[0] != '.');  // no temporaries
}

TEST_CASE("demo pictures: frame times come from scene.json, and a frame picked twice is shown once") {
    TempDir tmp;
    const std::string dir = tmp / "run";
    fake_run(dir);
    // 30 fps, every frame: frame n at n / 30 s, so 1 s and 2.5 s both pick the last frame.
    std::ofstream(dir + "/scene.json") << R"({"time": {"frames": 30, "fps": 30}, "output": {"every": 1}})";
    aq::app::write_demo_pictures(dir, "2007 -> CASA: IoU with the target", 0.92);
    const cv::Mat strip = cv::imread(dir + "/strip.png", cv::IMREAD_COLOR);
    REQUIRE(!strip.empty());
    const int tile = 256;
    CHECK(strip.cols >= 3 * tile);
    CHECK(strip.cols <= 3 * tile + 2 * 20);
    const int gap = (strip.cols - 3 * tile) / 2;
    const int expected[] = {1, 9, 30};
    for (int k = 0; k < 3; ++k) CHECK(shown_frame(strip, k, tile, gap) == expected[k]);
}

TEST_CASE("demo pictures: a folder without metrics or frames is an error naming the file") {
    TempDir tmp;
    const std::string dir = tmp / "run";
    fake_run(dir);
    fs::remove(dir + "/metrics.csv");
    CHECK(contains(runtime_error_of(dir), dir + "/metrics.csv"));

    fake_run(dir);
    fs::remove_all(dir + "/frames");
    CHECK(contains(runtime_error_of(dir), dir + "/frames"));
    fs::create_directories(dir + "/frames");
    CHECK(contains(runtime_error_of(dir), dir + "/frames"));
    CHECK(!fs::exists(dir + "/strip.png"));
}

TEST_CASE("metrics reader: columns by header name, empty fields and missing files") {
    TempDir tmp;
    const std::string dir = tmp / "run";
    fake_run(dir);
    const aq::app::MetricsColumns m = aq::app::read_metrics_csv(dir + "/metrics.csv");
    REQUIRE(m.t.size() == size_t(k_frames * k_steps_per_frame));
    REQUIRE(m.iou_target.size() == m.t.size());
    REQUIRE(m.kinetic_energy.size() == m.t.size());
    CHECK(m.t[2] == doctest::Approx(0.1));
    CHECK(m.iou_target[2] == doctest::Approx(0.32));
    CHECK(std::isnan(m.kinetic_energy[4]));  // step 5 left it empty
    CHECK(m.kinetic_energy[5] == doctest::Approx(0.001));
    CHECK(aq::app::nearest_row(m.t, 1.0) == 29);
    CHECK(aq::app::nearest_row(m.t, -5.0) == 0);
    CHECK(aq::app::nearest_row({}, 1.0) == -1);
    CHECK(aq::app::read_metrics_csv(tmp / "missing.csv").t.empty());
}
