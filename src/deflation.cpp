// Bubble deflation vectors (see deflation.h).
#include "deflation.h"

#include <deque>

namespace aq {

template <int D> void BubbleDeflation<D>::setup(const PoissonSystem<D>& A) {
    const GridShape<D>& g = A.grid();
    const size_t n = size_t(g.n_cells());
    label_.assign(n, -1);
    cells_.clear();
    inv_e_.clear();
    bool any_liquid = false, any_air = false;
    for (size_t i = 0; i < n; ++i) {
        if (!A.unknown()[i]) continue;
        (A.liquid()[i] ? any_liquid : any_air) = true;
    }
    if (!any_liquid || !any_air) return;  // no bubbles: one phase, or the free-surface model

    std::vector<char> seen(n, 0);
    std::deque<Index> queue;
    std::vector<Index> comp;
    for (Index start = 0; start < g.n_cells(); ++start) {
        if (seen[size_t(start)] || !A.unknown()[size_t(start)] || A.liquid()[size_t(start)]) continue;
        comp.clear();
        seen[size_t(start)] = 1;
        queue.push_back(start);
        while (!queue.empty()) {
            const Index i = queue.front();
            queue.pop_front();
            comp.push_back(i);
            const IVec<D> c = g.coord(i);
            for (int a = 0; a < D; ++a)
                for (int s = 0; s < 2; ++s) {
                    const IVec<D> nb = s ? IVec<D>(c + unit<D>(a)) : IVec<D>(c - unit<D>(a));
                    if (!g.inside(nb)) continue;
                    const Index j = g.index(nb);
                    if (seen[size_t(j)] || A.liquid()[size_t(j)] || !A.unknown()[size_t(j)]) continue;
                    if (A.off_diag(a, g.face_index(a, s ? nb : c)) == 0) continue;
                    seen[size_t(j)] = 1;
                    queue.push_back(j);
                }
        }
        // E_kk = z^T A z: the diagonals less the couplings inside the component, i.e. whatever
        // ties it to the liquid and to the open sides.
        const int k = int(inv_e_.size());
        for (Index i : comp) label_[size_t(i)] = k;
        Real e = 0, d = 0;
        for (Index i : comp) {
            const IVec<D> c = g.coord(i);
            e += A.diag()[size_t(i)];
            d += A.diag()[size_t(i)];
            for (int a = 0; a < D; ++a) {
                if (c[a] > 0 && label_[size_t(g.index(c - unit<D>(a)))] == k) e += A.off_diag(a, g.face_index(a, c));
                const IVec<D> up = c + unit<D>(a);
                if (up[a] < g.res[a] && label_[size_t(g.index(up))] == k) e += A.off_diag(a, g.face_index(a, up));
            }
        }
        if (!(e > 1e-10 * d)) {  // a component of air alone: its constant is the null space, not a bubble
            for (Index i : comp) label_[size_t(i)] = -1;
            continue;
        }
        inv_e_.push_back(1 / e);
        cells_.insert(cells_.end(), comp.begin(), comp.end());
    }
    acc_.assign(inv_e_.size(), 0);
    for (std::vector<Real>& o : out_) o.assign(n, 0);  // zero off the cells from here on
}

template <int D> const std::vector<Real>& BubbleDeflation<D>::apply_q(const std::vector<Real>& r, int slot) const {
    std::vector<Real>& y = out_[size_t(slot)];
    std::fill(acc_.begin(), acc_.end(), 0);
    for (Index i : cells_) acc_[size_t(label_[size_t(i)])] += r[size_t(i)];
    for (size_t k = 0; k < acc_.size(); ++k) acc_[k] *= inv_e_[k];
    for (Index i : cells_) y[size_t(i)] = acc_[size_t(label_[size_t(i)])];
    return y;
}

template class BubbleDeflation<2>;
template class BubbleDeflation<3>;

}  // namespace aq
