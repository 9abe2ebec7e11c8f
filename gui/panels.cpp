// The side bar's tabs, in order (gui/panels.h).
#include "panels.h"

namespace aq::gui {

const std::vector<Panel>& panels() {
    static const std::vector<Panel> list{
        {"Scene", scene_panel},
        {"GFM jump", control_panel},
        {"Sketch", sketch_panel},
        {"Morph", morph_panel},
        {"Export", export_panel},
    };
    return list;
}

}  // namespace aq::gui
