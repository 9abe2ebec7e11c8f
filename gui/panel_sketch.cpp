// The "Sketch" panel: paint the target (live: its SDF follows the strokes) and the source liquid
// (used at Reset) with a brush or an eraser, load an image into a canvas, save a canvas as PNG.
#include "panels.h"
#include "scene_meshes.h"
#include "widgets.h"

#include <nlohmann/json.hpp>

#include <imgui.h>
#include <imgui_stdlib.h>

namespace aq::gui {

namespace {

sim2d::SketchCanvas& canvas_of(SketchState& k, Brush b) { return b == Brush::Source ? k.source : k.target; }

void mark_painted(GuiState& s, Brush b) {
    if (b == Brush::Target) s.sketch.target_painted = true;
    if (b == Brush::Source) {
        s.sketch.source_painted = true;
        s.say("source painted: Reset (R) starts the liquid from it");
    }
}

}  // namespace

// 3D: the target is a mesh file; pick one, with its fit and margin, and Reset.
void mesh_target_panel(GuiState& s) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextUnformatted("3D targets come from meshes: an OBJ, glTF or GLB file. The liquid flows into the one "
                           "picked here from the next Reset.");
    ImGui::PopTextWrapPos();
    section("target mesh");
    MeshPick& m = s.mesh_pick;
    ImGui::InputText("file", &m.path);
    tip("A mesh file (.obj, .gltf, .glb); relative paths are relative to the folder aquaform was started in");
    static const char* const fits[] = {"contain", "none"};
    ImGui::Combo("fit", &m.fit, fits, 2);
    tip("contain: scaled and centred to fill the domain less the margin; none: the file's coordinates are metres");
    ImGui::SliderFloat("margin", &m.margin, 0, 0.45f, "%.2f");
    tip("contain: the fraction of the domain left free on each side");
    if (ImGui::Button("Use as target")) {
        try {
            const app::Json item = {{"mesh", m.path}, {"fit", fits[m.fit]}, {"margin", m.margin}};
            app::SceneItem<3> target;
            target.mesh = app::parse_mesh_item("the Sketch tab", ".", item, "target", target.subtract);
            std::vector<std::string> warnings;
            app::load_item_mesh<3>(s.scene, *target.mesh, "target", warnings);  // a broken file fails here
            s.scene.d3.target = {target};
            s.reset_requested = true;
            s.say(warnings.empty() ? "target: " + target.mesh->path : "warning: " + warnings.front(), !warnings.empty());
        } catch (const std::exception& e) {
            s.say(e.what(), true);
        }
    }
    tip("Read the mesh and Reset with it as the target (its problems are said in the status line)");
    ImGui::SameLine();
    if (ImGui::Button("Clear target")) {
        s.scene.d3.target.clear();
        s.reset_requested = true;
    }
    tip("No target: the liquid moves freely from the next Reset");
}

void sketch_panel(PanelContext& ctx) {
    GuiState& s = ctx.state;
    if (s.scene.dim == 3) {
        mesh_target_panel(s);
        return;
    }
    SketchState& k = s.sketch;
    if (!k.brush_chosen) {  // a first drag in the view paints the target
        k.brush = Brush::Target;
        k.brush_chosen = true;
    }
    int brush = static_cast<int>(k.brush);
    ImGui::TextUnformatted("Brush (left mouse button in the view):");
    ImGui::RadioButton("off", &brush, 0);
    tip("The mouse pans (right button) and zooms (wheel) only.");
    ImGui::SameLine();
    ImGui::RadioButton("target", &brush, 1);
    tip("Paint the target: its signed distance updates while you paint, and the liquid follows it.");
    ImGui::SameLine();
    ImGui::RadioButton("source", &brush, 2);
    tip("Paint the liquid to start from: applies at Reset (R).");
    k.brush = static_cast<Brush>(brush);
    ImGui::Checkbox("eraser", &k.eraser);
    tip("Erase instead of painting (holding Shift while painting erases too).");
    ImGui::SliderFloat("size", &k.radius_px, 1, 60, "%.0f px");
    tip("Brush radius in canvas pixels (the canvas is about 512 pixels across the domain).");

    section("canvases");
    const auto row = [&](Brush b, const char* name, bool painted) {
        ImGui::PushID(name);
        sim2d::SketchCanvas& c = canvas_of(k, b);
        ImGui::Text("%s: %s, %.0f px^2", name, painted ? "painted (replaces the scene's)" : "the scene's", c.inside_area());
        if (ImGui::Button("Clear")) {
            c.clear();
            mark_painted(s, b);
            if (b == Brush::Target) s.say("target cleared: paint a new one (the last target acts until then)");
        }
        tip("Empty this canvas (the painted shape then replaces the scene's once you paint again).");
        ImGui::SameLine();
        if (ImGui::Button("Use scene's")) {
            if (b == Brush::Target) {
                k.target_painted = false;
                ++k.generation;  // a target still being computed from the painting is dropped
                s.reset_requested = true;
            } else {
                k.source_painted = false;
            }
            c.clear();
        }
        tip("Forget the painting and go back to the scene file's shape (the target resets the simulation).");
        ImGui::SameLine();
        if (ImGui::Button("Load image")) {
            try {
                sim2d::ImageSpec spec;
                spec.path = k.image_path;
                c.load(spec);
                mark_painted(s, b);
                s.say("loaded " + k.image_path + " into the " + name);
            } catch (const std::exception& e) {
                s.say(e.what(), true);
            }
        }
        tip("Read the image file below into this canvas (Otsu threshold, bright = inside, stretched to the domain).");
        ImGui::SameLine();
        if (ImGui::Button("Save PNG")) {
            try {
                c.save_png(k.save_path);
                s.say("saved the " + std::string(name) + " to " + k.save_path);
            } catch (const std::exception& e) {
                s.say(e.what(), true);
            }
        }
        tip("Write this canvas as an 8-bit PNG (white = inside): a scene can use it as {\"sketch\": FILE, \"fit\": \"fill\", \"margin\": 0}.");
        ImGui::PopID();
    };
    row(Brush::Target, "target", k.target_painted);
    row(Brush::Source, "source", k.source_painted);
    ImGui::InputText("image to load", &k.image_path);
    tip("PNG, JPG or BMP; bright pixels are inside.");
    ImGui::InputText("save as", &k.save_path);
    tip("Where Save PNG writes.");
}

}  // namespace aq::gui
