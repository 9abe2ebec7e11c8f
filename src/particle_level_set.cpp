// Particle level set (see particle_level_set.h; Enright et al. 2002).
#include "particle_level_set.h"

#include "interpolate.h"
#include "level_set.h"
#include "ordered_sum.h"

#include <algorithm>
#include <cmath>

namespace aq {

namespace {

// Gradient of the interpolated phi at x by central differences over half a cell.
template <int D> Vec<D> sample_gradient(const CellField<D>& phi, const Vec<D>& x) {
    const Real d = 0.5 * phi.shape.h;
    Vec<D> g;
    for (int a = 0; a < D; ++a) {
        Vec<D> lo = x, hi = x;
        lo[a] -= d;
        hi[a] += d;
        g[a] = (sample(phi, hi) - sample(phi, lo)) / (2 * d);
    }
    return g;
}

template <int D> Vec<D> clamp_to_domain(const GridShape<D>& g, Vec<D> x) {
    for (int a = 0; a < D; ++a)
        x[a] = std::isfinite(x[a]) ? std::clamp(x[a], g.origin[a] + 1e-9, g.origin[a] + g.size()[a] - 1e-9) : g.origin[a];
    return x;
}

}  // namespace

template <int D> template <class F> void ParticleLevelSet<D>::for_each_block(F&& f) const {
    const Index n = Index(x_.size()), blocks = (n + k_block - 1) / k_block;
#pragma omp parallel for schedule(static)
    for (Index b = 0; b < blocks; ++b) f(b * k_block, std::min(k_block, n - b * k_block));
}

template <int D> void ParticleLevelSet<D>::add_particles(const CellField<D>& phi, const IVec<D>& c, int n) {
    const GridShape<D>& g = phi.shape;
    const Real h = g.h;
    std::uniform_real_distribution<Real> unit(0, 1);
    const Vec<D> lo = g.cell_center(c).array() - 0.5 * h;
    for (int k = 0; k < n; ++k) {
        Vec<D> x;
        for (int a = 0; a < D; ++a) x[a] = lo[a] + unit(rng_) * h;
        const Real phi0 = sample(phi, x);
        const Real s = phi0 < 0 ? -1 : 1;
        // Attraction to a random level in [r_min, band] h on the particle's own side (§3.1).
        const Real goal = s * h * (params_.r_min + unit(rng_) * (params_.band - params_.r_min));
        Real lambda = 1;
        for (int it = 0; it < 15; ++it) {
            const Real p = sample(phi, x);
            if (s * p >= params_.r_min * h && s * p <= params_.band * h) break;
            const Vec<D> grad = sample_gradient(phi, x);
            const Real gn = grad.norm();
            if (gn < 1e-12) break;
            Vec<D> next = x + lambda * (goal - p) * grad / (gn * gn);
            if (!((next - clamp_to_domain(g, next)).norm() == 0)) { lambda *= 0.5; continue; }  // stay inside
            x = next;
        }
        const Real p = sample(phi, x);
        if (s * p < 0) continue;  // attraction failed: it would start escaped
        x_.push_back(x);
        r_.push_back(std::clamp(s * p, params_.r_min * h, params_.r_max * h));
        s_.push_back(std::int8_t(s));
    }
}

template <int D> void ParticleLevelSet<D>::seed(const CellField<D>& phi) {
    x_.clear();
    r_.clear();
    s_.clear();
    const GridShape<D>& g = phi.shape;
    for (Index i = 0; i < g.n_cells(); ++i)
        if (std::abs(phi[i]) < params_.band * g.h) add_particles(phi, g.coord(i), per_cell());
}

template <int D> void ParticleLevelSet<D>::advect_block(const FaceField<D>& u, Real dt, Index p0, Index m) {
    const GridShape<D>& g = u.shape;
    const Vec<D> lo = g.origin.array() + 1e-9, hi = (g.origin + g.size()).array() - 1e-9;
    // clamp_to_domain with the bounds computed once, as whole-vector operations: a loop that
    // stored each coordinate of x and read x back whole stalled on store forwarding
    // (docs/performance.md). For finite coordinates min(max(...)) is std::clamp's value, so the
    // bits are the same.
    const Vec<D> origin = g.origin;
    auto clamp = [&](const Vec<D>& x) -> Vec<D> {
        Vec<D> y = x.cwiseMax(lo).cwiseMin(hi);
        if (!x.allFinite())  // rare: a particle in a velocity that is not finite
            for (int a = 0; a < D; ++a)
                if (!std::isfinite(x[a])) y[a] = origin[a];
        return y;
    };
    // Shu-Osher TVD RK3 (Enright et al. advect particles at third order). A particle's three
    // stages depend on each other, so the particles go in blocks, stage by stage: the samples of a
    // block are independent and the processor overlaps their memory reads (docs/performance.md).
    Vec<D>* x = x_.data() + p0;
    Vec<D> x1[k_block], x2[k_block], v[k_block];
    sample_velocities(u, x, v, m);
    for (Index k = 0; k < m; ++k) x1[k] = clamp(Vec<D>(x[k] + dt * v[k]));
    sample_velocities(u, x1, v, m);
    for (Index k = 0; k < m; ++k) x2[k] = clamp(Vec<D>(0.75 * x[k] + 0.25 * (x1[k] + dt * v[k])));
    sample_velocities(u, x2, v, m);
    for (Index k = 0; k < m; ++k) x[k] = clamp(Vec<D>(x[k] / 3 + 2.0 / 3 * (x2[k] + dt * v[k])));
}

template <int D> void ParticleLevelSet<D>::advect(const FaceField<D>& u, Real dt) {
    for_each_block([&](Index p0, Index m) { advect_block(u, dt, p0, m); });
}

template <int D>
void ParticleLevelSet<D>::test_escapes(const CellField<D>& phi, bool use_air, Index p0, Index m, std::vector<char>& out) const {
    Vec<D> x[k_block];
    std::fill_n(x, k_block, Vec<D>::Zero());  // the first n are set below; GCC cannot tell
    Index which[k_block];
    Index n = 0;
    for (Index p = p0; p < p0 + m; ++p)
        if (tested(p, use_air)) { x[n] = x_[size_t(p)]; which[n++] = p; }  // tested particles only
    Real phi_x[k_block];
    sample_cells(phi, x, phi_x, n);
    for (Index k = 0; k < n; ++k) {
        const Index p = which[k];
        out[size_t(p)] = escaped_at(p, phi_x[k]);
    }
}

namespace {

// The places of the set flags, in order (the rows of particles shared among the threads).
std::vector<Index> flagged(const std::vector<char>& out) {
    return ordered_lists<Index>(Index(out.size()), [&](Index p, std::vector<Index>& list) {
        if (out[size_t(p)]) list.push_back(p);
    });
}

}  // namespace

// The particles that have escaped (on the wrong side of phi by more than their radius), in
// order. The test runs in parallel; it is the costly part, as few particles escape in a step.
template <int D> std::vector<Index> ParticleLevelSet<D>::escaped(const CellField<D>& phi, bool use_air) const {
    std::vector<char> out(x_.size(), 0);
    for_each_block([&](Index p0, Index m) { test_escapes(phi, use_air, p0, m, out); });
    return flagged(out);
}

// Each block is tested right after its move, while its particles are in the cache: at 128^3 the
// dam break's 2.3M particles were read again for the test (docs/performance.md).
template <int D> Index ParticleLevelSet<D>::advect_and_correct(const FaceField<D>& u, Real dt, CellField<D>& phi, bool use_air) {
    std::vector<char> out(x_.size(), 0);
    for_each_block([&](Index p0, Index m) {
        advect_block(u, dt, p0, m);
        test_escapes(phi, use_air, p0, m, out);
    });
    return repair(phi, flagged(out));
}

template <int D> Index ParticleLevelSet<D>::correct(CellField<D>& phi, bool use_air) { return repair(phi, escaped(phi, use_air)); }

template <int D> Index ParticleLevelSet<D>::repair(CellField<D>& phi, const std::vector<Index>& esc) const {
    const GridShape<D>& g = phi.shape;
    if (esc.empty()) return 0;
    // The cells of the interpolation stencil around each escaped particle take its sphere,
    // s (r - |x - x_p|): the air's particles raise phi+ (max), the liquid's lower phi- (min), and
    // each touched cell keeps the one of smaller magnitude. Only the touched cells change (for
    // the others phi+ = phi- = phi), so they are listed rather than two copies of the grid made:
    // sorted by cell, stably, each cell's maxima and minima come in the particles' order.
    struct Touch {
        Index cell;
        Real phi_p;
        bool air;
    };
    std::vector<Touch> touch;
    touch.reserve(esc.size() * DimTraits<D>::n_corners);
    for (const Index p : esc) {
        const Real s = s_[size_t(p)], r = r_[size_t(p)];
        const Vec<D>& x = x_[size_t(p)];
        const Vec<D> gx = cell_coords(g, x);
        for (int k = 0; k < DimTraits<D>::n_corners; ++k) {
            IVec<D> c;
            for (int a = 0; a < D; ++a) c[a] = std::clamp(int(std::floor(gx[a])) + ((k >> a) & 1), 0, g.res[a] - 1);
            touch.push_back({g.index(c), s * (r - (g.cell_center(c) - x).norm()), s > 0});
        }
    }
    std::stable_sort(touch.begin(), touch.end(), [](const Touch& u, const Touch& v) { return u.cell < v.cell; });
    for (size_t k = 0; k < touch.size();) {
        const Index i = touch[k].cell;
        Real plus = phi[i], minus = phi[i];
        for (; k < touch.size() && touch[k].cell == i; ++k) {
            if (touch[k].air) plus = std::max(plus, touch[k].phi_p);
            else minus = std::min(minus, touch[k].phi_p);
        }
        phi[i] = std::abs(plus) <= std::abs(minus) ? plus : minus;
    }
    return Index(esc.size());
}

template <int D> Real ParticleLevelSet<D>::adjusted_radius(Index p, Real phi_x, Real h) const {
    const Real sp = s_[size_t(p)] * phi_x;
    if (sp < 0) return r_[size_t(p)];  // still escaped: keep its radius (it is an under-resolved feature)
    return std::clamp(sp, params_.r_min * h, params_.r_max * h);
}

template <int D> void ParticleLevelSet<D>::adjust_radii(const CellField<D>& phi) {
    const Real h = phi.shape.h;
    for_each_block([&](Index p0, Index m) {
        Real phi_x[k_block];
        sample_cells(phi, x_.data() + p0, phi_x, m);
        for (Index p = p0; p < p0 + m; ++p) r_[size_t(p)] = adjusted_radius(p, phi_x[p - p0], h);
    });
}

// At 128^3 the dam break's redistancing had sampled 3.7M particles one and a half times (the
// liquid's for the escape test, then all for the radii), and most of its calls find no escape.
template <int D> Index ParticleLevelSet<D>::correct_and_adjust_radii(CellField<D>& phi, bool use_air) {
    const Real h = phi.shape.h;
    std::vector<char> out(x_.size(), 0);
    r_next_.resize(x_.size());
    for_each_block([&](Index p0, Index m) {
        Real phi_x[k_block];
        sample_cells(phi, x_.data() + p0, phi_x, m);  // a particle's sample is the same in any batch
        for (Index p = p0; p < p0 + m; ++p) {
            if (tested(p, use_air)) out[size_t(p)] = escaped_at(p, phi_x[p - p0]);
            r_next_[size_t(p)] = adjusted_radius(p, phi_x[p - p0], h);
        }
    });
    const std::vector<Index> esc = flagged(out);
    if (esc.empty()) {  // phi stays as it was: the radii from its samples are adjust_radii's
        r_.swap(r_next_);
        return 0;
    }
    repair(phi, esc);
    adjust_radii(phi);
    return Index(esc.size());
}

template <int D> void ParticleLevelSet<D>::reseed(const CellField<D>& phi) {
    const GridShape<D>& g = phi.shape;
    const Real h = g.h;
    // Far from the interface a particle carries no information; escaped ones near it stay.
    std::vector<char> keep(x_.size());
    for_each_block([&](Index p0, Index m) {
        Real phi_x[k_block];
        sample_cells(phi, x_.data() + p0, phi_x, m);
        for (Index p = p0; p < p0 + m; ++p) keep[size_t(p)] = !(std::abs(phi_x[p - p0]) > (params_.band + 1) * h);
    });
    size_t kept = 0;
    for (size_t p = 0; p < x_.size(); ++p) {
        if (!keep[p]) continue;
        x_[kept] = x_[p];
        r_[kept] = r_[p];
        s_[kept] = s_[p];
        ++kept;
    }
    x_.resize(kept);
    r_.resize(kept);
    s_.resize(kept);
    // Each particle counted in its nearest cell, in parallel (the counts do not depend on the
    // order): at 128^3 a serial pass over 2.3M particles had been most of a reseed's 57 ms.
    std::vector<int> count(size_t(g.n_cells()), 0);
#pragma omp parallel for schedule(static)
    for (Index p = 0; p < Index(kept); ++p) {
        const Vec<D> gx = cell_coords(g, x_[size_t(p)]);
        IVec<D> c;
        for (int a = 0; a < D; ++a) c[a] = std::clamp(int(std::lround(gx[a])), 0, g.res[a] - 1);
#pragma omp atomic
        ++count[size_t(g.index(c))];
    }
    // The cells short of particles, found in parallel and then filled in cell order: add_particles
    // draws from one random sequence, so the particles are those of the serial loop.
    const std::vector<Index> short_cells = ordered_lists<Index>(g.n_cells(), [&](Index i, std::vector<Index>& list) {
        if (std::abs(phi[i]) < params_.band * h && count[size_t(i)] < per_cell() / 2) list.push_back(i);
    });
    for (const Index i : short_cells) add_particles(phi, g.coord(i), per_cell() - count[size_t(i)]);
}

template class ParticleLevelSet<2>;
template class ParticleLevelSet<3>;

}  // namespace aq
