// A mesh's signed distance on the grid's cells (SPEC §4): exact near the surface, its sign from
// the generalized winding number, so that a scan with holes still has the right inside.
#pragma once
#include "grid.h"
#include "mesh_query.h"

namespace aq {

// Negative inside. Cells within band_cells h of the mesh get their exact distance to it (the
// hierarchy's closest point); every cell's sign is "inside where |w| > 1/2" (w the winding
// number, so an inside-out mesh works too); the distances beyond the band come from fast
// sweeping out of it (level_set.h extend_distance). Away from the band, w is smooth and one
// sign holds a whole connected region, so w is evaluated on a lattice of every 4th cell and
// per cell only in a region whose samples disagree (a hole in the scan wider than the band).
template <int D> CellField<D> mesh_sdf(const MeshQuery<D>& query, const GridShape<D>& grid, Real band_cells = 3);

}  // namespace aq
