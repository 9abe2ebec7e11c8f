// The warm start's jump carried with the interface (see warm_start.h).
#include "warm_start.h"

namespace aq {

template <int D> void PressureWarmStart<D>::carry_jump(std::vector<Real>& p, const CellField<D>& phi, const CellField<D>* J) {
    const Index n = Index(phi.data.size());
    const bool carry = J && liquid_.size() == size_t(n) && p.size() == size_t(n) && J->data.size() == size_t(n);
    liquid_.resize(size_t(n));
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const bool liquid = phi[i] < 0;
        if (carry && liquid != bool(liquid_[size_t(i)])) p[size_t(i)] += liquid ? (*J)[i] : -(*J)[i];
        liquid_[size_t(i)] = liquid;
    }
}

template class PressureWarmStart<2>;
template class PressureWarmStart<3>;

}  // namespace aq
