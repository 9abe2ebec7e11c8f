// `aquaform morph` and `aquaform keyframes` (see morph_command.h).
#include "morph_command.h"

#include "contour_keyframes.h"
#include "target_image.h"
#include "mesh_io.h"
#include "morph.h"
#include "obj_io.h"
#include "mesh_picture.h"
#include "output.h"
#include "picture_strip.h"
#include "plot.h"
#include "scene.h"

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

namespace aq::app {

namespace {

namespace fs = std::filesystem;
constexpr double k_pi = 3.14159265358979323846;

template <int D> SimplexMesh<D> read_key(const std::string& path) {
    try {
        if constexpr (D == 2) return sim3d::load_polylines(path);
        else return sim3d::load_mesh(path);
    } catch (const sim3d::MeshFileError& e) {
        throw InputError(e.what());
    }
}


template <int D> MorphOptions<D> read_constraints(const std::string& file, int inbetweens) {
    MorphOptions<D> o;
    o.inbetweens = inbetweens;
    if (file.empty()) return o;
    std::ifstream in(file);
    if (!in) throw InputError("--constraints '" + file + "': no such file");
    std::stringstream ss;
    ss << in.rdbuf();
    const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
    if (j.is_discarded() || !j.is_object())
        throw InputError("--constraints '" + file + "': not JSON; expected {\"pins\": [vertex, ...], \"velocities\": [{\"frame\": n, \"vertex\": i, \"v\": [...]}]}");
    for (const auto& [key, value] : j.items())
        if (key != "pins" && key != "velocities")
            throw InputError("--constraints '" + file + "': unknown key '" + key + "'; expected pins and velocities");
    try {
        if (j.contains("pins"))
            for (const auto& p : j.at("pins")) o.pins.push_back(p.get<int>());
        if (j.contains("velocities"))
            for (const auto& v : j.at("velocities")) {
                MorphVelocity<D> c;
                c.frame = v.at("frame").get<int>();
                c.vertex = v.at("vertex").get<int>();
                const auto& vec = v.at("v");
                if (!vec.is_array() || vec.size() != size_t(D)) throw std::runtime_error("v needs " + std::to_string(D) + " numbers");
                for (int a = 0; a < D; ++a) c.v[a] = vec[size_t(a)].get<double>();
                o.velocities.push_back(c);
            }
    } catch (const std::exception& e) {
        throw InputError("--constraints '" + file + "': " + e.what() + "; expected pins: [vertex, ...], velocities: [{\"frame\": n, \"vertex\": i, \"v\": [...]}]");
    }
    return o;
}

// Five frames side by side (the first, a quarter, half, three quarters, the last), each under
// its frame number and volume error: 3D drawn by sim3d/mesh_picture.h in the frames' common box,
// 2D filled polygons.
template <int D> cv::Mat morph_strip(const std::vector<SimplexMesh<D>>& frames, const std::vector<double>& goal) {
    Vec<D> lo = frames.front().vertices.front(), hi = lo;
    for (const auto& f : frames)
        for (const auto& x : f.vertices) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
    const Vec<D> pad = 0.04 * Vec<D>::Constant((hi - lo).maxCoeff());
    lo -= pad;
    hi += pad;
    std::vector<cv::Mat> parts;
    const size_t n = frames.size();
    for (size_t k : {size_t(0), n / 4, n / 2, (3 * n) / 4, n - 1}) {
        cv::Mat img;
        if constexpr (D == 3) {
            SimplexMesh<3> m = frames[k];
            for (auto& x : m.vertices) x -= lo;
            sim3d::MeshView view;
            view.width = 300;
            view.height = 300;
            view.domain = hi - lo;
            img = sim3d::render_meshes(m, nullptr, view);
        } else {
            const int px = 260;
            const double scale = px / (hi - lo).maxCoeff();
            img = cv::Mat(px, px, CV_8UC3, cv::Scalar(250, 250, 250));
            std::vector<cv::Point> poly;
            for (const auto& x : frames[k].vertices)
                poly.emplace_back(int((x.x() - lo.x()) * scale), px - 1 - int((x.y() - lo.y()) * scale));
            const std::vector<std::vector<cv::Point>> polys{poly};
            cv::fillPoly(img, polys, cv::Scalar(204, 122, 52), cv::LINE_AA);
            cv::polylines(img, polys, true, cv::Scalar(90, 40, 10), 1, cv::LINE_AA);
        }
        char label[64];
        std::snprintf(label, sizeof label, "frame %zu  %+.3f %%", k, 100 * (frames[k].signed_volume() / goal[k] - 1));
        parts.push_back(sim2d::labelled(img, label));
    }
    return sim2d::side_by_side(parts, 8);
}

void write_volume_plot(const std::string& path, const std::vector<double>& error_pct, const std::vector<double>& linear_pct) {
    sim2d::PlotSeries v, l;
    v.label = "volume-preserving morph";
    l.label = "linear interpolation";
    for (size_t f = 0; f < error_pct.size(); ++f) {
        v.x.push_back(double(f));
        v.y.push_back(error_pct[f]);
        l.x.push_back(double(f));
        l.y.push_back(linear_pct[f]);
    }
    v.color = sim2d::plot_color(0);
    l.color = sim2d::plot_color(1);
    sim2d::PlotSpec spec;
    spec.title = "volume of each frame against its goal";
    spec.x_label = "frame";
    spec.y_label = "volume error [%]";
    spec.legend = sim2d::LegendCorner::lower_left;
    sim2d::write_line_plot(path, spec, {v, l});
}

template <int D> int morph_dim(const MorphOptionsCli& c, std::ostream& out) {
    std::vector<SimplexMesh<D>> keys;
    for (const std::string& k : c.keys) keys.push_back(read_key<D>(k));
    try {
        check_keyframes(keys, c.keys);
    } catch (const MorphError& e) {
        throw InputError(e.what());
    }
    const MorphOptions<D> o = read_constraints<D>(c.constraints, c.inbetweens);
    const std::vector<SimplexMesh<D>> linear = morph_linear(keys, c.inbetweens);
    std::vector<SimplexMesh<D>> frames = linear;
    MorphResult<D> r;
    if (c.method == "volume") {
        try {
            r = morph_volume(keys, o);
        } catch (const MorphError& e) {
            throw InputError(e.what());
        }
        frames = r.frames;
    }
    const std::string dir = c.out.empty() ? "out/morph" : c.out;
    make_dirs(dir);
    std::string csv = "frame,volume,goal,error_pct,linear_volume,linear_error_pct\n";
    double worst = 0, worst_linear = 0;
    const std::vector<double> goals = morph_goal_volumes(keys, c.inbetweens);
    std::vector<double> errors, linear_errors;
    for (size_t f = 0; f < frames.size(); ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "/%04u.obj", unsigned(f));
        sim3d::write_obj(dir + name, frames[f]);
        const double goal = goals[f];
        const double v = frames[f].signed_volume(), vl = linear[f].signed_volume();
        const double e = 100 * (v - goal) / goal, el = 100 * (vl - goal) / goal;
        errors.push_back(e);
        linear_errors.push_back(el);
        worst = std::max(worst, std::abs(e));
        worst_linear = std::max(worst_linear, std::abs(el));
        char row[200];
        std::snprintf(row, sizeof row, "%zu,%.12g,%.12g,%.6g,%.12g,%.6g\n", f, v, goal, e, vl, el);
        csv += row;
    }
    write_text_atomic(dir + "/volume.csv", csv);
    try {
        sim2d::write_png_atomic(dir + "/strip.png", morph_strip<D>(frames, goals));
        write_volume_plot(dir + "/volume.png", errors, linear_errors);
    } catch (const std::exception& e) {
        throw ResourceError(e.what());
    }
    char line[320];
    if (c.method == "volume")
        std::snprintf(line, sizeof line,
                      "aquaform morph: %zu frames (%zu keyframes, %d in-betweens a gap) in %s; worst volume error %.3g %% "
                      "(linear interpolation: %.3g %%), %d rounds, %.0f ms a round\n",
                      frames.size(), keys.size(), c.inbetweens, dir.c_str(), worst, worst_linear, r.rounds,
                      r.ms_rounds.empty() ? 0.0 : r.ms_rounds.back());
    else
        std::snprintf(line, sizeof line, "aquaform morph: %zu frames by linear interpolation in %s; worst volume error %.3g %%\n",
                      frames.size(), dir.c_str(), worst_linear);
    out << line;
    return 0;
}

}  // namespace

