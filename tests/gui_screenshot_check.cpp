// Checks the GUI smoke test's screenshots (tests/gui_smoke.sh): the window's size (INTERFACE.md
// 1280x800), that it is not blank (panels with text, a viewport with liquid), and that the
// viewport changed between an early and a later frame as the liquid moved.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <set>

namespace {

int failures = 0;
void check(bool ok, const char* what, double value) {
    std::printf("%s %s: %g\n", ok ? "ok  " : "FAIL", what, value);
    if (!ok) ++failures;
}

// Water-blue pixels of the rendered frame (sim2d/frame_image.cpp: RGB 52, 122, 204).
double liquid_fraction(const cv::Mat& bgr) {
    int n = 0;
    for (int r = 0; r < bgr.rows; ++r)
        for (int c = 0; c < bgr.cols; ++c) {
            const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
            if (std::abs(p[0] - 204) < 12 && std::abs(p[1] - 122) < 12 && std::abs(p[2] - 52) < 12) ++n;
        }
    return double(n) / double(bgr.total());
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: gui_screenshot_check EARLY.png LATE.png\n");
        return 2;
    }
    const cv::Mat early = cv::imread(argv[1], cv::IMREAD_COLOR), late = cv::imread(argv[2], cv::IMREAD_COLOR);
    if (early.empty() || late.empty()) {
        std::fprintf(stderr, "gui_screenshot_check: cannot read %s or %s\n", argv[1], argv[2]);
        return 1;
    }
    check(early.cols == 1280 && early.rows == 800, "window width (1280x800)", early.cols);
    check(late.size() == early.size(), "same size", late.rows);
    if (failures) return 1;

    const cv::Rect side(0, 0, 430, 800), view(430, 90, 850, 710);  // gui/gui_app.cpp's layout
    for (const cv::Mat* m : {&early, &late}) {
        cv::Mat grey;
        cv::cvtColor(*m, grey, cv::COLOR_BGR2GRAY);
        cv::Scalar mean, dev;
        cv::meanStdDev(grey, mean, dev);
        check(dev[0] > 20, "not blank: grey level standard deviation", dev[0]);
        std::set<int> colours;
        for (int r = 0; r < m->rows; r += 2)
            for (int c = 0; c < m->cols; c += 2) {
                const cv::Vec3b p = m->at<cv::Vec3b>(r, c);
                colours.insert((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
            }
        check(colours.size() > 100, "distinct colours (> 100)", double(colours.size()));
        cv::Mat side_grey = grey(side), edges;
        cv::Canny(side_grey, edges, 50, 150);
        check(cv::countNonZero(edges) > 5000, "side bar has text and widgets (edge pixels > 5000)", cv::countNonZero(edges));
        check(liquid_fraction((*m)(view)) > 0.02, "viewport shows liquid (fraction > 0.02)", liquid_fraction((*m)(view)));
    }
    cv::Mat diff;
    cv::absdiff(early(view), late(view), diff);
    cv::Mat grey_diff;
    cv::cvtColor(diff, grey_diff, cv::COLOR_BGR2GRAY);
    const double changed = double(cv::countNonZero(grey_diff > 30)) / double(grey_diff.total());
    check(changed > 0.005, "viewport pixels that changed between the frames (> 0.5 %)", changed);
    std::printf("%s\n", failures ? "gui_screenshot_check: FAILED" : "gui_screenshot_check: passed");
    return failures ? 1 : 0;
}
