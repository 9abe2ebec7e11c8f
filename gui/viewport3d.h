// The 3D view: the liquid's surface (shaded, or coloured by the jump J), the target translucent,
// the domain's box and floor, an axis-aligned slice through a field and the particles, drawn with
// OpenGL 3.3 core shaders into a framebuffer that the view window shows; the mouse orbits (left),
// pans (right or middle) and zooms (wheel); F fits.
#pragma once
#include "gui_state.h"

#include <memory>

namespace aq::gui {

class Viewport3D {
public:
    Viewport3D();
    ~Viewport3D();
    Viewport3D(const Viewport3D&) = delete;
    Viewport3D& operator=(const Viewport3D&) = delete;

    // Draws into the rest of the current ImGui window and handles its mouse input.
    void draw(GuiState& s, const Snapshot& snap);

private:
    struct Gl;  // the GL objects (viewport3d.cpp)
    std::unique_ptr<Gl> gl_;
};

}  // namespace aq::gui
