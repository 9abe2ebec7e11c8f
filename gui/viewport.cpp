// The viewport (gui/viewport.h).
#include "viewport.h"

#include "frame_image.h"

#include <GL/gl.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

namespace aq::gui {

ViewTexture::~ViewTexture() {
    if (id_) glDeleteTextures(1, &id_);
}

void ViewTexture::upload(const cv::Mat& rgba) {
    if (!id_) glGenTextures(1, &id_);
    glBindTexture(GL_TEXTURE_2D, id_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const cv::Mat c = rgba.isContinuous() ? rgba : rgba.clone();
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, c.cols, c.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, c.data);
    width_ = c.cols;
    height_ = c.rows;
}

cv::Mat coverage_from_sdf(const CellField<2>& phi, int width, int height) {
    const GridShape<2>& g = phi.shape;
    const Real px = g.h * g.res[0] / width, py = g.h * g.res[1] / height;
    cv::Mat c(height, width, CV_32FC1);
    for (int r = 0; r < height; ++r)
        for (int col = 0; col < width; ++col) {
            const Vec<2> x(g.origin.x() + (col + 0.5) * px, g.origin.y() + (height - r - 0.5) * py);
            c.at<float>(r, col) = float(std::clamp(0.5 - sim2d::sample_extrapolated(phi, x).value / std::min(px, py), 0.0, 1.0));
        }
    return c;
}

namespace {

ImU32 colour_u32(const std::array<unsigned char, 3>& c, int alpha = 255) { return IM_COL32(c[0], c[1], c[2], alpha); }

bool same_picture(const ViewOptions& a, const ViewOptions& b) {
    return a.field == b.field && a.target_outline == b.target_outline && a.particles == b.particles;
}

using Map = ColourMap;

}  // namespace

void colour_bar(ImDrawList* dl, const ImVec2& at, const char* label, double range, ColourMap map) {
    const bool diverging = map != Map::Sequential;
    const float w = 140, h = 10;
    for (int i = 0; i < 28; ++i) {
        const double v = diverging ? range * (2.0 * (i + 0.5) / 28 - 1) : range * (i + 0.5) / 28;
        const auto c = map == Map::Jump ? jump_colour(v, range) : diverging ? diverging_colour(v, range) : sequential_colour(v, range);
        dl->AddRectFilled(ImVec2(at.x + w * i / 28, at.y), ImVec2(at.x + w * (i + 1) / 28 + 1, at.y + h), colour_u32(c));
    }
    dl->AddRect(ImVec2(at.x, at.y), ImVec2(at.x + w, at.y + h), IM_COL32(60, 60, 60, 255));
    char text[96];
    if (diverging) std::snprintf(text, sizeof text, "%s  %.3g .. %.3g", label, -range, range);
    else std::snprintf(text, sizeof text, "%s  0 .. %.3g", label, range);
    dl->AddRectFilled(ImVec2(at.x, at.y + h), ImVec2(at.x + ImGui::CalcTextSize(text).x + 4, at.y + h + 16),
                      IM_COL32(255, 255, 255, 200));
    dl->AddText(ImVec2(at.x + 2, at.y + h + 1), IM_COL32(20, 20, 20, 255), text);
}

namespace {

void refresh(GuiState& s, const Snapshot& snap, ViewCache& cache, bool exact) {
    const bool new_state = cache.serial != snap.serial;
    const bool canvases = cache.target_revision != s.sketch.target.revision() ||
                          cache.source_revision != s.sketch.source.revision();
    if (cache.valid && !new_state && !canvases && same_picture(cache.drawn, s.view)) return;
    // A new state alone redraws the picture at most 20 times a second, and so that composing it
    // takes at most a quarter of the window's thread: it costs 10-25 ms (a 512^2 picture whatever
    // the grid), and a fast small grid publishes a state every 20 ms, which pulled the window under
    // 30 fps (bubbles_heart_2d at 64^2: 28 fps). Edits (canvas, options) redraw at once.
    const double now = ImGui::GetTime();
    const double interval = std::max(0.05, 4 * cache.compose_s);
    if (!exact && cache.valid && !canvases && same_picture(cache.drawn, s.view) && now - cache.drawn_at < interval) return;
    cache.drawn_at = now;
    const auto t0 = std::chrono::steady_clock::now();
    static const cv::Mat none;
    const cv::Mat& tc = s.sketch.target_painted ? s.sketch.target.coverage() : none;
    const cv::Mat& sc = s.sketch.source_painted ? s.sketch.source.coverage() : none;
    cache.texture.upload(compose_view(snap, s.view, tc, sc));
    cache.field_range = overlay_range(snap, s.view.field);
    if (new_state || !cache.valid) {
        cache.segments = interface_segments(snap.phi, snap.jump);
        std::vector<double> mags;
        for (const ValueSegment& seg : cache.segments) mags.push_back(std::abs(seg.value));
        cache.jump_range = robust_max(mags);
    }
    cache.serial = snap.serial;
    cache.target_revision = s.sketch.target.revision();
    cache.source_revision = s.sketch.source.revision();
    cache.drawn = s.view;
    cache.valid = true;
    cache.compose_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Left button: the brush (Shift or the eraser box: erase). The first stroke on a canvas starts
// from the shape it replaces, so painting edits it in place: the target canvas from the target,
// the source canvas from the liquid as it is now.
void paint(GuiState& s, const Snapshot& snap, const Vec<2>& x, bool pressed) {
    SketchState& k = s.sketch;
    if (!pressed || k.brush == Brush::Off) {
        k.stroke_active = false;
        return;
    }
    const bool target = k.brush == Brush::Target;
    sim2d::SketchCanvas& canvas = target ? k.target : k.source;
    bool& painted = target ? k.target_painted : k.source_painted;
    if (!painted) {
        const CellField<2>* base = target ? (snap.target ? &*snap.target : nullptr) : &snap.phi;
        if (base) canvas.set_coverage(coverage_from_sdf(*base, canvas.width(), canvas.height()));
        else canvas.clear();
        painted = true;
        if (!target) s.say("painting the source: Reset (R) starts the liquid from it");
    }
    const Vec<2> size(s.scene.size[0], s.scene.size[1]);
    const Vec<2> p = canvas.pixel_of(x, size);
    const bool erase = k.eraser || ImGui::GetIO().KeyShift;
    canvas.stroke(k.stroke_active ? k.last_point : p, p, k.radius_px,
                  erase ? sim2d::BrushTool::Erase : sim2d::BrushTool::Paint);
    k.last_point = p;
    k.stroke_active = true;
}

}  // namespace

void draw_viewport(GuiState& s, const Snapshot& snap, ViewCache& cache, bool exact, const std::vector<Vec<2>>& outline) {
    if (snap.serial == 0) {
        ImGui::TextUnformatted(s.message_is_error ? "no simulation: the scene did not build (see the message above); "
                                                    "fix it in the Scene tab or Open another scene"
                                                  : "building the simulation ...");
        return;
    }
    refresh(s, snap, cache, exact);
    ViewOptions& v = s.view;
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float fit = std::min(avail.x / float(cache.texture.width()), avail.y / float(cache.texture.height()));
    const float scale = fit * v.zoom;
    const ImVec2 size(cache.texture.width() * scale, cache.texture.height() * scale);
    const ImVec2 p0(origin.x + 0.5f * (avail.x - size.x) + v.pan_x, origin.y + 0.5f * (avail.y - size.y) + v.pan_y);
    const ImVec2 p1(p0.x + size.x, p0.y + size.y);

    ImGui::InvisibleButton("view", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                              ImGuiButtonFlags_MouseButtonMiddle);
    const bool hovered = ImGui::IsItemHovered();
    ImGuiIO& io = ImGui::GetIO();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(origin, ImVec2(origin.x + avail.x, origin.y + avail.y), true);
    dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(cache.texture.id())), p0, p1);

