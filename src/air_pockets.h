// Enclosed air: the air pockets that bubble mode controls (SPEC.md §3, `control.phase: "air"`).
#pragma once
#include "grid.h"
#include "params.h"

#include <vector>

namespace aq {

// 1 for every air cell (phi >= 0) of a face-connected air component that touches neither the top
// of the domain nor an open side, 0 elsewhere. "Top" is the side that -gravity points to (the
// largest component of g decides the axis), +y without gravity: the air above the liquid lives
// there, so a bubble that reaches it has burst into the atmosphere and is no longer controlled.
template <int D>
std::vector<char> enclosed_air(const CellField<D>& phi, const std::array<WallType, D>& walls, const Vec<D>& gravity);

// The pockets' air as a level set of its own: -phi inside the pockets (negative there) and in the
// liquid (positive there), +h in every other air cell. Its volume and IoU are the bubbles'.
template <int D> CellField<D> pocket_field(const CellField<D>& phi, const std::vector<char>& pockets);

}  // namespace aq
