// Outlines of pictures as morph keyframes (see contour_keyframes.h).
#include "contour_keyframes.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace aq::sim2d {

SimplexMesh<2> picture_outline(const cv::Mat& coverage, const Vec<2>& size, int n) {
    if (n < 3) throw std::invalid_argument("an outline needs at least 3 vertices");
    cv::Mat mask = coverage > 0.5f;
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (contours.empty()) throw std::invalid_argument("the picture has nothing inside (no pixel above half coverage)");
    size_t best = 0;
    for (size_t k = 1; k < contours.size(); ++k)
        if (cv::contourArea(contours[k]) > cv::contourArea(contours[best])) best = k;
    // Pixel centres to metres, y up.
    const Real sx = size.x() / coverage.cols, sy = size.y() / coverage.rows;
    std::vector<Vec<2>> p;
    for (const cv::Point& q : contours[best]) p.emplace_back((q.x + 0.5) * sx, size.y() - (q.y + 0.5) * sy);
    // Counter-clockwise (y up), so that the area is positive.
    Real area = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        const Vec<2>& a = p[i];
        const Vec<2>& b = p[(i + 1) % p.size()];
        area += a.x() * b.y() - a.y() * b.x();
    }
    if (area < 0) std::reverse(p.begin(), p.end());
    // Arc-length resampling to n vertices.
    std::vector<Real> s(p.size() + 1, 0);
    for (size_t i = 0; i < p.size(); ++i) s[i + 1] = s[i] + (p[(i + 1) % p.size()] - p[i]).norm();
    const Real total = s.back();
    SimplexMesh<2> m;
    size_t seg = 0;
    for (int k = 0; k < n; ++k) {
        const Real at = total * k / n;
        while (seg + 1 < p.size() && s[seg + 1] < at) ++seg;
        const Real len = s[seg + 1] - s[seg];
        const Real w = len > 0 ? (at - s[seg]) / len : 0;
        m.vertices.push_back((1 - w) * p[seg] + w * p[(seg + 1) % p.size()]);
        m.faces.push_back({k, (k + 1) % n});
    }
    return m;
}

SimplexMesh<2> matched_to(const SimplexMesh<2>& a, const SimplexMesh<2>& b) {
    const size_t n = b.vertices.size();
    if (a.vertices.size() != n) throw std::invalid_argument("outlines of different vertex counts cannot be matched");
    Vec<2> ca = Vec<2>::Zero(), cb = Vec<2>::Zero();
    for (size_t i = 0; i < n; ++i) {
        ca += a.vertices[i];
        cb += b.vertices[i];
    }
    ca /= Real(n);
    cb /= Real(n);
    size_t best = 0;
    Real best_cost = std::numeric_limits<Real>::infinity();
    for (size_t shift = 0; shift < n; ++shift) {
        Real cost = 0;
        for (size_t i = 0; i < n && cost < best_cost; ++i)
            cost += ((a.vertices[i] - ca) - (b.vertices[(i + shift) % n] - cb)).squaredNorm();
        if (cost < best_cost) {
            best_cost = cost;
            best = shift;
        }
    }
    SimplexMesh<2> out = b;
    for (size_t i = 0; i < n; ++i) out.vertices[i] = b.vertices[(i + best) % n];
    return out;
}

}  // namespace aq::sim2d
