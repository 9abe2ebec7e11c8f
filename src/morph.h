// The volume-preserving morph between keyframe shapes (second paper §4; SPEC §6), in 2D (closed
// polylines) and 3D (triangle meshes) on SimplexMesh<D>.
#pragma once
#include "simplex_mesh.h"

#include <string>
#include <vector>

namespace aq {

// A velocity constraint: vertex `vertex` moves by `v` from frame `frame` to frame + 1 (mesh units
// per frame; frames count over the whole sequence, keyframe 0 is frame 0).
template <int D> struct MorphVelocity {
    int frame = 0;
    int vertex = 0;
    Vec<D> v = Vec<D>::Zero();
};

template <int D> struct MorphOptions {
    int inbetweens = 30;                 // T in-between frames per gap of two keyframes
    double tolerance = 1e-4;             // stop when every frame's volume is within this fraction of its goal
    int max_rounds = 6;                  // re-linearization rounds at most
    std::vector<int> pins;               // vertices that follow the keyframes linearly (stay put when they agree)
    std::vector<MorphVelocity<D>> velocities;
};

template <int D> struct MorphResult {
    std::vector<SimplexMesh<D>> frames;  // (keys - 1) (T + 1) + 1 frames; keyframe k is frame k (T + 1)
    std::vector<double> goal_volume;     // per frame: the keyframes' volumes spread linearly over each gap
    int rounds = 0;
    double worst_error = 0;              // max over frames of |V - goal| / |goal|
    std::vector<double> ms_rounds;       // wall time of each round
    std::vector<double> round_errors;    // worst_error after each round
};

// Why keyframes cannot be morphed: different vertex or face counts, different connectivity, an
// open or degenerate keyframe, zero volume. what() is one line that says which and gives both counts.
struct MorphError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Checks the keyframes (MorphError) and solves SPEC §6: minimize the sum of the squared
// accelerations of every vertex over all frames, subject to each interval's volume change (T
// constrained intervals per gap, the constraint linearized on the interval's midpoint shape: in
// the first round from each face's rotation between its keyframes, by polar decomposition and
// slerp, then from the previous round), pinned vertices eliminated and velocity constraints as
// extra multipliers. The time matrix (second differences over the in-between frames, one row
// per frame) is the same for every vertex and coordinate: it is factored once (Cholesky) and
// applied to all D V columns; the multipliers come from the Schur complement, one row per
// constraint.
template <int D> MorphResult<D> morph_volume(const std::vector<SimplexMesh<D>>& keys, const MorphOptions<D>& options);

// Each frame's goal volume (area in 2D): the keyframes' volumes spread linearly over each gap of
// `inbetweens` frames, the frame layout of morph_volume and morph_linear.
template <int D> std::vector<double> morph_goal_volumes(const std::vector<SimplexMesh<D>>& keys, int inbetweens);

// Linear interpolation of the vertices between the keyframes, the same frame layout (the baseline).
template <int D> std::vector<SimplexMesh<D>> morph_linear(const std::vector<SimplexMesh<D>>& keys, int inbetweens);

// The keyframes' check alone (the same MorphError messages; `names` label them, may be empty).
template <int D> void check_keyframes(const std::vector<SimplexMesh<D>>& keys, const std::vector<std::string>& names = {});

}  // namespace aq
