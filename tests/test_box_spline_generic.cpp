// The generic box-spline evaluator (de Boor-Höllig recurrence) against the closed forms:
// written independently of bsp_linear, bsp_quintic and bsp_quartic, it checks all three,
// at random points and exactly on their knot planes.
#include "test_helpers.h"

#include <bccvol/kernels/box_spline.h>
#include <bccvol/kernels/box_spline_generic.h>

#include <catch2/catch.hpp>

#include <random>
#include <stdexcept>

using namespace bcc;

namespace {

using Dirs = std::vector<GenericBoxSpline::Direction>;

const Dirs kDiagonals = {{-1, 1, 1}, {1, -1, 1}, {1, 1, -1}, {-1, -1, -1}};

Dirs operator+(Dirs a, const Dirs& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

const Dirs kCube = {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}};

// A point with coordinates in (1/16) Z, moved onto one of the planes x_a = m, x_a + x_b = 2m,
// x_a - x_b = 2m (m an integer) so that it lies on it exactly: the knot planes of the
// three box splines.
Vec3 on_knot_plane(std::mt19937& rng, double r, int which) {
    std::uniform_int_distribution<int> q(-int(16 * r), int(16 * r));
    Vec3 x{q(rng) / 16.0, q(rng) / 16.0, q(rng) / 16.0};
    const int a = which % 3, b = (a + 1 + which / 3 % 2) % 3;
    switch (which / 6 % 3) {
        case 0: x[a] = std::round(x[a]); break;                                   // x_a = m
        case 1: x[b] = 2 * std::round((x[a] + x[b]) / 2) - x[a]; break;           // x_a + x_b = 2m
        default: x[b] = x[a] - 2 * std::round((x[a] - x[b]) / 2); break;          // x_a - x_b = 2m
    }
    return x;
}

template <class F>
double worst_difference(const GenericBoxSpline& g, F closed, int n, double r, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-r, r);
    double worst = 0;
    for (int t = 0; t < n; ++t) {
        const Vec3 x = t % 2 ? Vec3{u(rng), u(rng), u(rng)} : on_knot_plane(rng, r, t / 2);
        worst = std::max(worst, std::fabs(g(x) - closed(x)));
    }
    return worst;
}

}  // namespace

TEST_CASE("generic box spline: the cube, its normalisation and its half-open faces", "[kernels][box-spline]") {
    // Directions 2e1, 2e2, 2e3: 1/8 of the covolume inside [-1,1]^3, 0 outside.
    const GenericBoxSpline cube(kCube, 8.0);
    CHECK(cube.degree() == 0);
    CHECK(cube({0.3, -0.9, 0.99}) == 1.0);
    CHECK(cube({1.01, 0, 0}) == 0.0);
    // On a face the value is the limit from x + (e, e^2, e^3): the lower faces belong to the
    // cube, the upper ones do not, so its translates by 2Z^3 tile space exactly, faces,
    // edges and corners included.
    CHECK(cube({-1, 0, 0}) == 1.0);
    CHECK(cube({1, 0, 0}) == 0.0);
    CHECK(cube({0, -1, 1}) == 0.0);
    CHECK(cube({-1, -1, -1}) == 1.0);
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> q(-8, 8);
    for (int t = 0; t < 2000; ++t) {
        const Vec3 x{q(rng) / 2.0, q(rng) / 2.0, q(rng) / 2.0};  // half the points on a face
        double sum = 0;
        for (int i = -6; i <= 6; i += 2)
            for (int j = -6; j <= 6; j += 2)
                for (int k = -6; k <= 6; k += 2) sum += cube({x[0] - i, x[1] - j, x[2] - k});
        REQUIRE(sum == 1.0);
    }
    CHECK_THROWS_AS(GenericBoxSpline({{1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), std::invalid_argument);
    CHECK_THROWS_AS(GenericBoxSpline({{1, 0, 0}, {0, 1, 0}}), std::invalid_argument);
}

TEST_CASE("generic box spline equals bsp_linear and bsp_quintic to 1e-12, on knot planes too", "[kernels][box-spline]") {
    const GenericBoxSpline linear(kDiagonals), quintic(kDiagonals + kDiagonals);
    CHECK(linear.degree() == 1);
    CHECK(quintic.degree() == 5);
    CHECK(worst_difference(linear, bsp_linear, 40000, 2.5, 5) < 1e-12);
    CHECK(worst_difference(quintic, bsp_quintic, 6000, 4.5, 7) < 1e-12);
    // The paper's printed R2 is not the box spline: the reference sees it.
    CHECK(worst_difference(quintic, bsp_quintic_printed_r2, 6000, 4.5, 7) > 1e-4);
}

TEST_CASE("generic box spline equals bsp_quartic to 1e-12, on knot planes too", "[kernels][box-spline]") {
    const GenericBoxSpline quartic(kDiagonals + kCube);
    CHECK(quartic.degree() == 4);
    CHECK(worst_difference(quartic, bsp_quartic, 40000, 3.5, 11) < 1e-12);
    // Lattice points, where every knot plane family meets.
    double worst = 0;
    test::for_lattice_points_near(LatticeKind::BCC, {0, 0, 0}, 4, [&](int u, int v, int w) {
        const Vec3 x{double(u), double(v), double(w)};
        worst = std::max(worst, std::fabs(quartic(x) - bsp_quartic(x)));
    });
    CHECK(worst < 1e-15);
}
