// Tests of the sketch canvas (SPEC §4 sketch targets; sim2d/sketch_canvas.h): brush areas against
// the capsule's, erasing, the signed distance of a painted disc, and the PNG round trip.
#include "overlap.h"
#include "sketch_canvas.h"
#include "target_image_fixtures.h"  // max_error, k_pi
#include "test_helpers.h"

#include <fstream>

using namespace target_image_test;
using aq::test::TempDir;

namespace {

// The brush's linear ramp over [r - 1/2, r + 1/2] adds pi/12 px^2 to a round end's area against
// the sharp disc's (the ramp's first moment); straight edges add nothing.
constexpr Real k_ramp = k_pi / 12;

// A disc of radius r px at pixel (cx, cy) painted onto a canvas, and its exact distance in metres
// on a domain of `size` (y up).
struct Disc {
    Real cx = 101.3, cy = 87.6, r = 45;
};
void paint(SketchCanvas& canvas, const Disc& d) {
    canvas.stroke(Vec<2>(d.cx, d.cy), Vec<2>(d.cx, d.cy), d.r, BrushTool::Paint);
}
Real disc_exact(const Vec<2>& p, const Disc& d, const SketchCanvas& canvas, const Vec<2>& size) {
    const Real s = size.x() / canvas.width();  // metres per pixel, square pixels (a round disc)
    return std::hypot(p.x() - d.cx * s, p.y() - (size.y() - d.cy * s)) - d.r * s;
}

}  // namespace

TEST_CASE("sketch: a dot and a stroke have the areas of a disc and a capsule") {
    SketchCanvas canvas(200, 120);
    CHECK(canvas.empty());
    CHECK(canvas.inside_area() == 0);
    const Real r = 10;
    canvas.stroke(Vec<2>(50.3, 60.8), Vec<2>(50.3, 60.8), r, BrushTool::Paint);
    const Real dot = canvas.inside_area();
    MESSAGE("dot r = 10 px: area " << dot << " px^2, pi r^2 = " << k_pi * r * r << ", relative error "
                                   << dot / (k_pi * r * r) - 1);
    CHECK(dot == doctest::Approx(k_pi * r * r).epsilon(0.01));
    CHECK(dot == doctest::Approx(k_pi * r * r + k_ramp).epsilon(5e-4));
    CHECK(!canvas.empty());
    double lo = 0, hi = 0;
    cv::minMaxLoc(canvas.coverage(), &lo, &hi);
    CHECK((lo == 0 && hi == 1));

    canvas.clear();
    const Vec<2> a(30.2, 40.7), b(170.9, 83.1);  // oblique, off the pixel grid
    const Real len = (b - a).norm();
    canvas.stroke(a, b, r, BrushTool::Paint);
    const Real capsule = 2 * r * len + k_pi * r * r;
    MESSAGE("stroke L = " << len << " px, r = 10 px: area " << canvas.inside_area() << " px^2, 2rL + pi r^2 = " << capsule
                          << ", relative error " << canvas.inside_area() / capsule - 1);
    CHECK(canvas.inside_area() == doctest::Approx(capsule).epsilon(0.01));
    CHECK(canvas.inside_area() == doctest::Approx(capsule + k_ramp).epsilon(5e-4));
    // Painting it again changes nothing, and says so.
    const unsigned rev = canvas.revision();
    canvas.stroke(a, b, r, BrushTool::Paint);
    CHECK(canvas.revision() == rev);
    // A stroke far off the canvas touches nothing (and its bounding box does not overflow).
    canvas.stroke(Vec<2>(-1e12, 5e11), Vec<2>(-1e12, 6e11), r, BrushTool::Paint);
    CHECK(canvas.revision() == rev);
    CHECK_THROWS_AS(canvas.stroke(Vec<2>(NAN, 0), a, r, BrushTool::Paint), std::invalid_argument);
    CHECK_THROWS_AS(SketchCanvas(0, 10), std::invalid_argument);
}

TEST_CASE("sketch: erasing with the same brush empties; erasing half a line halves its area") {
    SketchCanvas canvas(240, 100);
    const Real r = 10;
    // Oblique and off the grid: where paint and erase ramps overlap, min(brush, 1 - brush) < 1/2
    // stays, a faint rim below the mask of 1/4 px^2 per px of outline (2L + 2 pi r) on average
    // over the pixels' phases.
    const Vec<2> p(20.3, 30.8), q(215.6, 70.1);
    canvas.stroke(p, q, r, BrushTool::Paint);
    canvas.stroke(p, q, r, BrushTool::Erase);
    const Real rim = (2 * (q - p).norm() + 2 * k_pi * r) / 4;
    MESSAGE("erased with the same brush: " << canvas.inside_area() << " px^2 left, rim estimate " << rim);
    CHECK(canvas.empty());
    CHECK(canvas.inside_area() == doctest::Approx(rim).epsilon(0.01));

    // Along a pixel row's centre, rows at exactly r get brush 1/2 from both tools: still empty.
    canvas.clear();
    const Vec<2> a(20, 50.5), b(220, 50.5);  // L = 200
    canvas.stroke(a, b, r, BrushTool::Paint);
    const Real full = canvas.inside_area();
    canvas.stroke(a, b, r, BrushTool::Erase);
    CHECK(canvas.empty());

    // A wide eraser across the right half, x in [120, 240] (the cap at b included), leaves the
    // left half: rectangle + round end, exactly half the line's 2rL + pi r^2 + pi/12.
    canvas.clear();
    canvas.stroke(a, b, r, BrushTool::Paint);
    const Real eraser = 60;
    canvas.stroke(Vec<2>(180, -100), Vec<2>(180, 200), eraser, BrushTool::Erase);
    MESSAGE("half erased: " << canvas.inside_area() << " px^2 of " << full << ", ratio " << canvas.inside_area() / full);
    CHECK(canvas.inside_area() == doctest::Approx(full / 2).epsilon(1e-3));
    CHECK(!canvas.empty());
}

