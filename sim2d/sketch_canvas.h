// The GUI-independent sketch canvas: brush strokes -> coverage -> signed distance (SPEC.md §4 sketch targets).
#pragma once
#include "grid.h"
#include "target_image.h"  // ImageSpec, Placement, TargetImageError

#include <opencv2/core.hpp>

#include <optional>
#include <string>

namespace aq::sim2d {

enum class BrushTool { Paint, Erase };

// The canvas keeps a coverage, not a mask, so that it goes through the same
// coverage -> grid -> distance pipeline as an image item (target_image.h) and a saved sketch
// is an ordinary anti-aliased picture that a scene's `sketch` item reads back unchanged.
class SketchCanvas {
public:
    SketchCanvas(int width, int height);  // pixels, coverage all 0; throws std::invalid_argument if < 1
    // Copies own their pixels (a cv::Mat copy would share them), so a copy handed to a worker
    // thread is not painted on by the next stroke.
    SketchCanvas(const SketchCanvas& other);
    SketchCanvas& operator=(const SketchCanvas& other);
    SketchCanvas(SketchCanvas&&) = default;
    SketchCanvas& operator=(SketchCanvas&&) = default;
    int width() const;
    int height() const;

    // Anti-aliased round brush swept along the segment a -> b (a capsule), pixel coordinates
    // (x right, y down, pixel (i,j) covers [i,i+1)x[j,j+1), centre i+0.5), radius in pixels;
    // a radius under 0.5 is taken as 0.5 (the canvas cannot hold a thinner line).
    // Paint: coverage = max(coverage, brush); Erase: coverage = min(coverage, 1 - brush), brush
    // = clamp(radius + 0.5 - distance_to_segment, 0, 1) at the pixel centre, and a pixel the
    // eraser reaches by half (brush >= 0.5) ends just below 0.5, outside. Touches only the
    // bounding box. Throws std::invalid_argument for a non-finite point or radius.
    void stroke(const Vec<2>& a, const Vec<2>& b, double radius, BrushTool tool);
    void clear();
    // Replaces the coverage with a copy of `coverage` (an undo step, a snapshot), clamped to [0,1];
    // std::invalid_argument unless it is CV_32FC1 of width() x height().
    void set_coverage(const cv::Mat& coverage);
    // Loads a picture as a scene's image item reads it (image_coverage: Otsu / threshold / invert,
    // alpha), resampled to the canvas size by area averaging (cv::INTER_AREA; stretched, the canvas
    // covers the whole domain; spec.place is not used). Throws TargetImageError as image_coverage
    // does; the canvas is unchanged then.
    void load(const ImageSpec& spec);
    // 8-bit grey PNG, 255 = inside, written atomically (write_png_atomic); std::runtime_error
    // naming the path on failure. image_coverage with default settings reads it back as the same
    // shape (within anti-aliasing).
    void save_png(const std::string& path) const;

    const cv::Mat& coverage() const;  // CV_32FC1 in [0,1], row 0 = top
    bool empty() const;               // no pixel at or above 0.5
    double inside_area() const;       // sum of coverage, in pixels^2
    // Increases on every change: clear, set_coverage and load always, a stroke when it changed a pixel (so a
    // caller that redoes the distance per revision skips strokes that repaint what is there).
    unsigned revision() const;

    // The canvas over the whole domain of `grid` (canvas_placement()) as a signed distance in
    // metres, negative inside: coverage_on_grid + sdf_from_coverage. std::nullopt when no cell is
    // inside or every cell is (nothing to aim at).
    std::optional<CellField<2>> sdf(const GridShape<2>& grid) const;
    // Canvas pixel coordinates of a domain point x (metres, y up, origin 0) for a domain of `size`.
    Vec<2> pixel_of(const Vec<2>& x, const Vec<2>& size) const;

private:
    cv::Mat coverage_;  // CV_32FC1, height() rows
    unsigned revision_ = 0;
};

// The placement that puts a saved sketch back exactly where it was painted: Fit::Fill, margin 0,
// scale 1.
Placement canvas_placement();

}  // namespace aq::sim2d
