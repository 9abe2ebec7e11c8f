// MAC grid layout: sizes, origins, indexing (ARCHITECTURE.md "grid").
#include "test_helpers.h"

using namespace aq;

TEST_CASE_TEMPLATE("MAC grid sizes, origins and flat indexing", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    IVec<D> res;
    for (int a = 0; a < D; ++a) res[a] = 4 + a;  // 4 x 5 (x 6)
    Vec<D> origin = Vec<D>::Constant(-0.25);
    const GridShape<D> g(res, 0.1, origin);
    Index n = 1;
    for (int a = 0; a < D; ++a) n *= res[a];
    CHECK(g.n_cells() == n);
    for (int a = 0; a < D; ++a) {
        CHECK(g.face_res(a)[a] == res[a] + 1);
        CHECK(g.n_faces(a) == n / res[a] * (res[a] + 1));
        // The first face of axis a lies on the domain's lower side; the first cell centre half a cell in.
        CHECK(g.face_center(a, IVec<D>::Zero())[a] == doctest::Approx(origin[a]));
        CHECK(g.cell_center(IVec<D>::Zero())[a] == doctest::Approx(origin[a] + 0.05));
        CHECK(g.face_center(a, res)[a] == doctest::Approx(origin[a] + 0.1 * res[a]));
    }
    // x fastest, and coord() inverts index().
    CHECK(g.index(unit<D>(0)) == 1);
    CHECK(g.index(unit<D>(1)) == res[0]);
    for (Index i = 0; i < n; i += 7) CHECK(g.index(g.coord(i)) == i);
    CellField<D> f(g, 2.0);
    FaceField<D> u(g);
    CHECK(f.data.size() == size_t(n));
    for (int a = 0; a < D; ++a) CHECK(u.u[a].size() == size_t(g.n_faces(a)));
    // for_each_cell visits every cell exactly once with a matching coordinate.
    std::vector<int> hits(size_t(n), 0);
    bool coords_ok = true;
    for_each_cell(g, [&](const IVec<D>& c, Index i) {
        hits[size_t(i)] += 1;
        if (g.index(c) != i) coords_ok = false;
    });
    CHECK(coords_ok);
    CHECK(std::all_of(hits.begin(), hits.end(), [](int k) { return k == 1; }));
}

TEST_CASE_TEMPLATE("dilate_box marks exactly the cells within the Chebyshev radius of a marked cell", DimT, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
    constexpr int D = DimT::value;
    IVec<D> res;
    for (int a = 0; a < D; ++a) res[a] = (D == 2 ? 37 : 13) + 3 * a;  // uneven sides, one longer than a chunk in 2D
    if (D == 2) res[0] = 600;
    const GridShape<D> g(res, 1.0);
    std::vector<char> mask(size_t(g.n_cells()), 0);
    unsigned state = 12345;
    for (char& m : mask) {
        state = state * 1103515245u + 12345u;
        m = (state >> 16) % 97 == 0;  // about 1 % marked
    }
    std::vector<IVec<D>> marked;  // (serial loops: for_each_cell runs in parallel)
    for (Index i = 0; i < g.n_cells(); ++i)
        if (mask[size_t(i)]) marked.push_back(g.coord(i));
    for (int r : {0, 1, 3, 8}) {
        const std::vector<char> got = dilate_box<D>(res, mask, r);
        Index wrong = 0, on = 0;
        for (Index i = 0; i < g.n_cells(); ++i) {
            const IVec<D> c = g.coord(i);
            bool want = false;
            for (const IVec<D>& m : marked) want = want || (c - m).cwiseAbs().maxCoeff() <= r;
            wrong += (got[size_t(i)] != 0) != want;
            on += want;
        }
        MESSAGE("D=" << D << " radius " << r << ": " << on << " cells within it, " << wrong << " wrong");
        CHECK(on > 0);
        CHECK(wrong == 0);
    }
}
