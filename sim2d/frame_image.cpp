// PNG frames and masks of a 2D liquid with OpenCV, written atomically (see frame_image.h).
#include "frame_image.h"

#include "atomic_file.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace aq::sim2d {

FieldSample sample_extrapolated(const CellField<2>& f, const Vec<2>& x) {
    const GridShape<2>& g = f.shape;
    int i0[2];
    Real t[2];
    for (int a = 0; a < 2; ++a) {
        const Real s = (x[a] - g.origin[a]) / g.h - 0.5;
        const int n = g.res[a];
        i0[a] = n < 2 ? 0 : std::clamp(int(std::floor(s)), 0, n - 2);
        t[a] = n < 2 ? 0 : s - i0[a];
    }
    const int i1x = std::min(i0[0] + 1, g.res[0] - 1), i1y = std::min(i0[1] + 1, g.res[1] - 1);
    const Real f00 = f(IVec<2>(i0[0], i0[1])), f10 = f(IVec<2>(i1x, i0[1]));
    const Real f01 = f(IVec<2>(i0[0], i1y)), f11 = f(IVec<2>(i1x, i1y));
    const Real fy0 = f00 + t[0] * (f10 - f00), fy1 = f01 + t[0] * (f11 - f01);
    FieldSample r;
    r.value = fy0 + t[1] * (fy1 - fy0);
    r.gradient = Vec<2>((1 - t[1]) * (f10 - f00) + t[1] * (f11 - f01), fy1 - fy0) / g.h;
    return r;
}

namespace {

// Signed distance to the zero level in pixels. Dividing by |grad phi| keeps the edge one pixel
// soft also where phi is not a distance; the floor limits the error where the gradient vanishes.
Real distance_px(const FieldSample& s, Real pixel) { return s.value / (std::max(s.gradient.norm(), 0.5) * pixel); }

// Fraction of a pixel's width (a box filter centred at d) that lies in the band [lo, hi].
Real band_coverage(Real d, Real lo, Real hi) { return std::clamp(std::min(d + 0.5, hi) - std::max(d - 0.5, lo), 0.0, 1.0); }

struct Rgb {
    Real r, g, b;
};
Rgb mix(const Rgb& a, const Rgb& b, Real w) { return {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b)}; }
Rgb blend(const Rgb& a, Real wa, const Rgb& b, Real wb, const Rgb& c, Real wc) {
    return {wa * a.r + wb * b.r + wc * c.r, wa * a.g + wb * b.g + wc * c.g, wa * a.b + wb * b.b + wc * c.b};
}

constexpr Rgb air_colour{244, 246, 248};
constexpr Rgb water_colour{52, 122, 204};
constexpr Rgb rim_colour{20, 68, 150};
constexpr Rgb target_colour{236, 92, 28};  // orange: stands out on both the blue and the white
constexpr Real rim_px = 1.5;               // rim width inside the liquid, pixels
constexpr Real target_px = 1.5;            // target line width, pixels

void write_png_atomically(const std::string& path, const cv::Mat& image) {
    write_atomically(path, [&](const std::string& tmp) { return cv::imwrite(tmp, image); });
}

}  // namespace

void write_frame_png(const std::string& path, const CellField<2>& phi, const CellField<2>* target,
                     int pixels_per_cell) {
    write_png_atomically(path, render_frame(phi, target, pixels_per_cell));
}

cv::Mat render_frame(const CellField<2>& phi, const CellField<2>* target, int pixels_per_cell) {
    if (pixels_per_cell < 1)
        throw std::invalid_argument("render_frame: pixels_per_cell must be >= 1, got " + std::to_string(pixels_per_cell));
    const GridShape<2>& g = phi.shape;
    const int width = g.res[0] * pixels_per_cell, height = g.res[1] * pixels_per_cell;
    const Real pixel = g.h / pixels_per_cell;
    cv::Mat image(height, width, CV_8UC3);

#pragma omp parallel for schedule(static)
    for (int row = 0; row < height; ++row) {
        auto* out = image.ptr<cv::Vec3b>(row);
        const Real y = g.origin.y() + (height - row - 0.5) * pixel;  // row 0 is the top
        for (int col = 0; col < width; ++col) {
            const Vec<2> x(g.origin.x() + (col + 0.5) * pixel, y);
            const Real d = distance_px(sample_extrapolated(phi, x), pixel);
            const Real liquid = band_coverage(d, -1e30, 0);
            const Real rim = band_coverage(d, -rim_px, 0);
            // The rim band lies inside the liquid, so its coverage is part of the liquid's.
            Rgb c = blend(air_colour, 1 - liquid, water_colour, liquid - rim, rim_colour, rim);
            if (target) {
                const Real dt = distance_px(sample_extrapolated(*target, x), pixel);
                c = mix(c, target_colour, band_coverage(dt, -0.5 * target_px, 0.5 * target_px));
            }
            out[col] = cv::Vec3b(cv::saturate_cast<uchar>(c.b), cv::saturate_cast<uchar>(c.g), cv::saturate_cast<uchar>(c.r));
        }
    }
    return image;
}

void write_mask_png(const std::string& path, const CellField<2>& phi) {
    const GridShape<2>& g = phi.shape;
    cv::Mat mask(g.res[1], g.res[0], CV_8UC1);
    for (int row = 0; row < g.res[1]; ++row) {
        auto* out = mask.ptr<uchar>(row);
        const int j = g.res[1] - 1 - row;  // row 0 is the top of the domain, y points up
        for (int i = 0; i < g.res[0]; ++i) out[i] = phi(IVec<2>(i, j)) < 0 ? 255 : 0;
    }
    write_png_atomically(path, mask);
}

}  // namespace aq::sim2d
