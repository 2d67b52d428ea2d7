#include <bccvol/io/image_file.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>
#include <unistd.h>

using namespace bcc;

namespace {
struct Dir {
    std::string path;
    Dir() {
        char t[] = "/tmp/bccvol-img-XXXXXX";
        path = mkdtemp(t);
    }
    ~Dir() { std::system(("rm -rf '" + path + "'").c_str()); }
};
}  // namespace

TEST_CASE("EXR keeps float channels by name, top row first", "[image]") {
    Dir d;
    Image img(5, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            img.channel("R")[y * 5 + x] = 0.1f * x;
            img.channel("depth")[y * 5 + x] = 100.0f * y + x;
            img.channel("normal.x")[y * 5 + x] = -1.5e-7f * (x + 1);
        }
    write_exr(img, d.path + "/a.exr");
    const Image back = read_exr(d.path + "/a.exr");
    CHECK(back.width == 5);
    CHECK(back.height == 3);
    CHECK(back.has("normal.x"));
    CHECK(back.channel("depth") == img.channel("depth"));
    CHECK(back.channel("normal.x") == img.channel("normal.x"));
    CHECK(back.channel("depth")[0] == 0.0f);  // row 0 is the top row
}

TEST_CASE("flip_rows turns a bottom-up readback into top-down rows", "[image]") {
    std::vector<float> v = {1, 1, 2, 2, 3, 3};  // width 1, 2 components, 3 rows
    flip_rows(v, 1, 3, 2);
    CHECK(v == std::vector<float>{3, 3, 2, 2, 1, 1});
}

TEST_CASE("PNG: sRGB colour and a linear grey scale for error images", "[image]") {
    Dir d;
    Image img(2, 1);
    img.channel("R") = {0.0f, 1.0f};
    img.channel("G") = {0.5f, 1.0f};
    img.channel("B") = {0.2158605f, 0.0f};  // linear of sRGB 128/255
    img.channel("angle") = {0.0f, 45.0f};
    write_png_rgb(img, d.path + "/c.png");
    int w, h, c;
    auto px = read_png(d.path + "/c.png", &w, &h, &c);
    REQUIRE(c == 3);
    CHECK(int(px[0]) == 0);
    CHECK(int(px[1]) == 188);  // sRGB(0.5)
    CHECK(int(px[2]) == 128);
    CHECK(int(px[3]) == 255);
    write_png_gray(img, "angle", 0.0f, 30.0f, d.path + "/g.png");
    px = read_png(d.path + "/g.png", &w, &h, &c);
    REQUIRE(c == 1);
    CHECK(int(px[0]) == 0);
    CHECK(int(px[1]) == 255);  // >= 30 degrees is white
    CHECK_THROWS_WITH(write_exr(img, d.path + "/no/such/x.exr"), Catch::Contains("cannot write"));
}
