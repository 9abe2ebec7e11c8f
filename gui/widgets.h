// Parameter widgets of the panels: a Dear ImGui control bound to one field of a parameter struct,
// with a tooltip that gives the meaning and the unit (issue #5: tooltips on every parameter).
#pragma once
#include <optional>

namespace aq::gui {

// Each returns true when the user changed the value this frame.
bool real_slider(const char* label, double& v, double lo, double hi, const char* tip, bool log = false,
                 const char* format = "%.4g");
bool int_slider(const char* label, int& v, int lo, int hi, const char* tip);
// An optional value: a checkbox "auto"/"none" (off: std::nullopt) and the slider when on.
bool optional_slider(const char* label, std::optional<double>& v, double lo, double hi, double fallback,
                     const char* off_text, const char* tip, bool log = false);
// A combo over an enum whose values are 0..n-1 in the order of `names`.
bool enum_combo(const char* label, int& v, const char* const* names, int n, const char* tip);
template <class E> bool enum_combo(const char* label, E& e, const char* const* names, int n, const char* tip) {
    int v = static_cast<int>(e);
    if (!enum_combo(label, v, names, n, tip)) return false;
    e = static_cast<E>(v);
    return true;
}
bool vec2_input(const char* label, double* xy, const char* tip);
// A heading line between groups of widgets (ImGui 1.86 has no SeparatorText).
void section(const char* title);
// The tooltip of the last item.
void tip(const char* text);

}  // namespace aq::gui
