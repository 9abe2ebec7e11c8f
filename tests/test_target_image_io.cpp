// Picture input and output of the target pipeline (SPEC.md §4, INTERFACE.md `sdf`): bad pictures,
// alpha and 16-bit pictures, and the sdf command.
#include "target_image_fixtures.h"

using namespace target_image_test;

TEST_CASE("target_image: bad pictures give one-line errors that name the file") {
    const Scratch scratch_dir("bad");
    const fs::path& dir = scratch_dir.path;
    auto coverage_error = [](const std::string& path, std::optional<double> t = {}, bool invert = false) {
        ImageSpec spec;
        spec.path = path;
        spec.threshold = t;
        spec.invert = invert;
        return error_of<TargetImageError>([&] { image_coverage(spec); });
    };
    auto names = [](const std::string& msg, const std::string& path) { return msg.find(path) != std::string::npos; };

    const std::string text_png = (dir / "notes.png").string();
    std::ofstream(text_png) << "this is not a picture\n";
    std::string m = coverage_error(text_png);
    MESSAGE(m);
    CHECK(names(m, text_png));
    CHECK(m.find("PNG, JPG or BMP") != std::string::npos);

    const std::string empty_png = (dir / "empty.png").string();
    std::ofstream(empty_png).close();
    m = coverage_error(empty_png);
    MESSAGE(m);
    CHECK(names(m, empty_png));
    CHECK(m.find("empty") != std::string::npos);

    const std::string black = write_png(dir, "black.png", cv::Mat(32, 32, CV_8U, cv::Scalar(0)));
    m = coverage_error(black);
    MESSAGE(m);
    CHECK(names(m, black));
    CHECK(m.find("all black") != std::string::npos);
    CHECK(m.find("invert") != std::string::npos);
    // With a numeric threshold too, and inverted: a black picture is then all inside.
    CHECK(coverage_error(black, 100.0).find("all black") != std::string::npos);
    CHECK(coverage_error(black, {}, true).find("all black") != std::string::npos);

    const std::string white = write_png(dir, "white.png", cv::Mat(32, 32, CV_8UC3, cv::Scalar(255, 255, 255)));
    m = coverage_error(white);
    MESSAGE(m);
    CHECK(names(m, white));
    CHECK(m.find("all white") != std::string::npos);

    cv::Mat half(32, 32, CV_8U, cv::Scalar(0));
    half(cv::Rect(0, 0, 16, 32)).setTo(255);
    const std::string ok = write_png(dir, "half.png", half);
    m = coverage_error(ok, 300.0);
    MESSAGE(m);
    CHECK(names(m, ok));
    CHECK(m.find("300") != std::string::npos);
    CHECK(m.find("0..255") != std::string::npos);
    CHECK(coverage_error(ok, -1.0).find("0..255") != std::string::npos);
    CHECK(coverage_error(ok, 128.0) == "<no error>");

    const std::string missing = (dir / "missing.png").string();
    m = coverage_error(missing);
    MESSAGE(m);
    CHECK(names(m, missing));
    CHECK(m.find("no such file") != std::string::npos);

    for (const std::string& msg : {coverage_error(text_png), coverage_error(empty_png), coverage_error(black)})
        CHECK(msg.find('\n') == std::string::npos);

    // Through the command: InputError, same message; a missing mesh is named too.
    app::SdfOptions o;
    o.input = missing;
    std::ostringstream sink;
    CHECK(names(error_of<app::InputError>([&] { app::run_sdf(o, sink); }), missing));
    o.input = black;
    CHECK(error_of<app::InputError>([&] { app::run_sdf(o, sink); }).find("all black") != std::string::npos);
    o.input = (dir / "cow.obj").string();
    CHECK(names(error_of<app::InputError>([&] { app::run_sdf(o, sink); }), o.input));
    CHECK(error_of<app::InputError>([&] { app::run_sdf(o, sink); }).find("no such file") != std::string::npos);
}

