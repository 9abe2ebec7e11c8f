// OpenVDB output (see vdb_io.h). OpenVDB's headers are heavy: they stay in this one file.
#include "vdb_io.h"

#include "atomic_file.h"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <cmath>
#include <mutex>

namespace aq::sim3d {

void write_vdb(const std::string& path, const CellField<3>& phi, Real band_voxels) {
    static std::once_flag initialized;
    std::call_once(initialized, [] { openvdb::initialize(); });
    const GridShape<3>& g = phi.shape;
    const float background = float(band_voxels * g.h);
    openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background);
    // Index (i, j, k) -> world origin + (i + 1/2, j + 1/2, k + 1/2) h: the cell centres.
    openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(g.h);
    xform->postTranslate(openvdb::Vec3d(g.origin.x() + 0.5 * g.h, g.origin.y() + 0.5 * g.h, g.origin.z() + 0.5 * g.h));
    grid->setTransform(xform);
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    grid->setName("surface");
    auto accessor = grid->getAccessor();
    // Serially: a tree accessor is not thread-safe.
    Index i = 0;
    for (int z = 0; z < g.res[2]; ++z)
        for (int y = 0; y < g.res[1]; ++y)
            for (int x = 0; x < g.res[0]; ++x, ++i)
                if (std::abs(phi[i]) < band_voxels * g.h) accessor.setValue(openvdb::Coord(x, y, z), float(phi[i]));
    openvdb::tools::signedFloodFill(grid->tree());
    write_atomically(path, [&](const std::string& tmp) {
        openvdb::io::File file(tmp);
        file.write({grid});
        file.close();
        return true;
    });
}

}  // namespace aq::sim3d
