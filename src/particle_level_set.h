// Particle level set (Enright, Fedkiw, Ferziger, Mitchell 2002): marker particles on both sides of
// the interface repair the volume the grid's level set loses in thin and curved features.
#pragma once
#include "grid.h"
#include "params.h"

#include <cstdint>
#include <random>
#include <vector>

namespace aq {


template <int D> class ParticleLevelSet {
public:
    ParticleLevelSet() = default;
    explicit ParticleLevelSet(const ParticleLevelSetParams& params) : params_(params) {}

    // Seeds the band of phi afresh (Enright et al. §3.1: random positions, attraction to a random
    // target level on the particle's own side, radius from its distance).
    void seed(const CellField<D>& phi);
    // Carries the particles through the MAC velocity over dt (third-order TVD Runge-Kutta).
    void advect(const FaceField<D>& u, Real dt);
    // advect, then correct(phi, use_air), with the escape test of each block of particles done
    // as soon as it has moved: the same result as the two calls, one pass over the particles.
    Index advect_and_correct(const FaceField<D>& u, Real dt, CellField<D>& phi, bool use_air = true);
    // Error correction (§3.2): escaped particles rebuild phi near them by the union of their
    // spheres, on each side; the two corrected fields merge by the smaller magnitude.
    // Returns the number of escaped particles used.
    // With use_air = false only the liquid's particles act: in the free-surface model the air moves
    // with an extrapolated, unphysical velocity, so air particles that close into the liquid would
    // carve it away (Enright, Marschner, Fedkiw 2002 keep only the water side's corrections there).
    Index correct(CellField<D>& phi, bool use_air = true);
    // After reinitialization (§3.3): radius = clamp(s phi(x), r_min, r_max) for particles that
    // have not escaped.
    void adjust_radii(const CellField<D>& phi);
    // correct(phi, use_air), then adjust_radii(phi), with one sample of phi at each particle for
    // both: the radii from it stand unless a particle escaped (phi then changed near it, and the
    // radii are taken again from the repaired phi). The result of the two calls.
    Index correct_and_adjust_radii(CellField<D>& phi, bool use_air = true);
    // Drops particles that left the band and tops up band cells that have too few (§3.4).
    void reseed(const CellField<D>& phi);

    Index size() const { return Index(x_.size()); }
    const std::vector<Vec<D>>& positions() const { return x_; }
    const std::vector<Real>& radii() const { return r_; }
    const std::vector<std::int8_t>& signs() const { return s_; }
    const ParticleLevelSetParams& params() const { return params_; }

private:
    int per_cell() const { return D == 2 ? params_.per_cell_2d : params_.per_cell_3d; }
    // Calls f(p0, m) for the particles [p0, p0 + m) in blocks of at most k_block, in parallel:
    // the loops sample the grid a block at a time (interpolate.h's batched samplers), so the
    // samples' memory reads overlap, and four go at once where the processor has AVX2.
    static constexpr Index k_block = 16;
    template <class F> void for_each_block(F&& f) const;
    // Indices of the particles outside their side of phi by more than their radius (§3.2).
    std::vector<Index> escaped(const CellField<D>& phi, bool use_air) const;
    // The escape test of the particles [p0, p0 + m) into out (one flag a particle).
    void test_escapes(const CellField<D>& phi, bool use_air, Index p0, Index m, std::vector<char>& out) const;
    // The advection of the particles [p0, p0 + m) (advect's RK3).
    void advect_block(const FaceField<D>& u, Real dt, Index p0, Index m);
    // correct's repair of phi by the escaped particles esc.
    Index repair(CellField<D>& phi, const std::vector<Index>& esc) const;
    // Adds n particles to cell c of phi's grid.
    void add_particles(const CellField<D>& phi, const IVec<D>& c, int n);
    // Whether the escape test looks at particle p (the air's only with use_air), and whether it
    // has escaped where phi is phi_x (not within its radius on its side).
    bool tested(Index p, bool use_air) const { return use_air || !(s_[size_t(p)] > 0); }
    bool escaped_at(Index p, Real phi_x) const { return !(s_[size_t(p)] * phi_x >= -r_[size_t(p)]); }
    // adjust_radii's radius of particle p where phi is phi_x.
    Real adjusted_radius(Index p, Real phi_x, Real h) const;

    ParticleLevelSetParams params_;
    std::vector<Vec<D>> x_;
    std::vector<Real> r_;
    std::vector<std::int8_t> s_;   // +1 air side, -1 liquid side
    std::vector<Real> r_next_;     // correct_and_adjust_radii's radii before they stand (kept: no new pages a call)
    std::mt19937_64 rng_{20020101};  // fixed seed: runs are reproducible
};

}  // namespace aq
