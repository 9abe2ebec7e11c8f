// The viewport's picture, on the CPU and free of GL: the frame a headless run writes, with the
// overlays a teacher switches on (pressure, target SDF, speed, particles, painted sketches), and
// the interface as segments coloured by the jump J (SPEC §2-§3: the first paper's control made visible).
#pragma once
#include "sim_worker.h"

#include <opencv2/core.hpp>

#include <array>
#include <vector>

namespace aq::gui {

enum class FieldOverlay { None, Pressure, TargetSdf, Speed };

struct ViewOptions {
    FieldOverlay field = FieldOverlay::None;
    bool target_outline = true;
    bool jump = true;                  // the interface coloured by J
    bool velocity = false;             // arrows
    bool particles = false;
    int arrow_every = 8;               // cells between arrows
    float zoom = 1;                    // viewport scale on top of the fit
    float pan_x = 0, pan_y = 0;        // pixels
};

// Pixels per cell of the view: the exported frames' (about 512 pixels across).
int view_pixels_per_cell(const GridShape<2>& grid);

// 8-bit RGBA, row 0 = top: render_frame(phi, target outline) with the field overlay blended in,
// particles as dots (liquid-side dark, air-side light), and painted canvases (CV_32FC1 coverage
// in [0, 1] over the whole domain, may be empty) tinted on top: target orange, source green.
cv::Mat compose_view(const Snapshot& s, const ViewOptions& o, const cv::Mat& target_canvas, const cv::Mat& source_canvas);

// The range the field overlay's colour map spans (symmetric for pressure): a robust maximum
// (the 99th percentile of |value|) so that one spike does not wash the picture out.
double overlay_range(const Snapshot& s, FieldOverlay field);
// The 99th percentile of the values (0 for none): the colour bars' and the arrows' scale.
double robust_max(std::vector<double> values);

// The zero level of phi as marching-squares segments between cell centres (metres), each with
// `value` interpolated at its midpoint: the J overlay. Total length approximates the perimeter.
struct ValueSegment {
    Vec<2> a, b;
    Real value;
};
std::vector<ValueSegment> interface_segments(const CellField<2>& phi, const CellField<2>& value);

// Colour maps, RGB 0..255. diverging: blue (-range) - white (0) - red (+range); jump_colour the
// same through a mid grey, so that a J near 0 still shows against the white air and the blue
// liquid; sequential: dark blue (0) - yellow (range).
std::array<unsigned char, 3> diverging_colour(double v, double range);
std::array<unsigned char, 3> jump_colour(double v, double range);
std::array<unsigned char, 3> sequential_colour(double v, double range);

}  // namespace aq::gui
