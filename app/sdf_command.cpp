// `aquaform sdf`: an image's signed distance on a grid around it, with its numbers and a picture
// (INTERFACE.md "Commands"; the pipeline is SPEC §4's, in sim2d/target_image.h), or a 3D mesh's
// (src/mesh_sdf.h) with its three middle slices.
#include "sdf_command.h"

#include "frame_image.h"
#include "grid_limits.h"
#include "mesh_io.h"
#include "mesh_query.h"
#include "mesh_sdf.h"
#include "picture_strip.h"
#include "scene_meshes.h"

#include "atomic_file.h"
#include "level_set.h"
#include "output.h"
#include "overlap.h"
#include "scene.h"
#include "target_image.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <ostream>

namespace aq::app {

namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}


struct Rgb {
    Real r, g, b;
};
Rgb mix(const Rgb& a, const Rgb& b, Real w) { return {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b)}; }

// A diverging map (blue inside, red outside, white at the contour, each side scaled to its own
// extreme), iso-lines every few cells and the zero contour in black, at least ~512 pixels wide. Lines are anti-aliased by their
// distance in pixels, phi / |grad phi| (exact for a signed distance).
cv::Mat sdf_picture(const CellField<2>& phi, Real lo, Real hi) {
    const GridShape<2>& g = phi.shape;
    const int ppc = std::max(1, int(std::ceil(512.0 / g.res[0])));
    const int width = g.res[0] * ppc, height = g.res[1] * ppc;
    const Real pixel = g.h / ppc;
    const Real range_in = std::max(-lo, g.h), range_out = std::max(hi, g.h), range = std::max(range_in, range_out);
    // Iso-line spacing: 4 cells, doubled until there are at most ~12 lines on the longer side.
    Real spacing = 4 * g.h;
    while (range / spacing > 12) spacing *= 2;
    constexpr Rgb white{247, 247, 247}, blue_mid{67, 147, 195}, blue_dark{5, 48, 97};
    constexpr Rgb red_mid{214, 96, 77}, red_dark{103, 0, 31}, black{0, 0, 0};
    cv::Mat image(height, width, CV_8UC3);
#pragma omp parallel for schedule(static)
    for (int row = 0; row < height; ++row) {
        auto* out = image.ptr<cv::Vec3b>(row);
        const Real y = g.origin.y() + (height - row - 0.5) * pixel;  // row 0 is the top, y up
        for (int col = 0; col < width; ++col) {
            const Real x = g.origin.x() + (col + 0.5) * pixel;
            const sim2d::FieldSample s = sim2d::sample_extrapolated(phi, Vec<2>(x, y));
            const bool in = s.value < 0;
            // Each side on its own scale, so that thin strokes still show their depth.
            const Real t = std::min(std::abs(s.value) / (in ? range_in : range_out), Real(1));
            Rgb c = t < 0.5 ? mix(white, in ? blue_mid : red_mid, 2 * t) : mix(in ? blue_mid : red_mid, in ? blue_dark : red_dark, 2 * t - 1);
            const Real grad = std::max(s.gradient.norm(), Real(0.5));
            // Iso-lines: one pixel wide, darkened.
            const Real nearest = std::round(s.value / spacing) * spacing;
            if (nearest != 0) {
                const Real d = std::abs(s.value - nearest) / (grad * pixel);
                const Real w = std::clamp(1.0 - d, 0.0, 1.0) * 0.45;
                c = mix(c, black, w);
            }
            // The zero contour: two pixels wide, black.
            const Real d0 = std::abs(s.value) / (grad * pixel);
            c = mix(c, black, std::clamp(1.5 - d0, 0.0, 1.0));
            out[col] = cv::Vec3b(cv::saturate_cast<uchar>(c.b), cv::saturate_cast<uchar>(c.g), cv::saturate_cast<uchar>(c.r));
        }
    }
    return image;
}

