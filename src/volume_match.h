// Volume matching between a source and a target (SPEC.md §3, control.match_volume).
#pragma once
#include "grid.h"

namespace aq {

// Centroid of {phi < 0} (supersampled like liquid_volume).
template <int D> Vec<D> inside_centroid(const CellField<D>& phi);

// "source": phi scaled about its centroid by s, phi_s(x) = s phi(c + (x - c) / s), with s chosen
// so that the measured volume of {phi_s < 0} is `volume` (up to ten corrections of
// s = (volume / V)^(1/D)). Returns the scaled field; *factor receives s.
template <int D> CellField<D> scale_to_volume(const CellField<D>& phi, Real volume, Real* factor = nullptr);

// "target": the level c with vol{phiT < c} = volume (bisection on the supersampled measure), so
// that the control can act towards phiT - c. Throws std::invalid_argument when no level of the
// field encloses that volume.
template <int D> Real level_for_volume(const CellField<D>& phiT, Real volume);

}  // namespace aq
