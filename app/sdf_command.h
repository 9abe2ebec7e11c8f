// `aquaform sdf INPUT --res N [--out FILE] [--json]` (INTERFACE.md "Commands").
#pragma once
#include <iosfwd>
#include <optional>
#include <string>

namespace aq::app {

struct SdfOptions {
    std::string input;
    int res = 256;
    std::string out;                  // PNG picture; empty: none
    bool json = false;
    std::optional<double> threshold;  // none: Otsu
    bool invert = false;
};

// Returns the exit code; throws InputError for bad input, ResourceError when the grid would be
// too big or the picture cannot be written. INPUT is a PNG/JPG/BMP or a mesh (.obj, .gltf, .glb).
// For an image the grid has `res` cells along the image's longest side,
// round(res * short / long) along the other, and covers the picture exactly (fit "fill"); units
// are pixels, h = long / res. Prints one line to stdout:
//   inside area 5026.5 px^2, res 128 (128 x 128 cells), h 1 px, SDF min -40 px, max 50.9 px
// or, with json, {"inside_area", "res", "h", "min", "max", ...} (px^2, cells, px, px, px).
// For a mesh: res cells along its box's longest side and three more on every side, in the file's
// units; the picture is the x-y, z-y and x-z middle slices; json
// {"inside_volume", "mesh_volume", "res", "h", "min", "max", "closed"}.
int run_sdf(const SdfOptions& options);
// The same, printing to `out` (for tests).
int run_sdf(const SdfOptions& options, std::ostream& out);

}  // namespace aq::app
