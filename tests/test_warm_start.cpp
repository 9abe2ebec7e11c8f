// The pressure solve's warm start (src/warm_start.h): the last pressure with its ghost-fluid jump
// carried along with the interface. A drop under a constant jump J and no flow has the pressure
// J inside and the air's outside (SPEC §2), exactly; moved by a cell and a half, the last pressure
// shifted across the jump is the new answer, while the last pressure as it was is off by J in
// the cells the interface passed.
#include "pcg.h"
#include "poisson.h"
#include "shapes.h"
#include "test_helpers.h"
#include "warm_start.h"

#include <string>
#include <type_traits>
#include <vector>

using namespace aq;

namespace {

template <int D> CellField<D> drop_at(const GridShape<D>& g, const Vec<D>& centre) {
    Shape<D> s;
    s.kind = Shape<D>::Kind::Sphere;
    s.a = centre;
    s.radius = 0.23;
    return shapes_sdf_field<D>(g, {s});
}

template <int D> void assemble(bool two_phase, const CellField<D>& phi, const CellField<D>& J, PoissonSystem<D>& A) {
    const FaceField<D> still(phi.shape);  // no flow: the jump alone drives the pressure
    if (two_phase) A.assemble_two_phase(phi, &J, still, 0.01, 1000, 1, GfmVariant::Variable, nullptr, {});
    else A.assemble_free_surface(phi, &J, still, 0.01, 1000, {}, 1e-3);
}

// The relative residual of x on A (the PCG's own measure, before any iteration), and the
// iterations from x to 1e-6.
template <int D> std::pair<Real, int> start_from(const PoissonSystem<D>& A, std::vector<Real> x) {
    PcgSolver<D> pcg(PressureSolver::Multigrid);
    std::vector<Real> y = x;
    const Real r0 = pcg.solve(A, y, 1e-6, 0).residual;
    return {r0, pcg.solve(A, x, 1e-6, 100).iters};
}

}  // namespace

TEST_CASE_TEMPLATE("the warm start carries the pressure jump with the interface", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const GridShape<D> g = test::unit_grid<D>(D == 2 ? 64 : 24);
    const CellField<D> J(g, 250);  // Pa, p_liquid - p_air everywhere on the interface
    const Vec<D> c0 = test::off_center<D>(0.47, 0.5, 0.5);
    Vec<D> c1 = c0;
    c1[0] += 1.5 * g.h;
    c1[1] -= 0.7 * g.h;
    const CellField<D> phi0 = drop_at<D>(g, c0), phi1 = drop_at<D>(g, c1);
    for (const bool two_phase : {true, false}) {
        CAPTURE(two_phase);
        PoissonSystem<D> A0, A1;
        assemble<D>(two_phase, phi0, J, A0);
        assemble<D>(two_phase, phi1, J, A1);
        std::vector<Real> p;
        PcgSolver<D> pcg(PressureSolver::Multigrid);
        REQUIRE(pcg.solve(A0, p, 1e-12, 200).converged);
        PressureWarmStart<D> ws;
        std::vector<Real> carried = p;
        ws.carry_jump(carried, phi0, &J);  // the first call only records the phases
        CHECK(carried == p);
        ws.carry_jump(carried, phi1, &J);
        Index moved = 0, liquid = 0;
        for (Index i = 0; i < g.n_cells(); ++i) {
            moved += carried[size_t(i)] != p[size_t(i)];
            liquid += phi1[i] < 0;
        }
        const auto [r_plain, it_plain] = start_from(A1, p);
        const auto [r_carried, it_carried] = start_from(A1, carried);
        const std::string model = two_phase ? "two-phase" : "free surface";
        MESSAGE("D=" << D << " " << model << ": the interface crossed " << moved << " cells (" << liquid
                     << " liquid); residual of the last pressure " << r_plain << " (" << it_plain
                     << " iterations), carried " << r_carried << " (" << it_carried << ")");
        CHECK(moved > 0);
        CHECK(r_plain > 0.4);
        CHECK(r_carried < 1e-9);
        CHECK(it_carried == 0);
        CHECK(it_plain >= 3);
    }
}

TEST_CASE_TEMPLATE("the warm start leaves the pressure alone without a jump or on a new grid", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    const GridShape<D> g = test::unit_grid<D>(16), g2 = test::unit_grid<D>(12);
    CellField<D> phi0 = drop_at<D>(g, test::off_center<D>()), phi1 = drop_at<D>(g, test::off_center<D>(0.6, 0.5, 0.5));
    const CellField<D> J(g, 100);
    std::vector<Real> p(size_t(g.n_cells()), 7);
    PressureWarmStart<D> ws;
    ws.carry_jump(p, phi0, &J);
    ws.carry_jump(p, phi1, nullptr);  // no jump this step: nothing to carry
    for (Real v : p) CHECK(v == 7);
    std::vector<Real> p2(size_t(g2.n_cells()), 7);
    ws.carry_jump(p2, drop_at<D>(g2, test::off_center<D>()), &J);  // another grid: recorded only
    for (Real v : p2) CHECK(v == 7);
}
