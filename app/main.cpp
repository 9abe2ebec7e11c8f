// The `aquaform` executable: the subcommands of INTERFACE.md "Commands" (CLI11 lives in this file only).
#include "bench_command.h"
#include "compare_command.h"
#include "demo_pictures.h"
#include "demo_scene.h"
#include "mesh_check_command.h"
#include "morph_command.h"
#include <filesystem>
#include <iostream>
#include "sdf_command.h"
#include "liquid_solver.h"
#include "scene.h"
#include "session.h"

#include <CLI/CLI.hpp>
#ifdef AQ_HAVE_GUI
#include "gui_app.h"
#endif

#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cstdio>
#include <string>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

using namespace aq::app;

// INTERFACE.md: every failure is one line on stderr.
int fail(const std::string& what, int code) {
    std::string line = what;
    for (char& c : line)
        if (c == '\n' || c == '\r') c = ' ';
    std::fprintf(stderr, "aquaform: error: %s\n", line.c_str());
    return code;
}

#ifndef AQ_HAVE_GUI
int no_gui() {
    return fail("this aquaform was built without the GUI (-DAQ_BUILD_GUI=OFF); run `aquaform demo` for the headless "
                "demo, or see `aquaform --help`",
                2);
}
#endif

void set_threads(int threads) {
    if (threads <= 0) return;
#ifdef _OPENMP
    omp_set_num_threads(threads);
#else
    std::fprintf(stderr, "aquaform: warning: built without OpenMP; --threads %d is ignored\n", threads);
#endif
}

// A step allocates and frees arrays of megabytes (a 128^3 grid's masks and lists). glibc gives an
// array above its mmap threshold fresh pages from the kernel, and hands freed heap memory back
// beyond its trim threshold, so each step paid the page faults and zeroing of its scratch again:
// in a virtual machine that was most of the velocity extrapolation's time at 128^3 (81 -> 15 ms;
// docs/performance.md). Keeping arrays below 32 MB in the heap, and the heap's free memory,
// reuses the same pages from step to step. The results are the same bits.
void keep_freed_memory() {
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

RunOptions run_options(const SceneConfig& scene, const std::string& out, bool quiet) {
    RunOptions options;
    options.out_dir = out.empty() ? "out/" + scene.name : out;
    options.quiet = quiet;
    options.progress = !quiet && isatty(STDOUT_FILENO);
    return options;
}

}  // namespace

