// Semi-Lagrangian advection with an RK2 (midpoint) back-trace (SPEC.md §1 step 2).
#pragma once
#include "grid.h"

namespace aq {

// Departure point of x after a step dt back along u (midpoint rule).
template <int D> Vec<D> trace_back(const FaceField<D>& u, const Vec<D>& x, Real dt);

// q_new(x) = q(trace_back(x)); cubic = clamped Catmull-Rom sampling, else multilinear.
template <int D> void advect_scalar(const CellField<D>& q, const FaceField<D>& u, Real dt, bool cubic, CellField<D>& q_new);
// MacCormack / BFECC-style correction (Selle et al. 2008): a forward and a backward semi-Lagrangian
// step estimate the error, half of which is removed; the result is clamped to the range of the
// samples the forward step interpolated from, so it never creates new extrema.
template <int D> void advect_scalar_maccormack(const CellField<D>& q, const FaceField<D>& u, Real dt, CellField<D>& q_new);
// Each MAC component is carried along the same velocity it belongs to. With near_phi, only the
// faces with a cell of near_phi < band on either side are computed and the others set to zero:
// in the free-surface model every other face is overwritten by the extrapolation (or zeroed)
// before anything reads it (LiquidSolver::advect).
template <int D>
void advect_velocity(const FaceField<D>& u, Real dt, bool cubic, FaceField<D>& u_new,
                     const CellField<D>* near_phi = nullptr, Real band = 0);

}  // namespace aq
