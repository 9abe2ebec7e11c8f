// `aquaform bench` (see bench_command.h): step cases, side-by-side solves, bandwidth.
#include "bench_command.h"

#include "big_array.h"
#include "bench_mesh.h"
#include "demo_scene.h"
#include "pcg.h"
#include "poisson.h"
#include "scene.h"
#include "session.h"
#include "shapes.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace aq::app {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

constexpr Real k_tol = 1e-6;  // INTERFACE.md: every solve to a 1e-6 relative max-norm residual

// A pool under air at 1000:1 rising into a text under gravity (two-phase with jump control). A
// timing case, not a demo: the pool leaves a spray of droplets behind as it is pulled up, with
// either solver (docs/performance.md).
constexpr const char* k_pool_scene = R"aqjson({
  "dim": 2,
  "grid":    { "res": [256, 256], "size": [1.0, 1.0] },
  "fluid":   { "model": "two_phase", "rho_liquid": 1000, "rho_air": 1.0, "gravity": [0, -9.81] },
  "source":  { "pool": { "height": 0.3 } },
  "target":  { "text": "AQ" },
  "control": { "method": "jump", "match_volume": "target", "k_out": 1.5e6, "k_in": 1.5e6 },
  "time":    { "frames": 30, "fps": 30 }
})aqjson";

// Seven enclosed air bubbles in a closed tank at 1000:1 gathering into an ellipse (bubble mode).
constexpr const char* k_bubble_scene = R"aqjson({
  "dim": 2,
  "grid":    { "res": [256, 256], "size": [1.0, 1.0] },
  "fluid":   { "model": "two_phase", "rho_liquid": 1000, "rho_air": 1.0, "gravity": [0, -9.81] },
  "source":  [ { "pool": { "height": 0.94 } },
               { "sphere": { "center": [0.20, 0.14], "radius": 0.068 }, "subtract": true },
               { "sphere": { "center": [0.38, 0.10], "radius": 0.068 }, "subtract": true },
               { "sphere": { "center": [0.56, 0.14], "radius": 0.068 }, "subtract": true },
               { "sphere": { "center": [0.74, 0.10], "radius": 0.068 }, "subtract": true },
               { "sphere": { "center": [0.29, 0.28], "radius": 0.068 }, "subtract": true },
               { "sphere": { "center": [0.47, 0.26], "radius": 0.068 }, "subtract": true },
               { "sphere": { "center": [0.65, 0.28], "radius": 0.068 }, "subtract": true } ],
  "target":  { "ellipsoid": { "center": [0.5, 0.55], "radii": [0.22, 0.12] } },
  "control": { "method": "jump", "phase": "air", "k_out": 5e5, "k_in": 5e5, "match_volume": "target" },
  "time":    { "frames": 30, "fps": 30 }
})aqjson";

// The 3D column of scenes/dam_break_3d.json: the fs3d cases' scene.
constexpr const char* k_dam_break_3d = R"aqjson({
  "dim": 3,
  "grid":   { "res": [64, 64, 64], "size": [1.0, 1.0, 1.0] },
  "fluid":  { "model": "free_surface", "rho_liquid": 1000, "gravity": [0, -9.81, 0] },
  "source": { "box": { "min": [0.0, 0.0, 0.0], "max": [0.25, 0.5, 1.0] } },
  "time":   { "frames": 30, "fps": 30, "cfl": 1.0 },
  "output": { "frames": true, "every": 1 }
})aqjson";

struct CaseSpec {
    std::string name;
    int dim;
    int res;
    const char* scene;   // nullptr: a solve-only case (fs3d_256)
    double sim_time;     // s: the short run covers this much simulated time, so that the systems
                         // compared across resolutions are the same physical state
    int max_steps;       // and at most this many steps
    bool quick;
    bool eigen;          // run Eigen's IC-CG baseline
    const char* base_dir = nullptr;  // where the scene's relative files are (the source tree's scenes/)
    const char* mesh = nullptr;      // a mesh distance case (bench_mesh.h): the file under the source tree
    bool morph = false;              // with `mesh`: the morph case instead
};