    const GridShape<2>& g = snap.phi.shape;
    const Real dx = g.h * g.res[0], dy = g.h * g.res[1];
    const auto screen = [&](const Vec<2>& x) {
        return ImVec2(p0.x + float((x.x() - g.origin.x()) / dx) * size.x, p1.y - float((x.y() - g.origin.y()) / dy) * size.y);
    };
    if (v.jump && cache.jump_range > 0) {
        const float thick = std::max(2.0f, 1.2f * scale * float(view_pixels_per_cell(g)));
        for (const ValueSegment& seg : cache.segments)
            dl->AddLine(screen(seg.a), screen(seg.b), colour_u32(jump_colour(seg.value, cache.jump_range)), thick);
    }
    for (size_t k = 0; k + 1 < outline.size(); k += 2)
        dl->AddLine(screen(outline[k]), screen(outline[k + 1]), IM_COL32(150, 40, 170, 255), 2.5f);
    if (v.velocity) {
        const int every = std::max(2, v.arrow_every);
        std::vector<double> speeds;
        for (const Vec<2>& u : snap.velocity) speeds.push_back(u.norm());
        const double top = robust_max(speeds);
        if (top > 0) {
            const double len = 0.9 * every * g.h / top;  // the 99th-percentile speed spans 0.9 of the spacing
            for (int j = every / 2; j < g.res[1]; j += every)
                for (int i = every / 2; i < g.res[0]; i += every) {
                    const Vec<2> c = g.cell_center(IVec<2>(i, j));
                    const Vec<2> u = snap.velocity[size_t(g.index(IVec<2>(i, j)))];
                    if (u.norm() < 1e-3 * top) continue;
                    const Vec<2> e = c + len * u;
                    const ImVec2 a = screen(c), b = screen(e);
                    const ImU32 col = snap.phi(IVec<2>(i, j)) < 0 ? IM_COL32(255, 255, 255, 230) : IM_COL32(30, 30, 30, 200);
                    dl->AddLine(a, b, col, 1.5f);
                    const Vec<2> d = (e - c) * 0.3;
                    const Vec<2> n(-d.y(), d.x());
                    dl->AddTriangleFilled(b, screen(e - d + 0.5 * n), screen(e - d - 0.5 * n), col);
                }
        }
    }
    dl->PopClipRect();