TEST_CASE("target_image: alpha is honoured and 16-bit pictures are scaled") {
    const Scratch scratch_dir("alpha");
    const fs::path& dir = scratch_dir.path;
    // An opaque disk on a transparent background whose colour is white everywhere: only the alpha
    // tells the shape.
    const cv::Mat disk = disk_image(64, 64, 32.2, 31.7, 20);
    cv::Mat rgba(64, 64, CV_8UC4, cv::Scalar(255, 255, 255, 0));
    for (int r = 0; r < 64; ++r)
        for (int c = 0; c < 64; ++c) rgba.at<cv::Vec4b>(r, c)[3] = disk.at<uchar>(r, c);
    ImageSpec spec;
    spec.path = write_png(dir, "alpha.png", rgba);
    const cv::Mat a = image_coverage(spec);
    cv::Mat d16;
    disk.convertTo(d16, CV_16U, 257);
    spec.path = write_png(dir, "disk16.png", d16);
    const cv::Mat b = image_coverage(spec);
    spec.path = write_png(dir, "disk8.png", disk);
    const cv::Mat c = image_coverage(spec);
    CHECK(cv::norm(a, c, cv::NORM_INF) < 1e-5);
    CHECK(cv::norm(b, c, cv::NORM_INF) < 1e-5);
    CHECK(cv::sum(c)[0] == doctest::Approx(k_pi * 400).epsilon(0.01));
    // invert flips the coverage.
    spec.invert = true;
    CHECK(cv::norm(image_coverage(spec), 1.0f - c, cv::NORM_INF) < 1e-6);
}

TEST_CASE("target_image: run_sdf --json and the picture") {
    const Scratch scratch_dir("run_sdf");
    const fs::path& dir = scratch_dir.path;
    app::SdfOptions o;
    o.input = write_png(dir, "disk.png", disk_image(128, 128, k_cx, k_cy, k_r));
    o.res = 128;
    o.json = true;
    o.out = (dir / "pics" / "disk_sdf.png").string();
    std::ostringstream out;
    REQUIRE(app::run_sdf(o, out) == 0);
    const nlohmann::json j = nlohmann::json::parse(out.str());
    MESSAGE("run_sdf --json: " << out.str());
    REQUIRE(j.is_object());
    CHECK(j.size() == 9);
    for (const char* key : {"inside_area", "res", "h", "min", "max", "pieces", "thin_fraction", "thinnest_cells", "res_to_hold"})
        CHECK(j.contains(key));
    CHECK(j["pieces"] == 1);
    CHECK(j["thin_fraction"].get<Real>() == 0);  // a disk 80 cells across has no thin part
    CHECK(j["res_to_hold"] == 0);
    const Real area = j["inside_area"].get<Real>();
    CHECK(area == doctest::Approx(k_pi * k_r * k_r).epsilon(0.01));
    CHECK(j["res"].get<int>() == 128);
    CHECK(j["h"].get<Real>() == doctest::Approx(1.0));
    CHECK(j["min"].get<Real>() == doctest::Approx(-k_r).epsilon(0.01));
    CHECK(j["max"].get<Real>() > 40);

    const cv::Mat pic = cv::imread(o.out, cv::IMREAD_COLOR);
    REQUIRE(!pic.empty());
    CHECK(pic.cols >= 512);
    CHECK(pic.rows == pic.cols);
    const cv::Vec3b centre = pic.at<cv::Vec3b>(int((k_cy) * pic.rows / 128), int(k_cx * pic.cols / 128));
    const cv::Vec3b corner = pic.at<cv::Vec3b>(2, 2);
    CHECK(centre[0] > centre[2]);  // blue inside (BGR)
    CHECK(corner[2] > corner[0]);  // red outside
    // The zero contour is black: on the disk's rightmost point.
    const cv::Vec3b edge = pic.at<cv::Vec3b>(int(k_cy * pic.rows / 128), int((k_cx + k_r) * pic.cols / 128));
    CHECK(edge[0] + edge[1] + edge[2] < 150);
    for (const auto& e : fs::directory_iterator(dir / "pics")) CHECK(e.path().filename().string()[0] != '.');

    // A non-square picture: res along the longest side, the aspect on the other; a plain line.
    cv::Mat wide(50, 200, CV_8U, cv::Scalar(0));
    cv::circle(wide, cv::Point(100, 25), 15, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
    o.input = write_png(dir, "wide.png", wide);
    o.res = 100;
    o.json = false;
    o.out.clear();
    std::ostringstream line;
    REQUIRE(app::run_sdf(o, line) == 0);
    MESSAGE("run_sdf: " << line.str());
    CHECK(line.str().find("(100 x 25 cells)") != std::string::npos);
    CHECK(line.str().find("h 2 px") != std::string::npos);
    const std::string text = line.str();
    CHECK(std::count(text.begin(), text.end(), '\n') == 2);  // the numbers, then the pieces and thin parts
    CHECK(text.find("at this resolution: 1 separate piece; 0 % of the middle under two cells wide") != std::string::npos);
}
