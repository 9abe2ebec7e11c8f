// The viewport's picture on the CPU (gui/view_image.h).
#include "view_image.h"

#include "frame_image.h"
#include "scene.h"

#include <algorithm>
#include <cmath>

namespace aq::gui {

namespace {

using Rgb = std::array<unsigned char, 3>;

Rgb lerp(const Rgb& a, const Rgb& b, double w) {
    w = std::clamp(w, 0.0, 1.0);
    return {static_cast<unsigned char>(a[0] + w * (b[0] - a[0])), static_cast<unsigned char>(a[1] + w * (b[1] - a[1])),
            static_cast<unsigned char>(a[2] + w * (b[2] - a[2]))};
}

void blend_into(cv::Vec4b& px, const Rgb& c, double w) {
    for (int k = 0; k < 3; ++k) px[k] = static_cast<unsigned char>(px[k] + w * (c[k] - px[k]));
}

// The overlay's value at a domain point, and whether it is drawn there: pressure only where the
// model solved for it (the liquid in the free-surface model), the SDF everywhere.
bool overlay_value(const Snapshot& s, FieldOverlay field, const Vec<2>& x, double& v) {
    switch (field) {
    case FieldOverlay::Pressure:
        v = sim2d::sample_extrapolated(s.pressure, x).value;
        return true;
    case FieldOverlay::TargetSdf:
        if (!s.target) return false;
        v = sim2d::sample_extrapolated(*s.target, x).value;
        return true;
    case FieldOverlay::Speed: {
        const GridShape<2>& g = s.phi.shape;
        const int i = std::clamp(int(x.x() / g.h), 0, g.res[0] - 1), j = std::clamp(int(x.y() / g.h), 0, g.res[1] - 1);
        v = s.velocity[size_t(g.index(IVec<2>(i, j)))].norm();
        return true;
    }
    case FieldOverlay::None: break;
    }
    return false;
}

}  // namespace

int view_pixels_per_cell(const GridShape<2>& grid) { return app::pixels_per_cell(grid.res[0]); }

std::array<unsigned char, 3> diverging_colour(double v, double range) {
    const double w = range > 0 ? std::clamp(v / range, -1.0, 1.0) : 0;
    const Rgb white{247, 247, 247}, red{202, 0, 32}, blue{5, 113, 176};
    return w >= 0 ? lerp(white, red, w) : lerp(white, blue, -w);
}

std::array<unsigned char, 3> jump_colour(double v, double range) {
    const double w = range > 0 ? std::clamp(v / range, -1.0, 1.0) : 0;
    const Rgb grey{150, 150, 150}, red{215, 25, 28}, blue{30, 90, 220};
    return w >= 0 ? lerp(grey, red, w) : lerp(grey, blue, -w);
}

std::array<unsigned char, 3> sequential_colour(double v, double range) {
    const double w = range > 0 ? std::clamp(v / range, 0.0, 1.0) : 0;
    const Rgb dark{37, 52, 148}, mid{65, 182, 196}, light{255, 255, 150};
    return w < 0.5 ? lerp(dark, mid, 2 * w) : lerp(mid, light, 2 * w - 1);
}

double overlay_range(const Snapshot& s, FieldOverlay field) {
    std::vector<double> mags;
    const GridShape<2>& g = s.phi.shape;
    const bool free_surface_pressure = field == FieldOverlay::Pressure;
    for (Index i = 0; i < g.n_cells(); ++i) {
        switch (field) {
        case FieldOverlay::Pressure:
            if (!free_surface_pressure || s.pressure.data[size_t(i)] != 0) mags.push_back(std::abs(s.pressure.data[size_t(i)]));
            break;
        case FieldOverlay::TargetSdf:
            if (s.target) mags.push_back(std::abs(s.target->data[size_t(i)]));
            break;
        case FieldOverlay::Speed: mags.push_back(s.velocity[size_t(i)].norm()); break;
        case FieldOverlay::None: break;
        }
    }
    if (mags.empty()) return 0;
    const size_t k = size_t(0.99 * double(mags.size() - 1));
    std::nth_element(mags.begin(), mags.begin() + std::ptrdiff_t(k), mags.end());
    return mags[k];
}

cv::Mat compose_view(const Snapshot& s, const ViewOptions& o, const cv::Mat& target_canvas, const cv::Mat& source_canvas) {
    const GridShape<2>& g = s.phi.shape;
    const int ppc = view_pixels_per_cell(g);
    const cv::Mat bgr = sim2d::render_frame(s.phi, o.target_outline && s.target ? &*s.target : nullptr, ppc);
    cv::Mat rgba(bgr.rows, bgr.cols, CV_8UC4);
    for (int r = 0; r < bgr.rows; ++r)
        for (int c = 0; c < bgr.cols; ++c) {
            const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
            rgba.at<cv::Vec4b>(r, c) = cv::Vec4b(p[2], p[1], p[0], 255);
        }
    const Real pixel = g.h / ppc;
    const auto domain_point = [&](int r, int c) {
        return Vec<2>(g.origin.x() + (c + 0.5) * pixel, g.origin.y() + (rgba.rows - r - 0.5) * pixel);
    };

    if (o.field != FieldOverlay::None) {
        const double range = overlay_range(s, o.field);
        const double band = 4 * g.h;  // SDF: a darker line every 4 cells shows the distance's levels
        for (int r = 0; r < rgba.rows; ++r)
            for (int c = 0; c < rgba.cols; ++c) {
                const Vec<2> x = domain_point(r, c);
                double v = 0;
                if (!overlay_value(s, o.field, x, v)) continue;
                // In the free-surface model the air has no pressure: keep it clear.
                if (o.field == FieldOverlay::Pressure && sim2d::sample_extrapolated(s.phi, x).value > 0 &&
                    s.pressure.data.size() && s.pressure(IVec<2>(std::clamp(int(x.x() / g.h), 0, g.res[0] - 1),
                                                                 std::clamp(int(x.y() / g.h), 0, g.res[1] - 1))) == 0)
                    continue;
                Rgb col = o.field == FieldOverlay::Speed ? sequential_colour(v, range) : diverging_colour(v, range);
                if (o.field == FieldOverlay::TargetSdf) {
                    const double f = std::abs(std::fmod(v, band)) / band;
                    if (f < 0.06 || f > 0.94) col = lerp(col, Rgb{40, 40, 40}, 0.5);
                }
                blend_into(rgba.at<cv::Vec4b>(r, c), col, 0.6);
            }
    }

    if (o.particles) {
        const Vec<2> lo = g.origin;
        for (size_t k = 0; k < s.particles.size(); ++k) {
            const Vec<2>& x = s.particles[k];
            const int c = int((x.x() - lo.x()) / pixel), r = rgba.rows - 1 - int((x.y() - lo.y()) / pixel);
            if (c < 0 || r < 0 || c >= rgba.cols || r >= rgba.rows) continue;
            const bool liquid_side = s.particle_signs.size() > k && s.particle_signs[k] < 0;
            blend_into(rgba.at<cv::Vec4b>(r, c), liquid_side ? Rgb{10, 30, 80} : Rgb{255, 255, 255}, 0.8);
        }
    }

    // Painted sketches: tinted where painted, so the stroke shows before the SDF catches up.
    const auto tint = [&](const cv::Mat& canvas, const Rgb& colour) {
        if (canvas.empty()) return;
        for (int r = 0; r < rgba.rows; ++r)
            for (int c = 0; c < rgba.cols; ++c) {
                const int cr = std::min(canvas.rows - 1, r * canvas.rows / rgba.rows);
                const int cc = std::min(canvas.cols - 1, c * canvas.cols / rgba.cols);
                const float w = canvas.at<float>(cr, cc);
                if (w > 0) blend_into(rgba.at<cv::Vec4b>(r, c), colour, 0.45 * w);
            }
    };
    tint(target_canvas, Rgb{236, 92, 28});
    tint(source_canvas, Rgb{40, 170, 80});
    return rgba;
}

std::vector<ValueSegment> interface_segments(const CellField<2>& phi, const CellField<2>& value) {
    // Marching squares on the dual grid of cell centres; a saddle is split by the centre's sign.
    const GridShape<2>& g = phi.shape;
    std::vector<ValueSegment> out;
    const auto centre = [&](int i, int j) { return Vec<2>(g.origin.x() + (i + 0.5) * g.h, g.origin.y() + (j + 0.5) * g.h); };
    for (int j = 0; j + 1 < g.res[1]; ++j)
        for (int i = 0; i + 1 < g.res[0]; ++i) {
            const std::array<IVec<2>, 4> c{IVec<2>(i, j), IVec<2>(i + 1, j), IVec<2>(i + 1, j + 1), IVec<2>(i, j + 1)};
            std::array<Real, 4> v;
            int inside = 0;
            for (int k = 0; k < 4; ++k) {
                v[size_t(k)] = phi(c[size_t(k)]);
                inside |= (v[size_t(k)] < 0) << k;
            }
            if (inside == 0 || inside == 15) continue;
            std::vector<Vec<2>> pts;
            std::vector<Real> vals;
            for (int k = 0; k < 4; ++k) {
                const int n = (k + 1) % 4;
                const Real a = v[size_t(k)], b = v[size_t(n)];
                if ((a < 0) == (b < 0)) continue;
                const Real t = a / (a - b);
                const IVec<2>& ca = c[size_t(k)];
                const IVec<2>& cb = c[size_t(n)];
                pts.push_back(centre(ca[0], ca[1]) + t * (centre(cb[0], cb[1]) - centre(ca[0], ca[1])));
                vals.push_back(value(ca) + t * (value(cb) - value(ca)));
            }
            if (pts.size() == 2) {
                out.push_back({pts[0], pts[1], 0.5 * (vals[0] + vals[1])});
            } else if (pts.size() == 4) {
                // Saddle: the mean decides which corners connect.
                const bool mid_inside = 0.25 * (v[0] + v[1] + v[2] + v[3]) < 0;
                const bool corner0_inside = v[0] < 0;
                if (mid_inside == corner0_inside) {
                    out.push_back({pts[0], pts[1], 0.5 * (vals[0] + vals[1])});
                    out.push_back({pts[2], pts[3], 0.5 * (vals[2] + vals[3])});
                } else {
                    out.push_back({pts[3], pts[0], 0.5 * (vals[3] + vals[0])});
                    out.push_back({pts[1], pts[2], 0.5 * (vals[1] + vals[2])});
                }
            }
        }
    return out;
}

}  // namespace aq::gui
