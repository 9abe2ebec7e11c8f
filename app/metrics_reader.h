// Reading a run's metrics.csv back (INTERFACE.md "Output folder"): the columns that `compare` and
// `demo` draw and tabulate.
#pragma once
#include <string>
#include <vector>

namespace aq::app {

// One entry a row of metrics.csv, in file order; every vector has the same length. An empty field
// (metrics.csv's NaN), an unreadable one or a column the header lacks reads as NaN.
struct MetricsColumns {
    std::vector<double> t;               // s, at the end of the step
    std::vector<double> iou_target;
    std::vector<double> kinetic_energy;
};

// The columns t, iou_target and kinetic_energy of path, found by their header names. A missing or
// empty file gives no rows (a run that failed before its first step has nothing to read).
MetricsColumns read_metrics_csv(const std::string& path);

// The index of the entry of t closest to time (the first of equals), ignoring NaN; -1 when t has
// no finite entry.
int nearest_row(const std::vector<double>& t, double time);

}  // namespace aq::app
