// The viewport's picture on the CPU (gui/view_image.h).
#include "view_image.h"

#include "frame_image.h"
#include "scene.h"

#include <opencv2/imgproc.hpp>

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

double robust_max(std::vector<double> v) {
    if (v.empty()) return 0;
    const size_t k = size_t(0.99 * double(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    return v[k];
}

double overlay_range(const Snapshot& s, FieldOverlay field) {
    std::vector<double> mags;
    const GridShape<2>& g = s.phi.shape;
    for (Index i = 0; i < g.n_cells(); ++i) {
        const size_t k = size_t(i);
        switch (field) {
        case FieldOverlay::Pressure:  // where compose_view shows it
            if (s.phi.data[k] < 0 || s.pressure.data[k] != 0) mags.push_back(std::abs(s.pressure.data[k]));
            break;
        case FieldOverlay::TargetSdf:
            if (s.target) mags.push_back(std::abs(s.target->data[k]));
            break;
        case FieldOverlay::Speed: mags.push_back(s.velocity[k].norm()); break;
        case FieldOverlay::None: break;
        }
    }
    return robust_max(std::move(mags));
}

cv::Mat compose_view(const Snapshot& s, const ViewOptions& o, const cv::Mat& target_canvas, const cv::Mat& source_canvas) {
    const GridShape<2>& g = s.phi.shape;
    const int ppc = view_pixels_per_cell(g);
    const cv::Mat bgr = sim2d::render_frame(s.phi, o.target_outline && s.target ? &*s.target : nullptr, ppc);
    cv::Mat rgba;
    cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
    const Real pixel = g.h / ppc;

    if (o.field != FieldOverlay::None) {
        // The field at the cells, resampled to the picture by OpenCV's bilinear resize (cell centres
        // land on pixel centres): sampling every pixel through the solver's interpolation took
        // 40 ms a picture at 512^2 and pulled the window under 30 fps.
        const double range = overlay_range(s, o.field);
        cv::Mat value(g.res[1], g.res[0], CV_32FC1), shown(g.res[1], g.res[0], CV_32FC1);
        for (int j = 0; j < g.res[1]; ++j)
            for (int i = 0; i < g.res[0]; ++i) {
                const IVec<2> c(i, j);
                const size_t k = size_t(g.index(c));
                double v = 0;
                bool on = true;
                switch (o.field) {
                case FieldOverlay::Pressure:
                    v = s.pressure.data[k];
                    on = s.phi.data[k] < 0 || v != 0;  // the free-surface model's air has no pressure
                    break;
                case FieldOverlay::TargetSdf:
                    on = s.target.has_value();
                    v = on ? s.target->data[k] : 0;
                    break;
                case FieldOverlay::Speed: v = s.velocity[k].norm(); break;
                case FieldOverlay::None: on = false; break;
                }
                const int row = g.res[1] - 1 - j;  // row 0 is the top
                value.at<float>(row, i) = float(v);
                shown.at<float>(row, i) = on ? 1.0f : 0.0f;
            }
        cv::Mat value_px, shown_px;
        cv::resize(value, value_px, rgba.size(), 0, 0, cv::INTER_LINEAR);
        cv::resize(shown, shown_px, rgba.size(), 0, 0, cv::INTER_LINEAR);
        const double band = 4 * g.h;  // SDF: a darker line every 4 cells shows the distance's levels
        for (int r = 0; r < rgba.rows; ++r) {
            const float* vr = value_px.ptr<float>(r);
            const float* sr = shown_px.ptr<float>(r);
            cv::Vec4b* out = rgba.ptr<cv::Vec4b>(r);
            for (int c = 0; c < rgba.cols; ++c) {
                if (sr[c] <= 0) continue;
                const double v = vr[c];
                Rgb col = o.field == FieldOverlay::Speed ? sequential_colour(v, range) : diverging_colour(v, range);
                if (o.field == FieldOverlay::TargetSdf) {
                    const double f = std::abs(std::fmod(v, band)) / band;
                    if (f < 0.08 || f > 0.92) col = lerp(col, Rgb{40, 40, 40}, 0.5);
                }
                blend_into(out[c], col, 0.6 * std::min(1.0f, sr[c]));
            }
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

    // Painted sketches, so the stroke shows before the SDF catches up: a strong outline along the
    // stroke's edge and a light tint inside, so the liquid under a painted target keeps its blue.
    const auto tint = [&](const cv::Mat& canvas, const Rgb& colour) {
        if (canvas.empty()) return;
        cv::Mat w;
        cv::resize(canvas, w, rgba.size(), 0, 0, cv::INTER_LINEAR);
        for (int r = 0; r < rgba.rows; ++r) {
            const float* wr = w.ptr<float>(r);
            cv::Vec4b* out = rgba.ptr<cv::Vec4b>(r);
            for (int c = 0; c < rgba.cols; ++c)
                if (wr[c] > 0.2f && wr[c] < 0.8f) blend_into(out[c], colour, 0.9);
                else if (wr[c] > 0) blend_into(out[c], colour, 0.15 * wr[c]);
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
