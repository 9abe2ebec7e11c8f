// A control shape on the grid (second paper §5; SPEC §5 steps 1-3): its inside cells, the control
// faces between inside and outside with the mesh's velocity, the regions those faces seal off,
// and each sealed region's flux correction. The projection's Neumann faces (step 4), the relaxed
// blend and refilling build on this.
#pragma once
#include "grid.h"
#include "mesh_query.h"

#include <vector>

namespace aq {

// A face of the MAC grid between an inside and an outside cell of the control shape.
template <int D> struct ControlFace {
    int axis = 0;
    IVec<D> face = IVec<D>::Zero();  // the face index (the cell above it along `axis` is `face`)
    int sign = 1;                    // +1: the outward normal points along +axis (the inside cell is below)
    Real u = 0;                      // the prescribed velocity component along `axis`, m/s
    int region = -1;                 // the inside region the face bounds
};

template <int D> struct ControlRaster {
    CellField<D, char> inside;       // 1 inside the shape (air pockets closed)
    CellField<D, int> region;        // inside cells: the sealed region, 0..n_regions-1; outside: -1
    int n_regions = 0;
    std::vector<Index> region_cells; // cells per region
    std::vector<ControlFace<D>> faces;
};

// Steps 1-2. Inside: the cell centres where the mesh's winding number exceeds 1/2 (mesh_sdf:
// exact in a band, flood-filled beyond), then every outside cell that no path of outside cells
// joins to the domain's boundary (a closed air pocket) made inside. Control faces: the faces
// between inside and outside cells (the domain's walls are not control faces); each carries the
// axis component of the mesh's velocity at the point of the mesh nearest the face's centre,
// interpolated from the vertex velocities with the barycentric weights of that point (a
// translation then carries no net flux through the staircase). Regions: the face-connected
// components of the inside cells; a thin neck of less than a cell seals off two.
template <int D>
ControlRaster<D> rasterize_control(const MeshQuery<D>& shape, const std::vector<Vec<D>>& vertex_velocity,
                                   const GridShape<D>& grid);

// Each region's net outward flux through its control faces, sum of sign u A (A = h^(D-1)), and
// the sum of |u| A (the flux's scale), in double, in region order.
template <int D> std::vector<Real> region_flux(const ControlRaster<D>& r, Real h, std::vector<Real>* magnitude = nullptr);

// Step 3: the faces of each region k in `correct` (a pure-Neumann region: no free surface in it)
// shifted by sign * delta_k, delta_k = (Q_k - flux_k) / (N_k A), so that the region's net outward
// flux is exactly its volume change Q_k (m^3/s; zero for a volume-keeping shape).
template <int D>
void correct_flux(ControlRaster<D>& r, Real h, const std::vector<Real>& Q, const std::vector<char>& correct);

}  // namespace aq
