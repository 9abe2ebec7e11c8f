// Target control by the pressure jump and the force baselines (see control.h; SPEC.md §3).
#include "control.h"

#include "interpolate.h"
#include "level_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aq {

Real control_ramp(const ControlParams& c, Real t) {
    return c.ramp_time > 0 ? std::clamp(t / c.ramp_time, Real(0), Real(1)) : Real(1);
}

Real control_jump_law(const ControlParams& c, Real d, Real kappa, Real h, Real ramp) {
    const bool air = c.phase == ControlPhase::Air;
    Real J;
    if (d > 0) {
        J = ramp * c.k_out * d;                      // outside: push the surface back
    } else if (c.inside_law == InsideLaw::Linear) {
        J = ramp * c.k_in * d;                       // inside: pull it out to fill the target
    } else {
        // The paper's "negative surface tension": it amplifies short waves, so SPEC §3 caps it.
        const Real cap = c.k_in * h;
        J = std::clamp(-ramp * c.sigma_c * kappa, -cap, cap);
        if (air) J = -J;                             // undo the flip below: this law does not flip
    }
    if (air) J = -J;                                 // J = p_liquid - p_air: the air is the one pushed
    if (c.j_max) J = std::clamp(J, -*c.j_max, *c.j_max);
    return J;
}

template <int D>
void add_control_jump(const CellField<D>& phi, const CellField<D>& phi_control, const ControlParams& c, Real t,
                      const std::vector<char>* controlled, CellField<D>& J) {
    const Real h = phi.shape.h, band = 2 * h, ramp = control_ramp(c, t);
    const bool curvature_needed = c.inside_law == InsideLaw::NegativeTension;
    for_each_cell(phi.shape, [&](const IVec<D>& cell, Index i) {
        if (std::abs(phi[i]) >= band) return;
        if (controlled && !(*controlled)[size_t(i)]) return;
        const Real kappa = curvature_needed ? curvature(phi, cell) : Real(0);
        J[i] += control_jump_law(c, phi_control[i], kappa, h, ramp);
    });
}

template <int D>
void apply_control_force(FaceField<D>& u, const CellField<D>& phi, const CellField<D>& phi_control,
                         const ControlParams& c, Real t, Real dt, const std::vector<char>* controlled) {
    if (c.method != ControlMethod::Potential && c.method != ControlMethod::Feedback) return;
    const GridShape<D>& g = phi.shape;
    const Real h = g.h, ramp = control_ramp(c, t);
    const bool potential = c.method == ControlMethod::Potential;
    for (int a = 0; a < D; ++a) {
        for_each_face(g, a, [&](const IVec<D>& hi, Index f) {
            const IVec<D> lo = hi - unit<D>(a);
            if (lo[a] < 0 || hi[a] >= g.res[a]) return;  // the walls' normal velocity stays prescribed
            const Index il = g.index(lo), ih = g.index(hi);
            // A face of the controlled phase: either side in it (liquid, or in bubble mode a pocket).
            const bool in_lo = controlled ? (*controlled)[size_t(il)] : phi[il] < 0;
            const bool in_hi = controlled ? (*controlled)[size_t(ih)] : phi[ih] < 0;
            if (!in_lo && !in_hi) return;
            const Real d = 0.5 * (phi_control[il] + phi_control[ih]);
            const Real grad = (phi_control[ih] - phi_control[il]) / h;
            Real& v = u.u[a][size_t(f)];
            if (potential) {
                v -= dt * ramp * c.k_ext * std::max(d, Real(0)) * grad;
            } else {
                if (std::abs(0.5 * (phi[il] + phi[ih])) >= 3 * h) return;
                v -= dt * ramp * (c.k_s * d * grad + c.k_v * v);
            }
        });
    }
}

template <int D> void damp_velocity(FaceField<D>& u, Real rate, Real dt) {
    if (!(rate > 0)) return;
    const Real factor = std::exp(-rate * dt);
    for (int a = 0; a < D; ++a) {
        std::vector<Real>& ua = u.u[a];
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < Index(ua.size()); ++i) ua[size_t(i)] *= factor;
    }
}

Real auto_damping(Real k, Real rho, Real size) { return k > 0 && size > 0 ? std::sqrt(k / (rho * size)) : 0; }

Real control_max_dt(const ControlParams& c, Real rho_sum, Real h) {
    const Real pi = std::acos(Real(-1));
    Real dt = std::numeric_limits<Real>::infinity();
    auto stiff = [&](Real k) {
        if (k > 0) dt = std::min(dt, std::sqrt(rho_sum * h / (pi * k)));
    };
    switch (c.method) {
    case ControlMethod::Jump:
        stiff(c.k_out);
        stiff(c.k_in);  // the negative-tension law is capped at k_in h, so it is no stiffer than k_in
        break;
    case ControlMethod::Potential:
        if (c.k_ext > 0) dt = std::min(dt, 1 / std::sqrt(c.k_ext));
        break;
    case ControlMethod::Feedback:
        if (c.k_s > 0) dt = std::min(dt, 1 / std::sqrt(c.k_s));
        if (c.k_v > 0) dt = std::min(dt, 1 / c.k_v);
        break;
    case ControlMethod::None: break;
    }
    return dt;
}

template void add_control_jump<2>(const CellField<2>&, const CellField<2>&, const ControlParams&, Real,
                                  const std::vector<char>*, CellField<2>&);
template void add_control_jump<3>(const CellField<3>&, const CellField<3>&, const ControlParams&, Real,
                                  const std::vector<char>*, CellField<3>&);
template void apply_control_force<2>(FaceField<2>&, const CellField<2>&, const CellField<2>&, const ControlParams&, Real,
                                     Real, const std::vector<char>*);
template void apply_control_force<3>(FaceField<3>&, const CellField<3>&, const CellField<3>&, const ControlParams&, Real,
                                     Real, const std::vector<char>*);
template void damp_velocity<2>(FaceField<2>&, Real, Real);
template void damp_velocity<3>(FaceField<3>&, Real, Real);

}  // namespace aq
