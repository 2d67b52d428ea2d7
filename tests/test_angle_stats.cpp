#include <bccvol/render/angle_stats.h>

#include <catch2/catch.hpp>

#include <vector>

using namespace bcc;

TEST_CASE("angle statistics over hit pixels only", "[render]") {
    std::vector<float> angle = {1, 2, 3, 4, 100, 50};
    std::vector<float> hit = {1, 1, 1, 1, 0, 1};
    const AngleStats s = angle_stats(angle, hit);
    CHECK(s.hits == 5);
    CHECK(s.mean == Approx(12.0));
    CHECK(s.median == Approx(3.0));
    CHECK(s.p95 == Approx(50.0));
    CHECK(s.max == Approx(50.0));
    CHECK(angle_stats({}, {}).hits == 0);
}
