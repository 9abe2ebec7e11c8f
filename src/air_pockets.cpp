// Enclosed air pockets by flood fill (see air_pockets.h).
#include "air_pockets.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace aq {

template <int D>
std::vector<char> enclosed_air(const CellField<D>& phi, const std::array<WallType, D>& walls, const Vec<D>& gravity) {
    const GridShape<D>& g = phi.shape;
    const Index n = g.n_cells();
    int up_axis = D > 1 ? 1 : 0, up_side = 1;  // +y without gravity
    if (gravity.norm() > 0) {
        gravity.cwiseAbs().maxCoeff(&up_axis);
        up_side = gravity[up_axis] < 0 ? 1 : -1;
    }
    // A cell on a side that lets the air escape: the top, or an open side.
    auto on_escape_side = [&](const IVec<D>& c) {
        for (int a = 0; a < D; ++a) {
            const bool lo = c[a] == 0, hi = c[a] == g.res[a] - 1;
            if (walls[size_t(a)] == WallType::Open && (lo || hi)) return true;
            if (a == up_axis && ((up_side > 0 && hi) || (up_side < 0 && lo))) return true;
        }
        return false;
    };
    // Neighbours by flat index (an IVec with one coordinate changed per neighbour stalls on
    // store forwarding; docs/performance.md).
    std::array<Index, D> stride;
    for (int a = 0; a < D; ++a) stride[size_t(a)] = GridShape<D>::stride(g.res, a);
    // 0 = not visited, 1 = pocket, 2 = atmosphere; one breadth-first fill per component.
    std::vector<char> state(size_t(n), 0), pocket(size_t(n), 0);
    std::vector<Index> component, queue;
    for (Index seed = 0; seed < n; ++seed) {
        if (phi[seed] < 0 || state[size_t(seed)]) continue;
        component.clear();
        queue.assign(1, seed);
        state[size_t(seed)] = 1;
        bool escapes = false;
        while (!queue.empty()) {
            const Index i = queue.back();
            queue.pop_back();
            component.push_back(i);
            const IVec<D> c = g.coord(i);
            escapes = escapes || on_escape_side(c);
            for (int a = 0; a < D; ++a)
                for (int s = -1; s <= 1; s += 2) {
                    if (s < 0 ? c[a] == 0 : c[a] == g.res[a] - 1) continue;  // outside the grid
                    const Index j = i + s * stride[size_t(a)];
                    if (phi[j] < 0 || state[size_t(j)]) continue;
                    state[size_t(j)] = 1;
                    queue.push_back(j);
                }
        }
        for (Index i : component) {
            state[size_t(i)] = escapes ? 2 : 1;
            pocket[size_t(i)] = !escapes;
        }
    }
    return pocket;
}

template <int D> CellField<D> pocket_field(const CellField<D>& phi, const std::vector<char>& pockets) {
    CellField<D> out(phi.shape);
    for (Index i = 0; i < phi.shape.n_cells(); ++i)
        out[i] = pockets[size_t(i)] || phi[i] < 0 ? -phi[i] : phi.shape.h;
    return out;
}

template CellField<2> pocket_field<2>(const CellField<2>&, const std::vector<char>&);
template CellField<3> pocket_field<3>(const CellField<3>&, const std::vector<char>&);
template std::vector<char> enclosed_air<2>(const CellField<2>&, const std::array<WallType, 2>&, const Vec<2>&);
template std::vector<char> enclosed_air<3>(const CellField<3>&, const std::array<WallType, 3>&, const Vec<3>&);

}  // namespace aq