template <int D> SimplexMesh<D> deformed(const SimplexMesh<D>& mesh, const Deformation& d) {
    SimplexMesh<D> m = mesh;
    Vec<D> lo = m.vertices.front(), hi = lo;
    for (const auto& x : m.vertices) {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
    }
    const Vec<D> c = 0.5 * (lo + hi);
    const Real across = D == 3 ? 1 / std::sqrt(d.stretch) : 1 / d.stretch;
    for (auto& x : m.vertices) {
        Vec<D> q = x - c;
        for (int a = 0; a < D; ++a) q[a] *= a == 1 ? d.stretch : across;
        x = c + q;
    }
    const Real bottom = c.y() - d.stretch * 0.5 * (hi.y() - lo.y()), height = d.stretch * (hi.y() - lo.y());
    for (auto& x : m.vertices) {
        const Real h = height > 0 ? (x.y() - bottom) / height : 0;
        if constexpr (D == 3) {
            const Real t = d.twist_deg * k_pi / 180 * h;
            const Real dx = x.x() - c.x(), dz = x.z() - c.z();
            x.x() = c.x() + std::cos(t) * dx + std::sin(t) * dz;
            x.z() = c.z() - std::sin(t) * dx + std::cos(t) * dz;
        } else {
            const Real t = d.twist_deg * k_pi / 180;
            const Vec<2> q = x - c;
            x = c + Eigen::Rotation2D<Real>(t) * q;
        }
        if (d.bend_deg != 0) {
            const Real t = d.bend_deg * k_pi / 180 * std::clamp(h, Real(0), Real(1));
            const Real dx = x.x() - c.x(), dy = x.y() - bottom;
            x.x() = c.x() + std::cos(t) * dx - std::sin(t) * dy;
            x.y() = bottom + std::sin(t) * dx + std::cos(t) * dy;
        }
    }
    return m;
}