const std::vector<CaseSpec>& cases() {
    static const std::vector<CaseSpec> list{
        {"fs2d_256", 2, 256, k_demo_scene_2d, 0.1, 60, true, true},
        {"fs2d_512", 2, 512, k_demo_scene_2d, 0.1, 60, false, true},
        {"tp2d_256", 2, 256, k_pool_scene, 0.1, 60, true, true},
        {"tp2d_512", 2, 512, k_pool_scene, 0.1, 60, false, true},
        {"bub2d_256", 2, 256, k_bubble_scene, 0.1, 60, true, true},
        {"fs3d_64", 3, 64, k_dam_break_3d, 0.1, 30, true, true},
        {"fs3d_128", 3, 128, k_dam_break_3d, 0.1, 30, false, true},
        {"fs3d_256", 3, 256, nullptr, 0, 0, false, false},
        {"sdf_spot_128", 3, 128, nullptr, 0, 0, true, false, nullptr, AQ_SOURCE_DIR "/meshes/spot.obj"},
        {"morph_1m", 3, 0, nullptr, 0, 0, false, false, nullptr, AQ_SOURCE_DIR "/meshes/spot.obj", true},
        {"spot3d_96", 3, 96, k_demo_scene_3d, 0.1, 30, false, true, AQ_SOURCE_DIR "/scenes"},
    };
    return list;
}

// The mean of v without its first entry (all of v if that is all there is).
double mean_after_first(const std::vector<double>& v) {
    if (v.empty()) return 0;
    const size_t first = v.size() > 1 ? 1 : 0;
    double sum = 0;
    for (size_t i = first; i < v.size(); ++i) sum += v[i];
    return sum / double(v.size() - first);
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct SolveTiming {
    double ms = 0, ms_setup = 0;
    int iters = 0;
    double residual = 0;
    bool converged = false;
};

// One cold-start solve, set-up included, after an untimed one that only allocates.
template <int D> SolveTiming time_pcg(const PoissonSystem<D>& A, PressureSolver kind) {
    PcgSolver<D> pcg(kind);
    std::vector<Real> x;
    pcg.solve(A, x, k_tol, 5000);
    std::fill(x.begin(), x.end(), 0);
    const auto t0 = Clock::now();
    const SolveResult r = pcg.solve(A, x, k_tol, 5000);
    SolveTiming t;
    t.ms = ms_since(t0);
    t.ms_setup = r.ms_setup;
    t.iters = r.iters;
    t.residual = r.residual;
    t.converged = r.converged;
    return t;
}

// Eigen's ConjugateGradient with IncompleteCholesky on the same system. A pure-Neumann
// component is made definite by fixing its first cell (the answer differs by a constant). Its
// stopping rule is the 2-norm; the loosest of a few tolerances that meets our max-norm rule is
// the one reported, its factorization and solve timed.
template <int D> SolveTiming time_eigen(const PoissonSystem<D>& A) {
    const GridShape<D>& g = A.grid();
    std::vector<int> slot(size_t(g.n_cells()), -1);
    std::vector<char> pinned(size_t(g.n_cells()), 0);
    for (const auto& comp : A.singular_components()) pinned[size_t(comp.front())] = 1;
    int m = 0;
    for (Index i = 0; i < g.n_cells(); ++i)
        if (A.unknown()[size_t(i)] && !pinned[size_t(i)]) slot[size_t(i)] = m++;
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(size_t(m) * (2 * D + 1));
    Eigen::VectorXd b(m);
    for (Index i = 0; i < g.n_cells(); ++i) {
        const int k = slot[size_t(i)];
        if (k < 0) continue;
        b[k] = A.rhs()[size_t(i)];
        trip.emplace_back(k, k, A.diag()[size_t(i)]);
        const IVec<D> c = g.coord(i);
        for (int a = 0; a < D; ++a) {
            if (c[a] + 1 >= g.res[a]) continue;
            const int j = slot[size_t(g.index(c + unit<D>(a)))];
            const Real v = A.up(a)[size_t(i)];
            if (j < 0 || v == 0) continue;
            trip.emplace_back(k, j, v);
            trip.emplace_back(j, k, v);
        }
    }
    Eigen::SparseMatrix<double> M(m, m);
    M.setFromTriplets(trip.begin(), trip.end());
    const double b_inf = b.lpNorm<Eigen::Infinity>(), b_2 = b.norm();
    SolveTiming t;
    if (m == 0 || b_inf == 0) { t.converged = true; return t; }
    for (double loosen : {30.0, 10.0, 3.0, 1.0}) {
        Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> cg;
        cg.setMaxIterations(5000);
        cg.setTolerance(loosen * k_tol * b_inf / b_2);
        const auto t0 = Clock::now();
        cg.compute(M);
        const Eigen::VectorXd x = cg.solve(b);
        t.ms = ms_since(t0);
        t.iters = int(cg.iterations());
        t.residual = (b - M * x).lpNorm<Eigen::Infinity>() / b_inf;
        t.converged = cg.info() == Eigen::Success && t.residual <= k_tol;
        if (t.converged) break;
    }
    return t;
}

// The bytes the stencil apply moves: inside the rows' spans of unknowns x, the diagonal, D
// couplings and y in double (the neighbours' x come from cache), 8 (D + 3) per cell; outside
// them only the zero written to y.
template <int D> double stencil_bytes(const PoissonSystem<D>& A) {
    const double n_span = double(A.span_cells()), n = double(A.grid().n_cells());
    return 8.0 * (D + 3) * n_span + 8.0 * (n - n_span);
}

// STREAM's triad a = b + s c over arrays well beyond the caches (24 bytes per element, as STREAM
// counts them). The first pass touches the pages.
struct Triad {
    std::vector<double> a, b, c;
    explicit Triad(size_t n) : a(n), b(n, 1.0), c(n, 2.0) { pass(); }
    double pass() {  // ms
        const auto t0 = Clock::now();
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < Index(a.size()); ++i) a[size_t(i)] = b[size_t(i)] + 3.0 * c[size_t(i)];
        const double ms = ms_since(t0);
        volatile double sink = a[a.size() / 2];
        (void)sink;
        return ms;
    }
    double gbs(double ms) const { return 24.0 * double(a.size()) / (ms * 1e-3) / 1e9; }
};

