// PNG pictures of a 2D liquid: rendered frames and grid-resolution masks (INTERFACE.md "Output folder").
#pragma once
#include "grid.h"

#include <opencv2/core.hpp>

#include <string>

namespace aq::sim2d {

// Value and gradient of a cell field at x, bilinear between cell centres. Beyond the outermost
// centres (the half cell along the walls) the nearest cells are extrapolated linearly rather
// than clamped, so that a signed distance keeps its slope there.
struct FieldSample {
    Real value;
    Vec<2> gradient;
};
FieldSample sample_extrapolated(const CellField<2>& f, const Vec<2>& x);

// RGB frame of the domain, pixels_per_cell (>= 1) pixels per cell along each axis: liquid
// (phi < 0) water-blue with a darker anti-aliased rim, air light, and, when target is given, the
// zero level of the target SDF as a thin contrasting line. Width nx * ppc, height ny * ppc, row
// 0 = top of the domain (y up). phi and target are signed distances in metres; the target may
// live on its own grid over the same domain.
void write_frame_png(const std::string& path, const CellField<2>& phi, const CellField<2>* target,
                     int pixels_per_cell);
// The same picture in memory (8-bit BGR), for the GUI's viewport and window export: the window
// shows what a headless run writes.
cv::Mat render_frame(const CellField<2>& phi, const CellField<2>* target, int pixels_per_cell);

// 8-bit liquid mask at grid resolution: width nx, height ny, 255 where phi < 0, 0 elsewhere,
// row 0 = top of the domain.
void write_mask_png(const std::string& path, const CellField<2>& phi);

// Both write to ".<name>.tmp.png" in the same folder and rename it, so a frame is never seen
// half written, and throw std::runtime_error naming the path on failure.

}  // namespace aq::sim2d
