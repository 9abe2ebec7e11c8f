// The step's kernels that issue #6 made parallel or reordered: the fast sweeps of the
// redistancing (rows skewed, planes pipelined over the threads), the velocity extrapolation (only
// the faces to fill visited), the particles' escape tests, radii and reseeding. Each gives the
// same bits on 1, 2 and 3 threads (3 on this 2-core machine also checks the pipeline when a thread
// is descheduled), and the extrapolation is checked against the answer for a plane. The
// particle correction (a list of the touched cells) and the sums over the rows' spans of the CG
// vectors are checked bit for bit against the forms they replaced.
#include "extrapolate.h"
#include "interpolate.h"
#include "liquid_solver.h"
#include "level_set.h"
#include "ordered_sum.h"
#include "overlap.h"
#include "particle_level_set.h"
#include "sample_simd.h"
#include "shapes.h"
#include "test_helpers.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace aq;

namespace {

// The zero level of a dam break's column with a drop above it: their signed distance, or (bent)
// that scaled and bent so that phi is far from a distance and the sweeps have work everywhere.
template <int D> CellField<D> column_and_drop(const GridShape<D>& g, bool bent = true) {
    Shape<D> column, drop;
    column.kind = Shape<D>::Kind::Box;
    column.a = Vec<D>::Zero();
    column.b = Vec<D>::Ones();
    column.b[0] = 0.3;
    column.b[1] = 0.45;
    drop.kind = Shape<D>::Kind::Sphere;
    drop.a = test::off_center<D>(0.62, 0.7, 0.55);
    drop.radius = 0.14;
    CellField<D> phi = shapes_sdf_field<D>(g, {column, drop});
    if (bent)
        for (Real& v : phi.data) v *= 1.3 + 0.2 * std::sin(40 * v);
    return phi;
}

// f() run on 1, 2 and 3 threads (where there is OpenMP), in that order.
template <class F> auto on_threads(F f) {
    std::vector<decltype(f())> out;
#ifdef _OPENMP
    const int before = omp_get_max_threads();
    for (int t : {1, 2, 3}) {
        omp_set_num_threads(t);
        out.push_back(f());
    }
    omp_set_num_threads(before);
#else
    out.push_back(f());
#endif
    return out;
}

template <class T> void check_all_equal(const std::vector<T>& runs) {
    for (size_t k = 1; k < runs.size(); ++k) CHECK(runs[k] == runs[0]);
}

// The upwind extrapolation written the plain way, as it was before issue #6: phi at every face,
// and each of the 2 x 2^D sweeps over every face of the grid. The oracle for the sweeps' order.
template <int D> void extrapolate_plain(FaceField<D>& u, const CellField<D>& phi, std::array<std::vector<char>, D>& valid, int n_layers) {
    const GridShape<D>& g = u.shape;
    for (int a = 0; a < D; ++a) {
        const IVec<D> fr = g.face_res(a);
        std::vector<Real> pf(size_t(g.n_faces(a)));
        for_each_point_swept<D>(fr, 0, [&](const IVec<D>& c, Index i) {
            IVec<D> lo = c, hi = c;
            lo[a] = std::max(c[a] - 1, 0);
            hi[a] = std::min(c[a], g.res[a] - 1);
            pf[size_t(i)] = 0.5 * (phi(lo) + phi(hi));
        });
        const std::vector<char> given = valid[a];
        for (int round = 0; round < 2; ++round)
            for (int dirs = 0; dirs < DimTraits<D>::n_corners; ++dirs)
                for_each_point_swept<D>(fr, dirs, [&](const IVec<D>& c, Index i) {
                    if (given[size_t(i)] || !(pf[size_t(i)] < n_layers * g.h)) return;
                    Real sum_w = 0, sum_wu = 0;
                    for (int b = 0; b < D; ++b) {
                        Real best = std::numeric_limits<Real>::max();
                        Index j_best = -1;
                        for (int s = -1; s <= 1; s += 2) {
                            IVec<D> nb = c;
                            nb[b] += s;
                            if (nb[b] < 0 || nb[b] >= fr[b]) continue;
                            const Index j = GridShape<D>::flat(fr, nb);
                            if (valid[a][size_t(j)] && pf[size_t(j)] < best) { best = pf[size_t(j)]; j_best = j; }
                        }
                        if (j_best < 0 || !(best < pf[size_t(i)])) continue;
                        sum_w += pf[size_t(i)] - best;
                        sum_wu += (pf[size_t(i)] - best) * u.u[a][size_t(j_best)];
                    }
                    if (sum_w > 0) { u.u[a][size_t(i)] = sum_wu / sum_w; valid[a][size_t(i)] = 1; }
                });
    }
}

}  // namespace

