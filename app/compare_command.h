// `aquaform compare SCENE --methods jump,potential,feedback [--out DIR]` (INTERFACE.md "Commands").
#pragma once
#include <string>
#include <vector>

namespace aq::app {

struct CompareOptions {
    std::string scene_path;
    std::vector<std::string> methods;  // jump | potential | feedback | none; an entry may hold a
                                       // comma-separated list ("jump,potential"), split here
    std::string out;                   // default: out/<scene name>_compare
    std::vector<std::string> sets;     // --set overrides applied to every run
    int frames = 0;                    // > 0: overrides time.frames
    bool quiet = false;                // no progress lines: stdout gets the table only
};

// The control.method words compare accepts, in the order the messages list them.
const std::vector<std::string>& compare_method_names();

// Runs the scene once per method into DIR/<method>/ and writes DIR/compare.png (2D), DIR/iou.png,
// DIR/compare.csv and DIR/compare.md. Returns the exit code: 0 when every run completed, 1 when
// at least one diverged (everything is still written), 130 / 143 when a run was interrupted (the
// methods run so far are tabulated). Throws InputError for bad input (before anything is written).
int run_compare(const CompareOptions& options);

}  // namespace aq::app
