// A z-buffer rasterizer for the pictures of 3D runs (see mesh_picture.h).
#include "mesh_picture.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace aq::sim3d {

namespace {

constexpr int k_supersample = 2;
constexpr Real k_pi = 3.14159265358979323846;

struct Camera {
    Vec<3> centre, right, up, toward_eye;
    Real scale = 1, cx = 0, cy = 0;  // pixels per metre; the image position of `centre`
    Vec<3> screen(const Vec<3>& p) const {  // x right, y down, z: larger is nearer
        const Vec<3> q = p - centre;
        return Vec<3>(cx + scale * q.dot(right), cy - scale * q.dot(up), q.dot(toward_eye));
    }
};

Camera make_camera(const MeshView& v, int width, int height) {
    Camera c;
    const Real az = v.azimuth_deg * k_pi / 180, el = v.elevation_deg * k_pi / 180;
    c.centre = 0.5 * v.domain;
    c.toward_eye = Vec<3>(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
    c.right = Vec<3>::UnitY().cross(c.toward_eye).normalized();
    c.up = c.toward_eye.cross(c.right);
    // Frame the domain's eight corners with 6 % of the picture to spare.
    Real x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
    for (int k = 0; k < 8; ++k) {
        const Vec<3> p((k & 1) * v.domain.x(), ((k >> 1) & 1) * v.domain.y(), ((k >> 2) & 1) * v.domain.z());
        const Vec<3> q = p - c.centre;
        x_lo = std::min(x_lo, q.dot(c.right));
        x_hi = std::max(x_hi, q.dot(c.right));
        y_lo = std::min(y_lo, q.dot(c.up));
        y_hi = std::max(y_hi, q.dot(c.up));
    }
    c.scale = 0.88 * std::min(width / (x_hi - x_lo), height / (y_hi - y_lo));
    c.cx = 0.5 * width - c.scale * 0.5 * (x_hi + x_lo);
    c.cy = 0.5 * height + c.scale * 0.5 * (y_hi + y_lo);
    return c;
}

// Nearest surface per pixel: its depth, its interpolated normal and what it is.
struct Layer {
    int width, height;
    std::vector<float> depth;
    std::vector<Vec<3>> normal;
    std::vector<unsigned char> material;  // 0 nothing
    Layer(int w, int h) : width(w), height(h), depth(size_t(w) * h, -std::numeric_limits<float>::infinity()),
                          normal(size_t(w) * h, Vec<3>::Zero()), material(size_t(w) * h, 0) {}
};

std::vector<Vec<3>> vertex_normals(const SimplexMesh<3>& m) {
    std::vector<Vec<3>> n(m.vertices.size(), Vec<3>::Zero());
    for (Index f = 0; f < m.n_faces(); ++f) {
        const Vec<3> an = m.face_area_normal(f);
        for (int v : m.faces[size_t(f)]) n[size_t(v)] += an;
    }
    for (auto& x : n) {
        const Real l = x.norm();
        if (l > 0) x /= l;
    }
    return n;
}

void rasterize(const SimplexMesh<3>& m, const Camera& cam, unsigned char material, Layer& layer) {
    const std::vector<Vec<3>> vn = vertex_normals(m);
    std::vector<Vec<3>> s(m.vertices.size());
    for (size_t i = 0; i < s.size(); ++i) s[i] = cam.screen(m.vertices[i]);
    for (const auto& f : m.faces) {
        const Vec<3>&a = s[size_t(f[0])], &b = s[size_t(f[1])], &c = s[size_t(f[2])];
        const Real area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
        if (std::abs(area) < 1e-12) continue;
        const int x0 = std::max(0, int(std::floor(std::min({a.x(), b.x(), c.x()}))));
        const int x1 = std::min(layer.width - 1, int(std::ceil(std::max({a.x(), b.x(), c.x()}))));
        const int y0 = std::max(0, int(std::floor(std::min({a.y(), b.y(), c.y()}))));
        const int y1 = std::min(layer.height - 1, int(std::ceil(std::max({a.y(), b.y(), c.y()}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const Real px = x + 0.5, py = y + 0.5;
                // Barycentric weights, either winding (both sides of a surface are drawn).
                const Real w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
                const Real w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
                const Real w2 = 1 - w0 - w1;
                if (w0 < 0 || w1 < 0 || w2 < 0) continue;
                const float z = float(w0 * a.z() + w1 * b.z() + w2 * c.z());
                const size_t i = size_t(y) * size_t(layer.width) + size_t(x);
                if (z <= layer.depth[i]) continue;
                layer.depth[i] = z;
                layer.normal[i] = w0 * vn[size_t(f[0])] + w1 * vn[size_t(f[1])] + w2 * vn[size_t(f[2])];
                layer.material[i] = material;
            }
    }
}

// Lambert shading from a key light above and to the side, plus a little from the eye.
Real shade(const Vec<3>& n_in, const Camera& cam) {
    const Real l = n_in.norm();
    if (!(l > 0)) return 0.6;
    const Vec<3> n = n_in / l;
    static const Vec<3> key = Vec<3>(0.35, 1.0, 0.55).normalized();
    return std::min(1.0, 0.22 + 0.6 * std::abs(n.dot(key)) + 0.25 * std::abs(n.dot(cam.toward_eye)));
}

}  // namespace

cv::Mat render_meshes(const SimplexMesh<3>& liquid, const SimplexMesh<3>* target, const MeshView& view) {
    const int w = view.width * k_supersample, h = view.height * k_supersample;
    const Camera cam = make_camera(view, w, h);
    Layer scene(w, h), over(w, h);
    SimplexMesh<3> floor;
    floor.vertices = {Vec<3>(0, 0, 0), Vec<3>(view.domain.x(), 0, 0), Vec<3>(view.domain.x(), 0, view.domain.z()),
                      Vec<3>(0, 0, view.domain.z())};
    floor.faces = {{0, 2, 1}, {0, 3, 2}};
    rasterize(floor, cam, 1, scene);
    rasterize(liquid, cam, 2, scene);
    if (target) rasterize(*target, cam, 3, over);

    cv::Mat big(h, w, CV_8UC3);
    const Vec<3> background(250, 250, 250), floor_colour(228, 226, 222), water(204, 122, 52), orange(40, 120, 230);
    // Where the liquid fills the target their surfaces nearly coincide: the target shows only
    // where it lies clearly in front (about a cell at 100 cells across), so the two never mottle.
    const float in_front = float(0.01 * view.domain.maxCoeff());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * size_t(w) + size_t(x);
            Vec<3> c = background;
            if (scene.material[i] == 1) c = floor_colour;
            if (scene.material[i] == 2) c = shade(scene.normal[i], cam) * water;
            // The target over what lies behind it, translucent.
            if (over.material[i] && (scene.material[i] != 2 || over.depth[i] > scene.depth[i] + in_front))
                c = 0.62 * c + 0.38 * shade(over.normal[i], cam) * orange;
            big.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(c[0]), cv::saturate_cast<uchar>(c[1]),
                                                cv::saturate_cast<uchar>(c[2]));
        }
    // The domain's twelve edges.
    for (int k = 0; k < 8; ++k)
        for (int a = 0; a < 3; ++a) {
            if (k & (1 << a)) continue;
            const int j = k | (1 << a);
            auto corner = [&](int n) {
                return Vec<3>((n & 1) * view.domain.x(), ((n >> 1) & 1) * view.domain.y(), ((n >> 2) & 1) * view.domain.z());
            };
            const Vec<3> p = cam.screen(corner(k)), q = cam.screen(corner(j));
            cv::line(big, cv::Point(int(p.x()), int(p.y())), cv::Point(int(q.x()), int(q.y())), cv::Scalar(150, 150, 150),
                     k_supersample, cv::LINE_AA);
        }
    cv::Mat out;
    cv::resize(big, out, cv::Size(view.width, view.height), 0, 0, cv::INTER_AREA);
    return out;
}

}  // namespace aq::sim3d
