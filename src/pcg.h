// Matrix-free preconditioned conjugate gradients on a PoissonSystem, with a multigrid V-cycle
// (multigrid.h, the default) or MIC(0) (Bridson 2015, "Fluid Simulation for Computer Graphics",
// ch. 5) behind one preconditioner interface.
#pragma once
#include "params.h"
#include "poisson.h"

#include <memory>
#include <vector>

namespace aq {

template <int D> class Preconditioner {
public:
    virtual ~Preconditioner() = default;
    virtual void setup(const PoissonSystem<D>& A) = 0;
    // z = M^-1 r. z has (or is resized to) the grid's size and must be zero off the unknowns: the
    // multigrid writes only the rows' spans of its active cells and leaves the rest (the air of a
    // free surface) as it is; PcgSolver zeroes its z at the start of each solve.
    virtual void apply(const std::vector<Real>& r, std::vector<Real>& z) const = 0;
};

// Modified incomplete Cholesky, tau = 0.97, with the safety fallback to the diagonal.
template <int D> class Mic0Preconditioner final : public Preconditioner<D> {
public:
    void setup(const PoissonSystem<D>& A) override;
    void apply(const std::vector<Real>& r, std::vector<Real>& z) const override;

private:
    const PoissonSystem<D>* A_ = nullptr;
    std::vector<Real> precon_;
    mutable std::vector<Real> q_;
};

struct SolveResult {
    int iters = 0;
    Real residual = 0;      // ||r||_inf / ||b||_inf at exit
    bool converged = false;
    double ms_setup = 0;    // preconditioner set-up, wall-clock
};

template <int D> class PcgSolver {
public:
    explicit PcgSolver(PressureSolver kind = PressureSolver::Multigrid);
    ~PcgSolver();
    // Solves A x = b (b = A.rhs()) from the given x (warm start) until ||r||_inf <= tol ||b||_inf.
    SolveResult solve(const PoissonSystem<D>& A, std::vector<Real>& x, Real tol, int max_iters);
    PressureSolver kind() const { return kind_; }

private:
    void precondition(const std::vector<Real>& r, std::vector<Real>& z);

    PressureSolver kind_;
    std::unique_ptr<Preconditioner<D>> precon_;
    const PoissonSystem<D>* A_ = nullptr;
    std::vector<Real> r_, z_, s_, q_;
    std::vector<std::pair<int, int>> last_spans_;  // where the last solve wrote them (PoissonSystem::spans)
    int last_nx_ = 0;                              // of rows this long
};

}  // namespace aq