int run_morph(const MorphOptionsCli& c, std::ostream& out) {
    if (c.keys.size() < 2) throw InputError("morph: give at least two keyframes (KEY0 KEY1 ...)");
    if (c.method != "volume" && c.method != "linear")
        throw InputError("--method '" + c.method + "': expected volume or linear");
    if (c.inbetweens < 1) throw InputError("--inbetweens " + std::to_string(c.inbetweens) + ": expected at least 1");
    for (const std::string& k : c.keys) {
        std::error_code ec;
        if (!fs::is_regular_file(k, ec)) throw InputError(k + ": no such file");
    }
    return sim3d::holds_polylines(c.keys.front()) ? morph_dim<2>(c, out) : morph_dim<3>(c, out);
}

int run_keyframes(const std::string& mesh, const std::string& out_dir, const Deformation& d, std::ostream& out) {
    if (!(d.stretch > 0)) throw InputError("--stretch/--squash: expected a factor > 0");
    std::error_code ec;
    if (!fs::is_regular_file(mesh, ec)) throw InputError(mesh + ": no such file");
    const std::string dir = out_dir.empty() ? "out/keyframes" : out_dir;
    make_dirs(dir);
    const auto write_pair = [&](const auto& m) {
        sim3d::write_obj(dir + "/key0.obj", m);
        sim3d::write_obj(dir + "/key1.obj", deformed(m, d));
    };
    if (sim3d::holds_polylines(mesh)) write_pair(read_key<2>(mesh));
    else write_pair(read_key<3>(mesh));
    out << "aquaform keyframes: " << dir << "/key0.obj (the mesh) and " << dir << "/key1.obj (deformed)\n";
    return 0;
}

int run_keyframes_from_images(const std::string& a, const std::string& b, const std::string& out_dir, int vertices,
                              std::ostream& out) {
    if (vertices < 8) throw InputError("--vertices " + std::to_string(vertices) + ": expected at least 8");
    cv::Mat cover[2];
    const std::string paths[2] = {a, b};
    for (int k = 0; k < 2; ++k) {
        sim2d::ImageSpec spec;
        spec.path = paths[k];
        try {
            cover[k] = sim2d::image_coverage(spec);
        } catch (const sim2d::TargetImageError& e) {
            throw InputError(e.what());
        }
    }
    const Vec<2> size(1.0, double(cover[0].rows) / cover[0].cols);
    SimplexMesh<2> key[2];
    for (int k = 0; k < 2; ++k) {
        try {
            key[k] = sim2d::picture_outline(cover[k], size, vertices);
        } catch (const std::invalid_argument& e) {
            throw InputError(paths[k] + ": " + e.what());
        }
    }
    key[1] = sim2d::matched_to(key[0], key[1]);
    const std::string dir = out_dir.empty() ? "out/keyframes" : out_dir;
    make_dirs(dir);
    sim3d::write_obj(dir + "/key0.obj", key[0]);
    sim3d::write_obj(dir + "/key1.obj", key[1]);
    char line[256];
    std::snprintf(line, sizeof line, "aquaform keyframes: %s/key0.obj and key1.obj, %d vertices each, areas %.4g and %.4g m^2\n",
                  dir.c_str(), vertices, key[0].signed_volume(), key[1].signed_volume());
    out << line;
    return 0;
}

template SimplexMesh<2> deformed<2>(const SimplexMesh<2>&, const Deformation&);
template SimplexMesh<3> deformed<3>(const SimplexMesh<3>&, const Deformation&);

}  // namespace aq::app