TEST_CASE("sketch: the signed distance of a painted disc is the disc's, in metres") {
    SketchCanvas canvas(256, 256);
    const GridShape<2> grid(IVec<2>(64, 64), 1.0 / 64);  // 1 m, 4 px per cell
    const Vec<2> size = grid.size();
    CHECK(!canvas.sdf(grid));  // nothing painted: nothing to aim at
    const Disc d;
    paint(canvas, d);
    const std::optional<CellField<2>> phi = canvas.sdf(grid);
    REQUIRE(phi);
    const Real h = grid.h;
    const Real err = max_error(*phi, [&](const Vec<2>& p) { return disc_exact(p, d, canvas, size); }, 3 * h);
    const Real far = max_error(*phi, [&](const Vec<2>& p) { return disc_exact(p, d, canvas, size); }, 10);
    const Real r_m = d.r / canvas.width();
    const Real area = liquid_volume<2>(*phi);
    CellField<2> exact(grid);  // liquid_volume's own error, on the exact distance sampled at the cells
    for (Index i = 0; i < grid.n_cells(); ++i) exact[i] = disc_exact(grid.cell_center(grid.coord(i)), d, canvas, size);
    MESSAGE("liquid_volume of the exact disc distance / pi R^2 - 1 = " << liquid_volume<2>(exact) / (k_pi * r_m * r_m) - 1);
    MESSAGE("disc r = 45 px on 64^2: max |phi - exact| within 3h = " << err / h << " h, everywhere " << far / h
                                                                     << " h; inside area / pi R^2 - 1 = "
                                                                     << area / (k_pi * r_m * r_m) - 1);
    CHECK(err <= 0.05 * h);
    CHECK(far <= 0.05 * h);
    CHECK(std::abs(area / (k_pi * r_m * r_m) - 1) <= 4e-3);

    // A non-square domain with a canvas of the same aspect: the distance stays Euclidean.
    SketchCanvas wide(320, 160);
    const GridShape<2> g2(IVec<2>(80, 40), 2.0 / 80);  // 2 m x 1 m
    paint(wide, d);
    const Real err2 = max_error(*wide.sdf(g2), [&](const Vec<2>& p) { return disc_exact(p, d, wide, g2.size()); }, 3 * g2.h);
    MESSAGE("disc on a 2 m x 1 m domain, 80 x 40 cells: max error within 3h = " << err2 / g2.h << " h");
    CHECK(err2 <= 0.05 * g2.h);

    // Fully painted: every cell is inside, nothing to aim at either.
    canvas.stroke(Vec<2>(0, 0), Vec<2>(256, 256), 400, BrushTool::Paint);
    CHECK(!canvas.sdf(grid));
}

TEST_CASE("sketch: a saved sketch reads back as the same shape, and load gives the coverage back") {
    const TempDir tmp("aq_test_sketch");
    SketchCanvas canvas(256, 192);
    canvas.stroke(Vec<2>(40.2, 50.7), Vec<2>(200.4, 140.1), 14, BrushTool::Paint);
    canvas.stroke(Vec<2>(60.5, 150.3), Vec<2>(180.8, 40.6), 9, BrushTool::Paint);
    canvas.stroke(Vec<2>(120.1, 95.2), Vec<2>(120.1, 95.2), 12, BrushTool::Erase);
    const std::string path = tmp / "sketch.png";
    canvas.save_png(path);
    CHECK(cv::imread(path, cv::IMREAD_UNCHANGED).type() == CV_8UC1);

    const GridShape<2> grid(IVec<2>(64, 48), 1.0 / 64);
    ImageSpec spec;
    spec.path = path;
    spec.place = canvas_placement();
    const CellField<2> from_file = image_sdf(spec, grid);
    const CellField<2> direct = *canvas.sdf(grid);
    Real worst = 0;
    for (Index i = 0; i < grid.n_cells(); ++i) worst = std::max(worst, std::abs(from_file[i] - direct[i]));
    const Real cov_diff = cv::norm(image_coverage(spec), canvas.coverage(), cv::NORM_INF);
    MESSAGE("saved and read back (Otsu): max |sdf difference| = " << worst / grid.h << " h, max coverage difference "
                                                                  << cov_diff);
    CHECK(worst <= 0.05 * grid.h);

    SketchCanvas other(256, 192);
    const unsigned rev = other.revision();
    other.load(spec);
    CHECK(other.revision() > rev);
    const Real back = cv::norm(other.coverage(), canvas.coverage(), cv::NORM_INF);
    MESSAGE("load of the saved PNG: max |coverage difference| = " << back);
    CHECK(back <= 0.02);
    CHECK(other.inside_area() == doctest::Approx(canvas.inside_area()).epsilon(2e-3));

    // Loaded at half the size, area averaging keeps the area (in the smaller pixels).
    SketchCanvas half(128, 96);
    half.load(spec);
    CHECK(4 * half.inside_area() == doctest::Approx(canvas.inside_area()).epsilon(2e-3));

    CHECK_THROWS_AS(canvas.save_png(tmp / "no_such_folder/sketch.png"), std::runtime_error);
}