// Grids of the tests that check against a plain version: a fine one, and thin ones with one or
// two cells along an axis (where the index arithmetic's side cases meet).
template <int D> std::vector<GridShape<D>> oracle_grids() {
    std::vector<IVec<D>> res;
    if constexpr (D == 2) res = {IVec<D>(96, 96), IVec<D>(7, 2), IVec<D>(1, 6), IVec<D>(2, 9)};
    else res = {IVec<D>(40, 40, 40), IVec<D>(5, 1, 4), IVec<D>(2, 3, 2), IVec<D>(6, 7, 1)};
    std::vector<GridShape<D>> out;
    for (const IVec<D>& r : res) out.emplace_back(r, 1.0 / r.maxCoeff());
    return out;
}

TEST_CASE_TEMPLATE("velocity extrapolation visits the faces to fill in the order of a sweep over every face", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    for (const GridShape<D>& g : oracle_grids<D>()) {
        CellField<D> phi = column_and_drop(g);
        reinitialize(phi, 2, false);
        const FaceField<D> u0 = test::swirl<D>(g);
        FaceField<D> u = u0, u_plain = u0;
        auto valid = liquid_faces(phi), valid_plain = valid;
        extrapolate_faces<D>(u, phi, valid, 6);
        extrapolate_plain<D>(u_plain, phi, valid_plain, 6);
        int n_filled = 0;
        for (int a = 0; a < D; ++a)
            for (size_t i = 0; i < valid[a].size(); ++i) n_filled += valid[a][i] && u.u[a][i] != u0.u[a][i];
        MESSAGE("D=" << D << " res " << g.res.transpose() << ": " << n_filled << " faces filled");
        if (g.res.minCoeff() > 8) CHECK(n_filled > 0);
        CHECK(valid == valid_plain);
        CHECK(u.u == u_plain.u);  // bit for bit: every face sees its neighbours as the plain order has them
    }
}

TEST_CASE_TEMPLATE("sample_velocity is sample_face along each axis, up to round-off, on fine and thin grids", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    for (const GridShape<D>& g : oracle_grids<D>()) {
        const FaceField<D> u = test::swirl<D>(g);
        Real worst = 0, scale = 0;
        for (int a = 0; a < D; ++a)
            for (Real v : u.u[a]) scale = std::max(scale, std::abs(v));
        // Points inside and up to a cell outside the domain (the samplers clamp), off any lattice.
        for (int k = 0; k < 2000; ++k) {
            Vec<D> x;
            for (int a = 0; a < D; ++a) x[a] = g.origin[a] + (std::fmod(0.6180339887 * (k + 1) * (a + 1.37), 1.0) * (g.res[a] + 2) - 1) * g.h;
            const Vec<D> v = sample_velocity(u, x);
            for (int a = 0; a < D; ++a) worst = std::max(worst, std::abs(v[a] - sample_face(u, a, x)));
        }
        MESSAGE("D=" << D << " res " << g.res.transpose() << ": largest difference " << worst << " (|u| up to " << scale << ")");
        CHECK(worst <= 1e-14 * scale);  // 1/h multiplied instead of h divided moves the last bits
    }
}

