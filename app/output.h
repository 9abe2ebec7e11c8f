// The output folder's text files (INTERFACE.md "Output folder"): atomic writes, metrics.csv, summary.json.
#pragma once
#include "scene.h"
#include "step_metrics.h"

#include <string>
#include <vector>

namespace aq::app {

// Writes text to DIR/.NAME.tmp and renames it to path, so no half-written file ever carries the
// final name. Throws ResourceError naming the path.
void write_text_atomic(const std::string& path, const std::string& text);

// Creates a folder with its parents; InputError naming it when that is impossible.
void make_dirs(const std::string& dir);

// "0001.png": output frame n (n >= 1), four digits.
std::string frame_file_name(int n, const std::string& extension);

// metrics.csv: the header of INTERFACE.md and one row a step; NaN is written as an empty field.
extern const char* const k_metrics_header;
std::string metrics_csv_row(const StepMetrics& m);
std::string metrics_csv(const std::vector<StepMetrics>& rows);

enum class RunStatus { Completed, Interrupted, Failed };

// What summary.json needs beyond the per-step metrics.
struct RunInfo {
    std::string name;
    int dim = 2;
    RunStatus status = RunStatus::Completed;
    std::string message;               // why the run stopped early; empty when completed
    int frames = 0;                    // output frames written
    double sim_time = 0;               // s reached
    double wall_s = 0;                 // whole run, set-up included
    double ms_setup = 0;               // one-time set-up: initial and target signed distances
    double initial_volume = 0;         // m^D
    bool has_target = false;
    double volume_ratio = 0;           // controlled volume / target volume after match_volume (0: no target)
    double damping = 0;                // 1/s, the control damping in use
};

// summary.json: INTERFACE.md's keys (iou_target null without a target), plus ms_setup, the
// per-phase totals in "ms_totals", the status and the run's identity.
Json summary_json(const std::vector<StepMetrics>& rows, const RunInfo& info);

}  // namespace aq::app
