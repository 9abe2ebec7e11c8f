// OpenVDB frames (sim3d/vdb_io.h) read back with OpenVDB itself: the grid's phi at the same
// points to float precision, a level set of voxel size h in metres.
#include "cli_helpers.h"
#include "level_set.h"
#include "shapes.h"
#include "vdb_io.h"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include <filesystem>

using namespace aq;
using namespace aq::test::cli;

namespace {

openvdb::FloatGrid::Ptr read_grid(const std::string& path) {
    openvdb::initialize();
    openvdb::io::File file(path);
    file.open();
    openvdb::GridBase::Ptr base = file.readGrid("surface");
    file.close();
    return openvdb::gridPtrCast<openvdb::FloatGrid>(base);
}

}  // namespace

TEST_CASE("vdb: a frame read back with OpenVDB gives phi to float precision at the cells' centres, in metres") {
    const test::TempDir tmp("vdb");
    // A sphere off the grid's symmetry on a grid whose origin is not zero.
    const GridShape<3> g(IVec<3>(20, 24, 16), 0.05, Vec<3>(0.1, -0.2, 0.3));
    const Vec<3> c(0.62, 0.41, 0.71);
    CellField<3> phi(g);
    for_each_cell(g, [&](const IVec<3>& q, Index i) { phi[i] = (g.cell_center(q) - c).norm() - 0.27; });
    sim3d::write_vdb(tmp / "f.vdb", phi);
    const openvdb::FloatGrid::Ptr grid = read_grid(tmp / "f.vdb");
    REQUIRE(grid);
    CHECK(grid->getGridClass() == openvdb::GRID_LEVEL_SET);
    CHECK(grid->voxelSize()[0] == doctest::Approx(0.05));
    CHECK(grid->background() == doctest::Approx(3 * 0.05));
    const auto accessor = grid->getConstAccessor();
    Real worst_band = 0, worst_world = 0;
    int active = 0, wrong_sign = 0;
    for_each_cell(g, [&](const IVec<3>& q, Index i) {
        const openvdb::Coord ijk(q.x(), q.y(), q.z());
        const float v = accessor.getValue(ijk);
        if (std::abs(phi[i]) < 3 * g.h) {
            worst_band = std::max(worst_band, std::abs(Real(v) - phi[i]) / std::max(std::abs(phi[i]), g.h));
            active += accessor.isValueOn(ijk);
        } else {
            wrong_sign += (v < 0) != (phi[i] < 0);  // beyond the band: -+ background, by the flood fill
        }
        const openvdb::Vec3d w = grid->indexToWorld(ijk);
        worst_world = std::max(worst_world, (Vec<3>(w.x(), w.y(), w.z()) - g.cell_center(q)).norm());
    });
    MESSAGE("worst relative difference in the band " << worst_band << ", " << active << " active voxels, "
                                                      << "world position off by " << worst_world << " m");
    CHECK(worst_band < 1e-6);  // float precision
    CHECK(active > 1000);
    CHECK(wrong_sign == 0);
    CHECK(worst_world < 1e-12);
}

TEST_CASE("vdb: output.vdb writes frames/NNNN.vdb beside the OBJ frames; 2D refuses it") {
    const test::TempDir tmp("vdb_run");
    const std::string scene = std::string(AQ_SOURCE_DIR) + "/scenes/dam_break_3d.json";
    const Result r = run_exe(tmp, "run " + quote(scene) + " --frames 2 --set 'grid.res=[16,16,16]' --set output.vdb=true --out " +
                                      quote(tmp / "out") + " --quiet");
    REQUIRE(r.code == 0);
    for (const char* f : {"frames/0001.vdb", "frames/0002.vdb", "frames/0002.obj"}) {
        CAPTURE(f);
        CHECK(std::filesystem::is_regular_file(tmp / ("out/" + std::string(f))));
    }
    const openvdb::FloatGrid::Ptr grid = read_grid(tmp / "out/frames/0002.vdb");
    REQUIRE(grid);
    CHECK(grid->voxelSize()[0] == doctest::Approx(1.0 / 16));
    // The column's deep inside is negative, the far corner's air positive.
    CHECK(grid->getConstAccessor().getValue(openvdb::Coord(0, 0, 8)) < 0);
    CHECK(grid->getConstAccessor().getValue(openvdb::Coord(15, 15, 8)) > 0);
    const Result bad = run_exe(tmp, "run " + quote(std::string(AQ_SOURCE_DIR) + "/scenes/star_2d.json") +
                                        " --set output.vdb=true --frames 1 --out " + quote(tmp / "o2"));
    CHECK(bad.code == 2);
    CHECK(contains(bad.err, "output.vdb"));
}
