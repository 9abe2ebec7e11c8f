// 2D targets and sources from pictures: image / text / sketch -> coverage -> signed distance (SPEC.md §4).
//
// The pipeline (docs/targets_2d.md): a picture becomes a coverage in [0, 1] that keeps its
// anti-aliasing (image_coverage, text_coverage); the coverage is resampled onto the grid first,
// as the exact area of pixel boxes in every cell (coverage_on_grid); the signed distance is then
// measured on the grid, in metres, from the sub-cell 0.5 contour of that cell coverage
// (sdf_from_coverage). Pixel distances are never scaled, so an anisotropic `fill` stays exact.
#pragma once
#include "coverage_contour.h"  // sdf_from_coverage
#include "grid.h"

#include <opencv2/core.hpp>

#include <optional>
#include <stdexcept>
#include <string>

namespace aq::sim2d {

// Bad picture input (not an image, empty, a mask with no inside, ...): what() is one line that
// names the file and the problem. The app turns it into an InputError (exit 2).
struct TargetImageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

enum class Fit { Contain, Fill };  // INTERFACE.md "fit"
struct Placement {
    Fit fit = Fit::Contain;
    double margin = 0.05;          // contain: fraction of the domain (per axis) kept free on every side
    double scale = 1.0;            // the placed picture is scaled by this about the domain centre
                                   // (text: TextSpec::font_scale); what leaves the domain is cut off
};

struct ImageSpec {
    std::string path;
    std::optional<double> threshold;  // 0..255; none: Otsu
    bool invert = false;              // dark pixels inside
    Placement place;
};

struct TextSpec {
    std::string text;                 // '\n' separates centred lines
    double font_scale = 1.0;          // size relative to what `fit` gives
    Placement place;
};

// Coverage of the inside in [0, 1], CV_32F, image orientation (row 0 = top).
// image_coverage: alpha where the picture has a not fully opaque alpha channel, else luminance;
// 16-bit scaled to 0..255; mapped piecewise linearly so that the threshold (or the midpoint of
// the two Otsu class means) is 0.5 and anti-aliased edges keep their sub-pixel position.
cv::Mat image_coverage(const ImageSpec& spec);
// text_coverage: white-on-black cv::putText (Hershey simplex, anti-aliased, glyphs ~300 px
// tall), cropped to the ink plus a small border.
cv::Mat text_coverage(const TextSpec& spec);

// Area coverage per grid cell of a coverage picture placed into the domain (origin 0, y up):
// pixels are constant boxes, every cell gets the exact area-weighted mean of the boxes it
// overlaps; cells outside the picture get 0. `coverage` must be a non-empty CV_32FC1.
CellField<2> coverage_on_grid(const cv::Mat& coverage, const GridShape<2>& grid, const Placement& place);
// The size of the picture's pixels on the grid, in cells per axis (> 1: the picture is coarser
// than the grid and every pixel spans several cells of equal coverage).
Vec<2> pixel_cells_on_grid(const cv::Mat& coverage, const GridShape<2>& grid, const Placement& place);
// sdf_from_coverage, the coverage -> signed distance step, is declared in coverage_contour.h.

// image_coverage + coverage_on_grid + sdf_from_coverage; TargetImageError (naming the file)
// also when the shape covers no cell, or every cell, of this grid.
CellField<2> image_sdf(const ImageSpec& spec, const GridShape<2>& grid);
CellField<2> text_sdf(const TextSpec& spec, const GridShape<2>& grid);

}  // namespace aq::sim2d
