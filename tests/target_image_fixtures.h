// Shared fixtures of the picture-to-SDF tests (tests/test_target_image*.cpp): generated pictures,
// exact distances and error measures.
#pragma once
#include "level_set.h"
#include "scene.h"
#include "sdf_command.h"
#include "target_image.h"
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>

using namespace aq;
using namespace aq::sim2d;
namespace fs = std::filesystem;

namespace target_image_test {

constexpr Real k_pi = 3.14159265358979323846;

// A fresh, empty folder per test case, removed at its end.
struct Scratch {
    fs::path path;
    explicit Scratch(const std::string& name)
        : path(fs::temp_directory_path() / ("aq_test_target_image_" + name + "_" + std::to_string(::getpid()))) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
};

// Exact area of the disk (centre c, radius r, image coordinates: y down) inside the pixel
// [x0, x0 + 1] x [y0, y0 + 1]: the chord through each of many thin columns is exact, so the
// midpoint rule in x leaves ~1e-5 of a pixel.
inline Real disk_pixel_area(Real cx, Real cy, Real r, Real x0, Real y0) {
    constexpr int n = 256;
    Real sum = 0;
    for (int k = 0; k < n; ++k) {
        const Real x = x0 + (k + 0.5) / n, u = x - cx;
        if (std::abs(u) >= r) continue;
        const Real s = std::sqrt(r * r - u * u);
        sum += std::max<Real>(0, std::min(y0 + 1, cy + s) - std::max(y0, cy - s));
    }
    return sum / n;
}

// An anti-aliased 8-bit grey disk, white on black: each pixel is its exact area coverage.
inline cv::Mat disk_image(int w, int h, Real cx, Real cy, Real r) {
    cv::Mat img(h, w, CV_8U);
    for (int row = 0; row < h; ++row)
        for (int col = 0; col < w; ++col) {
            const Real dx = std::max({Real(col) - cx, cx - Real(col + 1), Real(0)});
            const Real dy = std::max({Real(row) - cy, cy - Real(row + 1), Real(0)});
            const Real far_x = std::max(std::abs(col - cx), std::abs(col + 1 - cx));
            const Real far_y = std::max(std::abs(row - cy), std::abs(row + 1 - cy));
            Real a;
            if (dx * dx + dy * dy >= r * r) a = 0;
            else if (far_x * far_x + far_y * far_y <= r * r) a = 1;
            else a = disk_pixel_area(cx, cy, r, col, row);
            img.at<uchar>(row, col) = cv::saturate_cast<uchar>(std::lround(255 * a));
        }
    return img;
}

// The same disk thresholded to a binary picture.
inline cv::Mat binary(const cv::Mat& img) {
    cv::Mat b;
    cv::threshold(img, b, 127, 255, cv::THRESH_BINARY);
    return b;
}

inline std::string write_png(const fs::path& dir, const std::string& name, const cv::Mat& img) {
    const std::string path = (dir / name).string();
    REQUIRE(cv::imwrite(path, img));
    return path;
}

// The largest |phi - exact| over the cells whose exact distance is at most `band` (metres).
inline Real max_error(const CellField<2>& phi, const std::function<Real(const Vec<2>&)>& exact, Real band) {
    Real worst = 0;
    for (Index i = 0; i < phi.shape.n_cells(); ++i) {
        const Real e = exact(phi.shape.cell_center(phi.shape.coord(i)));
        if (std::abs(e) <= band) worst = std::max(worst, std::abs(phi[i] - e));
    }
    return worst;
}

// The brief's baseline: f = (0.5 - c) h redistanced by the level-set code (Chopp closest points
// near the interface, fast sweeping beyond), to compare with sdf_from_coverage.
inline CellField<2> baseline_sdf(const CellField<2>& cov) {
    CellField<2> f(cov.shape);
    for (Index i = 0; i < cov.shape.n_cells(); ++i) f[i] = (0.5 - cov[i]) * cov.shape.h;
    reinitialize<2>(f, 2, true);
    return f;
}

inline CellField<2> grid_coverage(const std::string& path, const GridShape<2>& g, Fit fit = Fit::Fill) {
    ImageSpec spec;
    spec.path = path;
    spec.place.fit = fit;
    return coverage_on_grid(image_coverage(spec), g, spec.place);
}

// Signed distance to an axis-aligned box (exact, Euclidean).
inline Real box_sdf(const Vec<2>& p, const Vec<2>& lo, const Vec<2>& hi) {
    const Vec<2> c = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    const Vec<2> q = (p - c).cwiseAbs() - half;
    return q.cwiseMax(0).norm() + std::min(q.maxCoeff(), Real(0));
}

// Signed distance to the ellipse (x/a)^2 + (y/b)^2 = 1, a >= b, centred at the origin: the
// closest point by bisection on the Lagrange parameter (Eberly, "Distance from a point to an
// ellipse"), exact to round-off.
inline Real ellipse_sdf(const Vec<2>& p, Real a, Real b) {
    const Real x0 = std::abs(p.x()), y0 = std::abs(p.y());
    const bool inside = (x0 / a) * (x0 / a) + (y0 / b) * (y0 / b) < 1;
    Real dist;
    if (y0 > 0 && x0 > 0) {
        auto f = [&](Real t) {
            const Real u = a * x0 / (t + a * a), v = b * y0 / (t + b * b);
            return u * u + v * v - 1;
        };
        Real lo = -b * b + b * y0, hi = -b * b + std::sqrt(a * a * x0 * x0 + b * b * y0 * y0);
        for (int it = 0; it < 200; ++it) {
            const Real mid = 0.5 * (lo + hi);
            (f(mid) > 0 ? lo : hi) = mid;
        }
        const Real t = 0.5 * (lo + hi);
        dist = std::hypot(a * a * x0 / (t + a * a) - x0, b * b * y0 / (t + b * b) - y0);
    } else if (y0 > 0) {
        dist = std::abs(y0 - b);
    } else if (x0 < (a * a - b * b) / a) {
        const Real x = a * a * x0 / (a * a - b * b), y = b * std::sqrt(std::max<Real>(0, 1 - (x / a) * (x / a)));
        dist = std::hypot(x - x0, y);
    } else {
        dist = std::abs(x0 - a);
    }
    return inside ? -dist : dist;
}

inline int components(const cv::Mat& mask8) {
    cv::Mat labels;
    return cv::connectedComponents(mask8, labels, 8) - 1;  // minus the background
}

inline cv::Mat inside_mask(const CellField<2>& phi) {
    const GridShape<2>& g = phi.shape;
    cv::Mat m(g.res[1], g.res[0], CV_8U);
    for (int j = 0; j < g.res[1]; ++j)
        for (int i = 0; i < g.res[0]; ++i) m.at<uchar>(g.res[1] - 1 - j, i) = phi(IVec<2>(i, j)) < 0 ? 255 : 0;
    return m;
}

template <class E> std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    }
    return "<no error>";
}

// A disk of radius 40 px, off the pixel grid, in a 128 x 128 picture.
constexpr Real k_cx = 64.3, k_cy = 63.6, k_r = 40;
inline Real disk_exact(const Vec<2>& p, Real px) {  // p in metres on a grid of px metres per pixel
    return std::hypot(p.x() / px - k_cx, 128 - p.y() / px - k_cy) * px - k_r * px;
}

}  // namespace target_image_test
