// Pictures made of pictures: a labelled frame, a row of frames with gaps, written atomically
// (`aquaform compare`'s compare.png, `aquaform demo`'s strip.png).
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace aq::sim2d {

// Writes image as a PNG (or any format OpenCV picks from path's extension) to a hidden temporary
// sibling and renames it onto path, so the file is never seen half written. Throws
// std::runtime_error "cannot write '<path>': ..." on failure.
void write_png_atomic(const std::string& path, const cv::Mat& image);

// picture (8-bit BGR) with a white strip above it carrying text, centred, dark grey (red-ish when
// failed); the font follows the picture's width and shrinks to fit long text, so the label never
// hides any of the picture. Width picture.cols, height picture.rows + the strip.
cv::Mat labelled(const cv::Mat& picture, const std::string& text, bool failed = false);

// The pictures (8-bit BGR, any sizes) left to right with gap white pixels between them; shorter
// ones are padded with white at the top, so pictures of a row share their bottom edge (labelled
// pictures whose label shrank keep their frames aligned). Throws std::invalid_argument when
// pictures is empty or one is not 8-bit BGR.
cv::Mat side_by_side(const std::vector<cv::Mat>& pictures, int gap);

}  // namespace aq::sim2d
