// The liquid's level set as an OpenVDB file (INTERFACE.md "Output folder": frames/NNNN.vdb), which
// Blender ("Import OpenVDB", as a sequence) and Houdini open directly.
#pragma once
#include "grid.h"

#include <string>

namespace aq::sim3d {

// One FloatGrid named "surface" of class level set: voxel size h, voxel (i, j, k) at the world
// position of cell (i, j, k)'s centre in metres, the cells with |phi| < band_voxels h active
// with phi's values (negative inside, as OpenVDB's level sets), the rest inactive at
// -+band_voxels h (a signed flood fill). Written to a temporary sibling and renamed; throws
// std::runtime_error naming the path when it cannot be written.
void write_vdb(const std::string& path, const CellField<3>& phi, Real band_voxels = 3);

}  // namespace aq::sim3d
