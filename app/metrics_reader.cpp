// Reading metrics.csv back (metrics_reader.h).
#include "metrics_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace aq::app {

namespace {

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

double field_value(const std::string& s) {
    if (s.empty()) return k_nan;  // metrics.csv writes NaN as an empty field
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    return end == s.c_str() ? k_nan : v;
}

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    return fields;
}

}  // namespace

MetricsColumns read_metrics_csv(const std::string& path) {
    MetricsColumns out;
    std::ifstream in(path, std::ios::binary);
    std::string line;
    if (!in || !std::getline(in, line)) return out;
    const std::vector<std::string> header = split_csv_line(line);
    auto column = [&](const std::string& name) {
        const auto it = std::find(header.begin(), header.end(), name);
        return it == header.end() ? -1 : int(it - header.begin());
    };
    const int c_t = column("t"), c_iou = column("iou_target"), c_ke = column("kinetic_energy");
    auto at = [](const std::vector<std::string>& row, int c) {
        return c >= 0 && c < int(row.size()) ? field_value(row[size_t(c)]) : k_nan;
    };
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const std::vector<std::string> row = split_csv_line(line);
        out.t.push_back(at(row, c_t));
        out.iou_target.push_back(at(row, c_iou));
        out.kinetic_energy.push_back(at(row, c_ke));
    }
    return out;
}

int nearest_row(const std::vector<double>& t, double time) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < t.size(); ++k) {
        const double d = std::abs(t[k] - time);
        if (std::isfinite(d) && d < best_d) {
            best_d = d;
            best = int(k);
        }
    }
    return best;
}

}  // namespace aq::app