// The batched samplers take eight points at a time with AVX-512 and four with AVX2 where the
// processor has them; they must give the scalar samplers' bits, for points inside, outside, on
// the sides and non-finite.
TEST_CASE_TEMPLATE("sample_velocities, sample_cells, sample_cells_cubic and sample_faces give the scalar samplers' bits, non-finite points too", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const Real inf = std::numeric_limits<Real>::infinity(), nan = std::numeric_limits<Real>::quiet_NaN();
    for (const GridShape<D>& g : oracle_grids<D>()) {
        const FaceField<D> u = test::swirl<D>(g);
        std::vector<Vec<D>> x;
        for (int k = 0; k < 1001; ++k) {  // not a multiple of 4: the last point takes the scalar path
            Vec<D> p;
            for (int a = 0; a < D; ++a) p[a] = g.origin[a] + (std::fmod(0.6180339887 * (k + 1) * (a + 1.37), 1.0) * (g.res[a] + 4) - 2) * g.h;
            if (k % 7 == 3) p[k % D] = g.origin[k % D] + (k % 2 ? g.size()[k % D] : 0);  // exactly on a side
            if (k % 11 == 5) p[k % D] = -0.0;
            if (k % 13 == 6) p[k % D] = k % 3 == 0 ? nan : (k % 3 == 1 ? inf : -inf);
            x.push_back(p);
        }
        auto same = [](Real p, Real q) { return (p == q && std::signbit(p) == std::signbit(q)) || (std::isnan(p) && std::isnan(q)); };
        std::vector<Vec<D>> v(x.size());
        sample_velocities(u, x.data(), v.data(), Index(x.size()));
        int differ = 0;
        for (size_t k = 0; k < x.size(); ++k) {
            const Vec<D> w = sample_velocity(u, x[k]);
            for (int a = 0; a < D; ++a) differ += !same(v[k][a], w[a]);
        }
        CHECK(differ == 0);
        // Each SIMD width on its own (the batch takes the widest the processor has): the points it
        // samples must have the scalar bits too. Where the processor lacks a width it samples none.
        for (const int lanes : {4, 8}) {
            std::vector<Vec<D>> vw(x.size());
            const Index done = velocities_simd(u, x.data(), vw.data(), Index(x.size()), lanes);
            CHECK(done % 4 == 0);
            int differ_width = 0;
            for (Index k = 0; k < done; ++k) {
                const Vec<D> w = sample_velocity(u, x[size_t(k)]);
                for (int a = 0; a < D; ++a) differ_width += !same(vw[size_t(k)][a], w[a]);
            }
            MESSAGE("D=" << D << ": " << done << " points sampled " << lanes << " at a time");
            CHECK(differ_width == 0);
        }
        for (Index n = 1; n < 16; ++n) {  // every tail length after the groups of eight and four
            sample_velocities(u, x.data() + 100, v.data(), n);
            int differ_tail = 0;
            for (Index k = 0; k < n; ++k) {
                const Vec<D> w = sample_velocity(u, x[size_t(100 + k)]);
                for (int a = 0; a < D; ++a) differ_tail += !same(v[size_t(k)][a], w[a]);
            }
            CHECK(differ_tail == 0);
        }
        const CellField<D> phi = column_and_drop(g);
        std::vector<Real> s(x.size());
        sample_cells(phi, x.data(), s.data(), Index(x.size()));
        int differ_cells = 0;
        for (size_t k = 0; k < x.size(); ++k) differ_cells += !same(s[k], sample(phi, x[k]));
        CHECK(differ_cells == 0);
        sample_cells_cubic(phi, x.data(), s.data(), Index(x.size()));
        int differ_cubic = 0;
        for (size_t k = 0; k < x.size(); ++k) differ_cubic += !same(s[k], sample_cubic(phi, x[k]));
        CHECK(differ_cubic == 0);
        for (const int lanes : {4, 8}) {
            std::vector<Vec<D>> gx(x.size());
            for (size_t k = 0; k < x.size(); ++k) gx[k] = cell_coords(g, x[k]);
            const Index done = linear_simd<D>(phi.data.data(), Index(phi.data.size()), g.res, gx.data(), s.data(), Index(x.size()), lanes);
            int differ_width = 0;
            for (Index k = 0; k < done; ++k) differ_width += !same(s[size_t(k)], sample(phi, x[size_t(k)]));
            CHECK(differ_width == 0);
            const Index done_cubic = cubic_simd<D>(phi.data.data(), Index(phi.data.size()), g.res, gx.data(), s.data(), Index(x.size()), lanes);
            int differ_width_cubic = 0;
            for (Index k = 0; k < done_cubic; ++k) differ_width_cubic += !same(s[size_t(k)], sample_cubic(phi, x[size_t(k)]));
            CHECK(differ_width_cubic == 0);
        }
        for (int a = 0; a < D; ++a) {
            sample_faces(u, a, x.data(), s.data(), Index(x.size()));
            int differ_faces = 0;
            for (size_t k = 0; k < x.size(); ++k) differ_faces += !same(s[k], sample_face(u, a, x[k]));
            CHECK(differ_faces == 0);
        }
    }
}

