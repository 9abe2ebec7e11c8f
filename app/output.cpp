// The output folder's text files: atomic writes, metrics.csv rows, summary.json (INTERFACE.md).
#include "output.h"

#include "atomic_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#ifndef AQ_VERSION
#define AQ_VERSION "unknown"
#endif

namespace aq::app {

namespace fs = std::filesystem;

void write_text_atomic(const std::string& path, const std::string& text) {
    try {
        write_atomically(path, [&](const std::string& tmp) {
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            out.write(text.data(), std::streamsize(text.size()));
            out.close();
            return bool(out);
        });
    } catch (const std::runtime_error& e) {
        throw ResourceError(e.what());
    }
}

void make_dirs(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw InputError("--out '" + dir + "': cannot create the output folder (" +
                         (ec ? ec.message() : std::string("a file of that name exists")) + ")");
}

std::string frame_file_name(int n, const std::string& extension) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%04d.", n);
    return buf + extension;
}

const char* const k_metrics_header =
    "step,t,dt,volume,volume_error_pct,iou_target,shape_error,max_div,cg_iters,cg_residual,kinetic_energy,"
    "ms_advect,ms_reinit,ms_control,ms_solve,ms_tracker,ms_total,theta_clamps,max_speed";

namespace {

// Enough digits to reproduce t and dt; NaN (no target, nothing measured) stays an empty field.
void append(std::string& row, double v, const char* format = "%.9g") {
    row += ',';
    if (std::isnan(v)) return;
    char buf[40];
    std::snprintf(buf, sizeof buf, format, v);
    row += buf;
}

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

const char* status_word(RunStatus s) {
    switch (s) {
    case RunStatus::Completed: return "completed";
    case RunStatus::Interrupted: return "interrupted";
    case RunStatus::Failed: return "failed";
    }
    return "failed";
}

}  // namespace

std::string metrics_csv_row(const StepMetrics& m) {
    std::string row = std::to_string(m.step);
    append(row, m.t, "%.12g");
    append(row, m.dt, "%.12g");
    append(row, m.volume);
    append(row, m.volume_error_pct);
    append(row, m.iou_target);
    append(row, m.shape_error);
    append(row, m.max_div);
    row += "," + std::to_string(m.cg_iters);
    append(row, m.cg_residual);
    append(row, m.kinetic_energy);
    for (double ms : {m.ms_advect, m.ms_reinit, m.ms_control, m.ms_solve, m.ms_tracker, m.ms_total})
        append(row, ms, "%.4f");
    // Beyond INTERFACE.md's list: the free-surface crossings clamped to min_theta (SPEC §2 asks to
    // count them) and the largest liquid speed.
    row += "," + std::to_string(m.theta_clamps);
    append(row, m.max_speed);
    return row;
}

std::string metrics_csv(const std::vector<StepMetrics>& rows) {
    std::string text = std::string(k_metrics_header) + "\n";
    text.reserve(text.size() + rows.size() * 160);
    for (const auto& m : rows) text += metrics_csv_row(m) + "\n";
    return text;
}

Json summary_json(const std::vector<StepMetrics>& rows, const RunInfo& info) {
    double advect = 0, reinit = 0, control = 0, solve = 0, tracker = 0, total = 0, max_div = 0, cg_iters = 0;
    double ke_peak = 0;
    for (const auto& m : rows) {
        ke_peak = std::max(ke_peak, m.kinetic_energy);
        advect += m.ms_advect;
        reinit += m.ms_reinit;
        control += m.ms_control;
        solve += m.ms_solve;
        tracker += m.ms_tracker;
        total += m.ms_total;
        max_div = std::max(max_div, m.max_div);
        cg_iters += m.cg_iters;
    }
    const double n = double(rows.size());
    const StepMetrics* last = rows.empty() ? nullptr : &rows.back();
    Json j;
    j["name"] = info.name;
    j["dim"] = info.dim;
    j["status"] = status_word(info.status);
    if (!info.message.empty()) j["message"] = info.message;
    j["version"] = AQ_VERSION;
    j["frames"] = info.frames;
    j["steps"] = rows.size();
    j["sim_time"] = info.sim_time;
    j["wall_s"] = info.wall_s;
    j["iou_target"] = info.has_target && last ? number_or_null(last->iou_target) : Json(nullptr);
    j["shape_error"] = info.has_target && last ? number_or_null(last->shape_error) : Json(nullptr);
    j["volume_initial"] = info.initial_volume;
    j["volume"] = last ? number_or_null(last->volume) : Json(info.initial_volume);
    j["volume_error_pct"] = last ? number_or_null(last->volume_error_pct) : Json(0.0);
    j["max_div"] = rows.empty() ? Json(nullptr) : number_or_null(max_div);  // worst step of the run
    j["mean_cg_iters"] = rows.empty() ? Json(nullptr) : Json(cg_iters / n);
    j["kinetic_energy"] = last ? number_or_null(last->kinetic_energy) : Json(0.0);
    j["kinetic_energy_peak"] = number_or_null(ke_peak);  // "at rest": kinetic_energy well under this
    if (info.has_target) {
        j["volume_ratio"] = info.volume_ratio;           // SPEC §3: reported whatever match_volume did
        j["damping"] = info.damping;
    }
    j["ms_per_step"] = rows.empty() ? Json(nullptr) : Json(total / n);
    j["control_cost_pct"] = total > 0 ? Json(100 * control / total) : Json(0.0);
    j["ms_setup"] = info.ms_setup;
    j["ms_totals"] = {{"advect", advect}, {"reinit", reinit}, {"control", control},
                      {"solve", solve},   {"tracker", tracker}, {"total", total}};
    return j;
}

}  // namespace aq::app
