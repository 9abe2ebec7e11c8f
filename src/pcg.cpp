// Matrix-free PCG with MIC(0) (see pcg.h).
#include "pcg.h"

#include "big_array.h"
#include "multigrid.h"
#include "ordered_sum.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace aq {

namespace {

// The CG vectors are zero off the unknowns by construction (b, A x and both preconditioners'
// outputs are), so the kernels below visit only the rows' spans of unknowns (most of a free
// surface's grid is air): sums in ordered_span_sums, which keeps ordered_sums' bits, and
// element-wise updates that would only turn zeros into zeros elsewhere.
using Spans = std::vector<std::pair<int, int>>;

Real dot(const std::vector<Real>& x, const std::vector<Real>& y, int nx, const Spans& spans) {
    return ordered_span_sums<1>(Index(x.size()), nx, spans, [&](Index lo, Index hi, std::array<Real, 1>& s) {
        for (Index i = lo; i < hi; ++i) s[0] += x[size_t(i)] * y[size_t(i)];
    })[0];
}

// Two dot products with x in one pass.
std::pair<Real, Real> dot2(const std::vector<Real>& x, const std::vector<Real>& y, const std::vector<Real>& w, int nx,
                           const Spans& spans) {
    const std::array<Real, 2> st = ordered_span_sums<2>(Index(x.size()), nx, spans, [&](Index lo, Index hi, std::array<Real, 2>& s) {
        for (Index i = lo; i < hi; ++i) {
            s[0] += x[size_t(i)] * y[size_t(i)];
            s[1] += x[size_t(i)] * w[size_t(i)];
        }
    });
    return {st[0], st[1]};
}

// max |x| over the rows' spans (x is zero elsewhere).
Real max_abs(const std::vector<Real>& x, int nx, const Spans& spans) {
    const Index rows = Index(spans.size());
    Real m = 0;
#pragma omp parallel for reduction(max : m) schedule(static)
    for (Index row = 0; row < rows; ++row)
        for (Index i = row * nx + spans[size_t(row)].first; i < row * nx + spans[size_t(row)].second; ++i)
            m = std::max(m, std::abs(x[size_t(i)]));
    return m;
}

// x += alpha s, r -= alpha q, and max |r|, in one pass.
Real update_x_r(Real alpha, const std::vector<Real>& s, const std::vector<Real>& q, std::vector<Real>& x, std::vector<Real>& r,
                int nx, const Spans& spans) {
    const Index rows = Index(spans.size());
    Real m = 0;
#pragma omp parallel for reduction(max : m) schedule(static)
    for (Index row = 0; row < rows; ++row)
        for (Index i = row * nx + spans[size_t(row)].first; i < row * nx + spans[size_t(row)].second; ++i) {
            x[size_t(i)] += alpha * s[size_t(i)];
            r[size_t(i)] -= alpha * q[size_t(i)];
            m = std::max(m, std::abs(r[size_t(i)]));
        }
    return m;
}

}  // namespace

template <int D> void Mic0Preconditioner<D>::setup(const PoissonSystem<D>& A) {
    // Bridson, "Fluid Simulation for Computer Graphics" (2nd ed.) fig. 5.7, for any D:
    // e = A_ii - sum_a (A_{i-a,i} p_{i-a})^2 - tau sum_a A_{i-a,i} (sum_{b != a} A_{i-a,i-a+b}) p_{i-a}^2.
    constexpr Real tau = 0.97, safety = 0.25;
    A_ = &A;
    const GridShape<D>& g = A.grid();
    precon_.assign(size_t(g.n_cells()), 0);
    q_.assign(size_t(g.n_cells()), 0);
    for (Index i = 0; i < g.n_cells(); ++i) {
        const Real d = A.diag()[size_t(i)];
        if (!A.unknown()[size_t(i)] || d <= 0) continue;
        const IVec<D> c = g.coord(i);
        Real e = d;
        for (int a = 0; a < D; ++a) {
            if (c[a] == 0) continue;
            const IVec<D> nb = c - unit<D>(a);
            const Real pn = precon_[size_t(g.index(nb))];
            if (pn == 0) continue;
            const Real k = A.off_diag(a, g.face_index(a, c));
            Real other = 0;
            for (int b = 0; b < D; ++b)
                if (b != a && nb[b] + 1 < g.res[b]) other += A.off_diag(b, g.face_index(b, nb + unit<D>(b)));
            e -= (k * pn) * (k * pn) + tau * k * other * pn * pn;
        }
        if (e < safety * d) e = d;
        precon_[size_t(i)] = 1 / std::sqrt(e);
    }
}

template <int D> void Mic0Preconditioner<D>::apply(const std::vector<Real>& r, std::vector<Real>& z) const {
    const PoissonSystem<D>& A = *A_;
    const GridShape<D>& g = A.grid();
    const Index n = g.n_cells();
    z.assign(size_t(n), 0);
    // Solve L q = r (forward), then L^T z = q (backward); L = (E + lower part of A) E^-1 ... as in Bridson.
    for (Index i = 0; i < n; ++i) {
        const Real pi = precon_[size_t(i)];
        if (pi == 0) { q_[size_t(i)] = 0; continue; }
        const IVec<D> c = g.coord(i);
        Real t = r[size_t(i)];
        for (int a = 0; a < D; ++a) {
            if (c[a] == 0) continue;
            const Index j = g.index(c - unit<D>(a));
            t -= A.off_diag(a, g.face_index(a, c)) * precon_[size_t(j)] * q_[size_t(j)];
        }
        q_[size_t(i)] = t * pi;
    }
    for (Index i = n - 1; i >= 0; --i) {
        const Real pi = precon_[size_t(i)];
        if (pi == 0) continue;
        const IVec<D> c = g.coord(i);
        Real t = q_[size_t(i)];
        for (int a = 0; a < D; ++a) {
            if (c[a] + 1 >= g.res[a]) continue;
            const IVec<D> up = c + unit<D>(a);
            t -= A.off_diag(a, g.face_index(a, up)) * pi * z[size_t(g.index(up))];
        }
        z[size_t(i)] = t * pi;
    }
}

