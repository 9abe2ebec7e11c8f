// Deflation of the bubbles' near-null modes in the two-phase pressure system (docs/performance.md).
//
// At 1000:1 an air component surrounded by liquid is a near-null mode: its air cells are tied to
// each other 1000 times more strongly than to the liquid around, so a constant pressure over it
// costs almost nothing, and no coarse grid that mixes air and liquid cells represents it. Each
// air component gets one deflation vector z_k (its indicator); the preconditioner becomes the
// balancing (Neumann-Neumann) form P = (I - Q A) M (I - A Q) + Q with Q = Z E^-1 Z^T,
// E = Z^T A Z, which is symmetric positive definite whenever M is (Tang, Nabben, Vuik, Erlangga
// 2009, "Comparison of two-level preconditioners derived from deflation, domain decomposition and
// multigrid methods"). Two air components never share a face, so E is diagonal.
#pragma once
#include "poisson.h"

#include <array>
#include <vector>

namespace aq {

template <int D> class BubbleDeflation {
public:
    // Finds the air components (cells not in the liquid, joined by nonzero couplings) of A.
    // A component whose own energy z^T A z vanishes (nothing but air) carries no vector.
    void setup(const PoissonSystem<D>& A);
    int vectors() const { return int(inv_e_.size()); }
    bool empty() const { return inv_e_.empty(); }
    // Q r = sum_k z_k (z_k^T r) / E_kk (zero off the components), into one of two buffers
    // (slot 0 or 1) that stay valid until the next call with that slot.
    const std::vector<Real>& apply_q(const std::vector<Real>& r, int slot) const;

private:
    std::vector<int> label_;       // per cell: the component's vector, or -1
    std::vector<Index> cells_;     // the labelled cells
    std::vector<Real> inv_e_;      // 1 / E_kk
    mutable std::vector<Real> acc_;
    mutable std::array<std::vector<Real>, 2> out_;
};

}  // namespace aq
