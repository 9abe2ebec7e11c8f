// The viewport: the view picture as an OpenGL texture with zoom and pan, the J-coloured interface,
// velocity arrows and colour bars drawn over it, and the mouse painting into the sketch canvases.
#pragma once
#include "gui_state.h"
#include "view_image.h"

struct ImDrawList;
struct ImVec2;

namespace aq::gui {

// A colour bar with its label and range, as the 2D and 3D views draw them in their corner.
enum class ColourMap { Diverging, Jump, Sequential };
void colour_bar(ImDrawList* dl, const ImVec2& at, const char* label, double range, ColourMap map);

class ViewTexture {
public:
    ViewTexture() = default;
    ~ViewTexture();
    ViewTexture(const ViewTexture&) = delete;
    ViewTexture& operator=(const ViewTexture&) = delete;
    void upload(const cv::Mat& rgba);  // 8-bit RGBA, row 0 = top
    unsigned id() const { return id_; }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    unsigned id_ = 0;
    int width_ = 0, height_ = 0;
};

// What the viewport keeps between frames, to redo the picture only when something changed.
struct ViewCache {
    ViewTexture texture;
    unsigned serial = 0, target_revision = 0, source_revision = 0;
    ViewOptions drawn;                  // the options the texture was made with
    bool valid = false;
    double drawn_at = 0;                // s (ImGui time) of the last redraw
    double compose_s = 0;               // s the last redraw took
    std::vector<ValueSegment> segments; // the interface with J, for `serial`
    double jump_range = 0;              // Pa, the J colour bar's half range
    double field_range = 0;             // the field overlay's colour bar range
};

// Draws the view into the rest of the current ImGui window and handles its mouse input. exact:
// the picture must show this very snapshot (a capture follows), not the last one the redraw
// budget allowed.
// outline: segment end points (metres) drawn over the picture, the Morph tab's frame.
void draw_viewport(GuiState& s, const Snapshot& snap, ViewCache& cache, bool exact, const std::vector<Vec<2>>& outline = {});

// The initial coverage of a canvas painted over an existing shape: clamp(0.5 - phi / pixel) at the
// canvas pixel centres, so painting adds to (or erases from) the scene's target.
cv::Mat coverage_from_sdf(const CellField<2>& phi, int width, int height);

}  // namespace aq::gui
