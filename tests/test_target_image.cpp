// Tests of the 2D picture targets (SPEC §4): coverage from images and text, exact area
// resampling onto the grid, Euclidean signed distances in metres, bad input, `aquaform sdf`.
// Every picture is drawn at run time with OpenCV into a scratch folder.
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

namespace {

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
Real disk_pixel_area(Real cx, Real cy, Real r, Real x0, Real y0) {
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
cv::Mat disk_image(int w, int h, Real cx, Real cy, Real r) {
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
cv::Mat binary(const cv::Mat& img) {
    cv::Mat b;
    cv::threshold(img, b, 127, 255, cv::THRESH_BINARY);
    return b;
}

std::string write_png(const fs::path& dir, const std::string& name, const cv::Mat& img) {
    const std::string path = (dir / name).string();
    REQUIRE(cv::imwrite(path, img));
    return path;
}

// The largest |phi - exact| over the cells whose exact distance is at most `band` (metres).
Real max_error(const CellField<2>& phi, const std::function<Real(const Vec<2>&)>& exact, Real band) {
    Real worst = 0;
    for (Index i = 0; i < phi.shape.n_cells(); ++i) {
        const Real e = exact(phi.shape.cell_center(phi.shape.coord(i)));
        if (std::abs(e) <= band) worst = std::max(worst, std::abs(phi[i] - e));
    }
    return worst;
}

// The brief's baseline: f = (0.5 - c) h redistanced by the level-set code (Chopp closest points
// near the interface, fast sweeping beyond), to compare with sdf_from_coverage.
CellField<2> baseline_sdf(const CellField<2>& cov) {
    CellField<2> f(cov.shape);
    for (Index i = 0; i < cov.shape.n_cells(); ++i) f[i] = (0.5 - cov[i]) * cov.shape.h;
    reinitialize<2>(f, 2, true);
    return f;
}

CellField<2> grid_coverage(const std::string& path, const GridShape<2>& g, Fit fit = Fit::Fill) {
    ImageSpec spec;
    spec.path = path;
    spec.place.fit = fit;
    return coverage_on_grid(image_coverage(spec), g, spec.place);
}

// Signed distance to an axis-aligned box (exact, Euclidean).
Real box_sdf(const Vec<2>& p, const Vec<2>& lo, const Vec<2>& hi) {
    const Vec<2> c = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    const Vec<2> q = (p - c).cwiseAbs() - half;
    return q.cwiseMax(0).norm() + std::min(q.maxCoeff(), Real(0));
}

// Signed distance to the ellipse (x/a)^2 + (y/b)^2 = 1, a >= b, centred at the origin: the
// closest point by bisection on the Lagrange parameter (Eberly, "Distance from a point to an
// ellipse"), exact to round-off.
Real ellipse_sdf(const Vec<2>& p, Real a, Real b) {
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

int components(const cv::Mat& mask8) {
    cv::Mat labels;
    return cv::connectedComponents(mask8, labels, 8) - 1;  // minus the background
}

cv::Mat inside_mask(const CellField<2>& phi) {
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
Real disk_exact(const Vec<2>& p, Real px) {  // p in metres on a grid of px metres per pixel
    return std::hypot(p.x() / px - k_cx, 128 - p.y() / px - k_cy) * px - k_r * px;
}

}  // namespace

TEST_CASE("target_image: anti-aliased disk, same resolution: |SDF - exact| <= 0.25 px within 10 px") {
    const Scratch scratch_dir("aa_disk");
    const fs::path& dir = scratch_dir.path;
    const std::string path = write_png(dir, "disk.png", disk_image(128, 128, k_cx, k_cy, k_r));
    const GridShape<2> g(IVec<2>(128, 128), 1.0);  // h = 1 px
    const CellField<2> cov = grid_coverage(path, g);
    const CellField<2> phi = sdf_from_coverage(cov);
    auto exact = [](const Vec<2>& p) { return disk_exact(p, 1.0); };
    const Real err = max_error(phi, exact, 10);
    const Real err_base = max_error(baseline_sdf(cov), exact, 10);
    MESSAGE("AA disk r=40 px, h=1 px: max |SDF - exact| within 10 px = " << err << " px (baseline (0.5-c)h + reinitialize: "
                                                                             << err_base << " px)");
    CHECK(err <= 0.25);
    // Far from the edge it stays Euclidean too: the centre is -r.
    const Real far = max_error(phi, exact, 200);
    MESSAGE("  over the whole grid: " << far << " px");
    CHECK(far <= 0.25);
}

TEST_CASE("target_image: anti-aliased disk on grids at half, twice and four times the image resolution") {
    const Scratch scratch_dir("aa_disk_res");
    const fs::path& dir = scratch_dir.path;
    const std::string path = write_png(dir, "disk.png", disk_image(128, 128, k_cx, k_cy, k_r));
    // Half: h = 2 px; each cell's coverage is the exact mean of 4 pixels, so the bound scales
    // with h: 0.25 cells = 0.5 px.
    {
        const GridShape<2> g(IVec<2>(64, 64), 2.0);
        const CellField<2> cov = grid_coverage(path, g);
        auto exact = [](const Vec<2>& p) { return disk_exact(p, 1.0); };
        const Real err = max_error(sdf_from_coverage(cov), exact, 10);
        const Real base = max_error(baseline_sdf(cov), exact, 10);
        MESSAGE("half resolution (h = 2 px): max error within 10 px = " << err << " px (baseline " << base << " px)");
        CHECK(err <= 0.5);
    }
    // Double: h = 0.5 px; the picture holds no detail below a pixel (each pixel is a constant box
    // over 2 x 2 cells), so the bound stays in pixels: 0.25 px = 0.5 cells. sdf_from_coverage is
    // told the pixel size (image_sdf does that itself); without it the blocks cost ~0.3 px.
    for (const int factor : {2, 4}) {
        const GridShape<2> g(IVec<2>(128 * factor, 128 * factor), 1.0 / factor);
        ImageSpec spec;
        spec.path = path;
        spec.place.fit = Fit::Fill;
        const cv::Mat picture = image_coverage(spec);
        const CellField<2> cov = coverage_on_grid(picture, g, spec.place);
        const Vec<2> pixel = pixel_cells_on_grid(picture, g, spec.place);
        CHECK(pixel.x() == doctest::Approx(factor));
        CHECK(pixel.y() == doctest::Approx(factor));
        auto exact = [](const Vec<2>& p) { return disk_exact(p, 1.0); };
        const Real err = max_error(sdf_from_coverage(cov, pixel), exact, 10);
        const Real unhinted = max_error(sdf_from_coverage(cov), exact, 10);
        const Real via_image = max_error(image_sdf(spec, g), exact, 10);
        MESSAGE(factor << "x the image resolution (h = " << 1.0 / factor << " px): max error within 10 px = " << err
                       << " px (without the pixel-size hint " << unhinted << " px)");
        CHECK(err <= 0.25);
        CHECK(via_image == doctest::Approx(err));
        if (factor == 2) {
            const Real base = max_error(baseline_sdf(cov), exact, 10);
            MESSAGE("  baseline at 2x: " << base << " px");
        }
    }
}

TEST_CASE("target_image: binary disk: |SDF - exact| <= 0.75 px within 10 px") {
    const Scratch scratch_dir("bin_disk");
    const fs::path& dir = scratch_dir.path;
    const std::string path = write_png(dir, "disk.png", binary(disk_image(128, 128, k_cx, k_cy, k_r)));
    const GridShape<2> g(IVec<2>(128, 128), 1.0);
    const CellField<2> cov = grid_coverage(path, g);
    for (Real c : cov.data) REQUIRE((c == 0 || c == 1));
    auto exact = [](const Vec<2>& p) { return disk_exact(p, 1.0); };
    const Real err = max_error(sdf_from_coverage(cov), exact, 10);
    const Real base = max_error(baseline_sdf(cov), exact, 10);
    MESSAGE("binary disk r=40 px, h=1 px: max error within 10 px = " << err << " px (baseline " << base << " px)");
    CHECK(err <= 0.75);
}

TEST_CASE("target_image: a square's corners get Euclidean, not chamfer, distances") {
    const Scratch scratch_dir("square");
    const fs::path& dir = scratch_dir.path;
    // Exact edges on pixel boundaries: x in [32, 96], image rows 40..87 -> y in [40, 88] (y up).
    cv::Mat img(128, 128, CV_8U, cv::Scalar(0));
    img(cv::Rect(32, 40, 64, 48)).setTo(255);
    const std::string path = write_png(dir, "square.png", img);
    const GridShape<2> g(IVec<2>(128, 128), 1.0);
    const CellField<2> cov = grid_coverage(path, g);
    const CellField<2> phi = sdf_from_coverage(cov);
    const Vec<2> lo(32, 40), hi(96, 88);
    const Vec<2> corners[4] = {lo, Vec<2>(hi.x(), lo.y()), hi, Vec<2>(lo.x(), hi.y())};
    // Diagonally outside each corner: the distance to the corner point.
    Real corner_err = 0, corner_base = 0, diag_err = 0;
    const CellField<2> base = baseline_sdf(cov);
    for (Index i = 0; i < g.n_cells(); ++i) {
        const Vec<2> p = g.cell_center(g.coord(i));
        for (const Vec<2>& c : corners) {
            const Vec<2> away = (c - 0.5 * (lo + hi)).cwiseSign();  // the corner's outward quadrant
            const Vec<2> d = p - c;
            if (d.x() * away.x() <= 0 || d.y() * away.y() <= 0 || d.norm() > 10) continue;
            corner_err = std::max(corner_err, std::abs(phi[i] - d.norm()));
            corner_base = std::max(corner_base, std::abs(base[i] - d.norm()));
            if (std::abs(std::abs(d.x()) - std::abs(d.y())) < 1e-9) diag_err = std::max(diag_err, std::abs(phi[i] - d.norm()));
        }
    }
    auto exact = [&](const Vec<2>& p) { return box_sdf(p, lo, hi); };
    const Real all = max_error(phi, exact, 10);
    MESSAGE("binary square, exact edges: outside the corners max error " << corner_err << " px (on the diagonals "
            << diag_err << "; baseline " << corner_base << " px); everywhere within 10 px " << all << " px");
    CHECK(corner_err <= 0.25);
    CHECK(all <= 0.25);

    // Anti-aliased edges at fractional positions: the exact area coverage of the box.
    const Vec<2> alo(32.3, 40.7), ahi(95.6, 88.2);
    cv::Mat aa(128, 128, CV_8U);
    for (int row = 0; row < 128; ++row)
        for (int col = 0; col < 128; ++col) {
            const Real y0 = 128 - row - 1;  // the pixel's y range in grid coordinates: [y0, y0 + 1]
            const Real fx = std::max<Real>(0, std::min<Real>(col + 1, ahi.x()) - std::max<Real>(col, alo.x()));
            const Real fy = std::max<Real>(0, std::min(y0 + 1, ahi.y()) - std::max(y0, alo.y()));
            aa.at<uchar>(row, col) = cv::saturate_cast<uchar>(std::lround(255 * fx * fy));
        }
    const std::string aa_path = write_png(dir, "square_aa.png", aa);
    const CellField<2> aa_phi = sdf_from_coverage(grid_coverage(aa_path, g));
    auto aa_exact = [&](const Vec<2>& p) { return box_sdf(p, alo, ahi); };
    const Real aa_err = max_error(aa_phi, aa_exact, 10);
    MESSAGE("anti-aliased square at fractional edges: max error within 10 px " << aa_err << " px");
    CHECK(aa_err <= 0.25);
}

TEST_CASE("target_image: an edge that meets the walls continues past them") {
    // The half-plane y < 0.45 x + 20 (grid coordinates, px, y up) over a 64 x 64 picture: its edge
    // runs from wall to wall, and walls are not interfaces (SPEC §2), so every cell's distance is
    // to the infinite line, also the cells along the walls whose foot point lies beyond them.
    const Scratch scratch_dir("walls");
    const fs::path& dir = scratch_dir.path;
    constexpr Real slope = 0.45, offset = 20;
    cv::Mat img(64, 64, CV_8U);
    for (int row = 0; row < 64; ++row)
        for (int col = 0; col < 64; ++col) {
            const Real y0 = 64 - row - 1;
            Real a = 0;
            for (int k = 0; k < 256; ++k) a += std::clamp(slope * (col + (k + 0.5) / 256) + offset - y0, 0.0, 1.0) / 256;
            img.at<uchar>(row, col) = cv::saturate_cast<uchar>(std::lround(255 * a));
        }
    const std::string path = write_png(dir, "half_plane.png", img);
    const GridShape<2> g(IVec<2>(64, 64), 1.0);
    const CellField<2> cov = grid_coverage(path, g);
    auto exact = [&](const Vec<2>& p) { return (p.y() - slope * p.x() - offset) / std::sqrt(1 + slope * slope); };
    const Real err = max_error(sdf_from_coverage(cov), exact, 1e9);
    const Real base = max_error(baseline_sdf(cov), exact, 1e9);
    MESSAGE("oblique edge through the walls: max error over the whole grid " << err << " px (baseline " << base << " px)");
    CHECK(err <= 0.05);
}

TEST_CASE("target_image: a 2:1 fill of a disk is an ellipse measured in metres") {
    const Scratch scratch_dir("ellipse");
    const fs::path& dir = scratch_dir.path;
    // Disk centre on the centre of cell (64, 32) of the 128 x 64 grid on 2 x 1 m: x 64.5 px,
    // 65 px from the bottom (a cell is 1 px wide and 2 px tall in the picture).
    const Real cx = 64.5, cy = 128 - 65, r = 40;
    const std::string path = write_png(dir, "disk.png", disk_image(128, 128, cx, cy, r));
    const GridShape<2> g(IVec<2>(128, 64), 2.0 / 128);
    const Real h = g.h;
    const CellField<2> phi = sdf_from_coverage(grid_coverage(path, g));
    const Real a = r * 2.0 / 128, b = r * 1.0 / 128;  // semi-axes in metres: 0.625, 0.3125
    const Vec<2> centre(cx * 2.0 / 128, 65.0 / 128);
    const Real at_centre = phi(IVec<2>(64, 32));
    MESSAGE("ellipse 2:1: centre value " << at_centre << " m, minus the semi-minor axis is " << -b << " m");
    CHECK(std::abs(at_centre + b) <= 0.05 * h);

    auto exact = [&](const Vec<2>& p) { return ellipse_sdf(p - centre, a, b); };
    const Real err = max_error(phi, exact, 10 * h);
    Real grad_lo = 10, grad_hi = 0;
    for (int j = 1; j < g.res[1] - 1; ++j)
        for (int i = 1; i < g.res[0] - 1; ++i) {
            const IVec<2> c(i, j);
            if (std::abs(phi(c)) > 3 * h) continue;
            const Real gx = (phi(IVec<2>(i + 1, j)) - phi(IVec<2>(i - 1, j))) / (2 * h);
            const Real gy = (phi(IVec<2>(i, j + 1)) - phi(IVec<2>(i, j - 1))) / (2 * h);
            const Real gn = std::hypot(gx, gy);
            grad_lo = std::min(grad_lo, gn);
            grad_hi = std::max(grad_hi, gn);
        }
    MESSAGE("  max |SDF - exact ellipse distance| within 10 cells: " << err << " m = " << err / h << " cells; |grad SDF| within 3 cells of the edge in ["
            << grad_lo << ", " << grad_hi << "]");
    CHECK(err <= 0.25 * h);
    CHECK(grad_lo >= 0.97);
    CHECK(grad_hi <= 1.03);
}

TEST_CASE("target_image: contain keeps the aspect and the margin") {
    const Scratch scratch_dir("contain");
    const fs::path& dir = scratch_dir.path;
    // A 200 x 100 picture, white rectangle over columns 20..179 and rows 10..89.
    cv::Mat img(100, 200, CV_8U, cv::Scalar(0));
    img(cv::Rect(20, 10, 160, 80)).setTo(255);
    const std::string path = write_png(dir, "wide.png", img);
    const GridShape<2> g(IVec<2>(90, 90), 1.0 / 90);
    ImageSpec spec;
    spec.path = path;
    spec.place = {Fit::Contain, 0.1, 1.0};
    const CellField<2> cov = coverage_on_grid(image_coverage(spec), g, spec.place);
    // The picture fills 0.8 x 0.4 m, centred: x in [0.1, 0.9], y in [0.3, 0.7]; the rectangle is
    // x in [0.18, 0.82], y in [0.34, 0.66].
    Real area = 0, mx = 0, my = 0;
    for (Index i = 0; i < g.n_cells(); ++i) {
        const Vec<2> p = g.cell_center(g.coord(i));
        area += cov[i] * g.h * g.h;
        mx += cov[i] * p.x() * g.h * g.h;
        my += cov[i] * p.y() * g.h * g.h;
    }
    CHECK(area == doctest::Approx(0.64 * 0.32).epsilon(1e-9));
    CHECK(mx / area == doctest::Approx(0.5).epsilon(1e-9));
    CHECK(my / area == doctest::Approx(0.5).epsilon(1e-9));
    // Bounding box of the inside from the signed distance's zero crossings along the middle row
    // and column (linear interpolation between cell centres).
    const CellField<2> phi = image_sdf(spec, g);
    auto crossings = [&](int axis) {
        std::vector<Real> xs;
        const int n = g.res[axis], mid = g.res[1 - axis] / 2;
        for (int k = 0; k + 1 < n; ++k) {
            IVec<2> c0, c1;
            c0[axis] = k; c0[1 - axis] = mid;
            c1 = c0; c1[axis] = k + 1;
            const Real p0 = phi(c0), p1 = phi(c1);
            if ((p0 < 0) != (p1 < 0)) xs.push_back((k + 0.5 + p0 / (p0 - p1)) * g.h);
        }
        return xs;
    };
    const std::vector<Real> bx = crossings(0), by = crossings(1);
    REQUIRE(bx.size() == 2);
    REQUIRE(by.size() == 2);
    MESSAGE("contain 2:1 picture, margin 0.1: inside x [" << bx[0] << ", " << bx[1] << "], y [" << by[0] << ", " << by[1]
                                                          << "] (expected [0.18, 0.82] x [0.34, 0.66])");
    CHECK(std::abs(bx[0] - 0.18) < 0.1 * g.h);
    CHECK(std::abs(bx[1] - 0.82) < 0.1 * g.h);
    CHECK(std::abs(by[0] - 0.34) < 0.1 * g.h);
    CHECK(std::abs(by[1] - 0.66) < 0.1 * g.h);

    // A tall picture in a wide domain: the height is the limit, margin 0.05 of the height.
    cv::Mat tall(200, 50, CV_8U, cv::Scalar(0));
    tall(cv::Rect(10, 0, 30, 200)).setTo(255);
    spec.path = write_png(dir, "tall.png", tall);
    spec.place = {Fit::Contain, 0.05, 1.0};
    const GridShape<2> wide(IVec<2>(200, 100), 0.01);  // 2 x 1 m
    const CellField<2> cov2 = coverage_on_grid(image_coverage(spec), wide, spec.place);
    // Picture 0.225 x 0.9 m centred at (1, 0.5): the white band x in [1 - 0.0675, 1 + 0.0675].
    Real area2 = 0;
    for (Real c : cov2.data) area2 += c * wide.h * wide.h;
    CHECK(area2 == doctest::Approx(0.135 * 0.9).epsilon(1e-9));
}

TEST_CASE("target_image: text renders CASA and 2007 as separate letters") {
    for (const std::string word : {"CASA", "2007"}) {
        TextSpec spec;
        spec.text = word;
        const cv::Mat cov = text_coverage(spec);
        REQUIRE(!cov.empty());
        CHECK(cov.type() == CV_32FC1);
        CHECK(cov.cols > 2 * cov.rows);  // four letters side by side
        double lo = 0, hi = 0;
        cv::minMaxLoc(cov, &lo, &hi);
        CHECK(lo == 0);
        CHECK(hi == 1);
        const cv::Mat mask = cov > 0.5f;
        const int n_pic = components(mask);
        // On a grid, placed by contain.
        const GridShape<2> g(IVec<2>(256, 256), 1.0 / 256);
        const CellField<2> phi = text_sdf(spec, g);
        const int n_grid = components(inside_mask(phi));
        Real area = liquid_volume<2>(phi);
        spec.font_scale = 0.5;
        const Real half_area = liquid_volume<2>(text_sdf(spec, g));
        MESSAGE("text '" << word << "': picture " << cov.cols << " x " << cov.rows << " px, " << n_pic << " components; on 256^2: "
                         << n_grid << " components, area " << area << " m^2, at font_scale 0.5 " << half_area << " m^2");
        CHECK(n_pic == 4);
        CHECK(n_grid == 4);
        CHECK(half_area == doctest::Approx(area / 4).epsilon(0.05));
    }
    CHECK(error_of<TargetImageError>([] { text_coverage(TextSpec{" \n ", 1.0, {}}); }).find("empty") != std::string::npos);
}

TEST_CASE("target_image: text and small pictures on coarse and fine grids give distance fields") {
    // Properties any signed distance has, on letters (thin strokes, sharp and round corners,
    // holes) from coarse grids to a picture 4x coarser than the grid: 1-Lipschitz between
    // neighbours, the sign of the coverage except right at the contour, the area of the coverage.
    // Area: within 1 %, except that strokes about a cell thick lose some cells (c < 0.5 on both
    // sides of a stroke that straddles them): 7 % on the coarse grid.
    auto check = [](const CellField<2>& phi, const CellField<2>& cov, Real pixel_cells, const std::string& what, Real area_tol = 0.01) {
        const GridShape<2>& g = phi.shape;
        Real lipschitz = 0, flip = 0, area_c = 0;
        for_each_cell<2>(g, [&](const IVec<2>& c, Index i) {
            (void)i;
            for (const IVec<2>& o : {IVec<2>(1, 0), IVec<2>(0, 1), IVec<2>(1, 1), IVec<2>(1, -1)}) {
                const IVec<2> nb = c + o;
                if (g.inside(nb)) lipschitz = std::max(lipschitz, std::abs(phi(nb) - phi(c)) / (o.cast<Real>().norm() * g.h));
            }
        });
        for (Index i = 0; i < g.n_cells(); ++i) {
            if ((phi[i] < 0) != (cov[i] >= 0.5)) flip = std::max(flip, std::abs(phi[i]) / g.h);
            area_c += cov[i] * g.h * g.h;
        }
        const Real area = liquid_volume<2>(phi);
        MESSAGE(what << ": max |dphi| / distance " << lipschitz << ", sign differs from c >= 0.5 up to |phi| = " << flip
                     << " cells, area " << area << " vs coverage " << area_c);
        CHECK(lipschitz <= 1 + 1e-9);
        CHECK(flip <= 0.6 * std::max(pixel_cells, Real(1)));
        CHECK(area == doctest::Approx(area_c).epsilon(area_tol));
    };
    for (const int n : {48, 160}) {
        for (const std::string word : {"CASA", "2007"}) {
            TextSpec spec;
            spec.text = word;
            const GridShape<2> g(IVec<2>(n, n / 2), 2.0 / n);
            const cv::Mat pic = text_coverage(spec);
            const CellField<2> cov = coverage_on_grid(pic, g, spec.place);
            check(text_sdf(spec, g), cov, pixel_cells_on_grid(pic, g, spec.place).maxCoeff(),
                  word + " on " + std::to_string(n) + " x " + std::to_string(n / 2), n < 100 ? 0.07 : 0.01);
        }
    }
    const Scratch scratch_dir("small");
    const fs::path& dir = scratch_dir.path;
    ImageSpec spec;
    spec.path = write_png(dir, "small_disk.png", disk_image(32, 32, 15.6, 16.3, 9.5));
    spec.place = {Fit::Contain, 0.0, 1.0};
    const GridShape<2> g(IVec<2>(128, 128), 1.0 / 128);
    const cv::Mat pic = image_coverage(spec);
    const Real pixel = pixel_cells_on_grid(pic, g, spec.place).x();
    CHECK(pixel == doctest::Approx(4));
    const CellField<2> phi = image_sdf(spec, g);
    check(phi, coverage_on_grid(pic, g, spec.place), pixel, "a 32 px disk on 128^2 (4 cells a pixel)");
    auto exact = [](const Vec<2>& p) { return std::hypot(p.x() * 32 - 15.6, 32 - p.y() * 32 - 16.3) / 32 - 9.5 / 32; };
    const Real err = max_error(phi, exact, 10.0 / 32);
    MESSAGE("  its max error within 10 px: " << err * 32 << " px");
    CHECK(err * 32 <= 0.25);
}

TEST_CASE("target_image: bad pictures give one-line errors that name the file") {
    const Scratch scratch_dir("bad");
    const fs::path& dir = scratch_dir.path;
    auto coverage_error = [](const std::string& path, std::optional<double> t = {}, bool invert = false) {
        ImageSpec spec;
        spec.path = path;
        spec.threshold = t;
        spec.invert = invert;
        return error_of<TargetImageError>([&] { image_coverage(spec); });
    };
    auto names = [](const std::string& msg, const std::string& path) { return msg.find(path) != std::string::npos; };

    const std::string text_png = (dir / "notes.png").string();
    std::ofstream(text_png) << "this is not a picture\n";
    std::string m = coverage_error(text_png);
    MESSAGE(m);
    CHECK(names(m, text_png));
    CHECK(m.find("PNG, JPG or BMP") != std::string::npos);

    const std::string empty_png = (dir / "empty.png").string();
    std::ofstream(empty_png).close();
    m = coverage_error(empty_png);
    MESSAGE(m);
    CHECK(names(m, empty_png));
    CHECK(m.find("empty") != std::string::npos);

    const std::string black = write_png(dir, "black.png", cv::Mat(32, 32, CV_8U, cv::Scalar(0)));
    m = coverage_error(black);
    MESSAGE(m);
    CHECK(names(m, black));
    CHECK(m.find("all black") != std::string::npos);
    CHECK(m.find("invert") != std::string::npos);
    // With a numeric threshold too, and inverted: a black picture is then all inside.
    CHECK(coverage_error(black, 100.0).find("all black") != std::string::npos);
    CHECK(coverage_error(black, {}, true).find("all black") != std::string::npos);

    const std::string white = write_png(dir, "white.png", cv::Mat(32, 32, CV_8UC3, cv::Scalar(255, 255, 255)));
    m = coverage_error(white);
    MESSAGE(m);
    CHECK(names(m, white));
    CHECK(m.find("all white") != std::string::npos);

    cv::Mat half(32, 32, CV_8U, cv::Scalar(0));
    half(cv::Rect(0, 0, 16, 32)).setTo(255);
    const std::string ok = write_png(dir, "half.png", half);
    m = coverage_error(ok, 300.0);
    MESSAGE(m);
    CHECK(names(m, ok));
    CHECK(m.find("300") != std::string::npos);
    CHECK(m.find("0..255") != std::string::npos);
    CHECK(coverage_error(ok, -1.0).find("0..255") != std::string::npos);
    CHECK(coverage_error(ok, 128.0) == "<no error>");

    const std::string missing = (dir / "missing.png").string();
    m = coverage_error(missing);
    MESSAGE(m);
    CHECK(names(m, missing));
    CHECK(m.find("no such file") != std::string::npos);

    for (const std::string& msg : {coverage_error(text_png), coverage_error(empty_png), coverage_error(black)})
        CHECK(msg.find('\n') == std::string::npos);

    // Through the command: InputError, same message; meshes are refused with a pointer.
    app::SdfOptions o;
    o.input = missing;
    std::ostringstream sink;
    CHECK(names(error_of<app::InputError>([&] { app::run_sdf(o, sink); }), missing));
    o.input = black;
    CHECK(error_of<app::InputError>([&] { app::run_sdf(o, sink); }).find("all black") != std::string::npos);
    o.input = (dir / "cow.obj").string();
    CHECK(error_of<app::InputError>([&] { app::run_sdf(o, sink); }).find("mesh inputs come with the 3D targets issue") !=
          std::string::npos);
}

TEST_CASE("target_image: alpha is honoured and 16-bit pictures are scaled") {
    const Scratch scratch_dir("alpha");
    const fs::path& dir = scratch_dir.path;
    // An opaque disk on a transparent background whose colour is white everywhere: only the alpha
    // tells the shape.
    const cv::Mat disk = disk_image(64, 64, 32.2, 31.7, 20);
    cv::Mat rgba(64, 64, CV_8UC4, cv::Scalar(255, 255, 255, 0));
    for (int r = 0; r < 64; ++r)
        for (int c = 0; c < 64; ++c) rgba.at<cv::Vec4b>(r, c)[3] = disk.at<uchar>(r, c);
    ImageSpec spec;
    spec.path = write_png(dir, "alpha.png", rgba);
    const cv::Mat a = image_coverage(spec);
    cv::Mat d16;
    disk.convertTo(d16, CV_16U, 257);
    spec.path = write_png(dir, "disk16.png", d16);
    const cv::Mat b = image_coverage(spec);
    spec.path = write_png(dir, "disk8.png", disk);
    const cv::Mat c = image_coverage(spec);
    CHECK(cv::norm(a, c, cv::NORM_INF) < 1e-5);
    CHECK(cv::norm(b, c, cv::NORM_INF) < 1e-5);
    CHECK(cv::sum(c)[0] == doctest::Approx(k_pi * 400).epsilon(0.01));
    // invert flips the coverage.
    spec.invert = true;
    CHECK(cv::norm(image_coverage(spec), 1.0f - c, cv::NORM_INF) < 1e-6);
}

TEST_CASE("target_image: run_sdf --json and the picture") {
    const Scratch scratch_dir("run_sdf");
    const fs::path& dir = scratch_dir.path;
    app::SdfOptions o;
    o.input = write_png(dir, "disk.png", disk_image(128, 128, k_cx, k_cy, k_r));
    o.res = 128;
    o.json = true;
    o.out = (dir / "pics" / "disk_sdf.png").string();
    std::ostringstream out;
    REQUIRE(app::run_sdf(o, out) == 0);
    const nlohmann::json j = nlohmann::json::parse(out.str());
    MESSAGE("run_sdf --json: " << out.str());
    REQUIRE(j.is_object());
    CHECK(j.size() == 5);
    for (const char* key : {"inside_area", "res", "h", "min", "max"}) CHECK(j.contains(key));
    const Real area = j["inside_area"].get<Real>();
    CHECK(area == doctest::Approx(k_pi * k_r * k_r).epsilon(0.01));
    CHECK(j["res"].get<int>() == 128);
    CHECK(j["h"].get<Real>() == doctest::Approx(1.0));
    CHECK(j["min"].get<Real>() == doctest::Approx(-k_r).epsilon(0.01));
    CHECK(j["max"].get<Real>() > 40);

    const cv::Mat pic = cv::imread(o.out, cv::IMREAD_COLOR);
    REQUIRE(!pic.empty());
    CHECK(pic.cols >= 512);
    CHECK(pic.rows == pic.cols);
    const cv::Vec3b centre = pic.at<cv::Vec3b>(int((k_cy) * pic.rows / 128), int(k_cx * pic.cols / 128));
    const cv::Vec3b corner = pic.at<cv::Vec3b>(2, 2);
    CHECK(centre[0] > centre[2]);  // blue inside (BGR)
    CHECK(corner[2] > corner[0]);  // red outside
    // The zero contour is black: on the disk's rightmost point.
    const cv::Vec3b edge = pic.at<cv::Vec3b>(int(k_cy * pic.rows / 128), int((k_cx + k_r) * pic.cols / 128));
    CHECK(edge[0] + edge[1] + edge[2] < 150);
    for (const auto& e : fs::directory_iterator(dir / "pics")) CHECK(e.path().filename().string()[0] != '.');

    // A non-square picture: res along the longest side, the aspect on the other; a plain line.
    cv::Mat wide(50, 200, CV_8U, cv::Scalar(0));
    cv::circle(wide, cv::Point(100, 25), 15, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
    o.input = write_png(dir, "wide.png", wide);
    o.res = 100;
    o.json = false;
    o.out.clear();
    std::ostringstream line;
    REQUIRE(app::run_sdf(o, line) == 0);
    MESSAGE("run_sdf: " << line.str());
    CHECK(line.str().find("(100 x 25 cells)") != std::string::npos);
    CHECK(line.str().find("h 2 px") != std::string::npos);
    const std::string text = line.str();
    CHECK(std::count(text.begin(), text.end(), '\n') == 1);
}