TEST_CASE("sketch: load of a file that is not an image throws and leaves the canvas as it was") {
    const TempDir tmp("aq_test_sketch");
    const std::string path = tmp / "notes.png";
    std::ofstream(path) << "not a picture\n";
    SketchCanvas canvas(64, 64);
    canvas.stroke(Vec<2>(20, 20), Vec<2>(40, 30), 5, BrushTool::Paint);
    const cv::Mat before = canvas.coverage().clone();
    const unsigned rev = canvas.revision();
    ImageSpec spec;
    spec.path = path;
    CHECK_THROWS_AS(canvas.load(spec), TargetImageError);
    spec.path = tmp / "missing.png";
    CHECK_THROWS_AS(canvas.load(spec), TargetImageError);
    CHECK(canvas.revision() == rev);
    CHECK(cv::norm(canvas.coverage(), before, cv::NORM_INF) == 0);
}

TEST_CASE("sketch: copies own their pixels; set_coverage replaces them") {
    SketchCanvas canvas(50, 40);
    canvas.stroke(Vec<2>(25, 20), Vec<2>(25, 20), 6, BrushTool::Paint);
    const SketchCanvas copy = canvas;
    SketchCanvas assigned(1, 1);
    assigned = canvas;
    const Real area = canvas.inside_area();
    canvas.stroke(Vec<2>(0, 0), Vec<2>(50, 40), 5, BrushTool::Paint);
    CHECK(copy.inside_area() == area);
    CHECK(assigned.inside_area() == area);
    CHECK(assigned.width() == 50);

    SketchCanvas other(50, 40);
    cv::Mat c = copy.coverage().clone();
    c.at<float>(0, 0) = 7;  // clamped
    other.set_coverage(c);
    CHECK(other.revision() == 1);
    CHECK(other.coverage().at<float>(0, 0) == 1);
    c.setTo(0);  // not shared
    CHECK(other.inside_area() == doctest::Approx(area + 1));
    CHECK_THROWS_AS(other.set_coverage(cv::Mat(40, 51, CV_32FC1, cv::Scalar(0))), std::invalid_argument);
    CHECK_THROWS_AS(other.set_coverage(cv::Mat(40, 50, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}

TEST_CASE("sketch: clear empties and bumps the revision; pixel_of maps the domain's corners") {
    SketchCanvas canvas(300, 100);
    canvas.stroke(Vec<2>(10, 10), Vec<2>(200, 80), 6, BrushTool::Paint);
    const unsigned rev = canvas.revision();
    CHECK(rev > 0);
    canvas.clear();
    CHECK(canvas.revision() > rev);
    CHECK(canvas.empty());
    CHECK(canvas.inside_area() == 0);

    // 300 x 100 px over a 2 m x 1 m domain: pixels of 2/300 m by 1/100 m (the canvas need not
    // share the domain's aspect; fill stretches it).
    const Vec<2> size(2.0, 1.0);
    const auto near = [](const Vec<2>& p, Real x, Real y) { return (p - Vec<2>(x, y)).norm() < 1e-9; };
    CHECK(near(canvas.pixel_of(Vec<2>(0, size.y()), size), 0, 0));
    CHECK(near(canvas.pixel_of(Vec<2>(size.x(), 0), size), 300, 100));
    CHECK(near(canvas.pixel_of(Vec<2>(0, 0), size), 0, 100));
    CHECK(near(canvas.pixel_of(Vec<2>(0.5, 0.25), size), 75, 75));
    // A dot painted at pixel_of(x) is where coverage_on_grid puts it: the cell holding x is inside.
    const GridShape<2> grid(IVec<2>(40, 20), 0.05);
    const Vec<2> x(1.37, 0.61);
    canvas.stroke(canvas.pixel_of(x, size), canvas.pixel_of(x, size), 8, BrushTool::Paint);
    const CellField<2> cov = coverage_on_grid(canvas.coverage(), grid, canvas_placement());
    CHECK(cov(IVec<2>(int(x.x() / grid.h), int(x.y() / grid.h))) > 0.9);
    CHECK((*canvas.sdf(grid))(IVec<2>(int(x.x() / grid.h), int(x.y() / grid.h))) < 0);
}
