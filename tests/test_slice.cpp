// bccvol slice: the picture shows the reconstruction eval computes, through the window
// asked for, and an error panel that is white exactly where the two agree.
#include "cli_helpers.h"

#include <bccvol/eval/slice.h>
#include <bccvol/io/image_file.h>
#include <bccvol/render/slice_image.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace bcc;
using namespace bcc::test;

namespace {

// "x y z value" lines of eval --at.
std::vector<double> values_of(const std::string& out) {
    std::istringstream in(out);
    std::vector<double> v;
    double x, y, z, f;
    while (in >> x >> y >> z >> f) v.push_back(f);
    return v;
}

double json_number(const std::string& json, const std::string& key) {
    const auto at = json.find("\"" + key + "\": ");
    REQUIRE(at != std::string::npos);
    return std::stod(json.substr(at + key.size() + 4));
}

}  // namespace

TEST_CASE("slice: the pixels are eval --at's values at the slice's points, through the window", "[slice][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 8x8x16 -o " + t / "b.vdb -q").code == 0);
    const Window w{-0.2, 0.9};
    const std::string common = " --axis y --position 0.3 --size 24x20 --window -0.2,0.9 --kernel bcc-linear";
    Run r = bccvol(t, "slice " + t / "b.vdb" + common + " -o " + t / "s.png --json");
    REQUIRE(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("\"columns\": 24") && Catch::Contains("\"rows\": 20"));

    LatticeSpec spec = parse_lattice_size(LatticeKind::BCC, "8x8x16", Box{}, 0);
    SlicePosition at;
    at.world = 0.3;
    const SliceGrid g = volume_slice_grid(spec, 1, at, {24, 20});
    std::ofstream pts(t / "p.txt");
    for (const Vec3& p : g.points()) pts << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    pts.close();
    r = bccvol(t, "eval " + t / "b.vdb --kernel bcc-linear --at " + t / "p.txt");
    REQUIRE(r.code == 0);
    const std::vector<double> expect = values_of(r.out);
    REQUIRE(expect.size() == std::size_t(24 * 20));

    int width, height, comps;
    const std::vector<unsigned char> px = read_png(t / "s.png", &width, &height, &comps);
    const int z = slice_zoom(24, 20);
    REQUIRE((width == 24 * z && height == 20 * z && comps == 1));
    CHECK(width >= kMinSide);
    int mismatches = 0, distinct = 0;
    std::vector<bool> seen(256, false);
    for (int row = 0; row < 20; ++row)
        for (int col = 0; col < 24; ++col) {
            const unsigned char got = px[std::size_t(row * z) * width + col * z];
            mismatches += got != window_grey(expect[std::size_t(row) * 24 + col], w);
            if (!seen[got]) ++distinct, seen[got] = true;
        }
    CHECK(mismatches == 0);
    CHECK(distinct > 20);  // a picture of the function, not one flat grey
    // The top row is the largest z: +v up.
    CHECK(g.point(0, 0)[2] == Approx(1.0));
    CHECK(g.point(0, 19)[2] == Approx(-1.0));
    CHECK(g.point(0, 0)[1] == 0.3);
}

TEST_CASE("slice: the window maps LO to 0 and HI to 255, linearly, clamped", "[slice]") {
    const Window w{-3, 5};
    CHECK(window_grey(-3, w) == 0);
    CHECK(window_grey(5, w) == 255);
    CHECK(window_grey(-100, w) == 0);
    CHECK(window_grey(100, w) == 255);
    CHECK(window_grey(1, w) == 128);  // the middle (127.5 rounds up)
    int last = -1;
    for (double x = -3; x <= 5; x += 0.01) {
        CHECK(window_grey(x, w) >= last);
        last = window_grey(x, w);
    }
    // The default window is the 1st and 99th percentiles: an outlier does not set it.
    std::vector<double> v(1000, 0.0);
    for (int i = 0; i < 1000; ++i) v[i] = i;
    v[500] = 1e9;
    CHECK(percentile(v, 99) < 1000);
    CHECK(percentile(v, 1) <= 10);
}

TEST_CASE("slice: the error panel is white exactly where reference and reconstruction agree", "[slice]") {
    const int cols = 10, rows = 8;
    std::vector<double> ref(cols * rows), recon;
    for (int i = 0; i < cols * rows; ++i) ref[i] = std::sin(0.3 * i);
    recon = ref;
    recon[3 * cols + 4] += 0.5;   // too bright
    recon[6 * cols + 1] -= 0.25;  // too dark
    PanelLayout l;
    ComparisonText text;
    text.caption = "RMSE " + short_number(0.1);
    const Rgb8 img = comparison_image(ref, recon, cols, rows, {-1, 1}, 0.5, text, &l);
    const std::array<unsigned char, 3> white{255, 255, 255};
    int white_agree = 0;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            const auto e = img.get(l.x0[2] + c * l.zoom + l.zoom / 2, l.y0 + r * l.zoom + l.zoom / 2);
            if (recon[r * cols + c] == ref[r * cols + c]) white_agree += e == white;
        }
    CHECK(white_agree == cols * rows - 2);
    const auto hot = img.get(l.x0[2] + 4 * l.zoom, l.y0 + 3 * l.zoom);
    const auto cold = img.get(l.x0[2] + 1 * l.zoom, l.y0 + 6 * l.zoom);
    CHECK((hot[0] > hot[2] && hot != white));   // positive: red
    CHECK((cold[2] > cold[0] && cold != white));  // negative: blue
    // The reference and reconstruction panels are the same grey where they agree.
    CHECK(img.get(l.x0[0], l.y0) == img.get(l.x0[1], l.y0));
    CHECK(diverging_rgb(0, 0) == white);
    CHECK(diverging_rgb(0, 1) == white);
}

