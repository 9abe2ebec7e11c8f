// Coverage -> signed distance in 2D (SPEC.md §4): the sub-cell 0.5 contour of a cell coverage field
// and the exact Euclidean distance to it (docs/targets_2d.md, "sub-cell contour" and "distance").
#pragma once
#include "grid.h"

namespace aq::sim2d {

// Signed distance in metres, negative inside, from the 0.5 iso-contour of a coverage field:
// the exact Euclidean distance to a sub-cell polyline reconstructed from the coverage (height
// functions, PLIC lines, restored corners; see coverage_contour.cpp and docs/targets_2d.md).
// pixel_cells: pixel_cells_on_grid (target_image.h) when the coverage comes from a picture
// coarser than the grid, so that its blocks of equal coverage are not read as detail. Without
// any cell on each side of 0.5 there is no contour: every cell gets +-(domain diagonal).
CellField<2> sdf_from_coverage(const CellField<2>& coverage, const Vec<2>& pixel_cells = Vec<2>::Ones());

}  // namespace aq::sim2d
