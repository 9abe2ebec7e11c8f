// Pictures of 3D runs without a display: a small software rasterizer (z-buffer, smooth Lambert
// shading) that draws the liquid's surface, a translucent target and the domain box from a fixed
// camera, so that a run's strip is made again by a command, never by hand.
#pragma once
#include "simplex_mesh.h"

#include <opencv2/core.hpp>

namespace aq::sim3d {

struct MeshView {
    int width = 480, height = 400;   // pixels
    Real azimuth_deg = 35;           // about y (up), from +z towards +x
    Real elevation_deg = 22;         // above the horizon
    Vec<3> domain = Vec<3>::Ones();  // the box [0, domain] framed and drawn
};

// 8-bit BGR. The liquid is blue, the target (when given) a translucent orange over whatever lies
// behind it, the domain's box grey lines and its floor a light grey.
cv::Mat render_meshes(const SimplexMesh<3>& liquid, const SimplexMesh<3>* target, const MeshView& view = {});

}  // namespace aq::sim3d
