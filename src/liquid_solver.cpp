// LiquidSolver<D>: the time step of SPEC.md §1 for the free-surface, two-phase and kinematic models.
#include "liquid_solver.h"

#include "advect.h"
#include "air_pockets.h"
#include "control.h"
#include "extrapolate.h"
#include "interpolate.h"
#include "kinematic.h"
#include "level_set.h"
#include "overlap.h"
#include "viscosity.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace aq {

namespace {

using Clock = std::chrono::steady_clock;
Real ms_since(Clock::time_point t0) { return std::chrono::duration<Real, std::milli>(Clock::now() - t0).count(); }

}  // namespace

template <int D>
LiquidSolver<D>::LiquidSolver(const GridShape<D>& grid, const SolverParams<D>& params)
    : grid_(grid), params_(params), phi_(grid, grid.h), u_(grid), p_(grid), particles_(params.particles), pcg_(params.pressure.solver) {}

template <int D> void LiquidSolver<D>::set_liquid(const CellField<D>& phi) {
    phi_ = phi;
    aq::reinitialize(phi_, 2, high_order_reinit(), reinit_band_cells());
    if (params_.particles.enabled) particles_.seed(phi_);
    volume0_ = liquid_volume(phi_);
}

template <int D> void LiquidSolver<D>::set_velocity(const FaceField<D>& u) {
    u_ = u;
    enforce_walls();
}

template <int D> void LiquidSolver<D>::set_target(const CellField<D>& phi_target) { target_ = phi_target; }

