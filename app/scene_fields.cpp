// Sources and targets as fields, and volume matching (see scene_fields.h).
#include "scene_fields.h"

#include "air_pockets.h"
#include "level_set.h"
#include "mesh_query.h"
#include "mesh_sdf.h"
#include "overlap.h"
#include "scene_meshes.h"
#include "volume_match.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aq::app {

namespace {

CellField<2> picture_sdf(const PictureItem& p, const GridShape<2>& grid) {
    return p.kind == PictureItem::Kind::Text ? sim2d::text_sdf(p.text, grid) : sim2d::image_sdf(p.image, grid);
}

template <int D> bool has_inside(const CellField<D>& phi) {
    return std::any_of(phi.data.begin(), phi.data.end(), [](Real v) { return v < 0; });
}

}  // namespace

template <int D>
CellField<D> items_sdf(const SceneConfig& scene, const std::vector<SceneItem<D>>& items, const std::string& key,
                       std::vector<std::string>* warnings) {
    const GridShape<D> grid = scene.grid<D>();
    CellField<D> phi(grid, std::numeric_limits<Real>::infinity());
    for (size_t n = 0; n < items.size(); ++n) {
        const SceneItem<D>& item = items[n];
        CellField<D> f;
        const std::string path = items.size() > 1 ? key + "[" + std::to_string(n) + "]" : key;
        if (item.mesh) {
            std::vector<std::string> said;
            const MeshQuery<D> query(load_item_mesh<D>(scene, *item.mesh, path + ".mesh", said));
            if (warnings) warnings->insert(warnings->end(), said.begin(), said.end());
            f = mesh_sdf(query, grid);
        } else if (item.picture) {
            if constexpr (D == 2) {
                try {
                    f = picture_sdf(*item.picture, grid);
                } catch (const sim2d::TargetImageError& e) {
                    throw InputError(scene.file + ": key '" + path + "': " + e.what());
                }
            }
        } else {
            Shape<D> shape = item;
            shape.subtract = false;  // the item's own distance; the cut is made below
            f = shapes_sdf_field<D>(grid, std::vector<Shape<D>>{shape});
        }
        // Union, or the item cut away: SPEC §4 items applied in order, as shapes_sdf does.
        for (size_t i = 0; i < phi.data.size(); ++i)
            phi.data[i] = item.subtract ? std::max(phi.data[i], -f.data[i]) : std::min(phi.data[i], f.data[i]);
    }
    return phi;
}

template <int D> ControlSetup<D> control_setup(const SceneConfig& scene) {
    const SceneDim<D>& part = scene.part<D>();
    const ControlParams& c = scene.control;
    const bool bubbles = c.phase == ControlPhase::Air;
    ControlSetup<D> s;
    s.liquid = items_sdf<D>(scene, part.source, "source", &s.warnings);
    if (!has_inside(s.liquid))
        throw InputError(scene.file + ": key 'source': the shapes hold no liquid inside the domain [0, size]; "
                                      "move them inside the grid");
    if (part.target.empty()) return s;
    s.target = items_sdf<D>(scene, part.target, "target", &s.warnings);
    if (!has_inside(*s.target))
        throw InputError(scene.file + ": key 'target': the shapes cover no cell of the domain [0, size]");
    // The controlled phase's volume: the liquid, or the enclosed air of bubble mode (SPEC §3).
    auto controlled_volume = [&](const CellField<D>& liquid) {
        if (!bubbles) return liquid_volume(liquid);
        CellField<D> phi = liquid;
        reinitialize(phi);  // the pockets are found on the same distances the solver will start from
        return liquid_volume(pocket_field(phi, enclosed_air<D>(phi, part.params.walls, part.params.fluid.gravity)));
    };
    s.target_volume = liquid_volume(*s.target);
    s.controlled_volume = controlled_volume(s.liquid);
    if (bubbles && !(s.controlled_volume > 0))
        throw InputError(scene.file + ": key 'source': bubble mode (control.phase \"air\") needs air bubbles enclosed "
                                      "in the liquid, e.g. a pool with a subtracted sphere; there are none");
    s.control_target = s.target;
    if (c.match_volume == MatchVolume::Source) {
        s.liquid = scale_to_volume(s.liquid, s.target_volume);
        s.controlled_volume = controlled_volume(s.liquid);
    } else if (c.match_volume == MatchVolume::Target) {
        try {
            s.control_target = levelled_target(*s.target, s.controlled_volume);
        } catch (const std::invalid_argument&) {
            throw InputError(scene.file + ": key 'control.match_volume': \"target\" needs a target level that holds "
                                          "the source's volume, and no level of this target does in the domain; "
                                          "use \"source\" or false");
        }
    }
    return s;
}

template <int D> CellField<D> levelled_target(const CellField<D>& target, Real volume) {
    const Real level = level_for_volume(target, volume);
    CellField<D> shifted = target;
    for (Real& v : shifted.data) v -= level;
    return shifted;
}

template CellField<2> levelled_target<2>(const CellField<2>&, Real);
template CellField<3> levelled_target<3>(const CellField<3>&, Real);
template CellField<2> items_sdf<2>(const SceneConfig&, const std::vector<SceneItem<2>>&, const std::string&,
                                   std::vector<std::string>*);
template CellField<3> items_sdf<3>(const SceneConfig&, const std::vector<SceneItem<3>>&, const std::string&,
                                   std::vector<std::string>*);
template ControlSetup<2> control_setup<2>(const SceneConfig&);
template ControlSetup<3> control_setup<3>(const SceneConfig&);

}  // namespace aq::app
