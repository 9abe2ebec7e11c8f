// The "Plots" panel (SPEC §9's metrics, live and rolling) and the "Export" panel (PNG sequences of
// the clean frame, the very files `aquaform run` writes, or of the whole window).
#include "panels.h"
#include "widgets.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>

namespace aq::gui {

namespace {

struct Series {
    const char* name;
    std::vector<float> v;
    ImU32 colour;
};

// Several lines in one frame with a shared scale, and a legend: ImGui 1.86 has no ImPlot.
void multi_plot(const char* label, const std::vector<Series>& series, float height, const char* unit) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const float w = ImGui::GetContentRegionAvail().x;
    ImGui::InvisibleButton(label, ImVec2(w, height));
    float hi = 0;
    for (const Series& s : series)
        for (float x : s.v) hi = std::max(hi, x);
    if (!(hi > 0)) hi = 1;
    dl->AddRectFilled(p0, ImVec2(p0.x + w, p0.y + height), IM_COL32(30, 34, 40, 255));
    for (const Series& s : series) {
        const size_t n = s.v.size();
        for (size_t i = 1; i < n; ++i) {
            const float x0 = p0.x + w * float(i - 1) / float(std::max<size_t>(n - 1, 1));
            const float x1 = p0.x + w * float(i) / float(std::max<size_t>(n - 1, 1));
            dl->AddLine(ImVec2(x0, p0.y + height * (1 - s.v[i - 1] / hi)), ImVec2(x1, p0.y + height * (1 - s.v[i] / hi)),
                        s.colour);
        }
    }
    char top[64];
    std::snprintf(top, sizeof top, "%s  max %.3g %s", label, hi, unit);
    dl->AddText(ImVec2(p0.x + 4, p0.y + 2), IM_COL32(220, 220, 220, 255), top);
    float x = p0.x + 4;
    for (const Series& s : series) {
        dl->AddText(ImVec2(x, p0.y + height - 15), s.colour, s.name);
        x += ImGui::CalcTextSize(s.name).x + 10;
    }
}

void line_plot(const char* label, const std::vector<float>& v, const char* format, const char* tip_text) {
    char overlay[96];
    if (v.empty() || std::isnan(v.back())) std::snprintf(overlay, sizeof overlay, "%s: -", label);
    else std::snprintf(overlay, sizeof overlay, format, label, double(v.back()));
    const auto [lo, hi] = v.empty() ? std::pair<float, float>{0, 1} : std::pair<float, float>{*std::min_element(v.begin(), v.end()),
                                                                                              *std::max_element(v.begin(), v.end())};
    ImGui::PlotLines("##plot", v.data(), int(v.size()), 0, overlay, lo, hi > lo ? hi : lo + 1,
                     ImVec2(ImGui::GetContentRegionAvail().x, 38));
    tip(tip_text);
}

}  // namespace

