// The MAC grid: cell-centred scalars, face-centred velocity components, flat x-fastest indexing.
#pragma once
#include "types.h"

#include <array>
#include <vector>

namespace aq {

// Resolution, cell size and origin (lower-left(-back) corner of the domain). Cell c has centre
// origin + (c + 1/2) h; the face of axis a with index c sits at origin + (c + 1/2 - e_a/2) h,
// so an axis has res[a] + 1 faces.
template <int D> struct GridShape {
    IVec<D> res = IVec<D>::Constant(1);
    Real h = 1;
    Vec<D> origin = Vec<D>::Zero();

    GridShape() = default;
    GridShape(const IVec<D>& res_, Real h_, const Vec<D>& origin_ = Vec<D>::Zero());

    Index n_cells() const { return count(res); }
    Vec<D> size() const { return res.template cast<Real>() * h; }
    IVec<D> face_res(int axis) const { return res + unit<D>(axis); }
    Index n_faces(int axis) const { return count(face_res(axis)); }

    Index index(const IVec<D>& c) const { return flat(res, c); }
    Index face_index(int axis, const IVec<D>& c) const { return flat(face_res(axis), c); }
    IVec<D> coord(Index i) const { return unflat(res, i); }
    IVec<D> face_coord(int axis, Index i) const { return unflat(face_res(axis), i); }

    bool inside(const IVec<D>& c) const { return (c.array() >= 0).all() && (c.array() < res.array()).all(); }
    Vec<D> cell_center(const IVec<D>& c) const { return origin + (c.template cast<Real>().array() + 0.5).matrix() * h; }
    Vec<D> face_center(int axis, const IVec<D>& c) const {
        Vec<D> x = cell_center(c);
        x[axis] -= 0.5 * h;
        return x;
    }
    // Cell measure h^D.
    Real cell_volume() const;

    static Index count(const IVec<D>& r) { Index n = 1; for (int a = 0; a < D; ++a) n *= r[a]; return n; }
    // The flat-index step to the next point along axis a of an x-fastest box of resolution r.
    static Index stride(const IVec<D>& r, int a) { Index s = 1; for (int b = 0; b < a; ++b) s *= r[b]; return s; }
    static Index flat(const IVec<D>& r, const IVec<D>& c) {
        Index i = c[D - 1];
        for (int a = D - 2; a >= 0; --a) i = i * r[a] + c[a];
        return i;
    }
    static IVec<D> unflat(const IVec<D>& r, Index i) {
        IVec<D> c;
        for (int a = 0; a < D; ++a) { c[a] = int(i % r[a]); i /= r[a]; }
        return c;
    }
    // c (a row's first point, c[0] = 0) becomes the next row's, in flat order: what unflat gives
    // for the next row without its 64-bit divisions, which cost more than a short row's work (a
    // row loop over a 128^3 level spent most of its time in them; docs/performance.md).
    static void next_row(const IVec<D>& r, IVec<D>& c) {
        for (int a = 1; a < D; ++a) {
            if (++c[a] < r[a]) return;
            c[a] = 0;
        }
    }
};

// f(row, c) for the rows [lo, hi) of an x-fastest box of resolution r, in order, c the row's first
// point (c[0] = 0), found with one unflat and then next_row.
template <int D, class F> void for_rows(const IVec<D>& r, Index lo, Index hi, F&& f) {
    if (lo >= hi) return;
    IVec<D> c = GridShape<D>::unflat(r, lo * r[0]);
    for (Index row = lo; row < hi; ++row, GridShape<D>::next_row(r, c)) f(row, static_cast<const IVec<D>&>(c));
}

// A scalar per cell.
template <int D, class T = Real> struct CellField {
    GridShape<D> shape;
    std::vector<T> data;

    CellField() = default;
    explicit CellField(const GridShape<D>& s, T value = T{}) : shape(s), data(size_t(s.n_cells()), value) {}
    T& operator()(const IVec<D>& c) { return data[size_t(shape.index(c))]; }
    const T& operator()(const IVec<D>& c) const { return data[size_t(shape.index(c))]; }
    T& operator[](Index i) { return data[size_t(i)]; }
    const T& operator[](Index i) const { return data[size_t(i)]; }
    void fill(T value) { std::fill(data.begin(), data.end(), value); }
};

// The MAC velocity: one array of normal components per axis.
template <int D> struct FaceField {
    GridShape<D> shape;
    std::array<std::vector<Real>, D> u;

    FaceField() = default;
    explicit FaceField(const GridShape<D>& s, Real value = 0) : shape(s) {
        for (int a = 0; a < D; ++a) u[a].assign(size_t(s.n_faces(a)), value);
    }
    Real& operator()(int axis, const IVec<D>& c) { return u[axis][size_t(shape.face_index(axis, c))]; }
    Real operator()(int axis, const IVec<D>& c) const { return u[axis][size_t(shape.face_index(axis, c))]; }
    void fill(Real value) { for (auto& v : u) std::fill(v.begin(), v.end(), value); }
};

// Calls f(coord, flat_index) for every point of a box of resolution r, in parallel over the
// slowest axis (OpenMP). f must only write to its own point.
template <int D, class F> void for_each_point(const IVec<D>& r, F&& f) {
    const Index n_slab = GridShape<D>::count(r) / r[D - 1];
    const int n_outer = r[D - 1];
#pragma omp parallel for schedule(static)
    for (int k = 0; k < n_outer; ++k) {
        IVec<D> c = IVec<D>::Zero();
        c[D - 1] = k;
        for (Index j = 0; j < n_slab; ++j) {
            f(c, Index(k) * n_slab + j);
            for (int a = 0; a < D - 1; ++a) {  // odometer increment over the slab's axes
                if (++c[a] < r[a]) break;
                c[a] = 0;
            }
        }
    }
}

// Fast-sweeping order (Zhao 2005): calls f(coord, flat_index) for every point of a box of
// resolution r, serially, with axis a running down when bit a of dirs is set and up otherwise.
// Sweeps are Gauss-Seidel in place, so the order is the point: never parallelize this.
template <int D, class F> void for_each_point_swept(const IVec<D>& r, int dirs, F&& f) {
    IVec<D> c;
    for (int a = 0; a < D; ++a) c[a] = ((dirs >> a) & 1) ? r[a] - 1 : 0;
    const Index n = GridShape<D>::count(r);
    for (Index k = 0; k < n; ++k) {
        f(c, GridShape<D>::flat(r, c));
        for (int a = 0; a < D; ++a) {  // odometer step in the sweep's directions
            const bool down = (dirs >> a) & 1;
            c[a] += down ? -1 : 1;
            if (c[a] >= 0 && c[a] < r[a]) break;
            c[a] = down ? r[a] - 1 : 0;
        }
    }
}

template <int D, class F> void for_each_cell(const GridShape<D>& s, F&& f) { for_each_point<D>(s.res, f); }

// Calls f(c) for every cell of the box [lo, hi] (inclusive).
template <int D, class F> void for_each_in_box(const IVec<D>& lo, const IVec<D>& hi, F&& f) {
    IVec<D> c = lo;
    while (true) {
        f(c);
        int a = 0;
        for (; a < D; ++a) {
            if (++c[a] <= hi[a]) break;
            c[a] = lo[a];
        }
        if (a == D) return;
    }
}
template <int D, class F> void for_each_face(const GridShape<D>& s, int axis, F&& f) { for_each_point<D>(s.face_res(axis), f); }

// The flat indices of the cells below and above face c of axis a (c - e_a and c) in a grid of
// resolution res, and whether each is inside the grid; the index of one outside is not to be
// read. Plain integers: an IVec copied with one coordinate changed stalls the load that follows
// on store forwarding, which cost the hot face loops more than their work (docs/performance.md).
template <int D>
inline void face_cells(const IVec<D>& res, int a, const IVec<D>& c, Index& lo, Index& hi, bool& has_lo, bool& has_hi) {
    hi = GridShape<D>::flat(res, c);  // one past the grid when c[a] = res[a]
    lo = hi - GridShape<D>::stride(res, a);
    has_lo = c[a] > 0;
    has_hi = c[a] < res[a];
}

// The velocity at cell c's centre: the mean of its two faces' components along each axis.
template <int D> inline Vec<D> cell_velocity(const FaceField<D>& u, const IVec<D>& c) {
    Vec<D> v;
    for (int a = 0; a < D; ++a) {
        IVec<D> up = c;
        up[a] += 1;
        v[a] = 0.5 * (u(a, c) + u(a, up));
    }
    return v;
}

// Largest |u| over the faces; NaN if any face is not finite (std::max would silently drop it).
template <int D> Real max_face_speed(const FaceField<D>& u);

// The plane of cells at `index` across `axis` of a 3D field, as a 2D field whose x and y are the
// other two axes in the order that reads upright with y up: (x, y) across z, (z, y) across x,
// (x, z) across y. Its cells keep h, and its origin is the plane's in those two axes.
CellField<2> axis_slice(const CellField<3>& f, int axis, int index);
// The two axes a slice across `axis` shows, as axis_slice orders them.
inline IVec<2> slice_axes(int axis) { return IVec<2>(axis == 0 ? 2 : 0, axis == 1 ? 2 : 1); }

// The cells within `radius` cells (Chebyshev) of a marked cell of a grid of resolution res, the
// marked ones included (mask: one char a cell, flat index); a negative radius counts as 0.
template <int D> std::vector<char> dilate_box(const IVec<D>& res, const std::vector<char>& mask, int radius);

}  // namespace aq
