// `aquaform bench [--quick] [--json FILE]` (INTERFACE.md "Benchmark output"; docs/performance.md).
#pragma once
#include <string>

namespace aq::app {

struct BenchOptions {
    bool quick = false;   // the small cases only, in well under a minute
    std::string json;     // write the results here as well ("" = table only)
    std::string only;     // comma-separated case names to run ("" = all of the chosen set)
};

// Runs the benchmark cases: a short run of each step case (milliseconds per step by phase, the
// median over steps), then one cold-start solve of its last pressure system with our multigrid
// PCG, MIC(0)-PCG and Eigen's IC-CG side by side, the stencil apply's bandwidth and a STREAM-like
// triad. Prints a table; returns 0, or 1 if a solve failed to converge (everything is reported).
int run_bench(const BenchOptions& options);

}  // namespace aq::app