    // Legends in the view's corner.
    float ly = origin.y + 6;
    if (v.jump && cache.jump_range > 0) {
        colour_bar(dl, ImVec2(origin.x + 6, ly), "J at the interface, Pa", cache.jump_range, Map::Jump);
        ly += 32;
    }
    if (v.field != FieldOverlay::None && cache.field_range > 0) {
        const char* name = v.field == FieldOverlay::Pressure ? "pressure, Pa"
                           : v.field == FieldOverlay::Speed  ? "speed, m/s"
                                                             : "target SDF, m";
        colour_bar(dl, ImVec2(origin.x + 6, ly), name, cache.field_range,
                   v.field == FieldOverlay::Speed ? Map::Sequential : Map::Diverging);
    }

    // Mouse: wheel zooms about the cursor, right or middle drag pans, left paints.
    if (hovered && io.MouseWheel != 0) {
        const float old_zoom = v.zoom;
        v.zoom = std::clamp(v.zoom * std::pow(1.15f, io.MouseWheel), 0.25f, 16.0f);
        const float f = v.zoom / old_zoom;
        const ImVec2 centre(origin.x + 0.5f * avail.x, origin.y + 0.5f * avail.y);
        // Keep the point under the cursor fixed: p0' = m - f (m - p0).
        v.pan_x = (io.MousePos.x - f * (io.MousePos.x - p0.x)) - (centre.x - 0.5f * size.x * f);
        v.pan_y = (io.MousePos.y - f * (io.MousePos.y - p0.y)) - (centre.y - 0.5f * size.y * f);
    }
    if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle))) {
        v.pan_x += io.MouseDelta.x;
        v.pan_y += io.MouseDelta.y;
    }
    const Vec<2> x(g.origin.x() + (io.MousePos.x - p0.x) / size.x * dx, g.origin.y() + (p1.y - io.MousePos.y) / size.y * dy);
    paint(s, snap, x, ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Left));
    if (hovered && s.sketch.brush != Brush::Off) {
        const float r = s.sketch.radius_px * size.x / float(s.sketch.target.width());
        dl->AddCircle(io.MousePos, r, IM_COL32(255, 255, 255, 200), 32, 1.5f);
    }
}

}  // namespace aq::gui