template <int D> void LiquidSolver<D>::set_control_target(const CellField<D>& phi_control) {
    control_target_ = phi_control;
    // The target's size for the auto damping: its largest extent (SPEC §3).
    Vec<D> lo = Vec<D>::Constant(std::numeric_limits<Real>::infinity()), hi = -lo;
    for (Index i = 0; i < grid_.n_cells(); ++i)
        if (phi_control[i] < 0) {
            const Vec<D> x = grid_.cell_center(grid_.coord(i));
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
    target_size_ = (hi - lo).maxCoeff() > 0 ? (hi - lo).maxCoeff() + grid_.h : grid_.h;
}

template <int D> bool LiquidSolver<D>::control_active() const {
    return control_target_ && params_.control.method != ControlMethod::None &&
           params_.fluid.model != FluidModel::Kinematic;
}

template <int D> Real LiquidSolver<D>::damping_rate() const {
    const ControlParams& c = params_.control;
    if (!control_active()) return 0;  // nothing is damped, so nothing may shorten the step
    if (c.damping) return *c.damping;
    // SPEC §3's default for the jump, and for the potential field (a potential too, which would
    // slosh for ever just the same); the feedback force has its own damping k_v.
    if (c.method == ControlMethod::Feedback) return 0;
    return auto_damping(c.k_out, params_.fluid.rho_liquid, target_size_);
}

template <int D> bool LiquidSolver<D>::bubble_mode() const {
    return params_.control.phase == ControlPhase::Air && params_.fluid.model == FluidModel::TwoPhase;
}

template <int D> std::vector<char> LiquidSolver<D>::pockets() const {
    return enclosed_air<D>(phi_, params_.walls, params_.fluid.gravity);
}

template <int D> Real LiquidSolver<D>::max_dt() const {
    const FluidParams<D>& f = params_.fluid;
    Real speed = max_face_speed(u_);
    if (f.model == FluidModel::Kinematic) {
        FaceField<D> v(grid_);
        fill_kinematic(f.velocity, t_, f.period, v);
        speed = max_face_speed(v);
    } else {
        // Bridson's estimate of the speed gravity adds within one step keeps the first steps stable.
        speed += std::sqrt(5 * grid_.h * f.gravity.norm());
    }
    if (!std::isfinite(speed)) {
        std::ostringstream msg;
        msg << "the simulation diverged after step " << n_steps_ << " (t = " << t_ << " s): non-finite velocity";
        throw SimulationError(msg.str());
    }
    Real dt = speed > 0 ? params_.cfl * grid_.h / speed : std::numeric_limits<Real>::infinity();
    if (f.model != FluidModel::Kinematic && f.sigma > 0) {
        // Brackbill et al. 1992: capillary waves of the shortest wavelength must be resolved in time
        // (SPEC §1 step 1; rho_air counts only in the two-phase model).
        const Real pi = std::acos(Real(-1)), h = grid_.h;
        dt = std::min(dt, std::sqrt((f.rho_liquid + air_density()) * h * h * h / (4 * pi * f.sigma)));
    }
    if (control_active()) dt = std::min(dt, control_max_dt(params_.control, f.rho_liquid + air_density(), grid_.h));
    const Real rate = damping_rate();
    if (rate > 0) dt = std::min(dt, 1 / rate);  // the damping factor exp(-rate dt) stays above 1/e
    return dt;
}

template <int D> StepMetrics LiquidSolver<D>::step(Real dt) {
    if (!(dt > 0) || !std::isfinite(dt)) {
        std::ostringstream msg;
        msg << "step " << n_steps_ + 1 << " (t = " << t_ << " s) was asked for a time step of " << dt << " s";
        throw SimulationError(msg.str());
    }
    const auto t_start = Clock::now();
    StepMetrics m;
    m.step = n_steps_ + 1;
    m.dt = dt;
    if (params_.fluid.model == FluidModel::Kinematic) prescribe_kinematic_velocity(t_ + 0.5 * dt);

    auto t0 = Clock::now();
    advect(dt);                                   // SPEC §1 step 2
    m.ms_advect = ms_since(t0);

    t0 = Clock::now();
    if (reinit_due(dt)) reinitialize();          // step 3
    const int reseed = params_.particles.reseed_every;  // now and then the band is reseeded (§3.4)
    if (params_.particles.enabled && reseed > 0 && m.step % reseed == 0) particles_.reseed(phi_);
    m.ms_reinit = ms_since(t0);

    std::vector<char> air;  // bubble mode's pockets: phi does not change again this step
    if (params_.fluid.model != FluidModel::Kinematic) {
        apply_gravity(dt);                        // step 4
        enforce_walls();
        apply_viscosity(dt, m);
        enforce_walls();
        t0 = Clock::now();
        // Bubble mode controls the enclosed air only (SPEC §3), found afresh every step. The force
        // baselines act on the pockets' faces; J on the crossings within the J band of a pocket,
        // so that mask is grown by two cells but never onto the air above the liquid.
        std::vector<char> band;
        const bool bubbles = control_active() && bubble_mode();
        if (bubbles) {
            air = pockets();
            band = jump_band(air);
        }
        const bool jump = jump_control_active();
        if (control_active()) apply_control_forces(dt, bubbles ? &air : nullptr);  // the baselines and the damping
        CellField<D> J;
        if (jump) {
            J = CellField<D>(grid_, 0);
            control_jump(J, bubbles ? &band : nullptr);
        }
        m.ms_control = ms_since(t0);
        if (params_.fluid.sigma > 0) surface_tension_jump(J);  // adds sigma kappa
        t0 = Clock::now();
        project(dt, jump || params_.fluid.sigma > 0 ? &J : nullptr, m);  // step 5
        m.ms_solve = ms_since(t0);
        if (params_.fluid.model == FluidModel::FreeSurface) {
            extrapolate_velocity();               // step 6: only the free surface has an air to fill
            enforce_walls();
        }
    }
    t_ += dt;
    n_steps_ = m.step;
    m.t = t_;
    measure(m, air.empty() ? nullptr : &air);   // step 7
    m.ms_total = ms_since(t_start);
    return m;
}

// level_set.reinit_every counts steps of the CFL size, in which the interface moves up to cfl
// cells. A stiff control shortens the step far below that (1.3 ms instead of 13 at 128² under
// gravity), and redistancing every 4 such steps pumped volume into the concave corners of a star
// (+6.8 % in 3 s, docs/control.md); with the control on, a step counts as its share of the CFL
// step. Without it every step counts as one, as before.
template <int D> bool LiquidSolver<D>::reinit_due(Real dt) {
    const int every = params_.level_set.reinit_every;
    if (every <= 0) return false;
    Real share = 1;
    if (control_active()) {
        const Real speed = max_face_speed(u_) + std::sqrt(5 * grid_.h * params_.fluid.gravity.norm());
        const Real dt_cfl = speed > 0 ? params_.cfl * grid_.h / speed : std::numeric_limits<Real>::infinity();
        share = std::min(Real(1), dt / dt_cfl);
    }
    reinit_progress_ += share;
    if (reinit_progress_ < every - 1e-9) return false;
    reinit_progress_ = 0;
    return true;
}

template <int D> void LiquidSolver<D>::advect(Real dt) {
    const bool cubic = params_.level_set.cubic_advection;
    if (params_.level_set.maccormack) advect_scalar_maccormack(phi_, u_, dt, phi_next_);
    else advect_scalar(phi_, u_, dt, cubic, phi_next_);
    std::swap(phi_, phi_next_);
    if (params_.particles.enabled) {
        // Enright et al. 2002 §3: the particles move with the same velocity, then repair phi.
        particles_.advect_and_correct(u_, dt, phi_, use_air_particles());
    }
    if (params_.fluid.model == FluidModel::Kinematic) return;
    // Free surface: a face with no liquid cell beside it is overwritten by the extrapolation of
    // step 6 (or zeroed beyond its band) before anything reads it, so only the faces next to the
    // liquid are advected; 3 cells of margin cover the redistancing's small shifts of the surface
    // before the projection. At 128^3 the dam break's velocity advection is 5x cheaper.
    const bool free_surface = params_.fluid.model == FluidModel::FreeSurface;
    advect_velocity(u_, dt, false, u_next_, free_surface ? &phi_ : nullptr, 3 * grid_.h);
    std::swap(u_, u_next_);
}

// Air particles correct only where the air's velocity is real: not in the free-surface model.
template <int D> bool LiquidSolver<D>::use_air_particles() const { return params_.fluid.model != FluidModel::FreeSurface; }

// Surface tension needs the curvature, which only second-order distances two cells either side of
// the interface give (docs/design.md); without it the first-order sweep keeps the tested figures.
// The jump control needs them too: J = k phiT is constant along a surface at rest on the target
// only when phi is a distance there as phiT is (a drop in a concentric target moved at 2e-3 m/s
// under a 500 Pa jump with the first-order distances, 2e-5 m/s with these; tests/test_control.cpp).
template <int D> bool LiquidSolver<D>::jump_control_active() const {
    return control_active() && params_.control.method == ControlMethod::Jump;
}

template <int D> bool LiquidSolver<D>::high_order_reinit() const {
    return params_.level_set.high_order || jump_control_active() ||
           (params_.fluid.sigma > 0 && params_.fluid.model != FluidModel::Kinematic);
}

// The redistancing during a run sweeps a narrow band (level_set.h). Every reader of phi looks
// within a few cells of the interface: the velocity extrapolation (extrapolation_layers, 6 by
// default, and the upwind neighbours it compares, nearer still), the particles (band + 1, 4),
// the velocity advection's near-liquid test (3), the jump control and surface tension (2 to 3);
// beyond that only the sign counts. The band is the deepest of them and 2 cells more (8 by
// default), where phi is the distance the whole-grid sweep gives. The first redistancing
// (set_liquid) keeps to the band too: a whole-grid distance there made phi's back-trace trace
// every cell until the first redistancing of the run (at 128^3, 45 ms a step instead of 19 for
// the dam break's first three steps), for values nothing reads.
template <int D> Real LiquidSolver<D>::reinit_band_cells() const {
    return std::max<Real>(Real(extrapolation_layers()), params_.particles.band + 1) + 2;
}

template <int D> void LiquidSolver<D>::reinitialize() {
    aq::reinitialize(phi_, 2, high_order_reinit(), reinit_band_cells());
    if (!params_.particles.enabled) return;
    // Reinitialization moves the interface a little; the particles put it back and their radii
    // follow the new distances (Enright et al. 2002 §3.3).
    particles_.correct_and_adjust_radii(phi_, use_air_particles());
}

template <int D> void LiquidSolver<D>::apply_gravity(Real dt) {
    for (int a = 0; a < D; ++a) {
        const Real dv = dt * params_.fluid.gravity[a];
        if (dv == 0) continue;
        std::vector<Real>& ua = u_.u[a];
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < Index(ua.size()); ++i) ua[size_t(i)] += dv;
    }
}