// The supersampled volumes written the plain way: every sample of every cell near the interface.
template <int D> Overlap overlap_plain(const CellField<D>& phi, const CellField<D>& target) {
    const GridShape<D>& g = phi.shape;
    const Real near = g.h * std::sqrt(Real(D));
    constexpr int n_sub = 4, n_samples = D == 2 ? 16 : 64;
    const Real cell = g.cell_volume();
    Overlap o;
    for (Index i = 0; i < g.n_cells(); ++i) {
        if (std::abs(phi[i]) >= near && std::abs(target[i]) >= near) {
            const bool ia = phi[i] < 0, ib = target[i] < 0;
            o.a += ia * cell; o.b += ib * cell; o.both += (ia && ib) * cell;
            continue;
        }
        const Vec<D> lo = g.cell_center(g.coord(i)).array() - 0.5 * g.h;
        int na = 0, nb = 0, nab = 0;
        for (int k = 0; k < n_samples; ++k) {
            Vec<D> x = lo;
            int rest = k;
            for (int a = 0; a < D; ++a) { x[a] += (rest % n_sub + 0.5) * g.h / n_sub; rest /= n_sub; }
            const bool ia = sample(phi, x) < 0, ib = sample(target, x) < 0;
            na += ia; nb += ib; nab += ia && ib;
        }
        o.a += cell * na / n_samples; o.b += cell * nb / n_samples; o.both += cell * nab / n_samples;
    }
    return o;
}

TEST_CASE_TEMPLATE("the volume and IoU count the samples a plain supersampling counts, non-finite values too", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    for (const GridShape<D>& g : oracle_grids<D>()) {
        CellField<D> phi = column_and_drop(g, false), target = column_and_drop(g);
        for (Real& v : target.data) v -= 0.7 * g.h;  // a shifted target, cut differently
        // Values the sign shortcut must not take at face value: -inf and NaN (0 * inf at a
        // clamped side), subnormals (a weight times one can round to -0).
        const Real odd[] = {-std::numeric_limits<Real>::infinity(), std::numeric_limits<Real>::infinity(),
                            std::numeric_limits<Real>::quiet_NaN(), -1e-310, 1e-310, -0.0};
        for (Index i = 0; i < g.n_cells(); i += 7) phi[i] = i % 2 ? odd[size_t(i / 7) % 6] : phi[i];
        const Overlap got = overlap<D>(phi, &target), want = overlap_plain<D>(phi, target);
        // Summed in another order (the threads' shares), so equal to round-off, not bit for bit.
        const Real tol = 1e-12 * g.size().prod();
        MESSAGE("D=" << D << " res " << g.res.transpose() << ": volume " << got.a << " / " << want.a << ", IoU " << got.iou() << " / " << want.iou());
        CHECK(std::abs(got.a - want.a) <= tol);
        CHECK(std::abs(got.b - want.b) <= tol);
        CHECK(std::abs(got.both - want.both) <= tol);
    }    // The case that needs the finiteness test: -inf everywhere but for one cell just inside the
    // surface at a corner. Its neighbourhood is all negative, but the samples next to the
    // clamped sides weigh -inf by 0, which is NaN, and count as outside.
    const GridShape<D> g = test::unit_grid<D>(8);
    CellField<D> phi(g, -std::numeric_limits<Real>::infinity()), none(g, 1);
    phi[0] = -0.5 * g.h;
    const Real got = overlap<D>(phi, &none).a, want = overlap_plain<D>(phi, none).a;
    MESSAGE("D=" << D << " all -inf but a corner: volume " << got << " / " << want);
    CHECK(got == want);
}

