// Volume matching (see volume_match.h; SPEC.md §3).
#include "volume_match.h"

#include "interpolate.h"
#include "level_set.h"
#include "overlap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aq {

template <int D> Vec<D> inside_centroid(const CellField<D>& phi) {
    // First moment by the same 4^D supersampling near the interface as the volume (SPEC §9).
    const GridShape<D>& g = phi.shape;
    const int n = 4;
    const Real h = g.h;
    Vec<D> moment = Vec<D>::Zero();
    Real vol = 0;
    for (Index i = 0; i < g.n_cells(); ++i) {
        const IVec<D> c = g.coord(i);
        const Vec<D> x0 = g.cell_center(c);
        if (std::abs(phi[i]) > h) {
            if (phi[i] < 0) { moment += x0; vol += 1; }
            continue;
        }
        const int total = 1 << (2 * D);  // 4^D sub-samples
        for (int s = 0; s < total; ++s) {
            Vec<D> x = x0;
            int code = s;
            for (int a = 0; a < D; ++a) { x[a] += ((code % n) + 0.5 - 0.5 * n) * h / n; code /= n; }
            if (sample(phi, x) < 0) { moment += x / total; vol += Real(1) / total; }
        }
    }
    return vol > 0 ? Vec<D>(moment / vol) : g.origin + g.size() / 2;
}

template <int D> CellField<D> scale_to_volume(const CellField<D>& phi, Real volume, Real* factor) {
    const GridShape<D>& g = phi.shape;
    const Real v0 = liquid_volume(phi);
    if (!(v0 > 0) || !(volume > 0)) throw std::invalid_argument("scale_to_volume: empty shape or target volume");
    const Vec<D> c = inside_centroid(phi);
    // The shape is cut by the domain (beyond it is air): max(phi, box distance), the distance of
    // an intersection. Sampling alone clamps to the border cells, which kept a source that touches
    // a wall stuck to it when it shrank (a pool never got below half its height).
    const Vec<D> box_lo = g.origin, box_hi = g.origin + g.size();
    auto box_sdf = [&](const Vec<D>& p) {
        const Vec<D> excess = (box_lo - p).cwiseMax(p - box_hi);  // > 0 on the axes where p is out
        if ((excess.array() > 0).any()) return excess.cwiseMax(Real(0)).norm();
        return excess.maxCoeff();  // inside: minus the distance to the nearest side
    };
    auto scaled = [&](Real s) {
        CellField<D> out(g);
        for_each_cell(g, [&](const IVec<D>& cell, Index i) {
            const Vec<D> p = c + (g.cell_center(cell) - c) / s;
            out[i] = s * std::max(sample(phi, p), box_sdf(p));
        });
        return out;
    };
    Real s = std::pow(volume / v0, Real(1) / D);
    CellField<D> out = scaled(s);
    for (int it = 0; it < 10; ++it) {  // the grid's measure is not exactly s^D V: correct
        const Real v = liquid_volume(out);
        if (std::abs(v - volume) <= 1e-4 * volume) break;
        s *= std::pow(volume / v, Real(1) / D);
        out = scaled(s);
    }
    if (factor) *factor = s;
    return out;
}

template <int D> Real level_for_volume(const CellField<D>& phiT, Real volume) {
    Real lo = *std::min_element(phiT.data.begin(), phiT.data.end());
    Real hi = *std::max_element(phiT.data.begin(), phiT.data.end());
    auto vol_at = [&](Real level) {
        CellField<D> shifted = phiT;
        for (Real& v : shifted.data) v -= level;
        return liquid_volume(shifted);
    };
    if (vol_at(hi) < volume || volume <= 0)
        throw std::invalid_argument("no level of the target encloses a volume of " + std::to_string(volume));
    for (int it = 0; it < 50 && hi - lo > 1e-6 * phiT.shape.h; ++it) {
        const Real mid = 0.5 * (lo + hi);
        (vol_at(mid) < volume ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

template Vec<2> inside_centroid<2>(const CellField<2>&);
template Vec<3> inside_centroid<3>(const CellField<3>&);
template CellField<2> scale_to_volume<2>(const CellField<2>&, Real, Real*);
template CellField<3> scale_to_volume<3>(const CellField<3>&, Real, Real*);
template Real level_for_volume<2>(const CellField<2>&, Real);
template Real level_for_volume<3>(const CellField<3>&, Real);

}  // namespace aq
