// GuiState's helpers: the live parameters and the scene a Reset or Save builds (gui/gui_state.h).
#include "gui_state.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

namespace aq::gui {

Snapshot shown_snapshot(const GuiState& s, const Snapshot& snap, std::vector<Vec<2>>& outline) {
    outline.clear();
    const MorphState& m = s.morph;
    if (!m.show || !m.result || !m.result->error.empty() || snap.serial == 0) return snap;
    const MorphResultView& r = *m.result;
    if (r.dim == 2 && snap.dim == 2 && !r.frames2.empty()) {
        const SimplexMesh<2>& f = r.frames2[size_t(std::clamp(m.frame, 0, int(r.frames2.size()) - 1))];
        for (const auto& e : f.faces) {
            outline.push_back(f.vertices[size_t(e[0])]);
            outline.push_back(f.vertices[size_t(e[1])]);
        }
        return snap;
    }
    if (r.dim != 3 || snap.dim != 3 || r.frames3.empty()) return snap;
    Snapshot out = snap;
    Vec<3> lo = r.frames3.front().vertices.front(), hi = lo;
    for (const auto& f : r.frames3)
        for (const auto& x : f.vertices) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
    const Vec<3> pad = Vec<3>::Constant(0.04 * (hi - lo).maxCoeff());
    SimplexMesh<3> frame = r.frames3[size_t(std::clamp(m.frame, 0, int(r.frames3.size()) - 1))];
    for (auto& x : frame.vertices) x -= lo - pad;
    out.view3.surface = std::move(frame);
    out.view3.surface_jump.assign(out.view3.surface.vertices.size(), 0.0f);
    out.view3.target = nullptr;
    out.view3.slice = CellField<2>();
    out.view3.particles.clear();
    out.view3.domain = hi - lo + 2 * pad;
    out.serial = 0x80000000u + (m.generation % 2048) * 1024 + unsigned(m.frame % 1024);
    return out;
}

LiveParams live_params(const app::SceneConfig& scene) {
    LiveParams p;
    p.fluid = scene.d2.params.fluid;
    p.fluid3 = scene.d3.params.fluid;
    p.control = scene.control;
    return p;
}

namespace {

// A sketch item that puts the saved canvas back where it was painted (fit fill, no margin).
app::SceneItem<2> sketch_item(const std::string& path) {
    app::SceneItem<2> item;
    app::PictureItem picture;
    picture.kind = app::PictureItem::Kind::Sketch;
    picture.image.path = path;
    picture.image.place = sim2d::canvas_placement();
    item.picture = picture;
    return item;
}

}  // namespace

app::SceneConfig scene_with_sketches(const GuiState& s, const std::string& dir, const std::string& stem) {
    app::SceneConfig scene = s.scene;
    const auto save = [&](const sim2d::SketchCanvas& canvas, const char* what) {
        if (canvas.empty())
            throw app::InputError(std::string("the painted ") + what + " is empty: paint it, or switch it back to the scene's");
        std::filesystem::create_directories(dir);
        const std::string path = std::filesystem::absolute(std::filesystem::path(dir) / (stem + "_" + what + ".png")).string();
        canvas.save_png(path);
        return path;
    };
    if (s.sketch.target_painted) scene.d2.target = {sketch_item(save(s.sketch.target, "target"))};
    if (s.sketch.source_painted) scene.d2.source = {sketch_item(save(s.sketch.source, "source"))};
    // Through the parser, so that the GUI cannot build what a scene file could not say.
    return app::parse_scene(app::scene_to_json(scene), "the edited scene", scene.name, scene.base_dir);
}

void fit_canvases(GuiState& s) {
    const double aspect = s.scene.size[1] / s.scene.size[0];
    const int w = aspect <= 1 ? 512 : std::max(16, int(512 / aspect));
    const int h = aspect <= 1 ? std::max(16, int(512 * aspect)) : 512;
    s.sketch.target = sim2d::SketchCanvas(w, h);
    s.sketch.source = sim2d::SketchCanvas(w, h);
    s.sketch.target_painted = s.sketch.source_painted = false;
    s.sketch.sent_revision = s.sketch.reset_revision = s.sketch.target.revision();
    ++s.sketch.generation;
}

}  // namespace aq::gui
