// Closest points and winding numbers on a SimplexMesh<D> (see mesh_query.h).
#include "mesh_query.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace aq {

namespace {

template <int D> Real sq_box_distance(const Vec<D>& x, const Vec<D>& lo, const Vec<D>& hi) {
    Real s = 0;
    for (int a = 0; a < D; ++a) {
        const Real d = x[a] < lo[a] ? lo[a] - x[a] : (x[a] > hi[a] ? x[a] - hi[a] : 0);
        s += d * d;
    }
    return s;
}

// The winding number's kernel constant: the full angle of the dimension (2 pi, or 4 pi steradians).
constexpr Real k_pi = 3.14159265358979323846;
template <int D> constexpr Real full_angle() { return D == 2 ? 2 * k_pi : 4 * k_pi; }

Vec<2> closest_on_segment(const Vec<2>& a, const Vec<2>& b, const Vec<2>& x) {
    const Vec<2> e = b - a;
    const Real ee = e.squaredNorm();
    const Real t = ee > 0 ? std::clamp((x - a).dot(e) / ee, Real(0), Real(1)) : 0;
    return a + t * e;
}

// Ericson, Real-Time Collision Detection (2005) §5.1.5: the Voronoi regions of the vertices,
// then of the edges, then the inside of the triangle.
Vec<3> closest_on_triangle(const Vec<3>& a, const Vec<3>& b, const Vec<3>& c, const Vec<3>& p) {
    const Vec<3> ab = b - a, ac = c - a, ap = p - a;
    const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Vec<3> bp = p - b;
    const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const Real vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
    const Vec<3> cp = p - c;
    const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const Real vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
    const Real va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const Real sum = va + vb + vc;
    if (!(sum > 0)) {  // a degenerate triangle: the nearest of its edges
        Vec<3> best = a;
        for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
            const Vec<3> e = v - u;
            const Real ee = e.squaredNorm();
            const Vec<3> q = u + (ee > 0 ? std::clamp((p - u).dot(e) / ee, Real(0), Real(1)) : 0) * e;
            if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
        }
        return best;
    }
    return a + ab * (vb / sum) + ac * (vc / sum);
}

}  // namespace

template <int D> MeshQuery<D>::MeshQuery(const SimplexMesh<D>& mesh, Real beta) : mesh_(mesh), beta_(beta) {
    const int n = int(mesh_.faces.size());
    if (n == 0) return;
    std::vector<Vec<D>> centroids(static_cast<size_t>(n));
    for (int f = 0; f < n; ++f) centroids[size_t(f)] = mesh_.face_centroid(f);
    order_.resize(size_t(n));
    for (int f = 0; f < n; ++f) order_[size_t(f)] = f;
    nodes_.reserve(size_t(2 * n));
    nodes_.emplace_back();
    build(0, 0, n, centroids);
}

