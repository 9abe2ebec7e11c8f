// The "Scene" panel: open and save scene files, the grid and the fluid's parameters (SPEC §1-§2),
// the run's length; Reset builds the simulation from what is set here.
#include "panels.h"
#include "widgets.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <filesystem>
#include <fstream>

namespace aq::gui {

template <int D> bool fluid_widgets(FluidParams<D>& f, bool& needs_reset) {
    static const char* const models[] = {"free surface", "two-phase"};
    bool changed = false;
    int model = f.model == FluidModel::TwoPhase ? 1 : 0;
    if (f.model != FluidModel::Kinematic &&
        enum_combo("fluid model", model, models, 2,
                   "free surface: the air is a constant pressure (SPEC §2).\n"
                   "two-phase: the air is simulated too (needed for bubbles). Applies at Reset.")) {
        f.model = model == 1 ? FluidModel::TwoPhase : FluidModel::FreeSurface;
        needs_reset = changed = true;
    }
    changed |= real_slider("rho liquid", f.rho_liquid, 1, 1e4, "kg/m^3: liquid density", true);
    if (f.model == FluidModel::TwoPhase)
        changed |= real_slider("rho air", f.rho_air, 0.1, 1e3, "kg/m^3: air density (two-phase only)", true);
    if constexpr (D == 2) {
        double g[2] = {f.gravity.x(), f.gravity.y()};
        if (vec2_input("gravity", g, "m/s^2: gravity (x, y); Earth is (0, -9.81)")) {
            f.gravity = Vec<2>(g[0], g[1]);
            changed = true;
        }
    } else {
        double g[3] = {f.gravity.x(), f.gravity.y(), f.gravity.z()};
        if (ImGui::InputScalarN("gravity", ImGuiDataType_Double, g, 3, nullptr, nullptr, "%.3g")) {
            f.gravity = Vec<3>(g[0], g[1], g[2]);
            changed = true;
        }
        tip("m/s^2: gravity (x, y, z); Earth is (0, -9.81, 0)");
    }
    changed |= real_slider("sigma", f.sigma, 0, 1, "N/m: surface tension (water-air 0.072)", false, "%.4f");
    changed |= real_slider("mu liquid", f.mu_liquid, 0, 10, "Pa s: liquid viscosity (water 0.001)", false, "%.4g");
    if (f.model == FluidModel::TwoPhase)
        changed |= real_slider("mu air", f.mu_air, 0, 1, "Pa s: air viscosity (air 1.8e-5)", false, "%.3g");
    return changed;
}

template bool fluid_widgets<2>(FluidParams<2>&, bool&);
template bool fluid_widgets<3>(FluidParams<3>&, bool&);

namespace {

void open_scene(GuiState& s, const std::string& path) {
    try {
        app::SceneConfig scene = app::load_scene(path);
        s.scene = scene;
        s.scene_path = s.loaded_path = path;
        fit_canvases(s);
        s.view3.fitted = false;  // a new domain: the 3D view fits it
        s.reset_requested = true;
        s.say("opened " + path);
    } catch (const std::exception& e) {
        s.say(e.what(), true);
    }
}

void save_scene(GuiState& s, const std::string& path) {
    try {
        const std::filesystem::path p(path);
        const std::string dir = p.parent_path().empty() ? "." : p.parent_path().string();
        const app::SceneConfig scene = scene_with_sketches(s, dir, p.stem().string());
        std::filesystem::create_directories(dir);
        std::ofstream out(path);
        out << app::scene_to_string(scene);
        if (!out) throw std::runtime_error("cannot write " + path);
        s.loaded_path = path;
        s.say("saved " + path + ((s.sketch.target_painted || s.sketch.source_painted) ? " (with its sketches beside it)" : ""));
    } catch (const std::exception& e) {
        s.say(e.what(), true);
    }
}

}  // namespace

void scene_panel(PanelContext& ctx) {
    GuiState& s = ctx.state;
    ImGui::InputText("file", &s.scene_path);
    tip("Scene file (.json, INTERFACE.md \"Scene files\"); relative paths in it resolve against its folder.");
    if (ImGui::Button("Open")) open_scene(s, s.scene_path);
    tip("Open the scene file and reset the simulation to it.");
    ImGui::SameLine();
    if (ImGui::Button("Save")) save_scene(s, s.scene_path);
    tip("Write the edited scene (every key, resolved) to the file; painted sketches are saved beside it as PNGs.");
    ImGui::SameLine();
    if (ImGui::Button("Reload")) s.reload_requested = true;
    tip("Read the scene last opened or saved again (the demo if none), dropping the edits, and reset.");

    section("grid");
    int n = s.scene.res[0];
    const bool three = s.scene.dim == 3;
    if (int_slider("resolution", n, 16, three ? 160 : 512,
                   three ? "cells along x (y and z follow the domain's aspect); applies at Reset"
                         : "cells along x (y follows the domain's aspect); applies at Reset")) {
        // Cells stay cubic (the parser requires it): the other sides are rounded to whole cells.
        const double h = s.scene.size[0] / n;
        s.scene.res[0] = n;
        for (size_t a = 1; a < s.scene.res.size(); ++a) {
            s.scene.res[a] = std::max(1, int(std::lround(s.scene.size[a] / h)));
            s.scene.size[a] = s.scene.res[a] * h;
        }
        s.needs_reset = true;
    }
    if (three)
        ImGui::Text("%d x %d x %d cells, h = %.4g m, domain %.3g x %.3g x %.3g m", s.scene.res[0], s.scene.res[1],
                    s.scene.res[2], s.scene.size[0] / s.scene.res[0], s.scene.size[0], s.scene.size[1], s.scene.size[2]);
    else
        ImGui::Text("%d x %d cells, h = %.4g m, domain %.3g x %.3g m", s.scene.res[0], s.scene.res[1],
                    s.scene.size[0] / s.scene.res[0], s.scene.size[0], s.scene.size[1]);

    section("fluid");
    if (three ? fluid_widgets(s.scene.d3.params.fluid, s.needs_reset) : fluid_widgets(s.scene.d2.params.fluid, s.needs_reset))
        s.live_dirty = true;

    section("pressure");
    static const char* const solvers[] = {"multigrid PCG", "MIC(0) PCG"};
    int solver = s.scene.d2.params.pressure.solver == PressureSolver::Mic0 ? 1 : 0;
    if (enum_combo("solver", solver, solvers, 2,
                   "the projection's linear solver: multigrid-preconditioned CG (the default, a few iterations) or "
                   "MIC(0)-preconditioned CG (the baseline, tens to hundreds); watch 'CG iterations' in the plots. "
                   "Applies at Reset.")) {
        for (PressureParams* p : {&s.scene.d2.params.pressure, &s.scene.d3.params.pressure})
            p->solver = solver == 1 ? PressureSolver::Mic0 : PressureSolver::Multigrid;
        s.needs_reset = true;
    }

    section("time");
    if (int_slider("frames", s.scene.time.frames, 1, 2000, "frames of the run; it lasts frames / fps seconds of simulated time"))
        s.needs_reset = true;
    double fps = s.scene.time.fps;
    if (real_slider("fps", fps, 1, 120, "frames per second of simulated time")) {
        s.scene.time.fps = fps;
        s.needs_reset = true;
    }
}

}  // namespace aq::gui
