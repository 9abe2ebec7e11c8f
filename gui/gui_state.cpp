// GuiState's helpers: the live parameters and the scene a Reset or Save builds (gui/gui_state.h).
#include "gui_state.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace aq::gui {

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
