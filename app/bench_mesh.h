// The bench's mesh case (INTERFACE.md "Benchmark output"): a mesh's signed distance on the grid,
// its hierarchical queries beside the brute-force sums they replace, timed in the same run.
#pragma once
#include <nlohmann/json_fwd.hpp>

#include <string>

namespace aq::app {

// sdf_<mesh>_<res>: mesh_sdf of `mesh_file` on res cells along its box's longest side (load and
// hierarchy included), and per point, on 2000 points around the mesh, the closest point through
// the hierarchy against every face, the winding number through the hierarchy against the exact
// sum. Fills out with ms_sdf, cells, band_cells, and {closest,winding}_us with their brute-force
// baselines. Returns false when the fast answers disagree with the brute force.
bool run_mesh_sdf_case(const std::string& mesh_file, int res, nlohmann::json& out);

// morph_1m: the mesh subdivided once (each triangle into four: about 11k vertices for Spot),
// twisted 120 degrees and stretched 1.5x, T = 30: about 10^6 unknowns. Fills ms_per_round (the
// mean over the rounds), rounds, unknowns and the worst volume error of both methods. False when
// the volume is not kept within 0.1 %.
bool run_morph_case(const std::string& mesh_file, nlohmann::json& out);

}  // namespace aq::app