size_t triad_size(bool quick) { return quick ? (size_t(1) << 23) : (size_t(3) << 23); }

struct StencilTiming {
    double ms = 0, gbs = 0;
    double stream_beside_gbs = 0;  // the triad's best, its passes between the applies (0: not run)
};

// The best of 10 applies. With `beside`, a triad pass follows each apply: this VM's bandwidth
// moved by 40 % within an hour, so the kernel's share of STREAM is read against a STREAM of the
// same seconds as well as against the run's first one.
template <int D> StencilTiming time_stencil(const PoissonSystem<D>& A, Triad* beside = nullptr) {
    std::vector<Real> x, y;  // on huge pages, as the solvers' vectors are (big_array.h)
    assign_large(x, A.rhs().size(), Real(0));
    assign_large(y, A.rhs().size(), Real(0));
    std::copy(A.rhs().begin(), A.rhs().end(), x.begin());
    A.apply(x, y);
    double best = 1e30, best_triad = 1e30;
    for (int k = 0; k < 10; ++k) {
        const auto t0 = Clock::now();
        A.apply(x, y);
        best = std::min(best, ms_since(t0));
        std::swap(x, y);
        if (beside) best_triad = std::min(best_triad, beside->pass());
    }
    StencilTiming t;
    t.ms = best;
    t.gbs = stencil_bytes(A) / (best * 1e-3) / 1e9;
    if (beside) t.stream_beside_gbs = beside->gbs(best_triad);
    return t;
}

// The run's STREAM: best of 5 triad passes after the first.
double stream_triad_gbs(bool quick) {
    Triad t(triad_size(quick));
    double best = 1e30;
    for (int rep = 0; rep < 5; ++rep) best = std::min(best, t.pass());
    return t.gbs(best);
}

nlohmann::json timing_json(const SolveTiming& t) {
    return {{"ms", t.ms}, {"iters", t.iters}, {"residual", t.residual}, {"converged", t.converged}};
}

std::string model_name(FluidModel m) {
    switch (m) {
    case FluidModel::FreeSurface: return "free_surface";
    case FluidModel::TwoPhase: return "two_phase";
    case FluidModel::Kinematic: return "kinematic";
    }
    return "";
}