// Fills nodes_[slot] for the faces order_[first, first + count), then its two children.
template <int D> void MeshQuery<D>::build(int slot, int first, int count, std::vector<Vec<D>>& centroids) {
    Node node;
    node.first = first;
    node.count = count;
    node.lo = Vec<D>::Constant(std::numeric_limits<Real>::infinity());
    node.hi = -node.lo;
    node.normal = Vec<D>::Zero();
    node.moment.setZero();
    for (auto& m : node.second) m.setZero();
    Vec<D> weighted = Vec<D>::Zero(), c_lo = node.lo, c_hi = node.hi;
    Real area = 0;
    for (int k = first; k < first + count; ++k) {
        const int f = order_[size_t(k)];
        for (int v : mesh_.faces[size_t(f)]) {
            node.lo = node.lo.cwiseMin(mesh_.vertices[size_t(v)]);
            node.hi = node.hi.cwiseMax(mesh_.vertices[size_t(v)]);
        }
        c_lo = c_lo.cwiseMin(centroids[size_t(f)]);
        c_hi = c_hi.cwiseMax(centroids[size_t(f)]);
        const Real a = mesh_.face_measure(f);
        weighted += a * centroids[size_t(f)];
        area += a;
        node.normal += mesh_.face_area_normal(f);
    }
    node.centre = area > 0 ? Vec<D>(weighted / area) : Vec<D>(0.5 * (node.lo + node.hi));
    for (int k = first; k < first + count; ++k) {
        const int f = order_[size_t(k)];
        node.moment += mesh_.face_area_normal(f) * (centroids[size_t(f)] - node.centre).transpose();
        // The face's second moment about the centre, exact for a segment or triangle (vertices
        // x_k relative to it): L/6 (2 a a^T + 2 b b^T + a b^T + b a^T), A/12 (sum x_k x_k^T + s s^T).
        const auto& face = mesh_.faces[size_t(f)];
        Eigen::Matrix<Real, D, D> m2 = Eigen::Matrix<Real, D, D>::Zero();
        Vec<D> sum = Vec<D>::Zero();
        for (int v : face) {
            const Vec<D> x = mesh_.vertices[size_t(v)] - node.centre;
            m2 += x * x.transpose();
            sum += x;
        }
        const Real measure = mesh_.face_measure(f);
        m2 = D == 2 ? Eigen::Matrix<Real, D, D>(measure / 6 * (m2 + sum * sum.transpose()))
                    : Eigen::Matrix<Real, D, D>(measure / 12 * (m2 + sum * sum.transpose()));
        const Vec<D> n = mesh_.face_normal(f);
        for (int i = 0; i < D; ++i) node.second[size_t(i)] += n[i] * m2;
        for (int v : mesh_.faces[size_t(f)])
            node.radius = std::max(node.radius, (mesh_.vertices[size_t(v)] - node.centre).norm());
    }
    if (count > k_leaf) {
        int axis = 0;
        (c_hi - c_lo).maxCoeff(&axis);
        const int half = count / 2;
        std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                         [&](int a, int b) { return centroids[size_t(a)][axis] < centroids[size_t(b)][axis]; });
        node.child = int(nodes_.size());
        nodes_.emplace_back();
        nodes_.emplace_back();
    }
    nodes_[size_t(slot)] = node;
    if (node.child >= 0) {
        build(node.child, first, count / 2, centroids);
        build(node.child + 1, first + count / 2, count - count / 2, centroids);
    }
}

template <int D> Vec<D> MeshQuery<D>::closest_on_face(Index f, const Vec<D>& x) const {
    const auto& face = mesh_.faces[size_t(f)];
    if constexpr (D == 2)
        return closest_on_segment(mesh_.vertices[size_t(face[0])], mesh_.vertices[size_t(face[1])], x);
    else
        return closest_on_triangle(mesh_.vertices[size_t(face[0])], mesh_.vertices[size_t(face[1])],
                                   mesh_.vertices[size_t(face[2])], x);
}

template <int D> typename MeshQuery<D>::Closest MeshQuery<D>::closest(const Vec<D>& x, Real max_distance) const {
    Closest best;
    if (nodes_.empty()) return best;
    Real best_sq = max_distance < std::numeric_limits<Real>::infinity() ? max_distance * max_distance
                                                                         : std::numeric_limits<Real>::infinity();
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[size_t(stack[--top])];
        if (sq_box_distance<D>(x, node.lo, node.hi) > best_sq) continue;
        if (node.child < 0) {
            for (int k = node.first; k < node.first + node.count; ++k) {
                const int f = order_[size_t(k)];
                const Vec<D> q = closest_on_face(f, x);
                const Real s = (q - x).squaredNorm();
                if (s <= best_sq) {
                    best_sq = s;
                    best.point = q;
                    best.face = f;
                }
            }
            continue;
        }
        const Node& l = nodes_[size_t(node.child)];
        const Node& r = nodes_[size_t(node.child + 1)];
        const Real dl = sq_box_distance<D>(x, l.lo, l.hi), dr = sq_box_distance<D>(x, r.lo, r.hi);
        // The nearer child is popped first.
        if (dl < dr) {
            if (dr <= best_sq) stack[top++] = node.child + 1;
            if (dl <= best_sq) stack[top++] = node.child;
        } else {
            if (dl <= best_sq) stack[top++] = node.child;
            if (dr <= best_sq) stack[top++] = node.child + 1;
        }
    }
    if (best.face >= 0) best.distance = std::sqrt(best_sq);
    return best;
}