int main(int argc, char** argv) {
    keep_freed_memory();
    CLI::App app{"aquaform: a liquid-simulation sandbox (level sets, ghost-fluid pressure, shape control)",
                 "aquaform"};
    app.set_version_flag("--version", std::string("aquaform ") + AQ_VERSION);
    app.require_subcommand(0, 1);

    CLI::App* run = app.add_subcommand("run", "Run a scene file headless into an output folder");
    std::string scene_path, run_out;
    std::vector<std::string> sets;
    int frames = 0, threads = 0;
    bool quiet = false;
    run->add_option("SCENE", scene_path, "Scene file (.json)")->required();
    run->add_option("--out", run_out, "Output folder, created with its parents (default: out/<scene name>)");
    run->add_option("--set", sets, "Override a scene key: KEY=VALUE, KEY a dotted path, VALUE JSON "
                                   "(plain words are strings); repeatable")
        ->allow_extra_args(false)  // one KEY=VALUE per --set, so the scene file after it stays positional
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    CLI::Option* frames_opt = run->add_option("--frames", frames, "Number of frames (overrides time.frames)");
    run->add_flag("--quiet", quiet, "No progress line: only warnings and the final summary");
    run->add_option("--threads", threads, "Number of OpenMP threads")->check(CLI::Range(1, 4096));

    CLI::App* compare = app.add_subcommand(
        "compare", "Run one scene once per control method: side-by-side picture, IoU curves and a table of final metrics");
    CompareOptions cmp;
    compare->add_option("SCENE", cmp.scene_path, "Scene file (.json); it needs a target")->required();
    compare->add_option("--methods", cmp.methods, "Comma-separated control methods: jump, potential, feedback, none")
        ->required()
        ->delimiter(',')
        ->allow_extra_args(false);
    compare->add_option("--out", cmp.out, "Output folder, created with its parents (default: out/<scene name>_compare)");
    compare->add_option("--set", cmp.sets, "Override a scene key in every run: KEY=VALUE (as for run); repeatable")
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    compare->add_option("--frames", cmp.frames, "Number of frames (overrides time.frames)")->check(CLI::PositiveNumber);
    compare->add_flag("--quiet", cmp.quiet, "No progress lines: only the table on stdout");
    compare->add_option("--threads", threads, "Number of OpenMP threads")->check(CLI::Range(1, 4096));

    CLI::App* sdf = app.add_subcommand("sdf", "Signed distance of an image or a mesh on a grid: inside area or volume, range, a picture");
    SdfOptions sdf_opts;
    double sdf_threshold = -1;
    sdf->add_option("INPUT", sdf_opts.input, "Image (PNG, JPG or BMP) or 3D mesh (.obj, .gltf, .glb)")->required();
    sdf->add_option("--res", sdf_opts.res, "Cells along the image's or mesh box's longest side")->required()->check(CLI::Range(2, 1 << 15));
    sdf->add_option("--out", sdf_opts.out, "Write a picture of the signed distance (PNG; three middle slices for a mesh)");
    sdf->add_flag("--json", sdf_opts.json, "Print {inside_area | inside_volume, res, h, min, max, ...} as JSON (pixels or the mesh's units)");
    CLI::Option* thr = sdf->add_option("--threshold", sdf_threshold, "Grey level 0..255 of the edge (default: Otsu)")
                           ->check(CLI::Range(0.0, 255.0));
    sdf->add_flag("--invert", sdf_opts.invert, "Dark pixels are inside");

    CLI::App* mesh_check = app.add_subcommand("mesh-check", "A mesh file's vertices, faces, holes, non-manifold and "
                                                            "misoriented edges, degenerate faces and volume");
    std::string mesh_check_path;
    bool mesh_check_json = false;
    mesh_check->add_option("MESH", mesh_check_path, "Mesh file (.obj, .gltf, .glb; an OBJ of 'l' lines is 2D)")->required();
    mesh_check->add_flag("--json", mesh_check_json, "Print the counts as JSON (INTERFACE.md)");

    CLI::App* morph = app.add_subcommand("morph", "The volume-preserving morph between keyframe meshes (OBJ: 3D triangles "
                                                   "or 2D 'l' polylines with the same connectivity): frames and volume.csv");
    MorphOptionsCli morph_opts;
    morph->add_option("KEYS", morph_opts.keys, "Keyframes, in order (at least two)")->required();
    morph->add_option("--inbetweens", morph_opts.inbetweens, "Frames between two keyframes")->check(CLI::Range(1, 10000));
    morph->add_option("--out", morph_opts.out, "Output folder (default: out/morph): 0000.obj (= KEY0), 0001.obj, ..., volume.csv");
    morph->add_option("--method", morph_opts.method, "volume (keeps the volume, the default) or linear (interpolation)")
        ->check(CLI::IsMember({"volume", "linear"}));
    morph->add_option("--constraints", morph_opts.constraints,
                      "JSON file: {\"pins\": [vertex, ...], \"velocities\": [{\"frame\": n, \"vertex\": i, \"v\": [...]}]}");

    CLI::App* keyframes = app.add_subcommand("keyframes", "Keyframes to morph between: OUT/key0.obj (the mesh) and OUT/key1.obj "
                                                           "(stretched, twisted, bent), or two pictures' outlines (--from-images)");
    std::string key_mesh, key_out;
    Deformation key_def;
    double squash = 0;
    keyframes->add_option("MESH", key_mesh, "The mesh (.obj; 3D triangles or 2D polylines)");
    std::vector<std::string> key_images;
    int key_vertices = 200;
    keyframes->add_option("--from-images", key_images, "Two pictures (or painted sketches): their shapes' outlines as 2D "
                                                        "keyframes with the same vertex count, matched vertex to vertex")
        ->expected(2);
    keyframes->add_option("--vertices", key_vertices, "Vertices of each outline with --from-images (default 200)");
    keyframes->add_option("--out", key_out, "Output folder (default: out/keyframes)");
    keyframes->add_option("--twist", key_def.twist_deg, "Degrees about the vertical (y) axis, growing from the bottom to the top (2D: a rotation)");
    keyframes->add_option("--stretch", key_def.stretch, "Along y by S and across by 1/sqrt(S) (2D: 1/S): the volume is kept")
        ->check(CLI::PositiveNumber);
    keyframes->add_option("--squash", squash, "--stretch 1/S")->check(CLI::PositiveNumber);
    keyframes->add_option("--bend", key_def.bend_deg, "Degrees about z through the bottom's centre, growing with the height");

    CLI::App* strip = app.add_subcommand("strip", "Pictures of a finished run folder: strip.png (frames side by side; 3D "
                                                   "frames drawn from a fixed camera) and iou.png when it had a target");
    std::string strip_dir;
    strip->add_option("DIR", strip_dir, "A run's output folder (frames/, metrics.csv, scene.json)")->required();
    std::vector<double> strip_times{0.3, 1.0, 2.5};
    strip->add_option("--times", strip_times, "Comma-separated times [s] of the frames shown between the first and the last")
        ->delimiter(',')
        ->check(CLI::NonNegativeNumber);

    CLI::App* demo = app.add_subcommand("demo", "Run the built-in demo headless: \"2007\" flows into \"CASA\" (2D), or a sphere into Spot the cow (--dim 3)");
    std::string demo_out;
    int demo_dim = 2;
    demo->add_option("--out", demo_out, "Output folder (default: out/<demo name>)");
    demo->add_option("--dim", demo_dim, "2 or 3")->check(CLI::IsMember({2, 3}));

    CLI::App* bench = app.add_subcommand("bench", "Benchmark: ms per step by phase, the pressure solve beside MIC(0)-PCG and "
                                                  "Eigen IC-CG, memory bandwidth (docs/performance.md)");
    BenchOptions bench_opts;
    int bench_threads = 0;
    bench->add_flag("--quick", bench_opts.quick, "The small cases only (256^2, 64^3), in well under a minute");
    bench->add_option("--json", bench_opts.json, "Also write the results as JSON (INTERFACE.md \"Benchmark output\")");
    bench->add_option("--cases", bench_opts.only, "Comma-separated case names to run (default: all, or the quick ones)");
    bench->add_option("--threads", bench_threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 4096));

    CLI::App* gui = app.add_subcommand("gui", "The GUI: a 1280x800 window with the sketch canvas, panels and live plots");
    std::string gui_scene, screenshot;
    int gui_frames = 10, gui_threads = 1;
    gui->add_option("SCENE", gui_scene, "Scene file to open, 2D or 3D (default: the demo, casa_2d)");
    gui->add_option("--screenshot", screenshot, "Run --frames frames, save the window as this PNG and exit");
    gui->add_option("--frames", gui_frames, "Simulation frames before the screenshot")->check(CLI::PositiveNumber);
    std::vector<std::string> gui_overlays;
    std::string gui_tab;
    gui->add_option("--overlays", gui_overlays, "Comma-separated overlays shown at the start: target, J, arrows, particles, "
                                               "and one of pressure, sdf, speed (default: target,J)")
        ->delimiter(',')
        ->allow_extra_args(false);
    gui->add_option("--tab", gui_tab, "Side bar tab open at the start: Scene, GFM jump, Sketch or Export");
    std::string gui_camera;
    gui->add_option("--camera", gui_camera, "3D scenes: the view's camera AZ,EL[,DIST] (degrees, degrees, metres)");
    gui->add_option("--threads", gui_threads, "OpenMP threads of the simulation (default 1: the window needs a core)")
        ->check(CLI::Range(1, 4096));

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        return fail(std::string(e.what()) + " (see aquaform --help)", 2);
    }

    try {
        if (*run) {
            set_threads(threads);
            if (*frames_opt) sets.push_back("time.frames=" + std::to_string(frames));
            const SceneConfig scene = load_scene(scene_path, sets);
            return run_scene(scene, run_options(scene, run_out, quiet));
        }
        if (*compare) {
            set_threads(threads);
            return run_compare(cmp);
        }
        if (*bench) {
            set_threads(bench_threads);
            return run_bench(bench_opts);
        }
        if (*sdf) {
            if (*thr) sdf_opts.threshold = sdf_threshold;
            return run_sdf(sdf_opts);
        }
        if (*mesh_check) return run_mesh_check(mesh_check_path, mesh_check_json, std::cout);
        if (*morph) return run_morph(morph_opts, std::cout);
        if (*keyframes) {
            if (!key_images.empty()) {
                if (!key_mesh.empty()) throw InputError("keyframes: give a MESH or --from-images A B, not both");
                return run_keyframes_from_images(key_images[0], key_images[1], key_out, key_vertices, std::cout);
            }
            if (key_mesh.empty()) throw InputError("keyframes: give a MESH to deform, or --from-images A B");
            if (squash > 0) key_def.stretch = 1 / squash;
            return run_keyframes(key_mesh, key_out, key_def, std::cout);
        }
        if (*strip) {
            try {
                const bool iou = write_demo_pictures(strip_dir, "IoU with the target: " +
                                                                    std::filesystem::path(strip_dir).filename().string(), 0,
                                                     strip_times);
                std::printf("aquaform strip: %s/strip.png%s\n", strip_dir.c_str(), iou ? (", " + strip_dir + "/iou.png").c_str() : "");
            } catch (const std::runtime_error& e) {
                throw InputError(e.what());
            }
            return 0;
        }
        if (*demo) {
            const bool three = demo_dim == 3;
            const SceneConfig scene = three ? load_scene_text(k_demo_scene_3d, k_demo_name_3d, {}, demo_base_dir_3d())
                                            : load_scene_text(k_demo_scene_2d, k_demo_name_2d);
            const RunOptions options = run_options(scene, demo_out, false);
            const int code = run_scene(scene, options);
            if (code != 0) return code;
            std::printf("aquaform demo: frames in %s/frames\n", options.out_dir.c_str());
            write_demo_pictures(options.out_dir, three ? "sphere -> Spot: IoU with the target" : "2007 -> CASA: IoU with the target",
                                three ? 0.85 : 0.92);
            std::printf("aquaform demo: strip in %s/strip.png, IoU curve in %s/iou.png\n", options.out_dir.c_str(),
                        options.out_dir.c_str());
            return 0;
        }
#ifdef AQ_HAVE_GUI
        aq::gui::GuiOptions options;  // no subcommand, or `gui`
        options.scene_path = gui_scene;
        options.screenshot = screenshot;
        options.frames = gui_frames;
        options.threads = gui_threads;
        options.overlays = gui_overlays;
        options.tab = gui_tab;
        options.camera = gui_camera;
        return aq::gui::run_gui(options);
#else
        return no_gui();  // no subcommand, or `gui`
#endif
    } catch (const InputError& e) {
        return fail(e.what(), InputError::exit_code);
    } catch (const ResourceError& e) {
        return fail(e.what(), ResourceError::exit_code);
    } catch (const aq::SimulationError& e) {
        return fail(std::string("the simulation failed at ") + e.what(), 1);
    } catch (const std::exception& e) {
        return fail(e.what(), 1);
    }
}
