// Checks the GUI smoke test's screenshots (tests/gui_smoke.sh): the window's size (INTERFACE.md
// 1280x800), that it is not blank (panels with text, a viewport with liquid), and that the
// viewport changed between an early and a later frame as the liquid moved.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <set>
#include <string>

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

// 3D screenshots (--3d A B): in the view, the shaded liquid (blue, in many shades) and the
// translucent target (orange) are both there, and two cameras give different pictures.
int check_3d(const char* path_a, const char* path_b) {
    const cv::Mat a = cv::imread(path_a, cv::IMREAD_COLOR), b = cv::imread(path_b, cv::IMREAD_COLOR);
    if (a.empty() || b.empty()) {
        std::fprintf(stderr, "gui_screenshot_check: cannot read %s or %s\n", path_a, path_b);
        return 1;
    }
    check(a.cols == 1280 && a.rows == 800 && b.size() == a.size(), "window size (1280x800)", a.cols);
    if (failures) return 1;
    const cv::Rect view(440, 100, 830, 690);
    for (const cv::Mat* m : {&a, &b}) {
        int blue = 0, orange = 0;
        std::set<int> shades;
        for (int r = view.y; r < view.y + view.height; ++r)
            for (int c = view.x; c < view.x + view.width; ++c) {
                const cv::Vec3b p = m->at<cv::Vec3b>(r, c);  // B, G, R
                if (p[0] > p[2] + 50 && p[0] > p[1]) {
                    ++blue;
                    shades.insert(p[0] / 4);
                }
                if (p[2] > p[0] + 40 && p[2] > p[1]) ++orange;
            }
        const double n = double(view.area());
        check(blue / n > 0.01, "view shows the liquid (blue fraction > 0.01)", blue / n);
        check(shades.size() > 15, "the liquid is shaded (distinct blue levels > 15)", double(shades.size()));
        check(orange / n > 0.005, "view shows the target (orange fraction > 0.005)", orange / n);
    }
    cv::Mat diff, grey;
    cv::absdiff(a(view), b(view), diff);
    cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
    const double changed = double(cv::countNonZero(grey > 30)) / double(grey.total());
    check(changed > 0.02, "the two cameras' views differ (> 2 % of the pixels)", changed);
    std::printf("%s\n", failures ? "gui_screenshot_check --3d: FAILED" : "gui_screenshot_check --3d: passed");
    return failures ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 4 && std::string(argv[1]) == "--3d") return check_3d(argv[2], argv[3]);
    if (argc != 3) {
        std::fprintf(stderr, "usage: gui_screenshot_check EARLY.png LATE.png | --3d A.png B.png\n");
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
