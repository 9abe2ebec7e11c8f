// `aquaform morph` and `aquaform keyframes` (INTERFACE.md "Commands"): the volume-preserving
// morph between keyframe meshes (src/morph.h), and deformed copies of one mesh to morph between.
#pragma once
#include "simplex_mesh.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace aq::app {

struct MorphOptionsCli {
    std::vector<std::string> keys;     // .obj: 3D triangles, or 2D polylines ('l' lines)
    int inbetweens = 30;
    std::string out;                   // default out/morph
    std::string method = "volume";     // volume | linear
    std::string constraints;           // JSON file: {"pins": [...], "velocities": [{"frame", "vertex", "v"}]}
};

// Writes DIR/0000.obj (= KEY0), 0001.obj, ... and DIR/volume.csv (frame, the method's volume, the
// goal, its error in %, and linear interpolation's volume and error beside it), DIR/strip.png
// (five frames) and DIR/volume.png (both methods' errors per frame), prints a summary line. InputError for keyframes that cannot be morphed (one line: both counts, or the fault).
int run_morph(const MorphOptionsCli& options, std::ostream& out);

struct Deformation {
    double twist_deg = 0;              // 3D: about the vertical axis (y) through the box's centre, growing
                                       // linearly from the bottom to the top; 2D: a rotation of the whole shape
    double stretch = 1;                // along y by S, across by 1/sqrt(S) (3D) or 1/S (2D): volume kept
    double bend_deg = 0;               // about z through the bottom's centre, growing with the height
};

// The mesh deformed (stretch, then twist, then bend), the same connectivity.
template <int D> SimplexMesh<D> deformed(const SimplexMesh<D>& mesh, const Deformation& d);

// `aquaform keyframes MESH --out DIR ...`: DIR/key0.obj (the mesh) and DIR/key1.obj (deformed).
int run_keyframes(const std::string& mesh, const std::string& out_dir, const Deformation& d, std::ostream& out);

// `aquaform keyframes --from-images A B --out DIR [--vertices N]`: the outlines of two pictures'
// largest shapes (Otsu threshold, dark or light by the image, as for a target) as 2D polylines of
// N vertices each, matched vertex to vertex (sim2d/contour_keyframes.h): DIR/key0.obj, key1.obj.
// Both pictures are stretched over a domain 1 m wide with the first one's aspect.
int run_keyframes_from_images(const std::string& a, const std::string& b, const std::string& out_dir, int vertices,
                              std::ostream& out);

}  // namespace aq::app
