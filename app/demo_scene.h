// The demo scenes, embedded so that `aquaform demo` runs from any folder; the same text as
// scenes/casa_2d.json (the first paper's Figure 5: "2007" flows into "CASA") and
// scenes/spot_3d.json (a liquid sphere flows into Spot; tests/test_scene.cpp checks both).
#pragma once

namespace aq::app {

constexpr const char* k_demo_name_2d = "casa_2d";
constexpr const char* k_demo_scene_2d = R"aqjson({
  "dim": 2,
  "grid":    { "res": [256, 256], "size": [1.0, 1.0] },
  "fluid":   { "model": "free_surface", "rho_liquid": 1000, "gravity": [0, 0] },
  "source":  [ { "text": "2007" },
               { "box": { "min": [0.06, 0.335], "max": [0.94, 0.375] } } ],
  "target":  [ { "text": "CASA" },
               { "box": { "min": [0.06, 0.335], "max": [0.94, 0.375] } } ],
  "control": { "method": "jump", "match_volume": "source" },
  "time":    { "frames": 240, "fps": 30 }
}
)aqjson";

constexpr const char* k_demo_name_3d = "spot_3d";
constexpr const char* k_demo_scene_3d = R"aqjson({
  "dim": 3,
  "grid":    { "res": [96, 96, 96], "size": [1.0, 1.0, 1.0] },
  "fluid":   { "model": "free_surface", "rho_liquid": 1000, "gravity": [0, 0, 0] },
  "source":  { "sphere": { "center": [0.5, 0.5, 0.5], "radius": 0.25 } },
  "target":  { "mesh": "../meshes/spot.obj", "fit": "contain", "margin": 0.1 },
  "control": { "method": "jump", "match_volume": "source" },
  "time":    { "frames": 60, "fps": 30 }
}
)aqjson";
// The 3D demo's mesh path is relative to the scenes folder of the source tree it was built from.
inline const char* demo_base_dir_3d() { return AQ_SOURCE_DIR "/scenes"; }

}  // namespace aq::app
