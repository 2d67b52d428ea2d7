#include <bccvol/render/camera.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace bcc;

TEST_CASE("orbit camera: azimuth 0 elevation 0 looks down -x at the target", "[render]") {
    const Camera c = orbit_camera(0, 0, 4, 30);
    CHECK(c.eye[0] == Approx(4));
    CHECK(c.eye[1] == Approx(0).margin(1e-12));
    const CameraFrame f = camera_frame(c);
    CHECK(f.forward[0] == Approx(-1));
    CHECK(f.up[2] == Approx(1));
    // The centre ray (between the four middle pixels of an even image) is the forward axis.
    const Vec3 mid = pixel_ray(c, 2, 2, 0.5, 0.5);
    CHECK(mid[0] == Approx(-1));
    // Top-left pixel looks up and to the left (left of -x, seen from +x, is -y).
    const Vec3 tl = pixel_ray(c, 64, 64, 0, 0);
    CHECK(tl[2] > 0);
    CHECK(tl[1] < 0);
    // The vertical field of view spans the top and bottom pixel edges.
    const Vec3 top = pixel_ray(c, 1, 1000, 0, -0.5);
    CHECK(std::atan2(top[2], -top[0]) * 180 / M_PI == Approx(15).epsilon(1e-9));
}

TEST_CASE("camera options are validated", "[render]") {
    CHECK_THROWS_WITH(orbit_camera(0, 95, 4, 30), Catch::Contains("-90 < elevation < 90"));
    CHECK_THROWS_WITH(orbit_camera(0, 0, -1, 30), Catch::Contains("expected > 0"));
    CHECK_THROWS_WITH(parse_lookat("1,2,3", 30), Catch::Contains("expected 'ex,ey,ez,tx,ty,tz"));
    CHECK_THROWS_WITH(parse_lookat("0,0,0,0,0,0", 30), Catch::Contains("eye != target"));
    const Camera c = parse_lookat("3,0,0,0,0,0,0,1,0", 40);
    CHECK(camera_frame(c).up[1] == Approx(1));
}