template <int D> Real LiquidSolver<D>::air_density() const {
    return params_.fluid.model == FluidModel::TwoPhase ? params_.fluid.rho_air : 0;
}

template <int D> void LiquidSolver<D>::apply_viscosity(Real dt, StepMetrics& m) {
    // Inviscid fluids come back bitwise unchanged from the module itself.
    const ViscosityResult r = aq::apply_viscosity<D>(u_, phi_, dt, params_.fluid, params_.walls);
    m.cg_iters += r.iters;
    if (!r.converged) {
        std::ostringstream msg;
        msg << "viscosity solve did not converge at step " << n_steps_ + 1 << " (t = " << t_ << " s): relative residual "
            << r.residual << " after " << r.iters << " iterations";
        throw SimulationError(msg.str());
    }
}

template <int D> void LiquidSolver<D>::apply_control_forces(Real dt, const std::vector<char>* controlled) {
    apply_control_force(u_, phi_, *control_target_, params_.control, t_, dt, controlled);
    damp_velocity(u_, damping_rate(), dt);
    enforce_walls();
}

template <int D> void LiquidSolver<D>::control_jump(CellField<D>& J, const std::vector<char>* controlled) const {
    add_control_jump(phi_, *control_target_, params_.control, t_, controlled, J);
}

template <int D> std::vector<char> LiquidSolver<D>::jump_band(const std::vector<char>& air) const {
    std::vector<char> band = dilate_box<D>(grid_.res, air, 2);
    for (size_t i = 0; i < band.size(); ++i) band[i] = band[i] && (air[i] || phi_.data[i] < 0);
    return band;
}