TEST_CASE_TEMPLATE("redistancing gives the same bits on 1, 2 and 3 threads", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const GridShape<D> g = test::unit_grid<D>(D == 2 ? 96 : 40);
    const CellField<D> phi0 = column_and_drop(g);
    for (const bool high_order : {false, true}) {
        const auto runs = on_threads([&] {
            CellField<D> phi = phi0;
            reinitialize(phi, 2, high_order);
            return phi.data;
        });
        check_all_equal(runs);
        // It did redistance (the bent values moved towards the distance: the accuracy is
        // test_level_set.cpp's), and no cell changed side.
        const CellField<D> exact = column_and_drop(g, false);
        Real moved = 0, err_before = 0, err_after = 0;  // mean |phi - distance| over the band
        int flipped = 0, n_band = 0;
        for (size_t i = 0; i < runs[0].size(); ++i) {
            flipped += (runs[0][i] < 0) != (phi0.data[i] < 0);
            moved = std::max(moved, std::abs(runs[0][i] - phi0.data[i]));
            if (std::abs(exact.data[i]) < 6 * g.h) {
                err_before += std::abs(phi0.data[i] - exact.data[i]);
                err_after += std::abs(runs[0][i] - exact.data[i]);
                ++n_band;
            }
        }
        err_before /= n_band;
        err_after /= n_band;
        MESSAGE("D=" << D << " high_order=" << high_order << ": largest change " << moved / g.h << " h; mean distance error in the band "
                     << err_before / g.h << " h before, " << err_after / g.h << " h after; " << flipped << " cells flipped");
        CHECK(flipped == 0);
        CHECK(err_after < 0.15 * g.h);  // 0.04 / 0.02 h in 2D, 0.10 / 0.07 h in 3D (the box's edges)
    }
}

TEST_CASE_TEMPLATE("velocity extrapolation: a plane's values carried straight up, the same bits on 1, 2 and 3 threads", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const int n = D == 2 ? 64 : 32;
    const GridShape<D> g = test::unit_grid<D>(n);
    // Liquid below y = 0.4: the upwind direction is straight down, so every face of the band
    // takes the value of the highest liquid face of its column (Adalsteinsson & Sethian 1999).
    CellField<D> phi(g);
    for_each_cell(g, [&](const IVec<D>& c, Index i) { phi[i] = g.cell_center(c)[1] - 0.4; });
    const FaceField<D> u0 = test::swirl<D>(g);
    const int layers = 6;
    const auto runs = on_threads([&] {
        FaceField<D> u = u0;
        auto valid = liquid_faces(phi);
        extrapolate_faces<D>(u, phi, valid, layers);
        return std::make_pair(u.u, valid);
    });
    check_all_equal(runs);
    const auto& [u, valid] = runs[0];
    const auto given = liquid_faces(phi);
    Real worst = 0;
    int filled = 0, beyond = 0;
    for (int a = 0; a < D; ++a) {
        const IVec<D> fr = g.face_res(a);
        for_each_point_swept<D>(fr, 0, [&](const IVec<D>& c, Index i) {  // serial: it counts
            if (given[a][size_t(i)]) return;
            // phi at the face (the mean of its cells), as the extrapolation measures the band.
            const Real y = g.face_center(a, c)[1];
            const Real pf = a == 1 ? std::clamp(y, 0.5 * g.h, 1 - 0.5 * g.h) - 0.4 : y - 0.4;
            if (pf >= layers * g.h - 1e-12) return;  // beyond the band: left alone
            IVec<D> top = c;  // the highest liquid face below, in the same column
            while (top[1] > 0 && !given[a][size_t(GridShape<D>::flat(fr, top))]) --top[1];
            const Real want = u0.u[a][size_t(GridShape<D>::flat(fr, top))];
            if (!valid[a][size_t(i)]) {
                ++beyond;
                return;
            }
            ++filled;
            worst = std::max(worst, std::abs(u[a][size_t(i)] - want));
        });
    }
    MESSAGE("D=" << D << ": " << filled << " faces filled, worst difference " << worst << ", " << beyond << " in the band left unfilled");
    CHECK(filled > 0);
    CHECK(beyond == 0);
    CHECK(worst <= 1e-14);
}

