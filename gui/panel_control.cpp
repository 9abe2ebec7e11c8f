// The "GFM jump" panel: SPEC §3's control parameters (the first paper's pressure jump and the
// external-force baselines of §3.2), with what the solver reports about them.
#include "panels.h"
#include "widgets.h"

#include <imgui.h>

namespace aq::gui {

bool control_widgets(ControlParams& c, GfmVariant& gfm, bool& needs_reset) {
    static const char* const methods[] = {"jump (GFM pressure jump)", "potential (force baseline)",
                                          "feedback (force baseline)", "none"};
    static const char* const phases[] = {"liquid", "air (bubble mode)"};
    static const char* const laws[] = {"linear", "negative tension"};
    static const char* const matches[] = {"source (scale the source)", "target (level the target)", "off"};
    static const char* const variants[] = {"variable", "classic", "modified"};
    bool changed = false;
    changed |= enum_combo("method", c.method, methods, 4,
                          "jump: J = k d across the liquid-air interface, inside the GFM projection (SPEC §3).\n"
                          "potential: f = -k_ext max(phiT,0) grad phiT (Hong & Kim 2004).\n"
                          "feedback: f = -k_s phiT grad phiT - k_v u near the interface (Shi & Yu 2005).");
    if (enum_combo("phase", c.phase, phases, 2,
                   "What is controlled: the liquid, or (two-phase only) the enclosed air bubbles. Applies at Reset."))
        needs_reset = changed = true;
    section("jump law");
    changed |= real_slider("k_out", c.k_out, 10, 1e7, "Pa/m: J = k_out d where the surface lies outside the target (d > 0)", true);
    changed |= enum_combo("inside law", c.inside_law, laws, 2,
                          "linear: J = k_in d inside the target.\n"
                          "negative tension: J = -sigma_c kappa inside (capped at k_in h).");
    changed |= real_slider("k_in", c.k_in, 10, 1e7, "Pa/m: J = k_in d where the surface lies inside the target (d <= 0)", true);
    if (c.inside_law == InsideLaw::NegativeTension)
        changed |= real_slider("sigma_c", c.sigma_c, 0, 10, "N/m: the negative tension inside the target");
    changed |= optional_slider("j_max", c.j_max, 1, 1e6, 1e4, "none",
                               "Pa: clamp of |J_control| (off: no clamp, SPEC §3's default)", true);
    changed |= real_slider("ramp", c.ramp_time, 0, 2, "s: the gains ramp in linearly over this time");
    changed |= optional_slider("damping", c.damping, 0, 100, 5, "auto sqrt(k/(rho L))",
                               "1/s: velocity damping of the controlled fluid (auto: SPEC §3's sqrt(k_out/(rho L)))");
    if (enum_combo("match volume", c.match_volume, matches, 3,
                   "Applied once, at Reset: scale the source to the target's volume, or level the target to the "
                   "liquid's volume (SPEC §3)."))
        needs_reset = changed = true;
    section("ghost fluid method");
    changed |= enum_combo("GFM variant", gfm, variants, 3,
                          "Two-phase only (SPEC §2): variable-density GFM, classic (Liu et al. 2000), or modified "
                          "(uses the last step's [p_x]; can misbehave).");
    section("baselines' gains");
    changed |= real_slider("k_ext", c.k_ext, 0, 1e4, "1/s^2: potential-field baseline gain", true);
    changed |= real_slider("k_s", c.k_s, 0, 1e4, "1/s^2: feedback baseline's spring gain", true);
    changed |= real_slider("k_v", c.k_v, 0, 100, "1/s: feedback baseline's velocity damping");
    return changed;
}

void control_panel(PanelContext& ctx) {
    GuiState& s = ctx.state;
    if (!s.scene.has_target() && !s.sketch.target_painted)
        ImGui::TextColored(ImVec4(0.9f, 0.6f, 0.2f, 1), "No target: paint one (Sketch) or open a scene with one.");
    GfmVariant& gfm = s.scene.dim == 3 ? s.scene.d3.params.fluid.gfm : s.scene.d2.params.fluid.gfm;
    if (control_widgets(s.scene.control, gfm, s.needs_reset)) s.live_dirty = true;
    section("in use");
    const Snapshot& snap = ctx.snapshot;
    ImGui::Text("control %s, damping %.3g 1/s", snap.control_active ? "active" : "off", snap.damping);
    tip("The damping rate the solver uses now (1/s).");
    if (snap.volume_ratio > 0) {
        ImGui::Text("volume ratio %.4f", snap.volume_ratio);
        tip("Controlled volume over target volume after match volume (1 = the liquid can fill the target exactly).");
    }
    if (!snap.gravity_note.empty()) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextColored(ImVec4(0.9f, 0.6f, 0.2f, 1), "gravity: %s", snap.gravity_note.c_str());
        ImGui::PopTextWrapPos();
    }
    std::vector<std::string> warnings = app::scene_warnings(s.scene);
    warnings.insert(warnings.end(), snap.limits.begin(), snap.limits.end());
    for (const std::string& w : warnings) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextColored(ImVec4(0.9f, 0.6f, 0.2f, 1), "warning: %s", w.c_str());
        ImGui::PopTextWrapPos();
    }
}

}  // namespace aq::gui