TEST_CASE("slice --reference: a volume against itself is an all-white error map with RMSE 0", "[slice][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 20 -o " + t / "c.nrrd -q").code == 0);
    Run r = bccvol(t, "slice " + t / "c.nrrd --kernel cc-trilinear --reference " + t / "c.nrrd --axis x --index 7 "
                                "--error-range 0.1 -o " + t / "cmp.png --json");
    REQUIRE(r.code == 0);
    // At its own grid points an interpolating kernel gives the samples back, to rounding
    // in the world-to-lattice map.
    CHECK(json_number(r.out, "rmse") < 1e-12);
    CHECK(json_number(r.out, "max_error") < 1e-12);
    int width, height, comps;
    const std::vector<unsigned char> px = read_png(t / "cmp.png", &width, &height, &comps);
    REQUIRE(comps == 3);
    CHECK(width >= 3 * kMinSide);
    // Recompute the layout of 20x20 points and look inside the error panel.
    PanelLayout l;
    std::vector<double> dummy(400, 0.0);
    comparison_image(dummy, dummy, 20, 20, {0, 1}, 0.1, {}, &l);
    int non_white = 0;
    for (int y = l.y0; y < l.y0 + 20 * l.zoom; ++y)
        for (int x = l.x0[2]; x < l.x0[2] + 20 * l.zoom; ++x)
            for (int c = 0; c < 3; ++c) non_white += px[(std::size_t(y) * width + x) * 3 + c] != 255;
    CHECK(non_white == 0);
    // A smoother kernel does not interpolate the samples: the map is no longer white.
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 12 -o " + t / "c12.nrrd -q").code == 0);
    r = bccvol(t, "slice " + t / "c12.nrrd --kernel cc-trilinear --reference " + t / "c.nrrd -o " + t / "cmp2.png --json");
    REQUIRE(r.code == 0);
    CHECK(json_number(r.out, "rmse") > 1e-4);
}

TEST_CASE("slice refuses a bad axis, position, window or output in one line, and writes nothing", "[slice][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 8x8x16 -o " + t / "b.vdb -q").code == 0);
    check_usage_errors(t, "slice " + t / "b.vdb --kernel bcc-linear ",
                       {{"--axis w", "--axis: expected x, y or z, given 'w'"},
                        {"--position 1.5", "expected a position inside the box's z range [-1, 1], given 1.5"},
                        {"--axis x --index 16", "--index: expected a lattice coordinate in [0, 15] along x, given 16"},
                        {"--position 0 --index 3", "expected one of them"},
                        {"--window 1,0", "--window: expected LO,HI with finite LO < HI, given '1,0'"},
                        {"--window 0", "--window: expected LO,HI"},
                        {"--window 0,nan", "--window: expected LO,HI"},
                        {"--size 1x10", "slice size: expected 2..16384"},
                        {"--error-range 1", "--error-range is for --reference SCAN"},
                        {"--position nan", "--position"}},
                       " -o " + t / "s.png");
    check_usage_errors(t, "slice " + t / "b.vdb --kernel bcc-linear ", {{"-o " + t / "s.exr", "expected a .png file"}}, "");
    CHECK(!t.has("s.png"));
}

TEST_CASE("slice: the image name is matched case-insensitively, as a volume's is", "[slice][cli][image]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 8x8x16 -o " + t / "b.vdb -q").code == 0);
    const Run r = bccvol(t, "slice " + t / "b.vdb --kernel bcc-linear -o " + t / "S.PNG");
    INFO(r.err);
    CHECK(r.code == 0);
    int w = 0, h = 0, c = 0;
    CHECK(!read_png(t / "S.PNG", &w, &h, &c).empty());
    CHECK(w > 0);
}

TEST_CASE("slice: the coefficient rule of eval and render", "[slice][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 8x8x16 -o " + t / "b.vdb -q").code == 0);
    // Samples under a kernel that does not interpolate: refused, the prefilter named.
    Run r = bccvol(t, "slice " + t / "b.vdb --kernel bcc-quintic -o " + t / "s.png");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("does not interpolate") && Catch::Contains("prefilter"));
    CHECK(lines(r.err) == 1);
    CHECK(!t.has("s.png"));
    // --force reconstructs from the samples on purpose; the prefiltered file needs nothing.
    CHECK(bccvol(t, "slice " + t / "b.vdb --kernel bcc-quintic --force -o " + t / "s.png").code == 0);
    REQUIRE(bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic -q -o " + t / "q.vdb").code == 0);
    CHECK(bccvol(t, "slice " + t / "q.vdb --kernel bcc-quintic -o " + t / "q.png").code == 0);
    // Another kernel's coefficients: refused.
    r = bccvol(t, "slice " + t / "q.vdb --kernel bcc-linear -o " + t / "l.png");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("holds coefficients for"));
}