template <int D> CellField<D> LiquidSolver<D>::interface_jump() const {
    CellField<D> J(grid_, 0);
    if (jump_control_active()) {
        if (bubble_mode()) {
            const std::vector<char> band = jump_band(pockets());
            control_jump(J, &band);
        } else {
            control_jump(J, nullptr);
        }
    }
    if (params_.fluid.sigma > 0 && params_.fluid.model != FluidModel::Kinematic) surface_tension_jump(J);
    return J;
}

template <int D> void LiquidSolver<D>::surface_tension_jump(CellField<D>& J) const {
    // Adds J_sigma = sigma kappa at the cell centres next to the interface (SPEC §2); the assembly
    // interpolates it to each crossing. Only cells with a neighbour across the interface matter.
    const Real sigma = params_.fluid.sigma;
    if (J.data.empty()) J = CellField<D>(grid_, 0);
    const Real band = 2 * grid_.h;
    for_each_cell(grid_, [&](const IVec<D>& c, Index i) {
        if (std::abs(phi_[i]) < band) J[i] += sigma * curvature(phi_, c);
    });
}

template <int D> void LiquidSolver<D>::project(Real dt, const CellField<D>* Jp, StepMetrics& m) {
    const FluidParams<D>& f = params_.fluid;
    const PressureParams& pp = params_.pressure;
    if (f.model == FluidModel::TwoPhase) {
        // The modified GFM's [p_x] estimate (SPEC §2) reads the last pressure; the assembly is done
        // with it before the solve overwrites p_.
        const CellField<D>* p_prev = f.gfm == GfmVariant::Modified ? &p_ : nullptr;
        system_.assemble_two_phase(phi_, Jp, u_, dt, f.rho_liquid, f.rho_air, f.gfm, p_prev, params_.walls);
    } else {
        system_.assemble_free_surface(phi_, Jp, u_, dt, f.rho_liquid, params_.walls, pp.min_theta);
    }
    // Warm start from the last pressure (SPEC §1 step 5), its jump moved with the interface (after
    // the assembly: the modified GFM reads the last pressure as it was).
    std::vector<Real>& p = p_.data;
    warm_start_.carry_jump(p, phi_, Jp);
    const SolveResult r = pcg_.solve(system_, p, pp.tol, pp.max_iters);
    m.cg_iters += r.iters;
    m.cg_residual = r.residual;
    m.theta_clamps = system_.theta_clamps();
    if (!r.converged) {
        std::ostringstream msg;
        msg << "pressure solve did not converge at step " << n_steps_ + 1 << " (t = " << t_ << " s): relative residual "
            << r.residual << " after " << r.iters << " iterations (tolerance " << pp.tol << ")";
        throw SimulationError(msg.str());
    }
    system_.update_velocity(p, dt, u_);
    m.max_div = system_.max_divergence(u_);
}

