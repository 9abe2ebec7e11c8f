// The volume of a level set's inside, and its overlap with a target's (the IoU of SPEC §9), by
// supersampling the cells an interface cuts.
#pragma once
#include "grid.h"

namespace aq {

// Measures of {phi < 0}, {phiT < 0} and their intersection, by 4^D samples per cell near
// either interface and the cell centre elsewhere.
struct Overlap {
    Real a = 0, b = 0, both = 0;
    Real iou() const { const Real u = a + b - both; return u > 0 ? both / u : 1; }
};
template <int D> Overlap overlap(const CellField<D>& phi, const CellField<D>* phi_target);
template <int D> Real liquid_volume(const CellField<D>& phi);
template <int D> Real iou(const CellField<D>& phi, const CellField<D>& phi_target);

}  // namespace aq