// The solves, baselines and stencil of one assembled system, into the case's JSON.
template <int D> bool solve_side_by_side(const PoissonSystem<D>& A, bool eigen, nlohmann::json& out) {
    const SolveTiming mg = time_pcg(A, PressureSolver::Multigrid);
    std::fprintf(stderr, "  multigrid PCG: %d iterations, %.1f ms\n", mg.iters, mg.ms);
    const SolveTiming mic = time_pcg(A, PressureSolver::Mic0);
    std::fprintf(stderr, "  MIC(0)-PCG: %d iterations, %.1f ms\n", mic.iters, mic.ms);
    out["solver"] = "multigrid_pcg";
    out["iters"] = mg.iters;
    out["ms_solve"] = mg.ms;
    out["ms_setup"] = mg.ms_setup;
    out["residual"] = mg.residual;
    out["converged"] = mg.converged;
    out["unknowns"] = A.n_unknowns();
    out["baselines"]["mic0_pcg"] = timing_json(mic);
    bool ok = mg.converged && mic.converged;
    if (eigen) {
        const SolveTiming ei = time_eigen(A);
        std::fprintf(stderr, "  Eigen IC-CG: %d iterations, %.1f ms\n", ei.iters, ei.ms);
        out["baselines"]["eigen_iccg"] = timing_json(ei);
        out["speedup_vs_eigen"] = ei.ms / mg.ms;
        ok = ok && ei.converged;
    }
    out["speedup_vs_mic0"] = mic.ms / mg.ms;
    const StencilTiming st = time_stencil(A);
    out["stencil_ms"] = st.ms;
    out["stencil_gbs"] = st.gbs;
    return ok;
}

template <int D> bool run_step_case(const CaseSpec& spec, nlohmann::json& out) {
    std::vector<std::string> sets{"grid.res=" + std::string(D == 2 ? "[" + std::to_string(spec.res) + "," + std::to_string(spec.res) + "]"
                                                                  : "[" + std::to_string(spec.res) + "," + std::to_string(spec.res) + "," +
                                                                        std::to_string(spec.res) + "]"),
                                  "output.frames=false"};
    SceneConfig scene = load_scene_text(spec.scene, spec.name, sets, spec.base_dir ? spec.base_dir : ".");
    const auto t0 = Clock::now();
    Session<D> session(scene);
    out["ms_scene_setup"] = ms_since(t0);
    out["model"] = model_name(scene.part<D>().params.fluid.model);
    std::vector<double> total, advect, reinit, control, solve, iters;
    while (session.time() < spec.sim_time - 1e-12 && int(session.metrics().size()) < spec.max_steps) {
        session.step();
        const StepMetrics& m = session.metrics().back();
        total.push_back(m.ms_total);
        advect.push_back(m.ms_advect);
        reinit.push_back(m.ms_reinit);
        control.push_back(m.ms_control);
        solve.push_back(m.ms_solve);
        iters.push_back(m.cg_iters);
        if (session.finished()) break;
    }
    const double t = median(total);
    out["steps"] = total.size();
    out["sim_time"] = session.time();
    out["ms_per_step"] = t;
    out["phases_ms"] = {{"advect", median(advect)}, {"reinit", median(reinit)}, {"control", median(control)},
                        {"solve", median(solve)},
                        {"other", std::max(0.0, t - median(advect) - median(reinit) - median(control) - median(solve))}};
    out["control_pct"] = t > 0 ? 100 * median(control) / t : 0;
    out["step_iters_warm"] = median(iters);
    // The median leaves out the steps that also redistance (every reinit_every CFL steps) or
    // reseed the particles; the mean over the steps after the first (which allocates the
    // solver's storage and builds the multigrid hierarchy) carries their share.
    const double t_mean = mean_after_first(total);
    out["ms_per_step_mean"] = t_mean;
    out["phases_ms_mean"] = {{"advect", mean_after_first(advect)}, {"reinit", mean_after_first(reinit)},
                             {"control", mean_after_first(control)}, {"solve", mean_after_first(solve)},
                             {"other", std::max(0.0, t_mean - mean_after_first(advect) - mean_after_first(reinit) -
                                                         mean_after_first(control) - mean_after_first(solve))}};
    std::fprintf(stderr, "  %zu steps: %.1f ms per step (median), %.1f (mean, redistancing included), solve %.1f ms, %g iterations warm\n",
                 total.size(), t, t_mean, median(solve), median(iters));
    return solve_side_by_side<D>(session.solver().pressure_system(), spec.eigen, out);
}

