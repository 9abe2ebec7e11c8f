// A scene's sources and targets as signed distances on the grid, and the control's set-up
// (SPEC.md §3 volume matching, §4 targets and sources).
#pragma once
#include "scene.h"

namespace aq::app {

// The union of the items in order, each subtracted one cut away (as shapes_sdf does), in metres,
// negative inside. Picture items go through sim2d (SPEC §4), mesh items through mesh_sdf (exact
// near the surface, inside by the winding number); their errors become InputErrors that name
// `key` ("source" or "target") and the file, and what is odd about a mesh (holes, non-manifold
// edges) is appended to `warnings` when given.
template <int D> CellField<D> items_sdf(const SceneConfig& scene, const std::vector<SceneItem<D>>& items,
                                        const std::string& key, std::vector<std::string>* warnings = nullptr);

// What the control starts from: the liquid (its source possibly scaled to the target's volume),
// the target as given (for the metrics) and the target the control acts towards.
template <int D> struct ControlSetup {
    CellField<D> liquid;
    std::optional<CellField<D>> target, control_target;
    Real controlled_volume = 0;        // liquid volume, or the enclosed air's in bubble mode
    Real target_volume = 0;
    std::vector<std::string> warnings;  // about the meshes read (scene_meshes.h mesh_warnings)
    Real volume_ratio() const { return target_volume > 0 ? controlled_volume / target_volume : 0; }
};

// Builds the fields and applies control.match_volume (SPEC §3): "source" scales the source about
// its centroid to the target's volume; "target" shifts the control target to the level that
// encloses the controlled volume. InputError when the source holds no liquid (or, in bubble
// mode, no enclosed air) or the target covers no cell.
template <int D> ControlSetup<D> control_setup(const SceneConfig& scene);

// match_volume "target" (SPEC §3): the target shifted to the level that encloses `volume`.
// std::invalid_argument when no level of the field does.
template <int D> CellField<D> levelled_target(const CellField<D>& target, Real volume);

}  // namespace aq::app
