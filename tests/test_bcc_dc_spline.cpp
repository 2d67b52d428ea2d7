// The DC-spline (lib/kernels/bcc_dc_spline) against its definition, written here
// independently of the evaluator (the registry-wide properties are in test_kernels.cpp).
#include "test_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

using namespace bcc;
using namespace bcc::test;

TEST_CASE("DC-spline: trilinear on the doubled grid, a non-BCC corner the mean of its two axis neighbours",
          "[kernels][weighted]") {
    const Kernel& k = find_kernel("bcc-dc");
    const Volume v = random_volume(LatticeKind::BCC, "7x7x14", 1, 47);
    const CosetView cs[2] = {v.view(0), v.view(1)};
    // The value the discrete filter gives a doubled-grid point: its sample on a BCC point;
    // else exactly one axis has the odd-one-out parity, and the point is the mean of its two
    // neighbours along that axis (both BCC points, same coset).
    auto corner = [&](const std::array<int, 3>& g) {
        const int par[3] = {g[0] & 1, g[1] & 1, g[2] & 1};
        if (par[0] == par[1] && par[1] == par[2]) return bcc_fetch(cs, g[0], g[1], g[2]);
        const int a = par[1] == par[2] ? 0 : (par[0] == par[2] ? 1 : 2);
        std::array<int, 3> lo = g, hi = g;
        --lo[a];
        ++hi[a];
        return 0.5 * (bcc_fetch(cs, lo[0], lo[1], lo[2]) + bcc_fetch(cs, hi[0], hi[1], hi[2]));
    };
    std::mt19937 rng(53);
    double worst = 0, worst_mid = 0;
    for (int t = 0; t < 20000; ++t) {
        Vec3 p = random_position(rng, v.spec);
        if (t % 4 == 0)
            for (double& x : p) x = x * 1.3 - 2.0;
        const int f[3] = {int(std::floor(p[0])), int(std::floor(p[1])), int(std::floor(p[2]))};
        double expect = 0;
        for (int c = 0; c < 8; ++c) {
            double w = 1;
            std::array<int, 3> g;
            for (int a = 0; a < 3; ++a) {
                const int up = (c >> a) & 1;
                g[a] = f[a] + up;
                w *= up ? p[a] - f[a] : 1 - (p[a] - f[a]);
            }
            expect += w * corner(g);
        }
        worst = std::max({worst, std::fabs(k.pp(cs, p) - expect), std::fabs(k.bform(cs, p) - expect)});
        // At the integer point itself: the filtered value, exactly what trilinear interpolates.
        const std::array<int, 3> g{f[0], f[1], f[2]};
        worst_mid = std::max(worst_mid, std::fabs(k.pp(cs, {double(g[0]), double(g[1]), double(g[2])}) - corner(g)));
    }
    CHECK(worst < 1e-12);
    CHECK(worst_mid < 1e-12);
}
