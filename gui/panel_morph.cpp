// The "Morph" panel: keyframe files (or, in 2D, the painted source and target canvases), T and
// the method; the morph (src/morph.h) runs off the window's thread; its frames play in the view
// and both methods' volume errors are plotted per frame (second paper §4).
#include "panels.h"
#include "widgets.h"

#include "contour_keyframes.h"
#include "mesh_io.h"
#include "morph.h"
#include "obj_io.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace aq::gui {

namespace {

template <int D> MorphResultView run(const std::vector<SimplexMesh<D>>& keys, int T, bool volume, int rounds) {
    MorphResultView v;
    v.dim = D;
    try {
        check_keyframes(keys);
        const std::vector<SimplexMesh<D>> lin = morph_linear(keys, T);
        std::vector<SimplexMesh<D>> frames = lin;
        const std::vector<double> goal = morph_goal_volumes(keys, T);
        if (volume) {
            MorphOptions<D> o;
            o.inbetweens = T;
            o.max_rounds = rounds;
            MorphResult<D> r = morph_volume(keys, o);
            v.rounds = r.rounds;
            for (double m : r.ms_rounds) v.ms_round += m / double(r.ms_rounds.size());
            frames = std::move(r.frames);
        }
        for (size_t f = 0; f < frames.size(); ++f) {
            v.error_pct.push_back(float(100 * (frames[f].signed_volume() / goal[f] - 1)));
            v.linear_error_pct.push_back(float(100 * (lin[f].signed_volume() / goal[f] - 1)));
        }
        if constexpr (D == 2) v.frames2 = std::move(frames);
        else v.frames3 = std::move(frames);
    } catch (const std::exception& e) {
        v.error = e.what();
    }
    return v;
}


}  // namespace

