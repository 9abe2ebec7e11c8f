// LiquidSolver<D>: the state of one liquid simulation and step(dt), the algorithm of SPEC.md §1.
#pragma once
#include "grid.h"
#include "params.h"
#include "particle_level_set.h"
#include "pcg.h"
#include "poisson.h"
#include "step_metrics.h"
#include "warm_start.h"

#include <optional>
#include <vector>
#include <stdexcept>

namespace aq {

// Thrown when a step produces NaN/inf or the pressure solve fails (INTERFACE.md exit code 1).
struct SimulationError : std::runtime_error { using std::runtime_error::runtime_error; };

template <int D> class LiquidSolver {
public:
    LiquidSolver(const GridShape<D>& grid, const SolverParams<D>& params);

    // Initial state: liquid signed distance (negative inside; reinitialized here) and velocity.
    void set_liquid(const CellField<D>& phi);
    void set_velocity(const FaceField<D>& u);
    // Optional target signed distance for iou_target and shape_error (SPEC §9).
    void set_target(const CellField<D>& phi_target);
    // The signed distance the control of params().control acts towards (SPEC §3): the target,
    // or the target shifted to the liquid's volume (match_volume "target"). Without one, or with
    // method "none", no control acts. Set it before set_liquid: the jump control redistances
    // phi to second order (see high_order_reinit).
    void set_control_target(const CellField<D>& phi_control);
    bool control_active() const;
    // The damping rate in use, 1/s: control.damping, or SPEC §3's default for this target.
    Real damping_rate() const;
    // Bubble mode: the enclosed air cells (air_pockets.h) of the current state.
    std::vector<char> pockets() const;
    bool bubble_mode() const;          // control.phase "air" in the two-phase model

    // Largest stable step: the CFL condition, the surface-tension and control-stiffness limits
    // (SPEC §1 step 1; viscosity is implicit and sets none).
    Real max_dt() const;
    // One step of SPEC §1; returns the metrics of §9. Throws SimulationError on divergence.
    StepMetrics step(Real dt);

    const GridShape<D>& grid() const { return grid_; }
    SolverParams<D>& params() { return params_; }
    const SolverParams<D>& params() const { return params_; }
    const CellField<D>& phi() const { return phi_; }
    const FaceField<D>& velocity() const { return u_; }
    const CellField<D>& pressure() const { return p_; }
    const ParticleLevelSet<D>& particles() const { return particles_; }
    const CellField<D>* target() const { return target_ ? &*target_ : nullptr; }
    const CellField<D>* control_target() const { return control_target_ ? &*control_target_ : nullptr; }
    // The pressure jump J (SPEC §2, §3) the projection applies across the current interface: the
    // control's (jump method) plus sigma kappa, at the cells next to the interface, 0 elsewhere.
    // For viewers: it is what the next step would use before advection moves phi.
    CellField<D> interface_jump() const;
    // The last step's pressure system, assembled (for the benchmark's side-by-side solves).
    const PoissonSystem<D>& pressure_system() const { return system_; }
    Real time() const { return t_; }
    Index steps() const { return n_steps_; }
    Real initial_volume() const { return volume0_; }

private:
    void advect(Real dt);
    bool reinit_due(Real dt);
    void reinitialize();
    bool use_air_particles() const;
    void apply_gravity(Real dt);
    void apply_viscosity(Real dt, StepMetrics& m);
    void apply_control_forces(Real dt, const std::vector<char>* controlled);
    void surface_tension_jump(CellField<D>& J) const;
    void control_jump(CellField<D>& J, const std::vector<char>* controlled) const;
    // Bubble mode: the cells whose J applies, the pockets grown by the J band but never onto the
    // air above the liquid.
    std::vector<char> jump_band(const std::vector<char>& air) const;
    Real air_density() const;
    bool high_order_reinit() const;
    bool jump_control_active() const;  // a control acts and it is the jump method
    void project(Real dt, const CellField<D>* J, StepMetrics& m);
    void extrapolate_velocity();
    int extrapolation_layers() const;  // cells of velocity extrapolated into the air
    Real reinit_band_cells() const;    // the narrow band of the redistancing during a run
    void enforce_walls();
    void prescribe_kinematic_velocity(Real t);
    // air: the step's pockets when it found them already (bubble mode), else nullptr.
    void measure(StepMetrics& m, const std::vector<char>* air) const;

    GridShape<D> grid_;
    SolverParams<D> params_;
    CellField<D> phi_;
    FaceField<D> u_;
    // The advection's outputs, swapped with phi_ and u_: their storage (tens of MB at 128^3) is
    // reused from step to step instead of being faulted in afresh (docs/performance.md).
    CellField<D> phi_next_;
    FaceField<D> u_next_;
    CellField<D> p_;
    PressureWarmStart<D> warm_start_;  // the last pressure's jump carried with the interface
    std::optional<CellField<D>> target_;
    std::optional<CellField<D>> control_target_;
    Real target_size_ = 0;             // m: the control target's largest extent, for the auto damping
    ParticleLevelSet<D> particles_;
    PoissonSystem<D> system_;
    PcgSolver<D> pcg_;
    Real t_ = 0;
    Index n_steps_ = 0;
    Real reinit_progress_ = 0;         // steps since the last redistancing, in CFL steps
    Real volume0_ = 0;
};

}  // namespace aq
