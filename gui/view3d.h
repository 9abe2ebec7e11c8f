// What the 3D view draws, extracted from the solver on the simulation thread (GL-free, so that
// tests check the hand-over headless): the liquid's surface with J at its vertices, the target's
// surface, an axis-aligned slice through a field, and the particles on request.
#pragma once
#include "liquid_solver.h"
#include "simplex_mesh.h"

#include <memory>
#include <vector>

namespace aq::gui {

enum class SliceField { None, Pressure, Jump, TargetSdf, Speed };

// Which plane the window asks for: a field, the axis the plane is across, and where along it (a
// fraction of the domain, 0..1).
struct SliceRequest {
    SliceField field = SliceField::None;
    int axis = 2;
    float position = 0.5f;
    bool particles = false;            // also copy the particles
    bool operator==(const SliceRequest& o) const {
        return field == o.field && axis == o.axis && position == o.position && particles == o.particles;
    }
};

struct View3D {
    SimplexMesh<3> surface;                        // the liquid: marching cubes of phi, closed, outward
    std::vector<float> surface_jump;               // Pa: J (SPEC §2) sampled at each surface vertex
    std::shared_ptr<const SimplexMesh<3>> target;  // the control target's zero level (shared: it rarely changes)
    Vec<3> domain = Vec<3>::Ones();                // metres
    IVec<3> res = IVec<3>::Ones();
    Real h = 1;
    SliceRequest slice_request;                    // what `slice` shows
    int slice_index = 0;                           // the cell plane along slice_request.axis
    CellField<2> slice;                            // the field on that plane (no cells: none asked)
    CellField<2> slice_phi;                        // the liquid's phi on the same plane
    std::vector<Vec<3>> particles;                 // m, when asked: at most 40000, evenly picked
    std::vector<signed char> particle_signs;
};

// The cell plane across `axis` nearest a fraction `position` of the domain along it.
int slice_index(const IVec<3>& res, int axis, float position);

// The field a slice shows on the cells of the whole grid: pressure (Pa), J (Pa), the control
// target's signed distance (m; empty without a target) or the speed at the cell centres (m/s).
CellField<3> slice_source(const LiquidSolver<3>& solver, SliceField field);

// Everything above from the solver; `target` is passed in (the worker keeps it until the target
// changes).
View3D extract_view3d(const LiquidSolver<3>& solver, const SliceRequest& request,
                      std::shared_ptr<const SimplexMesh<3>> target);

}  // namespace aq::gui