// The angle (2D) or solid angle (3D) face f subtends at x, signed so that an outward face seen
// from inside counts positive. 3D: Van Oosterom and Strackee (1983).
template <int D> Real MeshQuery<D>::face_winding(Index f, const Vec<D>& x) const {
    const auto& face = mesh_.faces[size_t(f)];
    if constexpr (D == 2) {
        const Vec<2> a = mesh_.vertices[size_t(face[0])] - x, b = mesh_.vertices[size_t(face[1])] - x;
        return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    } else {
        const Vec<3> a = mesh_.vertices[size_t(face[0])] - x, b = mesh_.vertices[size_t(face[1])] - x,
                     c = mesh_.vertices[size_t(face[2])] - x;
        const Real la = a.norm(), lb = b.norm(), lc = c.norm();
        const Real det = a.dot(b.cross(c));
        const Real den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        return 2 * std::atan2(det, den);
    }
}

template <int D> Real MeshQuery<D>::winding_number_exact(const Vec<D>& x) const {
    Real sum = 0;
    for (Index f = 0; f < mesh_.n_faces(); ++f) sum += face_winding(f, x);
    return sum / full_angle<D>();
}

template <int D> Real MeshQuery<D>::winding_number(const Vec<D>& x) const {
    if (nodes_.empty()) return 0;
    Real angle = 0, far = 0;  // the near faces' exact angles, and the far nodes' expansions
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[size_t(stack[--top])];
        const Vec<D> r = node.centre - x;
        const Real d2 = r.squaredNorm();
        if (node.child >= 0 && d2 > beta_ * beta_ * node.radius * node.radius) {
            // Barill et al. (2018) §3.1: the kernel K(y - x) = (y - x) / |y - x|^D expanded about
            // the centre c (R = c - x, y - c = e) to second order in e and integrated over the
            // node's faces: K(R).N + dK_i/dR_j T_ij + 1/2 d2K_i/dR_j dR_k C_ijk, with
            // dK_i/dR_j = (delta_ij - D R_i R_j / |R|^2) / |R|^D and
            // d2K_i/dR_j dR_k = -D (delta_ij R_k + delta_ik R_j + delta_jk R_i) / |R|^(D+2)
            //                   + D (D + 2) R_i R_j R_k / |R|^(D+4).
            const Real dD = D == 2 ? d2 : d2 * std::sqrt(d2);
            const Real first = r.dot(node.normal) + node.moment.trace() - D * r.dot(node.moment * r) / d2;
            // C_ijk's contractions: sum_ik R_k C_iik (twice, C symmetric in j, k), sum_ij R_i C_ijj,
            // and sum_ijk R_i R_j R_k C_ijk.
            Real c_iik = 0, c_ijj = 0, c_rrr = 0;
            for (int i = 0; i < D; ++i) {
                const auto& ci = node.second[size_t(i)];
                c_iik += ci.row(i).dot(r);
                c_ijj += r[i] * ci.trace();
                c_rrr += r[i] * r.dot(ci * r);
            }
            const Real second = 0.5 * (-D * (2 * c_iik + c_ijj) / d2 + D * (D + 2) * c_rrr / (d2 * d2));
            far += (first + second) / dD;
            continue;
        }
        if (node.child < 0) {
            for (int k = node.first; k < node.first + node.count; ++k) angle += face_winding(order_[size_t(k)], x);
            continue;
        }
        stack[top++] = node.child;
        stack[top++] = node.child + 1;
    }
    return (angle + far) / full_angle<D>();
}

template class MeshQuery<2>;
template class MeshQuery<3>;

}  // namespace aq