template <int D> void LiquidSolver<D>::extrapolate_velocity() {
    auto valid = liquid_faces(phi_);
    extrapolate_faces<D>(u_, phi_, valid, extrapolation_layers());
    // Faces beyond the extrapolated band keep stale values; zero them so they cannot blow up.
    for (int a = 0; a < D; ++a) {
        const std::vector<char>& va = valid[a];
        std::vector<Real>& ua = u_.u[a];
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < Index(ua.size()); ++i)
            if (!va[size_t(i)]) ua[size_t(i)] = 0;
    }
}

// The next step's RK2 back-trace reaches cfl cells into the air and samples 2 more around its
// foot, so the band must be at least that deep whatever the parameter says.
template <int D> int LiquidSolver<D>::extrapolation_layers() const {
    return std::max(params_.level_set.extrapolation_layers, int(std::ceil(params_.cfl)) + 3);
}

template <int D> void LiquidSolver<D>::enforce_walls() {
    // Closed sides are Neumann faces with zero normal velocity (SPEC §2); open sides are left free.
    for (int a = 0; a < D; ++a) {
        if (params_.walls[a] == WallType::Open) continue;
        const IVec<D> fr = grid_.face_res(a);
        IVec<D> side = fr;  // the faces of one side: the face grid one layer thick along a
        side[a] = 1;
        for (const int layer : {0, grid_.res[a]})
            for_each_point<D>(side, [&](IVec<D> c, Index) {
                c[a] = layer;
                u_.u[a][size_t(GridShape<D>::flat(fr, c))] = 0;
            });
    }
}

template <int D> void LiquidSolver<D>::prescribe_kinematic_velocity(Real t) {
    fill_kinematic(params_.fluid.velocity, t, params_.fluid.period, u_);
}