// fs3d_256: the first step's free-surface system of the 3D dam break at 256^3, assembled
// directly (a whole run at that size is not what this case measures).
bool run_solve_case_3d(const CaseSpec& spec, nlohmann::json& out) {
    const GridShape<3> g(IVec<3>::Constant(spec.res), 1.0 / spec.res);
    Shape<3> box;
    box.kind = Shape<3>::Kind::Box;
    box.a = Vec<3>(0, 0, 0);
    box.b = Vec<3>(0.25, 0.5, 1.0);
    const CellField<3> phi = shapes_sdf_field<3>(g, {box});
    FaceField<3> u(g);
    const Real dt = 1.0 / 30 / 4;
    for_each_face(g, 1, [&](const IVec<3>& c, Index i) {
        if (c[1] > 0 && c[1] < g.res[1]) u.u[1][size_t(i)] = -9.81 * dt;
    });
    PoissonSystem<3> A;
    A.assemble_free_surface(phi, nullptr, u, dt, 1000, {}, 1e-3);
    out["model"] = "free_surface";
    out["ms_per_step"] = nullptr;  // a solve-only case (INTERFACE.md: the solve and the stencil bandwidth)
    const bool ok = solve_side_by_side<3>(A, spec.eigen, out);
    // The same apply where every cell is an unknown (the box full of liquid): the kernel's
    // bandwidth without the dam break's seven eighths of air.
    A.assemble_free_surface(CellField<3>(g, -1.0), nullptr, u, dt, 1000, {}, 1e-3);
    Triad beside(triad_size(false));
    const StencilTiming full = time_stencil(A, &beside);
    out["stencil_full_ms"] = full.ms;
    out["stencil_full_gbs"] = full.gbs;
    out["stream_beside_gbs"] = full.stream_beside_gbs;
    out["stencil_full_pct_of_stream_beside"] = 100 * full.gbs / full.stream_beside_gbs;
    return ok;
}

std::string machine_cpu() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            const size_t p = line.find(':');
            return p == std::string::npos ? line : line.substr(p + 2);
        }
    return "unknown";
}

}  // namespace

