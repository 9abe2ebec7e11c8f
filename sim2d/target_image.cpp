// 2D targets and sources from pictures (SPEC.md §4; see target_image.h and docs/targets_2d.md):
// picture -> coverage -> cell coverage on the grid; the distance is in coverage_contour.cpp.
#include "target_image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace aq::sim2d {

namespace {

namespace fs = std::filesystem;

using V2 = Vec<2>;

const char* const k_accepted = "expected a PNG, JPG or BMP image";

[[noreturn]] void fail(const std::string& path, const std::string& what) {
    throw TargetImageError("image '" + path + "': " + what);
}

// ---------------------------------------------------------------------------------------------
// Picture -> value in 0..255 -> coverage

// The value a pixel votes with (SPEC §4 "alpha honoured"): alpha where there is an alpha channel
// that is not fully opaque (a logo on a transparent background), else luminance. CV_32F, 0..255.
cv::Mat pixel_value(const cv::Mat& raw, const std::string& path) {
    double to_255 = 1, opaque = 255;
    switch (raw.depth()) {
        case CV_8U: break;
        case CV_16U: to_255 = 255.0 / 65535.0; opaque = 65535; break;
        case CV_32F:
        case CV_64F: to_255 = 255; opaque = 1; break;
        default: fail(path, "unsupported pixel type (signed integers); " + std::string(k_accepted) + " with 8 or 16 bits");
    }
    const int channels = raw.channels();
    cv::Mat value;
    if (channels == 2 || channels == 4) {
        std::vector<cv::Mat> planes;
        cv::split(raw, planes);
        const cv::Mat& alpha = planes.back();
        double lo = 0, hi = 0;
        cv::minMaxLoc(alpha, &lo, &hi);
        if (lo < opaque) {
            value = alpha;
        } else if (channels == 2) {
            value = planes[0];
        } else {
            cv::cvtColor(raw, value, cv::COLOR_BGRA2GRAY);
        }
    } else if (channels == 3) {
        cv::cvtColor(raw, value, cv::COLOR_BGR2GRAY);
    } else if (channels == 1) {
        value = raw;
    } else {
        fail(path, std::to_string(channels) + " colour channels; " + k_accepted + " (grey, RGB or RGBA)");
    }
    cv::Mat out;
    value.convertTo(out, CV_32F, to_255);
    return out;
}

// Maps a value to coverage so that `edge` -> 0.5, `lo` -> 0 and `hi` -> 1, linearly on each
// side, clamped. An anti-aliased pixel then keeps its fraction, which is what places the edge
// between pixel centres (SPEC §4: coverage, not a hard mask).
cv::Mat map_to_coverage(const cv::Mat& value, float lo, float edge, float hi) {
    cv::Mat c(value.size(), CV_32F);
    for (int r = 0; r < value.rows; ++r) {
        const float* v = value.ptr<float>(r);
        float* o = c.ptr<float>(r);
        for (int k = 0; k < value.cols; ++k) {
            float x;
            if (v[k] <= edge) x = edge > lo ? 0.5f * (v[k] - lo) / (edge - lo) : (v[k] < edge ? 0.f : 0.5f);
            else x = hi > edge ? 0.5f + 0.5f * (v[k] - edge) / (hi - edge) : 1.f;
            o[k] = std::clamp(x, 0.f, 1.f);
        }
    }
    return c;
}

// Otsu (SPEC §4 default): the threshold splits the pixels into two classes; their means are
// the "black" and the "white" of the picture, and the edge is half-way between them, so an
// anti-aliased black/white picture's 50 % grey is the edge whatever the exact Otsu level.
// Returns false for a picture without two classes (uniform).
bool otsu_levels(const cv::Mat& value, float& lo, float& hi) {
    cv::Mat v8, binary;
    value.convertTo(v8, CV_8U);
    const double t = cv::threshold(v8, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    cv::Mat upper = v8 > t, lower = v8 <= t;
    if (cv::countNonZero(upper) == 0 || cv::countNonZero(lower) == 0) return false;
    lo = float(cv::mean(value, lower)[0]);
    hi = float(cv::mean(value, upper)[0]);
    return hi - lo > 1e-3f;
}

// The picture must have both an inside and an outside (INTERFACE.md "Image items"): say which is
// missing and what to change.
void check_mask(const cv::Mat& c, const std::string& path, bool invert, const std::string& level) {
    const bool any_inside = cv::countNonZero(c > 0.5f) > 0;
    const bool any_outside = cv::countNonZero(c < 0.5f) > 0;
    if (any_inside && any_outside) return;
    // Without invert the inside is the bright part: no inside = all black. With invert, flipped.
    const bool black = any_inside ? invert : !invert;
    std::string what = black ? "all black" : "all white";
    what += " at " + level + ": ";
    what += any_inside ? "everything is inside, nothing is outside; " : "nothing is inside; ";
    if (invert) what += any_inside ? "drop invert or lower the threshold" : "drop invert or raise the threshold";
    else what += any_inside ? "use invert: true for dark shapes on white, or a higher threshold"
                            : "use invert: true for dark shapes on white, or a lower threshold";
    fail(path, what);
}

// ---------------------------------------------------------------------------------------------
// Picture -> grid: exact area of pixel boxes per cell

// Overlap of grid cell k, [o + k h, o + (k + 1) h], with each pixel p, [x0 + p s, x0 + (p + 1) s],
// as a fraction of h: the 1D factor of the cell/pixel overlap area (both are axis-aligned boxes,
// so the 2D weight is the product along the axes, also for an anisotropic `fill`).
struct Weights {
    int first = 0;
    std::vector<Real> w;
};
std::vector<Weights> overlap_weights(int n_cells, Real h, Real o, int n_pix, Real x0, Real s) {
    std::vector<Weights> out(static_cast<size_t>(n_cells));
    for (int k = 0; k < n_cells; ++k) {
        const Real lo = o + k * h, hi = lo + h;
        const Real p_lo = std::floor((lo - x0) / s), p_hi = std::floor((hi - x0) / s);
        if (p_hi < 0 || p_lo > n_pix - 1) continue;
        const int first = int(std::max<Real>(p_lo, 0)), last = int(std::min<Real>(p_hi, n_pix - 1));
        Weights& wk = out[size_t(k)];
        wk.first = first;
        for (int p = first; p <= last; ++p)
            wk.w.push_back(std::max<Real>(0, std::min(hi, x0 + (p + 1) * s) - std::max(lo, x0 + p * s)) / h);
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Checks: a shape with an inside and an outside

void check_text(const TextSpec& spec) {
    bool visible = false;
    for (char ch : spec.text) visible = visible || !std::isspace(static_cast<unsigned char>(ch));
    if (!visible) throw TargetImageError("text target: the text is empty; give at least one visible character");
}

// Both an inside and an outside on the grid, else the target is no shape at this resolution.
void check_on_grid(const CellField<2>& cov, const std::string& what) {
    bool any_in = false, any_out = false;
    for (Real c : cov.data) { any_in = any_in || c >= 0.5; any_out = any_out || c < 0.5; }
    if (!any_in)
        throw TargetImageError(what + ": the shape covers no grid cell by half; use a finer grid, fit: \"fill\" or a "
                                      "smaller margin");
    if (!any_out)
        throw TargetImageError(what + ": the shape covers every grid cell, nothing is outside; use fit: \"contain\" "
                                      "with a margin, or invert");
}

}  // namespace

// ---------------------------------------------------------------------------------------------

cv::Mat image_coverage(const ImageSpec& spec) {
    const std::string& path = spec.path;
    // Validated at scene level too; checked here so no caller can bypass it.
    if (spec.threshold && !(*spec.threshold >= 0 && *spec.threshold <= 255)) {
        std::ostringstream t;
        t << *spec.threshold;
        fail(path, "threshold " + t.str() + " is out of range; expected 0..255 or \"otsu\"");
    }
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path, std::string("no such file; ") + k_accepted);
    if (fs::is_directory(path, ec)) fail(path, std::string("is a folder; ") + k_accepted);
    if (fs::file_size(path, ec) == 0 && !ec) fail(path, std::string("the file is empty (0 bytes); ") + k_accepted);
    if (!std::ifstream(path, std::ios::binary)) fail(path, std::string("cannot be opened for reading (permissions?); ") + k_accepted);
    cv::Mat raw;
    try {
        raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
        fail(path, std::string("OpenCV cannot read it (") + e.err + "); " + k_accepted);
    }
    // imread gives an empty matrix both for what it cannot decode and for a 0x0 image.
    if (raw.empty())
        fail(path, std::string("not an image OpenCV can read (another format, corrupt, or 0x0 pixels); ") + k_accepted);

    const cv::Mat value = pixel_value(raw, path);
    cv::Mat c;
    std::string level;
    if (spec.threshold) {
        const float t = float(*spec.threshold);
        c = map_to_coverage(value, 0, t, 255);
        std::ostringstream s;
        s << "threshold " << *spec.threshold;
        level = s.str();
    } else {
        float lo = 0, hi = 0;
        level = "the Otsu threshold";
        if (otsu_levels(value, lo, hi)) {
            c = map_to_coverage(value, lo, 0.5f * (lo + hi), hi);
        } else {
            // One grey level: no classes to split. Call it black or white by its brightness.
            c = cv::Mat(value.size(), CV_32F, cv::Scalar(cv::mean(value)[0] >= 127.5 ? 1.0 : 0.0));
            level = "any threshold (the picture is one uniform grey level)";
        }
    }
    if (spec.invert) c = 1.0f - c;
    check_mask(c, path, spec.invert, level);
    return c;
}

cv::Mat text_coverage(const TextSpec& spec) {
    check_text(spec);
    // Glyphs ~300 px tall keep the strokes' anti-aliased outline accurate to well under a
    // percent of a letter once it is resampled onto any practical grid (SPEC §4).
    constexpr int font = cv::FONT_HERSHEY_SIMPLEX;
    constexpr int glyph_px = 300;
    const int unit_height = cv::getTextSize("X", font, 1.0, 1, nullptr).height;
    const double scale = double(glyph_px) / std::max(unit_height, 1);
    const int thickness = std::max(1, int(std::lround(0.11 * glyph_px)));  // a bold stroke: liquid letters

    std::vector<std::string> lines;
    {
        std::string line;
        std::istringstream in(spec.text);
        while (std::getline(in, line)) lines.push_back(line);
    }
    std::vector<cv::Size> sizes;
    int width = 0;
    for (const std::string& l : lines) {
        int baseline = 0;
        sizes.push_back(cv::getTextSize(l.empty() ? " " : l, font, scale, thickness, &baseline));
        width = std::max(width, sizes.back().width);
    }
    const int pad = glyph_px / 4 + thickness, line_step = int(1.6 * glyph_px);
    const int height = 2 * pad + glyph_px + line_step * (int(lines.size()) - 1) + glyph_px / 2;
    cv::Mat canvas(height, width + 2 * pad, CV_8U, cv::Scalar(0));
    for (size_t k = 0; k < lines.size(); ++k) {
        const cv::Point org(pad + (width - sizes[k].width) / 2, pad + glyph_px + int(k) * line_step);
        cv::putText(canvas, lines[k], org, font, scale, cv::Scalar(255), thickness, cv::LINE_AA);
    }
    std::vector<cv::Point> ink;
    cv::findNonZero(canvas, ink);
    if (ink.empty()) throw TargetImageError("text target '" + spec.text + "': nothing drawn; give printable ASCII characters");
    constexpr int border = 4;  // a zero rim, so the contour closes inside the picture
    cv::Rect box = cv::boundingRect(ink);
    box.x -= border;
    box.y -= border;
    box.width += 2 * border;
    box.height += 2 * border;
    box &= cv::Rect(0, 0, canvas.cols, canvas.rows);
    cv::Mat c;
    canvas(box).convertTo(c, CV_32F, 1.0 / 255);  // white on black: the value is the coverage
    return c;
}

namespace {

// Where the picture goes: the rectangle [x0, x0 + pw] x [y0, y0 + ph], in metres.
struct Rect {
    Real x0, y0, pw, ph;
};
Rect placed_rect(int w, int h_px, const GridShape<2>& grid, const Placement& place) {
    if (!(place.margin >= 0 && place.margin < 0.5) || !(place.scale > 0))
        throw std::invalid_argument("coverage_on_grid: margin must be in [0, 0.5) and scale > 0");
    const V2 size = grid.size();
    Real pw = size.x(), ph = size.y();
    if (place.fit == Fit::Contain) {
        const Real ax = size.x() * (1 - 2 * place.margin), ay = size.y() * (1 - 2 * place.margin);
        const Real s = std::min(ax / w, ay / h_px);  // metres per pixel, equal on both axes
        pw = s * w;
        ph = s * h_px;
    }
    pw *= place.scale;
    ph *= place.scale;
    const V2 centre = grid.origin + 0.5 * size;
    return {centre.x() - 0.5 * pw, centre.y() - 0.5 * ph, pw, ph};
}

}  // namespace

Vec<2> pixel_cells_on_grid(const cv::Mat& coverage, const GridShape<2>& grid, const Placement& place) {
    const Rect r = placed_rect(coverage.cols, coverage.rows, grid, place);
    return V2(r.pw / coverage.cols, r.ph / coverage.rows) / grid.h;
}

CellField<2> coverage_on_grid(const cv::Mat& coverage, const GridShape<2>& grid, const Placement& place) {
    if (coverage.empty() || coverage.type() != CV_32FC1)
        throw std::invalid_argument("coverage_on_grid: expected a non-empty CV_32FC1 coverage picture");
    const int w = coverage.cols, h_px = coverage.rows;
    const V2 lo = grid.origin;
    const Rect rect = placed_rect(w, h_px, grid, place);
    const Real x0 = rect.x0, y0 = rect.y0, pw = rect.pw, ph = rect.ph;
    // Pixel column k spans x0 + k pw/w; pixel row r (row 0 at the top) spans from the top down, so
    // index the rows bottom-up as q = h_px - 1 - r.
    const std::vector<Weights> wx = overlap_weights(grid.res[0], grid.h, lo.x(), w, x0, pw / w);
    const std::vector<Weights> wy = overlap_weights(grid.res[1], grid.h, lo.y(), h_px, y0, ph / h_px);

    // Separable: first along x for every picture row, then along y.
    std::vector<Real> rows(size_t(h_px) * size_t(grid.res[0]), 0);
#pragma omp parallel for schedule(static)
    for (int r = 0; r < h_px; ++r) {
        const float* src = coverage.ptr<float>(r);
        Real* dst = &rows[size_t(r) * size_t(grid.res[0])];
        for (int i = 0; i < grid.res[0]; ++i) {
            const Weights& wi = wx[size_t(i)];
            Real sum = 0;
            for (size_t k = 0; k < wi.w.size(); ++k) sum += wi.w[k] * src[wi.first + int(k)];
            dst[i] = sum;
        }
    }
    CellField<2> out(grid, 0);
#pragma omp parallel for schedule(static)
    for (int j = 0; j < grid.res[1]; ++j) {
        const Weights& wj = wy[size_t(j)];
        for (int i = 0; i < grid.res[0]; ++i) {
            Real sum = 0;
            for (size_t k = 0; k < wj.w.size(); ++k) {
                const int r = h_px - 1 - (wj.first + int(k));
                sum += wj.w[k] * rows[size_t(r) * size_t(grid.res[0]) + size_t(i)];
            }
            out(IVec<2>(i, j)) = std::clamp(sum, Real(0), Real(1));
        }
    }
    return out;
}

CellField<2> image_sdf(const ImageSpec& spec, const GridShape<2>& grid) {
    const cv::Mat picture = image_coverage(spec);
    const CellField<2> cov = coverage_on_grid(picture, grid, spec.place);
    check_on_grid(cov, "image '" + spec.path + "'");
    return sdf_from_coverage(cov, pixel_cells_on_grid(picture, grid, spec.place));
}

CellField<2> text_sdf(const TextSpec& spec, const GridShape<2>& grid) {
    Placement place = spec.place;
    place.scale *= spec.font_scale;
    const cv::Mat picture = text_coverage(spec);
    const CellField<2> cov = coverage_on_grid(picture, grid, place);
    check_on_grid(cov, "text target '" + spec.text + "'");
    return sdf_from_coverage(cov, pixel_cells_on_grid(picture, grid, place));
}

}  // namespace aq::sim2d