template <int D> void LiquidSolver<D>::measure(StepMetrics& m, const std::vector<char>* air) const {
    const Overlap ov = overlap<D>(phi_, target_ && !bubble_mode() ? &*target_ : nullptr);
    m.volume = ov.a;
    m.volume_error_pct = volume0_ > 0 ? 100 * (ov.a - volume0_) / volume0_ : 0;
    // Kinetic energy and speed over the fluid cells: the liquid, and in the two-phase model the air
    // too (INTERFACE.md: "the sum over fluid cells"; spurious currents live on both sides).
    const bool both = params_.fluid.model == FluidModel::TwoPhase;
    const Real cell = grid_.cell_volume();
    // Per slab of the slowest axis, then summed in slab order: the same bits on any thread count.
    const int n_k = grid_.res[D - 1];
    std::vector<Real> ke_k(size_t(n_k), 0), vmax_k(size_t(n_k), 0);
    std::vector<int> bad_k(size_t(n_k), 0);  // non-finite phi or velocity
    const Index n_slab = grid_.n_cells() / n_k;
    const int nx = grid_.res[0];
    // Row by row, each face found by offsets from the row's first: the lower face along a of cell
    // x is at x plus the row's offset in the face grid of a, the upper one a stride further.
    std::array<IVec<D>, D> fres;
    std::array<Index, D> fstride;
    for (int a = 0; a < D; ++a) {
        fres[size_t(a)] = grid_.face_res(a);
        fstride[size_t(a)] = GridShape<D>::stride(fres[size_t(a)], a);
    }
#pragma omp parallel for schedule(static)
    for (int k = 0; k < n_k; ++k) {
        Real ke = 0, vmax = 0;
        int bad = 0;
        for (Index j0 = 0; j0 < n_slab; j0 += nx) {
            const Index i0 = Index(k) * n_slab + j0;
            const IVec<D> c = grid_.coord(i0);
            const Real* u_row[D];
            for (int a = 0; a < D; ++a) u_row[a] = u_.u[size_t(a)].data() + GridShape<D>::flat(fres[size_t(a)], c);
            for (int x = 0; x < nx; ++x) {
                const Index i = i0 + x;
                if (!std::isfinite(phi_[i])) ++bad;
                const bool liquid = phi_[i] < 0;
                if (!liquid && !both) continue;
                const Real rho = liquid ? params_.fluid.rho_liquid : params_.fluid.rho_air;
                Vec<D> v;
                for (int a = 0; a < D; ++a) v[a] = 0.5 * (u_row[a][x] + u_row[a][x + fstride[size_t(a)]]);
                if (!v.allFinite()) ++bad;
                ke += 0.5 * rho * v.squaredNorm() * cell;
                vmax = std::max(vmax, v.norm());
            }
        }
        ke_k[size_t(k)] = ke;
        vmax_k[size_t(k)] = vmax;
        bad_k[size_t(k)] = bad;
    }
    Real ke = 0, vmax = 0;
    int bad = 0;
    for (int k = 0; k < n_k; ++k) {
        ke += ke_k[size_t(k)];
        vmax = std::max(vmax, vmax_k[size_t(k)]);
        bad += bad_k[size_t(k)];
    }
    const bool finite = bad == 0;
    m.kinetic_energy = ke;
    m.max_speed = vmax;
    if (!finite) {
        std::ostringstream msg;
        msg << "the simulation diverged at step " << m.step << " (t = " << m.t << " s): non-finite level set or velocity";
        throw SimulationError(msg.str());
    }
    if (!target_) return;
    // SPEC §9: in bubble mode the IoU is that of the enclosed air with the target, so the field
    // measured is the pockets' air (negative inside them, positive everywhere else).
    const CellField<D>* shape = &phi_;
    CellField<D> bubbles;
    if (bubble_mode()) {
        bubbles = pocket_field(phi_, air ? *air : pockets());
        shape = &bubbles;
    }
    m.iou_target = bubble_mode() ? overlap<D>(*shape, &*target_).iou() : ov.iou();
    // Mean |phiT| over the interface crossings of the cell edges, in cells (SPEC §9).
    const std::vector<Crossing<D>> xs = interface_crossings(*shape);
    Real sum = 0;
    for (const Crossing<D>& x : xs) sum += std::abs(sample(*target_, x.x));
    m.shape_error = xs.empty() ? std::numeric_limits<Real>::quiet_NaN() : sum / (Real(xs.size()) * grid_.h);
}

template class LiquidSolver<2>;
template class LiquidSolver<3>;

}  // namespace aq