int run_bench(const BenchOptions& options) {
    std::vector<std::string> only;
    {
        std::stringstream ss(options.only);
        std::string item;
        while (std::getline(ss, item, ','))
            if (!item.empty()) only.push_back(item);
    }
    for (const std::string& name : only)
        if (std::none_of(cases().begin(), cases().end(), [&](const CaseSpec& c) { return c.name == name; })) {
            std::string known;
            for (const CaseSpec& c : cases()) known += (known.empty() ? "" : ", ") + c.name;
            throw InputError("bench: no case \"" + name + "\"; the cases are " + known);
        }
    // The JSON file is opened now, so that an unwritable path fails before minutes of benchmark.
    std::ofstream json_out;
    if (!options.json.empty()) {
        json_out.open(options.json);
        if (!json_out) throw InputError("bench: cannot write " + options.json + " (check the folder exists and is writable)");
    }
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    nlohmann::json report;
    report["machine"] = {{"cpu", machine_cpu()},
                         {"hardware_threads", std::thread::hardware_concurrency()},
                         {"omp_threads", threads}};
    std::fprintf(stderr, "bench: STREAM-like triad...\n");
    const double stream = stream_triad_gbs(options.quick);
    report["stream_gbs"] = stream;
    report["quick"] = options.quick;
    report["cases"] = nlohmann::json::array();
    bool ok = true;
    const auto t_all = Clock::now();
    for (const CaseSpec& spec : cases()) {
        if (!only.empty() ? std::find(only.begin(), only.end(), spec.name) == only.end() : (options.quick && !spec.quick))
            continue;
        std::fprintf(stderr, "bench: %s (%dD, %d^%d)\n", spec.name.c_str(), spec.dim, spec.res, spec.dim);
        nlohmann::json c{{"name", spec.name}, {"dim", spec.dim}, {"res", spec.res}};
        const auto t0 = Clock::now();
        bool case_ok;
        if (spec.mesh && spec.morph) case_ok = run_morph_case(spec.mesh, c);
        else if (spec.mesh) case_ok = run_mesh_sdf_case(spec.mesh, spec.res, c);
        else if (!spec.scene) case_ok = run_solve_case_3d(spec, c);
        else if (spec.dim == 2) case_ok = run_step_case<2>(spec, c);
        else case_ok = run_step_case<3>(spec, c);
        c["wall_s"] = ms_since(t0) * 1e-3;
        if (c.contains("stencil_gbs")) c["stencil_pct_of_stream"] = 100 * c["stencil_gbs"].get<double>() / stream;
        if (c.contains("stencil_full_gbs"))
            c["stencil_full_pct_of_stream"] = 100 * c["stencil_full_gbs"].get<double>() / stream;
        ok = ok && case_ok;
        report["cases"].push_back(c);
    }
    report["wall_s"] = ms_since(t_all) * 1e-3;

    // The table.
    std::printf("aquaform bench: %s, %d OpenMP threads, STREAM triad %.1f GB/s\n", machine_cpu().c_str(), threads, stream);
    std::printf("%-10s %-12s %9s %9s %8s %6s %9s %6s %9s %6s %7s %7s %8s\n", "case", "model", "ms/step", "mean", "solve", "iters",
                "MIC(0)", "iters", "Eigen", "iters", "xMIC0", "xEigen", "GB/s");
    for (const auto& c : report["cases"]) {
        if (!c["baselines"].contains("mic0_pcg")) continue;  // the mesh cases: their own lines below
        auto num = [&](const char* key) { return c.contains(key) && c[key].is_number() ? c[key].get<double>() : std::nan(""); };
        const auto& bl = c["baselines"];
        const bool ei = bl.contains("eigen_iccg");
        std::printf("%-10s %-12s %9.1f %9.1f %8.1f %6d %9.1f %6d %9.1f %6d %7.1f %7.1f %8.1f\n", c["name"].get<std::string>().c_str(),
                    c["model"].get<std::string>().c_str(), num("ms_per_step"), num("ms_per_step_mean"), num("ms_solve"), c["iters"].get<int>(),
                    bl["mic0_pcg"]["ms"].get<double>(), bl["mic0_pcg"]["iters"].get<int>(),
                    ei ? bl["eigen_iccg"]["ms"].get<double>() : std::nan(""), ei ? bl["eigen_iccg"]["iters"].get<int>() : 0,
                    num("speedup_vs_mic0"), num("speedup_vs_eigen"), num("stencil_gbs"));
    }
    for (const auto& c : report["cases"])
        if (c.contains("ms_sdf"))
            std::printf("%s: mesh_sdf %.0f ms on %lld cells; a point's closest point %.2f us (every face: %.0f us), "
                        "winding number %.2f us (the exact sum: %.0f us)\n",
                        c["name"].get<std::string>().c_str(), c["ms_sdf"].get<double>(), c["cells"].get<long long>(),
                        c["closest_us"].get<double>(), c["baselines"]["closest_every_face_us"].get<double>(),
                        c["winding_us"].get<double>(), c["baselines"]["winding_exact_sum_us"].get<double>());
    for (const auto& c : report["cases"])
        if (c.contains("ms_per_round"))
            std::printf("%s: %lld unknowns, %d rounds, %.0f ms a round; volume error %.2g %% (linear interpolation %.3g %%)\n",
                        c["name"].get<std::string>().c_str(), c["unknowns"].get<long long>(), c["rounds"].get<int>(),
                        c["ms_per_round"].get<double>(), c["worst_error_pct"].get<double>(),
                        c["baselines"]["linear_interpolation"]["worst_error_pct"].get<double>());
    for (const auto& c : report["cases"])
        if (c.contains("control_pct") && c["name"].get<std::string>().rfind("spot", 0) == 0)
            std::printf("%s: the control (J from the mesh's distance) is %.1f %% of the step\n", c["name"].get<std::string>().c_str(),
                        c["control_pct"].get<double>());
    for (const auto& c : report["cases"])
        if (c.contains("stencil_full_gbs"))
            std::printf("%s, every cell an unknown: the stencil apply moves %.1f GB/s, %.0f %% of the run's STREAM and %.0f %% of "
                        "the %.1f GB/s of triad passes between the applies\n",
                        c["name"].get<std::string>().c_str(), c["stencil_full_gbs"].get<double>(),
                        c["stencil_full_pct_of_stream"].get<double>(), c["stencil_full_pct_of_stream_beside"].get<double>(),
                        c["stream_beside_gbs"].get<double>());
    std::printf("(solves: one cold start to a 1e-6 relative max-norm residual, set-up included; ms/step: median of a "
                "short run, mean: the same run's steps after the first, with the redistancing and reseeding; %.0f s in all)\n", report["wall_s"].get<double>());
    if (json_out.is_open()) {
        json_out << report.dump(2) << "\n";
        json_out.close();
        if (!json_out) throw InputError("bench: cannot write " + options.json);
        std::printf("aquaform bench: results in %s\n", options.json.c_str());
    }
    return ok ? 0 : 1;
}

}  // namespace aq::app
