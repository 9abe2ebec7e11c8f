// The sketch canvas (sketch_canvas.h): a capsule brush on a coverage picture, and the image pipeline
// of target_image.h for loading, saving and the signed distance (SPEC.md §4).
#include "sketch_canvas.h"

#include "coverage_contour.h"
#include "picture_strip.h"  // write_png_atomic

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aq::sim2d {

namespace {

const float k_below_half = std::nextafter(0.5f, 0.0f);

// Distance from p to the segment a -> b (a point when a == b).
double segment_distance(const Vec<2>& p, const Vec<2>& a, const Vec<2>& b) {
    const Vec<2> ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (p - (a + t * ab)).norm();
}

// Pixels [first, last] whose centres k + 0.5 lie in [lo, hi], clipped to [0, n - 1]; empty when
// first > last. Clipped in double before the cast, so far-off strokes cannot overflow an int.
void pixel_span(double lo, double hi, int n, int& first, int& last) {
    first = int(std::max(0.0, std::ceil(lo - 0.5)));
    last = int(std::min(double(n - 1), std::floor(hi - 0.5)));
}

}  // namespace

SketchCanvas::SketchCanvas(int width, int height) {
    if (width < 1 || height < 1)
        throw std::invalid_argument("sketch canvas: width and height must be at least 1 pixel, got " +
                                    std::to_string(width) + " x " + std::to_string(height));
    coverage_ = cv::Mat(height, width, CV_32FC1, cv::Scalar(0));
}

SketchCanvas::SketchCanvas(const SketchCanvas& other) : coverage_(other.coverage_.clone()), revision_(other.revision_) {}

SketchCanvas& SketchCanvas::operator=(const SketchCanvas& other) {
    if (this != &other) {
        coverage_ = other.coverage_.clone();
        revision_ = other.revision_;
    }
    return *this;
}

int SketchCanvas::width() const { return coverage_.cols; }
int SketchCanvas::height() const { return coverage_.rows; }

void SketchCanvas::stroke(const Vec<2>& a, const Vec<2>& b, double radius, BrushTool tool) {
    if (!a.allFinite() || !b.allFinite() || !std::isfinite(radius))
        throw std::invalid_argument("sketch canvas: stroke with a non-finite point or radius");
    radius = std::max(radius, 0.5);
    const double reach = radius + 0.5;  // where the brush falls to 0
    int i0, i1, j0, j1;
    pixel_span(std::min(a.x(), b.x()) - reach, std::max(a.x(), b.x()) + reach, width(), i0, i1);
    pixel_span(std::min(a.y(), b.y()) - reach, std::max(a.y(), b.y()) + reach, height(), j0, j1);
    bool changed = false;
    for (int j = j0; j <= j1; ++j) {
        float* row = coverage_.ptr<float>(j);
        for (int i = i0; i <= i1; ++i) {
            const double d = segment_distance(Vec<2>(i + 0.5, j + 0.5), a, b);
            const float brush = float(std::clamp(reach - d, 0.0, 1.0));
            float next = tool == BrushTool::Paint ? std::max(row[i], brush) : std::min(row[i], 1.0f - brush);
            // A pixel centre at exactly the radius gets brush 1/2 from both tools, and 1/2 reads as
            // inside (>= 0.5): the eraser's edge must belong to the outside, or erasing a stroke
            // with its own brush leaves a ring of inside pixels when the stroke lies on the pixel grid.
            if (tool == BrushTool::Erase && brush >= 0.5f) next = std::min(next, k_below_half);
            changed = changed || next != row[i];
            row[i] = next;
        }
    }
    if (changed) ++revision_;
}

void SketchCanvas::clear() {
    coverage_.setTo(cv::Scalar(0));
    ++revision_;
}

void SketchCanvas::set_coverage(const cv::Mat& coverage) {
    if (coverage.type() != CV_32FC1 || coverage.size() != coverage_.size())
        throw std::invalid_argument("sketch canvas: set_coverage expects a CV_32FC1 picture of " + std::to_string(width()) +
                                    " x " + std::to_string(height()) + " pixels");
    coverage_ = cv::min(cv::max(coverage, 0.0), 1.0);  // a new buffer: nothing shared with the caller
    ++revision_;
}

void SketchCanvas::load(const ImageSpec& spec) {
    const cv::Mat picture = image_coverage(spec);  // throws before anything is touched
    cv::Mat resized;
    cv::resize(picture, resized, coverage_.size(), 0, 0, cv::INTER_AREA);
    // Area averaging of values in [0, 1] stays in [0, 1] but for rounding; keep the invariant exact.
    coverage_ = cv::min(cv::max(resized, 0.0), 1.0);
    ++revision_;
}

void SketchCanvas::save_png(const std::string& path) const {
    cv::Mat grey;
    coverage_.convertTo(grey, CV_8U, 255.0);  // rounds: 0.5 is stored as 128, the Otsu edge stays put
    write_png_atomic(path, grey);
}

const cv::Mat& SketchCanvas::coverage() const { return coverage_; }

bool SketchCanvas::empty() const {
    double lo = 0, hi = 0;
    cv::minMaxLoc(coverage_, &lo, &hi);
    return hi < 0.5;
}

double SketchCanvas::inside_area() const { return cv::sum(coverage_)[0]; }

unsigned SketchCanvas::revision() const { return revision_; }

std::optional<CellField<2>> SketchCanvas::sdf(const GridShape<2>& grid) const {
    const Placement place = canvas_placement();
    const CellField<2> cov = coverage_on_grid(coverage_, grid, place);
    // Without a cell on each side of 0.5 there is no contour (sdf_from_coverage would give every
    // cell +-diagonal); the GUI shows "nothing to aim at" instead of an error, hence no throw.
    const auto inside = [](Real c) { return c >= 0.5; };
    const long n_in = std::count_if(cov.data.begin(), cov.data.end(), inside);
    if (n_in == 0 || n_in == long(cov.data.size())) return std::nullopt;
    return sdf_from_coverage(cov, pixel_cells_on_grid(coverage_, grid, place));
}

Vec<2> SketchCanvas::pixel_of(const Vec<2>& x, const Vec<2>& size) const {
    // Fit::Fill with margin 0: the canvas spans the domain; pixel rows run down, the domain's y up.
    return Vec<2>(x.x() / size.x() * width(), (size.y() - x.y()) / size.y() * height());
}

Placement canvas_placement() {
    Placement p;
    p.fit = Fit::Fill;
    p.margin = 0;
    p.scale = 1;
    return p;
}

}  // namespace aq::sim2d
