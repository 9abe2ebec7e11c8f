// 2D keyframes from pictures: the outline of a picture's largest shape as a closed polyline of
// a given vertex count, and two such outlines matched vertex to vertex, so that a student paints
// two shapes and morphs between them (src/morph.h).
#pragma once
#include "simplex_mesh.h"

#include <opencv2/core.hpp>

namespace aq::sim2d {

// coverage: CV_32FC1 in [0, 1], row 0 = top (image_coverage, a sketch canvas), mapped onto the
// domain [0, size] (fit "fill"). The boundary of the largest piece where coverage > 1/2,
// resampled by arc length to n vertices, counter-clockwise, in metres. std::invalid_argument
// when nothing is inside.
SimplexMesh<2> picture_outline(const cv::Mat& coverage, const Vec<2>& size, int n);

// b's vertices shifted cyclically so that they lie nearest a's (the least sum of squared
// distances, both taken about their centroids): the correspondence a morph needs.
SimplexMesh<2> matched_to(const SimplexMesh<2>& a, const SimplexMesh<2>& b);

}  // namespace aq::sim2d
