// Target control (SPEC.md §3): the first paper's pressure jump across the liquid surface, and the
// external-force baselines it is compared with (§3.2). The solver calls these from step(dt).
#pragma once
#include "grid.h"
#include "params.h"

#include <vector>

namespace aq {

// The gains' ramp factor at time t: linear from 0 to 1 over ramp_time (SPEC §3).
Real control_ramp(const ControlParams& c, Real t);

// The jump law at one point (SPEC §3): d = phiT there (negative inside the target), kappa the
// liquid surface's curvature (read by negative_tension only), ramp from control_ramp. In bubble
// mode the linear law's sign flips, so that the air is pushed back where it pokes out of the
// target; negative tension does not flip. The result is clamped to j_max when one is given.
Real control_jump_law(const ControlParams& c, Real d, Real kappa, Real h, Real ramp);

// Adds J_control to J at every cell within 2h of the interface, the law applied to phiT at the
// cell centre; the assembly interpolates J linearly to each crossing (SPEC §2), so J_G is the law
// applied to the interpolated phiT. Where the liquid's surface runs parallel to the target's
// levels (a drop in a concentric target, and any surface at rest on the target) the interpolation
// errors of phi and phiT cancel and J is constant to round-off; sampling phiT at the crossings
// instead was measured to be 5x worse there. controlled: in bubble mode, the cells whose J
// applies (the pockets and the liquid within the band around them); nullptr: all.
template <int D>
void add_control_jump(const CellField<D>& phi, const CellField<D>& phi_control, const ControlParams& c, Real t,
                      const std::vector<char>* controlled, CellField<D>& J);

// The baselines of SPEC §3.2, explicit, on the controlled phase's faces (liquid faces; in bubble
// mode the faces of `controlled`): potential f = -k_ext max(phiT, 0) grad phiT; feedback
// f = -k_s phiT grad phiT - k_v u within 3h of the interface. grad phiT is the central
// difference across each face. Does nothing for the jump method.
template <int D>
void apply_control_force(FaceField<D>& u, const CellField<D>& phi, const CellField<D>& phi_control,
                         const ControlParams& c, Real t, Real dt, const std::vector<char>* controlled);

// SPEC §3's damping: the linear law is a potential, and without dissipation the liquid would
// slosh around the target for ever. u *= exp(-rate dt) on every face: the whole fluid in the
// two-phase model; in the free-surface model the air's faces are extrapolated afresh after the
// projection, so this is the liquid's damping. SPEC §3 damps only the band |phi| < 3h; we damp uniformly,
// because a band damping factor alpha(x) makes vorticity, curl(alpha u) = alpha curl u +
// grad alpha x u, at the band's inner edge, which no surface pressure can remove: a star at 256^2
// with band damping of 9.5 or 30 1/s still sloshed after 4 s (kinetic energy 5e-3 of its peak),
// with uniform damping of 3.7 1/s it was at 1e-5 (docs/design.md).
template <int D> void damp_velocity(FaceField<D>& u, Real rate, Real dt);

// SPEC §3's default damping, sqrt(k / (rho L)): about the frequency of the lowest surface mode of
// a target of size L (its largest extent) under the control's effective gravity k / rho.
Real auto_damping(Real k, Real rho, Real size);

// The largest stable step the control allows (SPEC §1 step 1): sqrt(rho_sum h / (pi k)) for each
// jump gain (the control acts on surface waves like a gravity k / rho), 1/sqrt(k_ext) and
// 1/sqrt(k_s) for the force baselines, and k_v dt < 1. rho_sum = rho_l + rho_a.
Real control_max_dt(const ControlParams& c, Real rho_sum, Real h);

}  // namespace aq