// The particle tests' grid, level set (a column and a drop, redistanced) and swirling velocity.
template <int D> struct ParticleScene {
    GridShape<D> g = test::unit_grid<D>(D == 2 ? 64 : 24);
    CellField<D> phi = redistanced(column_and_drop(g));
    FaceField<D> u = test::swirl<D>(g);
    static CellField<D> redistanced(CellField<D> f) {
        reinitialize(f, 2, false);
        return f;
    }
};

TEST_CASE_TEMPLATE("particles: advection, escapes, radii and reseeding give the same bits on 1, 2 and 3 threads", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const ParticleScene<D> scene;
    const CellField<D>& phi0 = scene.phi;
    const FaceField<D>& u = scene.u;
    struct State {
        std::vector<Vec<D>> x;
        std::vector<Real> r, phi;
        Index escaped;
        bool operator==(const State& o) const { return x == o.x && r == o.r && phi == o.phi && escaped == o.escaped; }
    };
    const auto runs = on_threads([&] {
        ParticleLevelSet<D> pls{ParticleLevelSetParams{}};
        pls.seed(phi0);
        CellField<D> phi = phi0;
        Index escaped = 0;
        for (int step = 0; step < 4; ++step) {
            pls.advect(u, 0.02);  // up to about a cell a step
            escaped += pls.correct(phi, true);
        }
        pls.adjust_radii(phi);
        pls.reseed(phi);
        return State{pls.positions(), pls.radii(), phi.data, escaped};
    });
    check_all_equal(runs);
    MESSAGE("D=" << D << ": " << runs[0].x.size() << " particles, " << runs[0].escaped << " escapes used");
    CHECK(runs[0].escaped > 0);  // the correction did run
}

TEST_CASE_TEMPLATE("particles: advect_and_correct gives the bits of advect then correct, the air's particles used or not", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const ParticleScene<D> scene;
    const CellField<D>& phi0 = scene.phi;
    const FaceField<D>& u = scene.u;
    for (const bool use_air : {true, false}) {
        ParticleLevelSet<D> apart{ParticleLevelSetParams{}}, fused{ParticleLevelSetParams{}};
        apart.seed(phi0);
        fused.seed(phi0);
        CellField<D> phi_apart = phi0, phi_fused = phi0;
        Index esc_apart = 0, esc_fused = 0;
        for (int step = 0; step < 4; ++step) {  // phi stays, so particles escape (up to a cell a step)
            apart.advect(u, 0.02);
            esc_apart += apart.correct(phi_apart, use_air);
            esc_fused += fused.advect_and_correct(u, 0.02, phi_fused, use_air);
        }
        INFO("D=" << D << ", use_air " << use_air);
        CHECK(esc_apart > 0);
        CHECK(esc_fused == esc_apart);
        CHECK(fused.positions() == apart.positions());
        CHECK(phi_fused.data == phi_apart.data);
    }
}

