// Picture items of a scene's source and target (see scene_pictures.h).
#include "scene_pictures.h"

#include "json_reader.h"

#include <filesystem>

namespace aq::app {

namespace {

const std::vector<std::pair<std::string, sim2d::Fit>> k_fits = {{"contain", sim2d::Fit::Contain},
                                                                 {"fill", sim2d::Fit::Fill}};

}  // namespace

PictureItem parse_picture(const std::string& origin, const std::string& base_dir, const Json& item,
                          const std::string& kind, const std::string& path, bool& subtract) {
    PictureItem p;
    const bool text = kind == "text";
    std::vector<std::string> known = {kind, "fit", "margin", "subtract"};
    for (const char* k : text ? std::vector<const char*>{"font_scale"} : std::vector<const char*>{"threshold", "invert"})
        known.push_back(k);
    const ObjectReader r(origin, item, path, known);
    subtract = r.boolean("subtract", false);
    sim2d::Placement place;
    place.fit = enum_of(r.choice("fit", "contain", words_of(k_fits)), k_fits);
    place.margin = r.number("margin", place.margin);
    r.require(place.margin >= 0 && place.margin < 0.5, "margin", "expected a fraction of the domain in [0, 0.5)");
    if (text) {
        p.kind = PictureItem::Kind::Text;
        p.text.text = r.string(kind, "");
        r.require(!p.text.text.empty(), kind, "expected the text to write, a non-empty string");
        p.text.font_scale = r.number("font_scale", p.text.font_scale);
        r.require(p.text.font_scale > 0 && p.text.font_scale <= 1, "font_scale",
                  "expected a size relative to the fitted text in (0, 1]");
        p.text.place = place;
        return p;
    }
    p.kind = kind == "image" ? PictureItem::Kind::Image : PictureItem::Kind::Sketch;
    const std::string file = r.string(kind, "");
    r.require(!file.empty(), kind, "expected the path of a PNG, JPG or BMP file");
    namespace fs = std::filesystem;
    const fs::path full = fs::path(file).is_absolute() ? fs::path(file) : fs::path(base_dir) / file;
    std::error_code ec;
    r.require(fs::is_regular_file(full, ec), kind,
              "file '" + full.string() + "' not found (relative paths are relative to the scene file)");
    p.image.path = fs::absolute(full, ec).lexically_normal().string();
    if (const Json* t = r.find("threshold")) {
        if (!(t->is_string() && *t == "otsu")) {
            const std::string accepted = "expected \"otsu\" or a grey level in 0..255 for image '" + p.image.path + "'";
            r.require(t->is_number(), "threshold", accepted);
            const double v = t->get<double>();
            r.require(v >= 0 && v <= 255, "threshold", accepted);
            p.image.threshold = v;
        }
    }
    p.image.invert = r.boolean("invert", false);
    p.image.place = place;
    return p;
}

Json picture_json(const PictureItem& p) {
    Json item;
    const sim2d::Placement& place = p.kind == PictureItem::Kind::Text ? p.text.place : p.image.place;
    if (p.kind == PictureItem::Kind::Text) {
        item["text"] = p.text.text;
        item["font_scale"] = p.text.font_scale;
    } else {
        item[p.kind == PictureItem::Kind::Image ? "image" : "sketch"] = p.image.path;
        item["threshold"] = p.image.threshold ? Json(*p.image.threshold) : Json("otsu");
        item["invert"] = p.image.invert;
    }
    item["fit"] = word_of(place.fit, k_fits);
    item["margin"] = place.margin;
    return item;
}

}  // namespace aq::app
