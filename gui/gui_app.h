// The GUI's entry point: `aquaform` with no arguments and `aquaform gui [SCENE]` (INTERFACE.md).
#pragma once
#include <string>
#include <vector>

namespace aq::gui {

struct GuiOptions {
    std::string scene_path;            // "" : the built-in demo scene (casa_2d)
    std::string screenshot;            // "" : interactive; else run `frames` frames, save the window, exit
    int frames = 10;                   // simulation frames before the screenshot
    int threads = 1;                   // OpenMP threads of the simulation (the window needs the other core)
    std::vector<std::string> overlays; // empty: target and J; else any of target, J, arrows, particles and one
                                       // field of pressure, sdf, speed
    std::string tab;                   // the side bar tab open at the start ("" : the first)
    std::string camera;                // 3D: "AZ,EL[,DIST]" (degrees, degrees, metres); "" : fitted, 35, 22
};

// Applies an --overlays list to the 2D and 3D views (in 3D, pressure, sdf and speed pick the
// slice's field); InputError naming the word and the accepted ones.
struct ViewOptions;
struct View3DState;
void apply_overlays(const std::vector<std::string>& words, ViewOptions& view, View3DState& view3);

// Opens the 1280x800 window and runs until it is closed (or the screenshot is written). Returns the
// exit code: 0; 1 when the simulation failed in screenshot mode; 2 without a display (one line
// pointing to `aquaform demo`) or for a scene the GUI cannot show. Scene errors throw InputError.
int run_gui(const GuiOptions& options);

}  // namespace aq::gui