// Writes a picture atomically as a PNG, creating its folder; a failure is a ResourceError.
void write_picture(const std::string& path, const cv::Mat& picture) {
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty()) make_dirs(parent.string());
    try {
        write_atomically(path, [&](const std::string& tmp) { return cv::imwrite(tmp, picture); });
    } catch (const std::runtime_error& e) {
        throw ResourceError(e.what());
    }
}

SimplexMesh<3> read_mesh(const std::string& path) {
    try {
        return sim3d::load_mesh(path);
    } catch (const sim3d::MeshFileError& e) {
        throw InputError(e.what());
    }
}

// `aquaform sdf MESH`: a 3D mesh's distance on res cells along its box's longest side, with
// three cells to spare on every side.
int run_mesh_sdf(const SdfOptions& options, std::ostream& out) {
    const SimplexMesh<3> mesh = read_mesh(options.input);
    const MeshQuery<3> query(mesh);
    const Vec<3> lo = query.box_min(), hi = query.box_max();
    const Real h = (hi - lo).maxCoeff() / options.res;
    if (!(h > 0)) throw InputError(options.input + ": the mesh has no extent (all its vertices coincide)");
    constexpr int pad = 3;
    const IVec<3> res = (((hi - lo) / h).array().ceil().cast<int>() + 2 * pad).max(1);
    constexpr Index max_cells = Index(1) << 27;  // ~100 bytes a cell on the way: ~13 GB
    const Index cells = Index(res[0]) * res[1] * res[2];
    if (cells > max_cells)
        throw ResourceError("--res " + std::to_string(options.res) + ": a " + std::to_string(res[0]) + " x " +
                            std::to_string(res[1]) + " x " + std::to_string(res[2]) + " grid needs about " +
                            std::to_string(cells * 100 / (1 << 20)) + " MB; the limit is " +
                            std::to_string(max_cells * 100 / (1 << 20)) + " MB");
    const GridShape<3> grid(res, h, lo - Vec<3>::Constant(pad * h));
    const CellField<3> phi = mesh_sdf(query, grid);
    const auto [lo_it, hi_it] = std::minmax_element(phi.data.begin(), phi.data.end());
    const Real volume = liquid_volume<3>(phi);
    const MeshCheck check_result = check(mesh);
    if (!options.out.empty()) {
        std::vector<cv::Mat> parts;
        const char* names[3] = {"x", "y", "z"};
        for (int axis : {2, 0, 1}) {
            const CellField<2> slice = axis_slice(phi, axis, res[axis] / 2);
            const auto [s_lo, s_hi] = std::minmax_element(slice.data.begin(), slice.data.end());
            char label[96];
            std::snprintf(label, sizeof label, "%s = %.4g (mid slice)", names[axis],
                          grid.origin[axis] + (res[axis] / 2 + 0.5) * h);
            parts.push_back(sim2d::labelled(sdf_picture(slice, *s_lo, *s_hi), label));
        }
        write_picture(options.out, sim2d::side_by_side(parts, 8));
    }
    if (options.json) {
        nlohmann::ordered_json j;
        j["inside_volume"] = volume;
        j["mesh_volume"] = mesh.signed_volume();
        j["res"] = options.res;
        j["h"] = h;
        j["min"] = *lo_it;
        j["max"] = *hi_it;
        j["closed"] = check_result.closed;
        out << j.dump() << "\n";
    } else {
        char line[320];
        std::snprintf(line, sizeof line,
                      "inside volume %.6g, mesh volume %.6g%s, res %d (%d x %d x %d cells), h %.6g, SDF min %.6g, max %.6g "
                      "(the file's units)",
                      volume, mesh.signed_volume(), check_result.closed ? "" : " (open: depends on the origin)", options.res,
                      res[0], res[1], res[2], h, *lo_it, *hi_it);
        out << line << "\n";
        for (const std::string& w : mesh_warnings<3>(options.input, check_result)) out << "warning: " << w << "\n";
    }
    out.flush();
    return 0;
}

}  // namespace