void morph_panel(PanelContext& ctx) {
    GuiState& s = ctx.state;
    MorphState& m = s.morph;
    ImGui::PushTextWrapPos(0);
    ImGui::TextUnformatted("Keyframes with the same connectivity (aquaform keyframes makes them from one mesh); the morph "
                           "keeps every frame's volume where linear interpolation loses it.");
    ImGui::PopTextWrapPos();
    section("keyframes");
    for (size_t k = 0; k < m.keys.size(); ++k) {
        ImGui::PushID(int(k));
        ImGui::InputText(("key " + std::to_string(k)).c_str(), &m.keys[k]);
        ImGui::PopID();
    }
    tip("OBJ files: 3D triangle meshes, or 2D closed polylines ('l' lines)");
    if (ImGui::SmallButton("+ keyframe")) m.keys.emplace_back();
    ImGui::SameLine();
    if (m.keys.size() > 2 && ImGui::SmallButton("- keyframe")) m.keys.pop_back();
    const bool can_canvas = s.scene.dim == 2 && s.sketch.source_painted && s.sketch.target_painted;
    if (s.scene.dim == 2) {
        ImGui::SameLine();
        if (ImGui::SmallButton("from the canvases")) {
            if (!can_canvas) {
                s.say("paint both a source and a target in the Sketch tab first", true);
            } else {
                try {
                    const Vec<2> size(s.scene.size[0], s.scene.size[1]);
                    const SimplexMesh<2> a = sim2d::picture_outline(s.sketch.source.coverage(), size, 200);
                    const SimplexMesh<2> b = sim2d::matched_to(a, sim2d::picture_outline(s.sketch.target.coverage(), size, 200));
                    const std::string dir = (std::filesystem::temp_directory_path() / "aquaform-morph-keys").string();
                    std::filesystem::create_directories(dir);
                    // Written as OBJ polylines, so the keyframes can also be morphed headless.
                    sim3d::write_obj(dir + "/source.obj", a);
                    sim3d::write_obj(dir + "/target.obj", b);
                    m.keys = {dir + "/source.obj", dir + "/target.obj"};
                    s.say("keyframes: the painted source and target, 200 vertices each (" + dir + ")");
                } catch (const std::exception& e) {
                    s.say(std::string("keyframes from the canvases: ") + e.what(), true);
                }
            }
        }
        tip("The outlines of the painted source (key 0) and target (key 1), matched vertex to vertex");
    }
    section("morph");
    int_slider("in-betweens", m.inbetweens, 1, 120, "frames between two keyframes");
    static const char* const methods[] = {"volume-preserving", "linear interpolation"};
    enum_combo("method", m.method, methods, 2, "volume: SPEC §6, the second paper's morph; linear: vertices interpolated");
    if (m.method == 0) int_slider("rounds", m.max_rounds, 1, 10, "re-linearization rounds at most (they stop once every frame is within 0.01 %)");
    const bool busy = m.job.valid();
    if (ImGui::Button(busy ? "computing ..." : "Morph") && !busy) {
        const std::vector<std::string> keys = m.keys;
        const int T = m.inbetweens;
        const bool volume = m.method == 0;
        const int rounds = m.max_rounds;
        m.job = std::async(std::launch::async, [keys, T, volume, rounds]() {
            MorphResultView bad;
            try {
                for (const std::string& k : keys)
                    if (!std::filesystem::is_regular_file(k)) throw std::runtime_error("'" + k + "': no such file");
                if (sim3d::holds_polylines(keys.front())) {
                    std::vector<SimplexMesh<2>> k2;
                    for (const std::string& k : keys) k2.push_back(sim3d::load_polylines(k));
                    return run<2>(k2, T, volume, rounds);
                }
                std::vector<SimplexMesh<3>> k3;
                for (const std::string& k : keys) k3.push_back(sim3d::load_mesh(k));
                return run<3>(k3, T, volume, rounds);
            } catch (const std::exception& e) {
                bad.error = e.what();
            }
            return bad;
        });
    }
    tip("Compute the in-betweens (off the window's thread)");
    if (m.job.valid() && m.job.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        m.result = m.job.get();
        ++m.generation;
        m.frame = 0;
        if (!m.result->error.empty()) {
            s.say("morph: " + m.result->error, true);
        } else {
            m.show = true;
            s.view3.fitted = false;  // the 3D view frames the morph's box
        }
    }
    if (!m.result || !m.result->error.empty()) return;
    const MorphResultView& r = *m.result;
    const int n = int(r.error_pct.size());
    if (r.rounds > 0) ImGui::Text("%d frames, %d rounds, %.0f ms a round", n, r.rounds, r.ms_round);
    else ImGui::Text("%d frames by linear interpolation", n);
    if (r.dim != (ctx.snapshot.serial ? ctx.snapshot.dim : s.scene.dim)) {
        ImGui::TextDisabled("a %dD morph shows in a %dD scene's view", r.dim, r.dim);
        m.show = false;
    } else if (ImGui::Checkbox("show in the view", &m.show)) {
        s.view3.fitted = false;  // the 3D view frames the morph's box, or the domain again
    }
    tip("The morph frame replaces the liquid in the view (the simulation goes on behind it)");
    ImGui::SameLine();
    ImGui::Checkbox("play", &m.play);
    if (m.play && ImGui::GetTime() - m.last_advance > 1.0 / 30) {
        m.frame = (m.frame + 1) % n;
        m.last_advance = ImGui::GetTime();
    }
    ImGui::SliderInt("frame", &m.frame, 0, n - 1);
    section("volume per frame, % from the goal");
    float lo = 0, hi = 0;
    for (int f = 0; f < n; ++f) {
        lo = std::min({lo, r.error_pct[size_t(f)], r.linear_error_pct[size_t(f)]});
        hi = std::max({hi, r.error_pct[size_t(f)], r.linear_error_pct[size_t(f)]});
    }
    const float pad = std::max(0.01f, 0.05f * (hi - lo));
    char label[64];
    std::snprintf(label, sizeof label, "morph, worst %.3g %%", double(*std::max_element(r.error_pct.begin(), r.error_pct.end(),
                                                                                        [](float a, float b) { return std::abs(a) < std::abs(b); })));
    ImGui::PlotLines("##morph", r.error_pct.data(), n, 0, label, lo - pad, hi + pad, ImVec2(-1, 34));
    std::snprintf(label, sizeof label, "linear, worst %.3g %%", double(*std::max_element(r.linear_error_pct.begin(), r.linear_error_pct.end(),
                                                                                         [](float a, float b) { return std::abs(a) < std::abs(b); })));
    ImGui::PlotLines("##linear", r.linear_error_pct.data(), n, 0, label, lo - pad, hi + pad, ImVec2(-1, 34));
}

}  // namespace aq::gui