void plots_panel(PanelContext& ctx) {
    PlotHistory& h = ctx.state.plots;
    if (h.session != ctx.status.session) {  // a new simulation starts new plots
        h.steps.clear();
        h.seen = 0;
        h.session = ctx.status.session;
    }
    h.seen = ctx.worker.metrics_since(h.seen, h.steps);
    if (int(h.steps.size()) > 4 * h.window) h.steps.erase(h.steps.begin(), h.steps.end() - h.window);
    const size_t first = h.steps.size() > size_t(h.window) ? h.steps.size() - size_t(h.window) : 0;
    const auto pick = [&](auto f) {
        std::vector<float> v;
        for (size_t i = first; i < h.steps.size(); ++i) v.push_back(float(f(h.steps[i])));
        return v;
    };
    ImGui::PushID("plots");
    std::vector<float> iou = pick([](const StepMetrics& m) { return m.iou_target; });
    if (!iou.empty() && std::isnan(iou.back())) iou.clear();  // no target: "IoU: -"
    for (float& x : iou)
        if (std::isnan(x)) x = 0;  // steps before a target was painted
    const struct {
        const char* label;
        std::vector<float> values;
        const char* format;
        const char* tip;
    } lines[] = {
        {"IoU", std::move(iou), "%s %.4f", "Intersection over union of the liquid (or the bubbles' air) with the target (SPEC §9)"},
        {"volume error", pick([](const StepMetrics& m) { return m.volume_error_pct; }), "%s %.3f %%",
         "Liquid volume relative to the start, per cent"},
        {"kinetic energy", pick([](const StepMetrics& m) { return m.kinetic_energy; }), "%s %.3g J",
         "sum 1/2 rho |u|^2 h^2 (J per metre of depth)"},
        {"CG iterations", pick([](const StepMetrics& m) { return m.cg_iters; }), "%s %.0f",
         "Iterations of the pressure solve(s) of a step"},
        {"max divergence", pick([](const StepMetrics& m) { return m.max_div; }), "%s %.2g 1/s",
         "Largest |div u| over the pressure unknowns after the projection"},
    };
    for (const auto& l : lines) {
        ImGui::PushID(l.label);
        line_plot(l.label, l.values, l.format, l.tip);
        ImGui::PopID();
    }
    multi_plot("step time",
               {{"advect", pick([](const StepMetrics& m) { return m.ms_advect; }), IM_COL32(110, 190, 255, 255)},
                {"reinit", pick([](const StepMetrics& m) { return m.ms_reinit; }), IM_COL32(120, 220, 120, 255)},
                {"control", pick([](const StepMetrics& m) { return m.ms_control; }), IM_COL32(255, 140, 60, 255)},
                {"solve", pick([](const StepMetrics& m) { return m.ms_solve; }), IM_COL32(240, 80, 80, 255)},
                {"total", pick([](const StepMetrics& m) { return m.ms_total; }), IM_COL32(230, 230, 230, 255)}},
               70, "ms");
    tip("Wall time of each step by phase, milliseconds");
    ImGui::PopID();
}

void export_panel(PanelContext& ctx) {
    GuiState& s = ctx.state;
    ExportState& e = s.exports;
    ImGui::BeginDisabled(e.running);
    ImGui::InputText("folder", &e.dir);
    tip("Clean frames go to FOLDER/frames/NNNN.png (as `aquaform run` names them), window frames to FOLDER/window/NNNN.png.");
    ImGui::SliderInt("every", &e.every, 1, 30, "%d frames");
    tip("Write every n-th simulation frame");
    ImGui::Checkbox("clean frames", &e.clean);
    tip("The rendered frame alone, exactly the PNG a headless run writes");
    ImGui::SameLine();
    ImGui::Checkbox("window", &e.window);
    tip("The whole window, overlays and panels included (the simulation waits for each capture)");
    ImGui::EndDisabled();
    if (!e.running) {
        const bool start = ImGui::Button("Start export");
        if (start && !e.clean && !e.window) s.say("tick clean frames or window (or both) to export", true);
        if (start && (e.clean || e.window)) {
            if (e.clean) ctx.worker.export_clean(e.dir, e.every);
            if (e.window) ctx.worker.hold_for_window(e.every);
            e.window_written = 0;
            e.running = true;
            s.say("exporting to " + e.dir + (ctx.status.playing ? "" : "; press Play"));
        }
        tip("Frames that land from now on are written");
    } else {
        // The worker stops a clean export whose folder cannot be written (its error says why).
        if (e.clean && ctx.status.clean_export_dir.empty() && !e.window) e.running = false;
        if (ImGui::Button("Stop export")) {
            ctx.worker.export_clean("", 1);
            ctx.worker.hold_for_window(0);
            e.running = false;
            s.say("export stopped");
        }
        const int total = std::max(1, ctx.status.n_frames / std::max(1, e.every));
        const int written = std::max(ctx.status.clean_frames_written, e.window_written);
        char text[64];
        std::snprintf(text, sizeof text, "%d / %d frames", written, total);
        ImGui::ProgressBar(float(written) / float(total), ImVec2(-1, 0), text);
        ImGui::Text("clean %d, window %d", ctx.status.clean_frames_written, e.window_written);
    }
}

}  // namespace aq::gui