int run_sdf(const SdfOptions& options) { return run_sdf(options, std::cout); }

int run_sdf(const SdfOptions& options, std::ostream& out) {
    const std::string& input = options.input;
    const std::string ext = lower_extension(input);
    if (options.res < 2) throw InputError("--res " + std::to_string(options.res) + ": expected at least 2 cells");
    if (!options.out.empty() && lower_extension(options.out) != ".png")
        throw InputError("--out '" + options.out + "': the SDF picture is a PNG; give a file name ending in .png");
    if (ext == ".obj" || ext == ".gltf" || ext == ".glb") return run_mesh_sdf(options, out);

    sim2d::ImageSpec spec;
    spec.path = input;
    spec.threshold = options.threshold;
    spec.invert = options.invert;
    spec.place.fit = sim2d::Fit::Fill;
    cv::Mat coverage;
    try {
        coverage = sim2d::image_coverage(spec);
    } catch (const sim2d::TargetImageError& e) {
        throw InputError(e.what());
    }

    // res cells along the longest side, the picture's aspect on the other (INTERFACE.md).
    const int w = coverage.cols, hp = coverage.rows, longest = std::max(w, hp);
    const Real h = Real(longest) / options.res;
    const int other = std::max(1, int(std::lround(Real(options.res) * std::min(w, hp) / longest)));
    const IVec<2> res = w >= hp ? IVec<2>(options.res, other) : IVec<2>(other, options.res);
    constexpr Index max_cells = Index(1) << 24;  // ~100 bytes a cell on the way: ~1.7 GB
    const Index cells = Index(res[0]) * res[1];
    if (cells > max_cells)
        throw ResourceError("--res " + std::to_string(options.res) + ": a " + std::to_string(res[0]) + " x " +
                            std::to_string(res[1]) + " grid needs about " + std::to_string(cells * 100 / (1 << 20)) +
                            " MB; the limit is " + std::to_string(max_cells * 100 / (1 << 20)) + " MB (res 4096 on a square)");
    const GridShape<2> grid(res, h);  // units: pixels

    CellField<2> phi;
    try {
        phi = sim2d::image_sdf(spec, grid);
    } catch (const sim2d::TargetImageError& e) {
        throw InputError(e.what());
    }
    const auto [lo_it, hi_it] = std::minmax_element(phi.data.begin(), phi.data.end());
    const Real lo = *lo_it, hi = *hi_it;
    const Real area = liquid_volume<2>(phi);  // px^2: the supersampled measure of {phi < 0}
    // What this grid can hold of the picture as a target: its pieces and its thin parts.
    const ShapeLimits limits = shape_limits<2>(phi, nullptr);

    if (!options.out.empty()) write_picture(options.out, sdf_picture(phi, lo, hi));

    if (options.json) {
        nlohmann::ordered_json j;
        j["inside_area"] = area;
        j["res"] = options.res;
        j["h"] = h;
        j["min"] = lo;
        j["max"] = hi;
        j["pieces"] = limits.target_pieces;
        j["thin_fraction"] = limits.thin_fraction;  // of the middle under two cells wide
        j["thinnest_cells"] = limits.thinnest_cells;
        j["res_to_hold"] = limits.res_to_hold;      // 0: every part is two cells wide or more
        out << j.dump() << "\n";
    } else {
        char line[256];
        std::snprintf(line, sizeof line, "inside area %.6g px^2, res %d (%d x %d cells), h %.6g px, SDF min %.6g px, max %.6g px",
                      area, options.res, res[0], res[1], h, lo, hi);
        out << line << "\n" << "at this resolution: " << limits_line(limits) << "\n";
        for (const std::string& warning : limit_warnings(limits, input)) out << "warning: " << warning << "\n";
    }
    out.flush();
    return 0;
}

}  // namespace aq::app
