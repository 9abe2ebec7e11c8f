// Image, sketch and text items of a scene's source and target (SPEC §4; INTERFACE.md "Scene
// files"), 2D only: parsed from JSON and written back for the resolved scene.
#pragma once
#include "scene.h"

#include <string>

namespace aq::app {

// `item` holds the key `kind` ("image", "sketch" or "text") at `path`; relative picture paths
// resolve against base_dir and are stored absolute. `subtract` receives the item's flag.
PictureItem parse_picture(const std::string& origin, const std::string& base_dir, const Json& item,
                          const std::string& kind, const std::string& path, bool& subtract);
Json picture_json(const PictureItem& p);

}  // namespace aq::app