template <int D>
PcgSolver<D>::PcgSolver(PressureSolver kind)
    : kind_(kind),
      precon_(kind == PressureSolver::Mic0 ? std::unique_ptr<Preconditioner<D>>(std::make_unique<Mic0Preconditioner<D>>())
                                           : std::make_unique<MultigridPreconditioner<D>>()) {}

template <int D> PcgSolver<D>::~PcgSolver() = default;

template <int D> void PcgSolver<D>::precondition(const std::vector<Real>& r, std::vector<Real>& z) {
    precon_->apply(r, z);
    A_->project_null_space(z);
}

template <int D> SolveResult PcgSolver<D>::solve(const PoissonSystem<D>& A, std::vector<Real>& x, Real tol, int max_iters) {
    const std::vector<Real>& b = A.rhs();
    const size_t n = b.size();
    x.resize(n, 0);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < Index(n); ++i)
        if (!A.unknown()[size_t(i)]) x[size_t(i)] = 0;
    A.project_null_space(x);
    SolveResult res;
    const int nx = A.grid().res[0];
    const Spans& spans = A.spans();
    const Real b_norm = max_abs(b, nx, spans);  // b is zero off the unknowns
    if (b_norm <= 1e-13 * A.rhs_scale() || b_norm == 0) {  // b is round-off: the answer is p = const
        std::fill(x.begin(), x.end(), 0);
        res.converged = true;
        return res;
    }
    // The vectors are written only in the rows' spans of unknowns (as b and A x are zero outside
    // them): those of the last solve are cleared, and the new ones, where z may be left as it is
    // (the multigrid writes its active cells only). At 128^3 the dam break's unknowns are an eighth
    // of the grid, and whole-grid passes here took about a tenth of its solve.
    if (r_.size() != n || last_nx_ != nx || last_spans_.size() != spans.size()) {  // another grid
        for (std::vector<Real>* v : {&r_, &z_, &s_, &q_}) assign_large(*v, n, Real(0));  // huge pages for the 3D vectors
    } else {
        for (const Spans* sp : {static_cast<const Spans*>(&last_spans_), &spans})
            for_each_span(nx, *sp, [&](Index lo, Index hi) {
                for (std::vector<Real>* v : {&r_, &z_, &s_, &q_}) std::fill(v->begin() + lo, v->begin() + hi, Real(0));
            });
    }
    last_spans_ = spans;
    last_nx_ = nx;
    A.apply_in_spans(x, q_);
    for_each_span(nx, spans, [&](Index lo, Index hi) {
        for (Index i = lo; i < hi; ++i) r_[size_t(i)] = b[size_t(i)] - q_[size_t(i)];
    });
    A.project_null_space(r_);
    res.residual = max_abs(r_, nx, spans) / b_norm;
    if (res.residual <= tol) { res.converged = true; return res; }

    const auto t0 = std::chrono::steady_clock::now();
    precon_->setup(A);
    A_ = &A;
    res.ms_setup = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    precondition(r_, z_);
    for_each_span(nx, spans, [&](Index lo, Index hi) { std::copy(z_.begin() + lo, z_.begin() + hi, s_.begin() + lo); });
    Real rho = dot(z_, r_, nx, spans);
    for (res.iters = 1; res.iters <= max_iters; ++res.iters) {
        A.apply_in_spans(s_, q_);  // q is zero outside the spans since the first apply
        const Real sq = dot(s_, q_, nx, spans);
        if (!(sq > 0)) break;  // breakdown: not positive definite on this subspace
        const Real alpha = rho / sq;
        res.residual = update_x_r(alpha, s_, q_, x, r_, nx, spans) / b_norm;
        if (res.residual <= tol) break;
        precondition(r_, z_);
        // Polak-Ribiere's beta (flexible CG), z.(r - r_old) / rho = -alpha z.q / rho: the float
        // V-cycle is linear only up to round-off, and this form keeps CG's convergence when the
        // preconditioner varies that little (Notay 2000); for a fixed one it equals z.r / rho.
        const auto [rho_new, zq] = dot2(z_, r_, q_, nx, spans);
        const Real beta = -alpha * zq / rho;
        rho = rho_new;
        for_each_span(nx, spans, [&](Index lo, Index hi) {
            for (Index i = lo; i < hi; ++i) s_[size_t(i)] = z_[size_t(i)] + beta * s_[size_t(i)];
        });
    }
    if (res.residual <= tol) res.converged = true;
    res.iters = std::min(res.iters, max_iters);
    return res;
}

template class Mic0Preconditioner<2>;
template class Mic0Preconditioner<3>;
template class PcgSolver<2>;
template class PcgSolver<3>;

}  // namespace aq
