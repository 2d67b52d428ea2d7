#include <bccvol/functions/function.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace bcc;

TEST_CASE("Marschner-Lobb values match the definition", "[functions]") {
    // At the origin: r = 0, rho = cos(2 pi 6) = 1; f = (1 - 0 + 0.25 * 2) / 2.5 = 0.6.
    CHECK(marschner_lobb({0, 0, 0}) == Approx(0.6).epsilon(1e-15));
    // z = 1: sin(pi/2) = 1 -> f = 0.25 (1 + rho) / 2.5, at r = 1: rho = cos(12 pi cos(pi/2)) = 1.
    CHECK(marschner_lobb({1, 0, 1}) == Approx(0.2).epsilon(1e-12));
    const Function& f = find_function("ml");
    CHECK(f.box == Box{});
    CHECK_THROWS_WITH(find_function("carp"), Catch::Contains("expected one of: ml"));
}

TEST_CASE("analytic gradients match central differences", "[functions]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (const Function& f : functions()) {
        INFO(f.name);
        double worst = 0;
        for (int t = 0; t < 2000; ++t) {
            const Vec3 p{u(rng), u(rng), u(rng)};
            const Vec3 g = f.gradient(p);
            const double h = 1e-6;
            for (int a = 0; a < 3; ++a) {
                Vec3 lo = p, hi = p;
                lo[a] -= h;
                hi[a] += h;
                worst = std::max(worst, std::fabs((f.value(hi) - f.value(lo)) / (2 * h) - g[a]));
            }
        }
        CHECK(worst < 1e-5);
    }
}
