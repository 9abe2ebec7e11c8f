// The GUI's panels: free functions over the parameter structs (ARCHITECTURE.md: the GUI never owns
// simulation data). A panel edits GuiState (the scene being edited, view and export settings) and
// sends commands to the worker; the main loop turns requests (reset, reload) into actions.
#pragma once
#include "gui_state.h"
#include "sim_worker.h"

#include <vector>

namespace aq::gui {

struct PanelContext {
    GuiState& state;
    SimWorker& worker;
    const Snapshot& snapshot;
    const WorkerStatus& status;
};

struct Panel {
    const char* title;
    void (*draw)(PanelContext&);
};

// The tabs of the side bar, in order (the Morph, Relaxed and Waves panels will join them).
const std::vector<Panel>& panels();

void scene_panel(PanelContext& ctx);    // panel_scene.cpp
void control_panel(PanelContext& ctx);  // panel_control.cpp: "GFM jump"
void sketch_panel(PanelContext& ctx);   // panel_sketch.cpp
void morph_panel(PanelContext& ctx);    // panel_morph.cpp
void export_panel(PanelContext& ctx);   // panel_output.cpp
void plots_panel(PanelContext& ctx);    // panel_output.cpp: always shown under the tabs

// Widgets over one struct each; true when a value changed. needs_reset is set when the change
// takes effect only when the simulation is built again.
template <int D> bool fluid_widgets(FluidParams<D>& f, bool& needs_reset);
bool control_widgets(ControlParams& c, GfmVariant& gfm, bool& needs_reset);

}  // namespace aq::gui
