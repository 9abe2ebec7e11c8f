// Parameter widgets with tooltips (gui/widgets.h).
#include "widgets.h"

#include <imgui.h>

namespace aq::gui {

void tip(const char* text) {
    if (text && ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30);
        ImGui::TextUnformatted(text);
        ImGui::PopTextWrapPos();
        ImGui::EndTooltip();
    }
}

void section(const char* title) {
    ImGui::Spacing();
    ImGui::TextDisabled("%s", title);
    ImGui::Separator();
}

bool real_slider(const char* label, double& v, double lo, double hi, const char* tip_text, bool log, const char* format) {
    // A scene may hold a value beyond the usual range (sigma 24.5 in the rising-bubble benchmark):
    // the range grows to hold it rather than clamp it at the first drag.
    if (v > hi) hi = 1.5 * v;
    if (v < lo) lo = v < 0 ? 1.5 * v : v;
    const ImGuiSliderFlags flags = log ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None;
    const bool changed = ImGui::SliderScalar(label, ImGuiDataType_Double, &v, &lo, &hi, format, flags);
    tip(tip_text);
    return changed;
}

bool int_slider(const char* label, int& v, int lo, int hi, const char* tip_text) {
    const bool changed = ImGui::SliderInt(label, &v, lo, hi);
    tip(tip_text);
    return changed;
}

bool optional_slider(const char* label, std::optional<double>& v, double lo, double hi, double fallback,
                     const char* off_text, const char* tip_text, bool log) {
    ImGui::PushID(label);
    bool on = v.has_value();
    bool changed = ImGui::Checkbox("##on", &on);
    tip(tip_text);
    if (changed) v = on ? std::optional<double>(fallback) : std::nullopt;
    ImGui::SameLine();
    if (v) {
        changed |= real_slider(label, *v, lo, hi, tip_text, log);
    } else {
        ImGui::TextDisabled("%s: %s", label, off_text);
        tip(tip_text);
    }
    ImGui::PopID();
    return changed;
}

bool enum_combo(const char* label, int& v, const char* const* names, int n, const char* tip_text) {
    const bool changed = ImGui::Combo(label, &v, names, n);
    tip(tip_text);
    return changed;
}

bool vec2_input(const char* label, double* xy, const char* tip_text) {
    const bool changed = ImGui::InputScalarN(label, ImGuiDataType_Double, xy, 2, nullptr, nullptr, "%.3g");
    tip(tip_text);
    return changed;
}

}  // namespace aq::gui
