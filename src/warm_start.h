// The pressure solve's warm start (SPEC §1 step 5): the last pressure, with the ghost-fluid jump
// carried along with the interface.
//
// The GFM pressure jumps by J = p_liquid - p_air across the interface (SPEC §2). The last
// pressure has that jump where the interface was at the last solve; a cell the interface has
// since passed holds the other phase's value, off by J. With the jump control's J of 10^4 Pa
// those few cells made the warm start's residual 5 to 55 times the right side's (a cold start
// is 1), and the solve spent a V-cycle on them. Shifting each such cell by J across the jump
// (+J where it turned liquid, -J where it turned air) removes that; the rest of the field is
// kept as it was. In the free-surface model the air's pressure is 0, so a cell that turned
// liquid starts at J, the liquid's pressure at the surface.
#pragma once
#include "grid.h"

#include <vector>

namespace aq {

template <int D> class PressureWarmStart {
public:
    // Before a solve: shifts p where phi's phase differs from the last call's by J (when J is
    // given: no jump, nothing to carry), then records phi's phases for the next call. The first
    // call, or one on another grid, only records them.
    void carry_jump(std::vector<Real>& p, const CellField<D>& phi, const CellField<D>* J);

private:
    std::vector<char> liquid_;  // phi < 0 at the last call
};

}  // namespace aq
