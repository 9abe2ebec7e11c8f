// Level-set geometry: reinitialization that keeps the interface fixed (SPEC.md §1 step 3),
// normals, curvature, and supersampled volume and IoU (SPEC.md §9).
#pragma once
#include "grid.h"

#include <limits>
#include <vector>

namespace aq {

// Redistances phi to a signed distance. The cells next to a sign change are first set to their
// distance to the linearly reconstructed interface and held fixed (SPEC §1 step 3); fast
// sweeping (Zhao 2005, Godunov upwind) fills the rest, n_rounds rounds of 2^D sweeps each.
// That leaves the curvature of SPEC §2 off by 20-30 % at single cells. With high_order, every
// cell within three cells of those is instead set to its distance to the closest point on the
// zero level of phi's C1 cubic interpolant (Chopp 2001), accurate to O(h^4): the curvature at
// the crossings stays within 0.2 % at R/h = 16, also after 20 calls. Where phi is not resolved
// (kinks, sheets a cell or two thick) or where the interpolation stencil leaves the padded box
// (see reinitialize's padding across the domain sides) it keeps the first-order values.
// Off by default: it is for surface tension; the particle level set's area bounds were tuned
// with the first-order distances (single vortex: -1.06 % instead of -0.78 % with it on).
//
// band_cells (a narrow band, Adalsteinsson & Sethian 1995; Peng et al. 1999): only the cells
// within band_cells (box distance) of a cell next to a sign change are swept, and phi beyond
// them is set to +-band_cells h, so a call costs the band's share of the grid instead of all of
// it. Within the band the distances are those of the whole-grid sweep, bit for bit below
// (band_cells - 1) h (tests/test_level_set.cpp): an upwind update reads only neighbours nearer the
// interface than itself, and those lie in the band too. The default sweeps every cell.
template <int D>
void reinitialize(CellField<D>& phi, int n_rounds = 2, bool high_order = false,
                  Real band_cells = std::numeric_limits<Real>::infinity());

// Fills |phi| of every cell not marked in `fixed` (one char a cell) with its distance from the
// fixed cells' distances, by the same fast sweeping, keeping every cell's sign; the fixed cells
// keep their values. For a signed distance known exactly near a surface (a mesh's, mesh_sdf.h).
template <int D> void extend_distance(CellField<D>& phi, const std::vector<char>& fixed, int n_rounds = 2);

// Central-difference gradient at a cell (one-sided at the domain edge).
template <int D> Vec<D> gradient(const CellField<D>& phi, const IVec<D>& c);
// Mean curvature div(grad phi / |grad phi|) at a cell centre, clamped to |kappa| <= 1/h
// (SPEC §2: a circle of radius R has kappa = +1/R in 2D, a sphere 2/R in 3D).
template <int D> Real curvature(const CellField<D>& phi, const IVec<D>& c);

// Where the zero level crosses a grid edge between cell `lo` and lo + e_axis: at
// x = centre(lo) + theta h e_axis, theta = phi_lo / (phi_lo - phi_hi) (SPEC §2, §9).
template <int D> struct Crossing {
    IVec<D> lo;
    int axis;
    Real theta;
    Vec<D> x;
};
template <int D> std::vector<Crossing<D>> interface_crossings(const CellField<D>& phi);

}  // namespace aq
