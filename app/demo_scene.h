// The demo scenes, embedded so that `aquaform demo` runs from any folder; the same text as
// scenes/casa_2d.json (the first paper's Figure 5: "2007" flows into "CASA") and
// scenes/dam_break_3d.json (tests/test_scene.cpp checks it).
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

constexpr const char* k_demo_name_3d = "dam_break_3d";
constexpr const char* k_demo_scene_3d = R"aqjson({
  "dim": 3,
  "grid":   { "res": [64, 64, 64], "size": [1.0, 1.0, 1.0] },
  "fluid":  { "model": "free_surface", "rho_liquid": 1000, "gravity": [0, -9.81, 0] },
  "source": { "box": { "min": [0.0, 0.0, 0.0], "max": [0.25, 0.5, 1.0] } },
  "time":   { "frames": 30, "fps": 30, "cfl": 1.0 },
  "output": { "frames": true, "every": 1 }
}
)aqjson";

}  // namespace aq::app
