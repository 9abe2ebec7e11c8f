// Labelled pictures in a row, written atomically (picture_strip.h).
#include "picture_strip.h"

#include "atomic_file.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aq::sim2d {

namespace {
const cv::Scalar k_white(255, 255, 255);
}

void write_png_atomic(const std::string& path, const cv::Mat& image) {
  write_atomically(path, [&](const std::string& tmp) { return cv::imwrite(tmp, image); });
}

cv::Mat labelled(const cv::Mat& picture, const std::string& text, bool failed) {
  const int w = picture.cols;
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  double scale = std::max(0.45, w / 560.0);
  int thickness = std::max(1, static_cast<int>(std::lround(2 * scale)));
  int baseline = 0;
  cv::Size size = cv::getTextSize(text, font, scale, thickness, &baseline);
  if (size.width > w - 12) {  // long statuses on small frames: shrink to fit
    scale *= static_cast<double>(w - 12) / size.width;
    thickness = std::max(1, static_cast<int>(std::lround(2 * scale)));
    size = cv::getTextSize(text, font, scale, thickness, &baseline);
  }
  const int strip_h = size.height + baseline + 16;
  cv::Mat out(picture.rows + strip_h, w, CV_8UC3, k_white);
  picture.copyTo(out(cv::Rect(0, strip_h, w, picture.rows)));
  const cv::Scalar colour = failed ? cv::Scalar(30, 30, 190) : cv::Scalar(40, 40, 40);
  cv::putText(out, text, cv::Point((w - size.width) / 2, 8 + size.height), font, scale, colour, thickness,
              cv::LINE_AA);
  return out;
}

cv::Mat side_by_side(const std::vector<cv::Mat>& pictures, int gap) {
  if (pictures.empty()) throw std::invalid_argument("side_by_side: no pictures");
  int rows = 0;
  for (const cv::Mat& p : pictures) {
    if (p.empty() || p.type() != CV_8UC3)
      throw std::invalid_argument("side_by_side: every picture must be a non-empty 8-bit BGR image");
    rows = std::max(rows, p.rows);
  }
  std::vector<cv::Mat> parts;
  for (const cv::Mat& p : pictures) {
    if (!parts.empty() && gap > 0) parts.emplace_back(rows, gap, CV_8UC3, k_white);
    cv::Mat part = p;
    if (part.rows < rows) cv::copyMakeBorder(p, part, rows - p.rows, 0, 0, 0, cv::BORDER_CONSTANT, k_white);
    parts.push_back(part);
  }
  cv::Mat row;
  cv::hconcat(parts, row);
  return row;
}

}  // namespace aq::sim2d
