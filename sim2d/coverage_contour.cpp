// Coverage -> signed distance in 2D (SPEC.md §4; docs/targets_2d.md): the 0.5 contour of a cell
// coverage field as sub-cell polylines (height functions, Cummins et al. 2005; PLIC, Youngs 1982;
// restored corners, Kobbelt et al. 2001) and the exact Euclidean distance to it (Danielsson 1980).
#include "coverage_contour.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace aq::sim2d {

namespace {

using V2 = Vec<2>;

Real cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Area of {x in [-1/2, 1/2]^2 : n.x < s} for a unit normal with |n_x| = a, |n_y| = b (the area
// does not depend on the signs): the sum of the four clipped corner triangles.
Real cut_area(Real a, Real b, Real s) {
    if (a < b) std::swap(a, b);
    const Real t = s + 0.5 * (a + b);
    if (t <= 0) return 0;
    if (t >= a + b) return 1;
    if (b < 1e-6) return std::clamp(t / a, Real(0), Real(1));
    auto sq = [](Real x) { return x > 0 ? x * x : 0; };
    return (t * t - sq(t - a) - sq(t - b) + sq(t - a - b)) / (2 * a * b);
}

// The s with cut_area(n, s) = c (monotone in s): the PLIC line of a cell (Youngs 1982). Cells
// are few (the contour's length in cells), so plain bisection to round-off is cheap enough.
Real plic_offset(const V2& n, Real c) {
    const Real a = std::abs(n.x()), b = std::abs(n.y());
    Real lo = -0.5 * (a + b), hi = 0.5 * (a + b);
    for (int it = 0; it < 64 && hi - lo > 1e-15; ++it) {
        const Real mid = 0.5 * (lo + hi);
        (cut_area(a, b, mid) < c ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

struct Segment {
    V2 a, b;
};

// Squared distance from p to a segment.
Real segment_distance2(const V2& p, const Segment& s) {
    const V2 d = s.b - s.a;
    const Real l2 = d.squaredNorm();
    const Real t = l2 > 0 ? std::clamp((p - s.a).dot(d) / l2, Real(0), Real(1)) : 0;
    return (s.a + t * d - p).squaredNorm();
}

// The reconstruction of the 0.5 contour of a cell coverage field, as polylines through the dual
// grid (cell centres): marching squares on the inside flags, with the crossing on each dual edge
// placed from the coverage:
//  1. a height function (the VOF technique, e.g. Cummins et al. 2005): along the axis closest to
//     the normal, the coverage summed over a line of cells from a fully inside to a fully outside
//     one is the inside length, so it places the interface exactly for any straight edge whatever
//     its slope; the parallel lines either side give a curvature correction (fourth order). When
//     the picture is coarser than the grid (a pixel spans m x m cells, all with the pixel's
//     coverage) a line's sum is off by up to half a pixel's slope, so the lines are averaged
//     over a tent of half-width m instead, which is exact again for straight edges;
//  2. else (lines that do not end fully inside and outside: corners, thin strokes) the PLIC line
//     of a cut cell (Youngs 1982: the straight line that cuts the cell with area c);
//  3. else (a binary picture) the midpoint, i.e. the pixel boundary.
// The inside flags are c >= 0.5, or the side of a nearby valid height (they agree for exact area
// fractions; with coarse pixels c >= 0.5 is off by up to a quarter pixel). Corners, which marching
// squares cuts off, are then put back (sharpen), and a contour that meets a wall is continued
// straight past it (walls are not interfaces, SPEC §2).
class Contour {
public:
    Contour(const CellField<2>& cov, const std::vector<V2>& normals, const V2& pixel_cells)
        : cov_(cov), g_(cov.shape), normal_(normals) {
        for (int a = 0; a < 2; ++a) {
            tent_[a] = std::max(1, int(std::lround(pixel_cells[a])));
            reach_[a] = std::max(3, int(std::ceil(1.5 * pixel_cells[a])));
        }
        const Index n = g_.n_cells();
        // Inside flags: c >= 0.5, except that a cell within 1.5 cells (pixels, if coarser) of a
        // valid height takes its side from it. For a straight edge through exact area fractions
        // the two agree; where the picture is coarser than the grid (a pixel's cells share its
        // coverage) c >= 0.5 misplaces the contour by up to a quarter pixel, the heights do not.
        flag_.resize(size_t(n));
        for_each_cell<2>(g_, [&](const IVec<2>& c, Index i) {
            flag_[size_t(i)] = cov[i] >= 0.5;
            const int axis = height_axis(normals[size_t(i)]);
            if (axis < 0) return;
            const Height hgt = height(c, axis);
            if (std::abs(hgt.pos) < 1.5 * tent_[axis]) flag_[size_t(i)] = hgt.low_inside ? hgt.pos > 0 : hgt.pos < 0;
        });
        build();
    }

    const std::vector<Segment>& segments() const { return segments_; }
    // The neighbours of segment s along its chain (-1 at an open end).
    int prev_segment(int s) const { return seg_prev_[size_t(s)]; }
    int next_segment(int s) const { return seg_next_[size_t(s)]; }
    // Inside or not, per cell: the sign of the distance.
    bool inside_cell(Index i) const { return flag_[size_t(i)] != 0; }

private:
    const CellField<2>& cov_;
    const GridShape<2>& g_;
    std::vector<V2> normal_;
    std::vector<char> flag_;
    std::vector<Segment> segments_;
    std::vector<int> seg_prev_, seg_next_;
    int tent_[2] = {1, 1};   // per axis: half-width (lines) of the height average across that axis
    int reach_[2] = {3, 3};  // per axis: the least number of cells a height line extends either side

    Index clamped(IVec<2> c) const {
        for (int a = 0; a < 2; ++a) c[a] = std::clamp(c[a], 0, g_.res[a] - 1);
        return g_.index(c);
    }
    Real cov(const IVec<2>& c) const { return cov_[clamped(c)]; }
    bool inside(const IVec<2>& c) const { return flag_[size_t(clamped(c))] != 0; }
    // A cut cell (0 < c < 1, with a normal) inside the grid holds its PLIC line n.(x - x_c) = s h,
    // which bounds the inside (area c).
    bool has_line(const IVec<2>& c) const {
        if (!g_.inside(c)) return false;
        const Real v = cov(c);
        return v > 1e-6 && v < 1 - 1e-6 && normal_[size_t(g_.index(c))].squaredNorm() > 0.5;
    }
    // The cell centre's signed distance to its PLIC line, -s h (negative inside: c > 0.5 <=>
    // s > 0); else (0.5 - c) h, which is +-h/2 for an uncut cell: the pixel boundary midway.
    Real phi0(const IVec<2>& c) const {
        return has_line(c) ? -plic_offset(normal_[size_t(g_.index(c))], cov(c)) * g_.h : (0.5 - cov(c)) * g_.h;
    }
    V2 centre(const IVec<2>& c) const { return g_.cell_center(c); }
    // Dual edges are keyed by their lower cell and axis.
    Index key(const IVec<2>& c, int axis) const { return g_.index(c) * 2 + axis; }

    // Height function (1. above): where the interface crosses the line of cells through c along
    // `axis`, in cells from c's centre (pos), from the coverage of the cells c - r e .. c + r e;
    // NaN unless every line used runs monotonely from fully inside to fully outside. low_inside:
    // the inside is towards -axis.
    struct Height {
        Real pos;
        bool low_inside;
    };
    Height height(const IVec<2>& c, int axis) const {
        constexpr Real full = 0.03;  // "fully" inside / outside, allowing some picture noise
        const int across = 1 - axis;
        // Near a wall the lines beyond it would be the replicated wall line: use line 0 alone
        // there (exact for straight edges through exact area fractions).
        int m = tent_[across];
        const int n_side = m == 1 ? 1 : m - 1;
        const bool alone = c[across] - n_side < 0 || c[across] + n_side > g_.res[across] - 1;
        const int n_lines = alone ? 0 : n_side;  // lines -n..n across
        if (alone) m = 0;
        // At least reach_ cells either side (a 45-degree edge spans two cells, or pixels), more
        // where the transition is longer, until every line ends fully inside / outside.
        for (int reach = reach_[axis]; reach <= 2 * reach_[axis]; ++reach) {
            IVec<2> lo = c, hi = c;
            lo[axis] -= reach;
            hi[axis] += reach;
            const bool low_inside = cov(lo) >= 0.5;
            bool ends_full = true;
            for (int o = -n_lines; o <= n_lines && ends_full; ++o) {
                IVec<2> a = lo, b = hi;
                a[across] += o;
                b[across] += o;
                const Real first = cov(a), last = cov(b);
                ends_full = low_inside ? (first >= 1 - full && last <= full) : (first <= full && last >= 1 - full);
            }
            if (!ends_full) continue;
            // Each line must also pass from inside to outside once: monotone (within the noise),
            // not across a thin stroke or gap on the way (its sum would count that too).
            bool monotone = true;
            for (int o = -n_lines; o <= n_lines && monotone; ++o) {
                IVec<2> q = lo;
                q[across] += o;
                Real prev = cov(q);
                for (int k = 1; k <= 2 * reach && monotone; ++k) {
                    ++q[axis];
                    const Real v = cov(q);
                    monotone = low_inside ? v <= prev + full : v >= prev - full;
                    prev = v;
                }
            }
            if (!monotone) return {std::numeric_limits<Real>::quiet_NaN(), low_inside};
            auto line = [&](int o) {  // interface position from the low face, in cells
                IVec<2> q = lo;
                q[across] += o;
                Real sum = 0;
                for (int k = 0; k <= 2 * reach; ++k, ++q[axis]) sum += cov(q);
                return low_inside ? sum : 2 * reach + 1 - sum;
            };
            Real pos;
            if (m == 0) {
                pos = line(0);
            } else if (m == 1) {
                // A line's sum is the mean of the interface height y(x) over its width; for
                // y = A + B x + C x^2 that is A + C / 12 on line 0, and the second difference of
                // the lines is 2 C: A = H_0 - (H_1 - 2 H_0 + H_-1) / 24.
                const Real h0 = line(0);
                pos = h0 - (line(1) - 2 * h0 + line(-1)) / 24;
            } else {
                pos = 0;
                for (int o = -n_lines; o <= n_lines; ++o) pos += Real(m - std::abs(o)) / (m * m) * line(o);
            }
            return {pos - (reach + 0.5), low_inside};
        }
        return {std::numeric_limits<Real>::quiet_NaN(), false};
    }
    // The axis closest to the normal at c (slopes up to 1), or -1 without a normal.
    int height_axis(const V2& n) const {
        if (!(n.squaredNorm() > 0)) return -1;
        return std::abs(n.x()) >= std::abs(n.y()) ? 0 : 1;
    }

    // The crossing on the dual edge p -> p + e_axis from height functions, as t in [0, 1], or NaN.
    // Heights are taken along the axis closest to the normal (slopes up to 1); along the other
    // one a line's transition is long and its height varies fast across the three lines. When
    // that is the edge's own axis the height is the crossing; else the heights of the lines
    // through p and q (across the edge) give two points of the interface, joined linearly.
    Real height_crossing(const IVec<2>& p, int axis) const {
        const Real nan = std::numeric_limits<Real>::quiet_NaN();
        const IVec<2> q = p + unit<2>(axis);
        const int along = height_axis(normal_[size_t(clamped(p))] + normal_[size_t(clamped(q))]);
        if (along < 0) return nan;
        Real t;
        if (along == axis) {
            t = height(p, axis).pos;
        } else {
            const Real sp = height(p, along).pos, sq = height(q, along).pos;
            if (!(std::abs(sp - sq) > 1e-12)) return nan;
            t = sp / (sp - sq);
        }
        return std::isnan(t) ? nan : std::clamp(t, Real(0), Real(1));
    }

    // Where the contour crosses the dual edge from cell p to p + e_axis (their flags differ).
    V2 crossing(const IVec<2>& p, int axis) const {
        Real t = height_crossing(p, axis);
        if (std::isnan(t)) {
            const IVec<2> q = p + unit<2>(axis);
            const Real fp = phi0(p), fq = phi0(q);
            // Linear between the cells' own values (exact between uncut cells: the pixel
            // boundary), when their signs agree with the flags.
            t = (fp <= 0) != (fq <= 0) ? fp / (fp - fq) : 0.5;
            // A cut cell's line, where it meets the edge; of two, the one more across the edge
            // (a cell at a corner holds a line of the other side).
            Real best = 0.2;
            for (const IVec<2>& cell : {p, q}) {
                if (!has_line(cell)) continue;
                const Real slope = normal_[size_t(clamped(cell))][axis];
                if (std::abs(slope) <= best) continue;
                const Real t_line = cell == p ? -fp / (slope * g_.h) : 1 - fq / (slope * g_.h);
                if (t_line >= 0 && t_line <= 1) { t = t_line; best = std::abs(slope); }
            }
            t = std::clamp(t, Real(0), Real(1));
        }
        V2 x = centre(p);
        x[axis] += t * g_.h;
        return x;
    }

    struct Piece {
        V2 a, b;
        Index ka, kb;
    };

    void build() {
        std::vector<Piece> pieces;
        for (int j = 0; j + 1 < g_.res[1]; ++j) {
            for (int i = 0; i + 1 < g_.res[0]; ++i) {
                const IVec<2> c0(i, j);
                const IVec<2> corner[4] = {c0, c0 + IVec<2>(1, 0), c0 + IVec<2>(1, 1), c0 + IVec<2>(0, 1)};
                bool in[4];
                for (int k = 0; k < 4; ++k) in[k] = inside(corner[k]);
                // Edge k joins corner k and corner k+1 (counter-clockwise): lower cell and axis.
                const IVec<2> edge_lo[4] = {corner[0], corner[1], corner[3], corner[0]};
                const int edge_axis[4] = {0, 1, 0, 1};
                int cut[4], n_cut = 0;
                for (int k = 0; k < 4; ++k)
                    if (in[k] != in[(k + 1) % 4]) cut[n_cut++] = k;
                if (n_cut == 0) continue;
                V2 xs[4];
                for (int k = 0; k < n_cut; ++k) xs[cut[k]] = crossing(edge_lo[cut[k]], edge_axis[cut[k]]);
                auto add = [&](int e1, int e2, int ref_corner) {
                    Piece p{xs[e1], xs[e2], key(edge_lo[e1], edge_axis[e1]), key(edge_lo[e2], edge_axis[e2])};
                    // Inside on the left, so that chains can be followed through the crossings.
                    const V2 r = centre(corner[ref_corner]);
                    if ((cross(p.b - p.a, r - p.a) > 0) != in[ref_corner]) {
                        std::swap(p.a, p.b);
                        std::swap(p.ka, p.kb);
                    }
                    pieces.push_back(p);
                };
                if (n_cut == 2) {
                    // Reference: the corner farthest from the segment (never on it).
                    const V2 a = xs[cut[0]], b = xs[cut[1]];
                    int ref = 0;
                    Real far = -1;
                    for (int k = 0; k < 4; ++k) {
                        const Real dist = std::abs(cross(b - a, centre(corner[k]) - a));
                        if (dist > far) { far = dist; ref = k; }
                    }
                    add(cut[0], cut[1], ref);
                } else {
                    // Saddle: the mean coverage decides whether the block's centre is inside,
                    // i.e. whether the two inside corners are joined through it.
                    Real mean = 0;
                    for (int k = 0; k < 4; ++k) mean += cov(corner[k]);
                    const bool centre_in = mean >= 2;
                    // Cut off the two corners that differ from the centre: corner k lies between
                    // edges k-1 and k.
                    for (int k = 0; k < 4; ++k)
                        if (in[k] != centre_in) add((k + 3) % 4, k, k);
                }
            }
        }
        // Chains: every crossing ends one piece and starts the next (open chains end at the
        // outermost cell centres).
        const int n = int(pieces.size());
        std::unordered_map<Index, int> starting;
        starting.reserve(size_t(n) * 2);
        for (int k = 0; k < n; ++k) starting[pieces[size_t(k)].ka] = k;
        std::vector<int> next(size_t(n), -1), prev(size_t(n), -1);
        for (int k = 0; k < n; ++k) {
            auto it = starting.find(pieces[size_t(k)].kb);
            if (it != starting.end()) { next[size_t(k)] = it->second; prev[size_t(it->second)] = k; }
        }
        std::vector<char> used(size_t(n), 0);
        for (int k0 = 0; k0 < n; ++k0) {
            if (used[size_t(k0)]) continue;
            int start = k0;
            for (int guard = 0; guard < n && prev[size_t(start)] >= 0 && prev[size_t(start)] != k0; ++guard)
                start = prev[size_t(start)];
            const bool closed = prev[size_t(start)] == k0 || (start == k0 && prev[size_t(k0)] >= 0);
            std::vector<V2> pts;
            int k = start;
            do {
                used[size_t(k)] = 1;
                pts.push_back(pieces[size_t(k)].a);
                const int nx = next[size_t(k)];
                if (nx < 0 || nx == start) { if (nx < 0) pts.push_back(pieces[size_t(k)].b); break; }
                k = nx;
            } while (!used[size_t(k)]);
            if (closed) rotate_to_straightest(pts);
            pts = sharpen(pts, closed);
            if (!closed) extend_through_walls(pts);
            const size_t m = pts.size();
            // Segments of a chain are stored in order, with their neighbours along it.
            const int first = int(segments_.size());
            for (size_t s = 0; s + 1 < m; ++s) segments_.push_back({pts[s], pts[s + 1]});
            if (closed && m > 1) segments_.push_back({pts[m - 1], pts[0]});
            const int last = int(segments_.size()) - 1;
            for (int s = first; s <= last; ++s) {
                seg_prev_.push_back(s > first ? s - 1 : (closed ? last : -1));
                seg_next_.push_back(s < last ? s + 1 : (closed ? first : -1));
            }
        }
    }

    // An open chain ends on the outermost cell centres, where the contour meets a wall. Walls are
    // not interfaces (SPEC §2): the contour goes on straight past them, like reinitialize's linear
    // continuation across the domain sides, so that the cells along a wall measure their
    // distance to it and not to its end. Each end gets a straight continuation of k_extend cells
    // along the chain's direction over its last two cells.
    void extend_through_walls(std::vector<V2>& pts) const {
        constexpr Real k_extend = 8;
        if (pts.size() < 2) return;
        auto direction = [&](bool at_end) {
            const int m = int(pts.size());
            const V2& tip = at_end ? pts[size_t(m - 1)] : pts[0];
            V2 from = tip;
            for (int k = 1; k < m; ++k) {
                from = at_end ? pts[size_t(m - 1 - k)] : pts[size_t(k)];
                if ((tip - from).norm() >= 2 * g_.h) break;
            }
            return unit_dir(tip - from);
        };
        const V2 d0 = direction(false), d1 = direction(true);
        if (d0.squaredNorm() > 0) pts.insert(pts.begin(), pts.front() + k_extend * g_.h * d0);
        if (d1.squaredNorm() > 0) pts.push_back(pts.back() + k_extend * g_.h * d1);
    }

    static V2 unit_dir(const V2& d) {
        const Real l = d.norm();
        return l > 0 ? V2(d / l) : V2::Zero();
    }

    // A closed chain starts where it is straightest, so that no corner spans its ends.
    static void rotate_to_straightest(std::vector<V2>& pts) {
        const size_t m = pts.size();
        if (m < 3) return;
        size_t best = 0;
        Real straightest = -2;
        for (size_t i = 0; i < m; ++i) {
            const V2 din = unit_dir(pts[i] - pts[(i + m - 1) % m]), dout = unit_dir(pts[(i + 1) % m] - pts[i]);
            if (din.dot(dout) > straightest) { straightest = din.dot(dout); best = i; }
        }
        std::rotate(pts.begin(), pts.begin() + std::ptrdiff_t(best), pts.end());
    }

    // Marching squares cuts every corner: a 90-degree corner of a square loses 0.35 h along its
    // diagonal, and the distance field outside it becomes a chamfer. Where a chain runs straight
    // (two segments within 2 degrees) into a corner span of one to three segments and straight
    // out of it, turning by more than 60 degrees, the span is replaced by the intersection of the
    // two straight runs (Kobbelt et al. 2001's feature points of extended marching cubes, with the
    // tangents from the chain itself). Smooth curves turn gradually and are left alone; so is a
    // corner whose restoration would move the contour across a cell centre (the inside flags
    // stay the truth).
    std::vector<V2> sharpen(const std::vector<V2>& pts, bool closed) const {
        const int m = int(pts.size());
        if (m < 5) return pts;
        constexpr Real degree = 3.14159265358979323846 / 180;
        const Real straight = std::cos(2 * degree), sharp = std::cos(60 * degree);
        auto at = [&](int i) -> const V2& { return pts[size_t(closed ? ((i % m) + m) % m : i)]; };
        auto valid = [&](int i) { return closed || (i >= 0 && i < m); };
        std::vector<V2> out;
        out.reserve(pts.size() + 8);
        int i = 0;
        while (i < m) {
            out.push_back(at(i));
            int advance = 1;
            if (valid(i - 2) && valid(i - 1)) {
                const V2 din = unit_dir(at(i) - at(i - 1));
                if (unit_dir(at(i - 1) - at(i - 2)).dot(din) >= straight) {
                    for (int k = 1; k <= 3 && i + k < m; ++k) {
                        if (!valid(i + k + 2)) break;
                        const V2 dout = unit_dir(at(i + k + 1) - at(i + k));
                        if (unit_dir(at(i + k + 2) - at(i + k + 1)).dot(dout) < straight) continue;
                        if (din.dot(dout) > sharp) continue;
                        V2 x;
                        if (!corner_point(at(i), din, at(i + k), dout, k, x)) continue;
                        std::vector<V2> poly;
                        for (int s = i; s <= i + k; ++s) poly.push_back(at(s));
                        poly.push_back(x);
                        if (!free_of_centres(poly)) continue;
                        out.push_back(x);
                        advance = k;
                        break;
                    }
                }
            }
            i += advance;
        }
        return out;
    }

    // The intersection x = a + u din = b + w dout of the runs into a and out of b, ahead of a and
    // behind b, and near both.
    bool corner_point(const V2& a, const V2& din, const V2& b, const V2& dout, int span, V2& x) const {
        const Real den = cross(din, dout);
        if (std::abs(den) < 1e-9) return false;
        const Real u = cross(b - a, dout) / den, w = cross(b - a, din) / den;
        const Real near = (span + 1) * g_.h, tiny = 1e-6 * g_.h;
        if (!(u > tiny && -w > tiny && u < near && -w < near)) return false;
        x = a + u * din;
        return true;
    }

    // No cell centre inside (or on) the polygon swept between the old span and the new corner.
    bool free_of_centres(const std::vector<V2>& poly) const {
        V2 lo = poly[0], hi = poly[0];
        for (const V2& p : poly) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
        const Real tol = 1e-9 * g_.h;
        const int i0 = int(std::floor((lo.x() - g_.origin.x()) / g_.h - 0.5)), i1 = int(std::ceil((hi.x() - g_.origin.x()) / g_.h - 0.5));
        const int j0 = int(std::floor((lo.y() - g_.origin.y()) / g_.h - 0.5)), j1 = int(std::ceil((hi.y() - g_.origin.y()) / g_.h - 0.5));
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                const V2 c = centre(IVec<2>(i, j));
                bool in = false;
                for (size_t e = 0; e < poly.size(); ++e) {
                    const V2& p = poly[e];
                    const V2& q = poly[(e + 1) % poly.size()];
                    if (segment_distance2(c, {p, q}) <= tol * tol) return false;
                    if ((p.y() > c.y()) != (q.y() > c.y()) && c.x() < p.x() + (c.y() - p.y()) * (q.x() - p.x()) / (q.y() - p.y()))
                        in = !in;
                }
                if (in) return false;
            }
        return true;
    }
};

// Youngs' (1982) normals: minus the Sobel gradient of the coverage, normalised; zero where the
// coverage is flat (a feature thinner than the stencil: no usable direction). Over a picture
// coarser than the grid the stencil steps by a pixel (`stride` cells per axis), else the inside
// of a pixel's block of cells, all of one coverage, would have no gradient.
std::vector<V2> youngs_normals(const CellField<2>& cov, const IVec<2>& stride = IVec<2>::Ones()) {
    const GridShape<2>& g = cov.shape;
    std::vector<V2> n(size_t(g.n_cells()), V2::Zero());
    auto at = [&](int i, int j) {
        return cov(IVec<2>(std::clamp(i, 0, g.res[0] - 1), std::clamp(j, 0, g.res[1] - 1)));
    };
    const int sx = stride[0], sy = stride[1];
    for_each_cell<2>(g, [&](const IVec<2>& c, Index k) {
        const int i = c[0], j = c[1];
        const Real gx = ((at(i + sx, j - sy) + 2 * at(i + sx, j) + at(i + sx, j + sy)) -
                         (at(i - sx, j - sy) + 2 * at(i - sx, j) + at(i - sx, j + sy))) / sx;
        const Real gy = ((at(i - sx, j + sy) + 2 * at(i, j + sy) + at(i + sx, j + sy)) -
                         (at(i - sx, j - sy) + 2 * at(i, j - sy) + at(i + sx, j - sy))) / sy;
        const V2 grad(gx, gy);
        const Real len = grad.norm();
        if (len > 1e-3) n[size_t(k)] = -grad / len;
    });
    return n;
}

// Unsigned Euclidean distance from every cell centre to a set of segments: each segment is
// measured exactly at the cells around its block, then the closest segments are handed on to
// neighbours by raster sweeps in the four diagonal orders (Danielsson 1980's vector propagation,
// with segments for points). A cell then holds the exact distance to the closest segment any
// neighbour knows, Euclidean everywhere (no chamfer or Godunov-upwind metric error).
std::vector<Real> distance_to_segments(const GridShape<2>& g, const Contour& contour) {
    const std::vector<Segment>& segs = contour.segments();
    const Index n = g.n_cells();
    std::vector<Real> d2(size_t(n), std::numeric_limits<Real>::infinity());
    std::vector<int> best(size_t(n), -1);
    // A candidate segment, then along its chain while that gets closer: a neighbour's closest
    // segment is near this cell's closest one on the same curve, and the walk reaches it (plain
    // vector propagation leaves ~0.03 px errors inside a disk of r = 40 px).
    auto test = [&](Index cell, const IVec<2>& c, int s) {
        const V2 x = g.cell_center(c);
        Real e = segment_distance2(x, segs[size_t(s)]);
        for (const bool forward : {true, false}) {
            int k = s;
            for (int steps = 0; steps < 64; ++steps) {
                const int nk = forward ? contour.next_segment(k) : contour.prev_segment(k);
                if (nk < 0 || nk == s) break;
                const Real en = segment_distance2(x, segs[size_t(nk)]);
                if (!(en < e)) break;
                e = en;
                k = nk;
            }
            if (k != s) { s = k; break; }
        }
        if (e < d2[size_t(cell)]) { d2[size_t(cell)] = e; best[size_t(cell)] = s; }
    };
    constexpr int reach = 2;  // cells around a segment's bounding box measured directly
    for (int s = 0; s < int(segs.size()); ++s) {
        const V2 lo = segs[size_t(s)].a.cwiseMin(segs[size_t(s)].b), hi = segs[size_t(s)].a.cwiseMax(segs[size_t(s)].b);
        const int i0 = int(std::floor((lo.x() - g.origin.x()) / g.h)) - reach, i1 = int(std::floor((hi.x() - g.origin.x()) / g.h)) + reach;
        const int j0 = int(std::floor((lo.y() - g.origin.y()) / g.h)) - reach, j1 = int(std::floor((hi.y() - g.origin.y()) / g.h)) + reach;
        for (int j = std::max(j0, 0); j <= std::min(j1, g.res[1] - 1); ++j)
            for (int i = std::max(i0, 0); i <= std::min(i1, g.res[0] - 1); ++i) {
                const IVec<2> c(i, j);
                test(g.index(c), c, s);
            }
    }
    // One round of the four sweeps: with the walk along the chains a second one changes nothing
    // measurable (docs/targets_2d.md).
    for (int dirs = 0; dirs < 4; ++dirs) {
        const int sx = (dirs & 1) ? -1 : 1, sy = (dirs & 2) ? -1 : 1;
        const IVec<2> nbs[4] = {IVec<2>(-sx, 0), IVec<2>(-sx, -sy), IVec<2>(0, -sy), IVec<2>(sx, -sy)};
        for (int jj = 0; jj < g.res[1]; ++jj) {
            const int j = sy > 0 ? jj : g.res[1] - 1 - jj;
            for (int ii = 0; ii < g.res[0]; ++ii) {
                const IVec<2> c(sx > 0 ? ii : g.res[0] - 1 - ii, j);
                const Index cell = g.index(c);
                for (const IVec<2>& o : nbs) {
                    const IVec<2> nb = c + o;
                    if (!g.inside(nb)) continue;
                    const int s = best[size_t(g.index(nb))];
                    if (s >= 0 && s != best[size_t(cell)]) test(cell, c, s);
                }
            }
        }
    }
    for (Real& v : d2) v = std::sqrt(v);
    return d2;
}

}  // namespace

CellField<2> sdf_from_coverage(const CellField<2>& coverage, const Vec<2>& pixel_cells) {
    const GridShape<2>& g = coverage.shape;
    CellField<2> phi(g);
    bool any_in = false, any_out = false;
    for (Real c : coverage.data) { any_in = any_in || c >= 0.5; any_out = any_out || c < 0.5; }
    if (!any_in || !any_out) {
        phi.fill((any_in ? -1 : 1) * g.size().norm());
        return phi;
    }
    // The normals only choose each height's axis and orient the PLIC fallback lines: Youngs'
    // are good enough (a second pass with the distance field's gradient changes nothing
    // measurable, docs/targets_2d.md).
    // The heights cost the cube of the cells a pixel spans: capped at 4 (docs/targets_2d.md).
    const Vec<2> hint = pixel_cells.cwiseMin(Vec<2>::Constant(4));
    const IVec<2> stride(std::max(1, int(std::lround(hint.x()))), std::max(1, int(std::lround(hint.y()))));
    const Contour contour(coverage, youngs_normals(coverage, stride), hint);
    if (contour.segments().empty()) {  // the heights moved every cell to one side
        for (Index i = 0; i < g.n_cells(); ++i) phi[i] = (contour.inside_cell(i) ? -1 : 1) * g.size().norm();
        return phi;
    }
    const std::vector<Real> d = distance_to_segments(g, contour);
    for (Index i = 0; i < g.n_cells(); ++i) phi[i] = contour.inside_cell(i) ? -d[size_t(i)] : d[size_t(i)];
    return phi;
}

}  // namespace aq::sim2d