TEST_CASE_TEMPLATE("particles: correct_and_adjust_radii gives the bits of correct then adjust_radii, with escapes and without", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const ParticleScene<D> scene;
    const CellField<D>& phi0 = scene.phi;
    const FaceField<D>& u = scene.u;
    for (const bool use_air : {true, false}) {
        for (const Real dt : {0.0, 0.03}) {  // no move: nothing escapes; a cell or so: many do
            ParticleLevelSet<D> apart{ParticleLevelSetParams{}}, fused{ParticleLevelSetParams{}};
            apart.seed(phi0);
            fused.seed(phi0);
            apart.advect(u, dt);
            fused.advect(u, dt);
            CellField<D> phi_apart = phi0, phi_fused = phi0;
            reinitialize(phi_apart, 2, false, 8);  // what the step does before them
            reinitialize(phi_fused, 2, false, 8);
            const Index esc_apart = apart.correct(phi_apart, use_air);
            apart.adjust_radii(phi_apart);
            const Index esc_fused = fused.correct_and_adjust_radii(phi_fused, use_air);
            INFO("D=" << D << ", use_air " << use_air << ", dt " << dt);
            CHECK((dt == 0) == (esc_apart == 0));
            CHECK(esc_fused == esc_apart);
            CHECK(fused.radii() == apart.radii());
            CHECK(fused.positions() == apart.positions());
            CHECK(phi_fused.data == phi_apart.data);
        }
    }
}

TEST_CASE_TEMPLATE("the particle correction gives the two-grid union's bits: phi+ and phi- from every escaped sphere, the smaller kept", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const ParticleScene<D> scene;
    const GridShape<D>& g = scene.g;
    CellField<D> phi = scene.phi;
    const FaceField<D>& u = scene.u;
    ParticleLevelSet<D> pls{ParticleLevelSetParams{}};
    pls.seed(phi);
    pls.advect(u, 0.05);  // a couple of cells: many particles end up on the wrong side
    // Enright et al. 2002 §3.2, as correct() did it before it listed the touched cells: the
    // escaped particles in order, their spheres in two copies of the grid, then a merge.
    CellField<D> plus = phi, minus = phi;
    Index n_escaped = 0;
    for (Index p = 0; p < pls.size(); ++p) {
        const Real s = pls.signs()[size_t(p)], r = pls.radii()[size_t(p)];
        const Vec<D>& x = pls.positions()[size_t(p)];
        if (s * sample(phi, x) >= -r) continue;
        ++n_escaped;
        const Vec<D> gx = cell_coords(g, x);
        for (int k = 0; k < DimTraits<D>::n_corners; ++k) {
            IVec<D> c;
            for (int a = 0; a < D; ++a) c[a] = std::clamp(int(std::floor(gx[a])) + ((k >> a) & 1), 0, g.res[a] - 1);
            const Real phi_p = s * (r - (g.cell_center(c) - x).norm());
            if (s > 0) plus(c) = std::max(plus(c), phi_p);
            else minus(c) = std::min(minus(c), phi_p);
        }
    }
    CellField<D> expected = phi;
    for (Index i = 0; i < g.n_cells(); ++i) expected[i] = std::abs(plus[i]) <= std::abs(minus[i]) ? plus[i] : minus[i];
    CellField<D> got = phi;
    const Index used = pls.correct(got, true);
    Index changed = 0;
    for (Index i = 0; i < g.n_cells(); ++i) changed += got[i] != phi[i];
    MESSAGE("D=" << D << ": " << used << " escaped particles changed " << changed << " cells");
    CHECK(used == n_escaped);
    CHECK(changed > 0);  // the correction did something to compare
    CHECK(got.data == expected.data);
}

