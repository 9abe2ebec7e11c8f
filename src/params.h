// Plain parameter structs of the solver, with defaults and units (SPEC.md §1, §2, §10).
// The scene parser fills them, the GUI binds sliders to them; nothing else copies them.
#pragma once
#include "types.h"

#include <array>
#include <optional>

namespace aq {

enum class FluidModel { FreeSurface, TwoPhase, Kinematic };
enum class GfmVariant { Variable, Classic, Modified };     // SPEC §2 (two-phase variants come with issue #3)
enum class WallType { FreeSlip, NoSlip, Open };            // one per axis, both sides (INTERFACE.md grid.walls)
enum class KinematicField { Rotation, Deformation };       // SPEC §10

template <int D> struct FluidParams {
    FluidModel model = FluidModel::FreeSurface;
    Real rho_liquid = 1000;          // kg/m^3
    Real rho_air = 1;                // kg/m^3 (ignored by the free-surface model)
    Real sigma = 0;                  // N/m surface tension (issue #3)
    Real mu_liquid = 0;              // Pa s (issue #3)
    Real mu_air = 0;                 // Pa s (issue #3)
    Vec<D> gravity = Vec<D>::Zero(); // m/s^2
    GfmVariant gfm = GfmVariant::Variable;
    KinematicField velocity = KinematicField::Rotation;  // kinematic model only
    Real period = 1;                 // s, kinematic model: T of SPEC §10
};

enum class PressureSolver { Multigrid, Mic0 };   // CG's preconditioner (docs/performance.md)

struct PressureParams {
    PressureSolver solver = PressureSolver::Multigrid;
    Real tol = 1e-6;                 // stop when ||r||_inf <= tol ||b||_inf (SPEC §1 step 5)
    int max_iters = 2000;            // a solve that needs more has failed
    Real min_theta = 1e-3;           // clamp of the distance to the crossing, in cells (SPEC §2)
};

struct LevelSetParams {
    bool cubic_advection = true;     // clamped cubic sampling of phi in the back-trace (less volume loss)
    bool maccormack = false;         // MacCormack correction of phi's advection (SPEC §1 step 2 option)
    bool high_order = false;         // closest-point (Chopp 2001) distances near the interface; always on
                                     // when sigma > 0, since the curvature needs them (docs/design.md)
    int reinit_every = 4;            // steps between reinitializations (each one moves the interface a little;
                                     // the scan behind this choice is in docs/design.md)
    int extrapolation_layers = 6;    // cells of velocity extrapolated into the air (SPEC §1 step 6; at least cfl + 3)
};

// Particle level set of Enright et al. 2002 (src/particle_level_set.h).
struct ParticleLevelSetParams {
    bool enabled = true;             // SPEC §1 step 2: on by default, plain level set as a switch
    int per_cell_2d = 16;            // particles seeded per band cell (Enright et al. use 16 in 2D)
    int per_cell_3d = 32;            //   and 64 in 3D; 32 keeps memory moderate at 128^3
    Real band = 3;                   // cells: particles live where |phi| < band h
    Real r_min = 0.1, r_max = 0.5;   // radius bounds, in cells (Enright et al. §3)
    int reseed_every = 20;           // steps between reseedings of the band
};

// Target control (SPEC §3: the first paper's pressure jump; §3.2: the external-force baselines).
enum class ControlMethod { Jump, Potential, Feedback, None };
enum class ControlPhase { Liquid, Air };            // air: bubble mode, two-phase only
enum class InsideLaw { Linear, NegativeTension };
enum class MatchVolume { Source, Target, Off };     // applied once, when the scene is set up

struct ControlParams {
    ControlMethod method = ControlMethod::Jump;
    ControlPhase phase = ControlPhase::Liquid;
    Real k_out = 5000;               // Pa/m: J = k_out d where the surface is outside the target (d > 0)
    Real k_in = 5000;                // Pa/m: J = k_in d inside it (d <= 0), linear law
    InsideLaw inside_law = InsideLaw::Linear;
    Real sigma_c = 0;                // N/m: J = -sigma_c kappa inside the target, negative_tension law
    std::optional<Real> j_max;       // Pa clamp of |J_control|; none by default (SPEC §3)
    Real ramp_time = 0.2;            // s over which the gains ramp in linearly
    std::optional<Real> damping;     // 1/s in the band |phi| < 3h; none: "auto" = sqrt(k_out / (rho L))
    MatchVolume match_volume = MatchVolume::Source;
    Real k_ext = 50;                 // 1/s^2, potential-field baseline (Hong & Kim 2004)
    Real k_s = 50;                   // 1/s^2, feedback baseline (Shi & Yu 2005)
    Real k_v = 2;                    // 1/s, feedback baseline's velocity damping
};

template <int D> struct SolverParams {
    FluidParams<D> fluid;
    std::array<WallType, D> walls{};  // free slip by default
    PressureParams pressure;
    LevelSetParams level_set;
    ParticleLevelSetParams particles;
    ControlParams control;            // acts once a control target is set (LiquidSolver::set_control_target)
    Real cfl = 1.0;                   // CFL number C of SPEC §1 step 1 (2 loses 4x more volume in a splash)
};

}  // namespace aq