TEST_CASE("sums over the rows' spans give ordered_sums' bits on 1, 2 and 3 threads, odd sizes too") {
    // Terms that are zero outside each row's span (as the CG vectors are off the unknowns), rows of
    // odd length and an odd count, so that the threads' static shares split rows and spans.
    for (const auto& [nx, rows] : {std::pair<int, int>{37, 29}, std::pair<int, int>{64, 48}}) {
        const Index n = Index(nx) * rows;
        std::mt19937 rng(7);
        std::uniform_int_distribution<int> at(0, nx);
        std::uniform_real_distribution<Real> value(-1, 1);
        std::vector<std::pair<int, int>> spans(static_cast<size_t>(rows));
        std::vector<Real> x(static_cast<size_t>(n), 0.0), y(static_cast<size_t>(n), 0.0);
        for (int row = 0; row < rows; ++row) {
            int lo = at(rng), hi = at(rng);
            if (lo > hi) std::swap(lo, hi);
            if (row % 5 == 0) hi = lo;  // some rows hold nothing
            spans[size_t(row)] = {lo, hi};
            for (int i = lo; i < hi; ++i) {
                x[size_t(row * nx + i)] = value(rng);
                y[size_t(row * nx + i)] = value(rng) * 1e3;
            }
        }
        const auto runs = on_threads([&] {
            const Real all = ordered_sums<1>(n, [&](Index i, std::array<Real, 1>& s) { s[0] += x[size_t(i)] * y[size_t(i)]; })[0];
            const Real in_spans = ordered_span_sums<1>(n, nx, spans, [&](Index lo, Index hi, std::array<Real, 1>& s) {
                for (Index i = lo; i < hi; ++i) s[0] += x[size_t(i)] * y[size_t(i)];
            })[0];
            return std::pair<Real, Real>{all, in_spans};
        });
        for (const auto& [all, in_spans] : runs) CHECK(all == in_spans);
    }
}

TEST_CASE("ordered_lists gives the serial loop's list on 1, 2 and 3 threads") {
    // An odd count, and items that only some i append (one to three each), so that the threads'
    // lists differ in length; the interface crossings and the multigrid's boundary cells are built
    // this way.
    const Index n = 1001;
    auto append = [](Index i, std::vector<Index>& out) {
        for (Index k = 0; k < (i * 7) % 4; ++k) out.push_back(i * 10 + k);
    };
    std::vector<Index> serial;
    for (Index i = 0; i < n; ++i) append(i, serial);
    const auto runs = on_threads([&] { return ordered_lists<Index>(n, append); });
    for (const std::vector<Index>& r : runs) CHECK(r == serial);
    CHECK(serial.size() > size_t(n));  // the lists are not trivially one item each
}

#ifdef _OPENMP
TEST_CASE_TEMPLATE("a run gives the same bits twice on 3 threads (sums add the threads' shares in order)", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const GridShape<D> g = test::unit_grid<D>(D == 2 ? 64 : 24);
    SolverParams<D> p;
    p.fluid.gravity[1] = -9.81;
    const CellField<D> phi0 = column_and_drop(g, false);
    struct Run {
        std::vector<Real> phi, metrics;
        std::array<std::vector<Real>, D> u;
        bool operator==(const Run& o) const { return phi == o.phi && metrics == o.metrics && u == o.u; }
    };
    auto run = [&] {
        LiquidSolver<D> s(g, p);
        s.set_liquid(phi0);
        Run r;
        for (int k = 0; k < 12; ++k) {
            const StepMetrics m = s.step(s.max_dt());
            r.metrics.insert(r.metrics.end(), {m.volume, m.kinetic_energy, m.max_speed, m.cg_residual, Real(m.cg_iters)});
        }
        r.phi = s.phi().data;
        r.u = s.velocity().u;
        return r;
    };
    const int before = omp_get_max_threads();
    omp_set_num_threads(3);
    const Run a = run(), b = run();
    omp_set_num_threads(before);
    CHECK(a == b);
}
#endif
