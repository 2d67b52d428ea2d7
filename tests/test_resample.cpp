#include <bccvol/functions/function.h>
#include <bccvol/kernels/reconstructor.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace bcc;

TEST_CASE("resampling a function stores f at every sample's world position, padding included", "[resample]") {
    const Function& f = find_function("ml");
    const Volume v = resample_function(f, parse_lattice_size(LatticeKind::BCC, "5x5x10", Box{}, 2));
    for (int c = 0; c < 2; ++c)
        for (int k = -2; k < 7; ++k)
            for (int j = -2; j < 7; ++j)
                for (int i = -2; i < 7; ++i)
                    REQUIRE(v.at(c, i, j, k) == float(f.value(v.spec.sample_world(c, i, j, k))));
    CHECK(v.meta.at("bccvol:source") == "function:ml");
}

TEST_CASE("CC -> BCC -> CC through linear kernels keeps a linear function", "[resample]") {
    const Function& ramp = find_function("ramp");
    const Volume cc = resample_function(ramp, parse_lattice_size(LatticeKind::CC, "9", Box{}, 0));
    const Volume bcc = resample_volume(cc, find_kernel("cc-trilinear"),
                                       parse_lattice_size(LatticeKind::BCC, "6x6x12", Box{}, 1), nullptr);
    // Trilinear reproduces the ramp inside the box; padding samples lie outside the source
    // and see its clamped edge, so only the box interior is exact.
    for (int c = 0; c < 2; ++c)
        for (int k = 0; k < 6; ++k)
            for (int j = 0; j < 6; ++j)
                for (int i = 0; i < 6; ++i)
                    REQUIRE(bcc.at(c, i, j, k) == Approx(ramp.value(bcc.spec.sample_world(c, i, j, k))).margin(1e-6));
    const Reconstructor rec(bcc, find_kernel("bcc-linear"), Form::PP);
    for (double x : {-0.9, -0.31, 0.0, 0.47, 0.88})
        CHECK(rec({x, 0.5 * x, -x}) == Approx(ramp.value({x, 0.5 * x, -x})).margin(1e-6));
}

TEST_CASE("samples-ratio picks a lattice with about that many samples", "[resample]") {
    // The paper: CC 40^3 = 64000 vs BCC 28x28x56 = 43904 (ratio 0.686).
    const LatticeSpec s = size_for_ratio(LatticeKind::BCC, Box{}, 0.686 * 64000, 0);
    CHECK(s.size == std::array<int, 3>{28, 28, 56});
    const LatticeSpec c = size_for_ratio(LatticeKind::CC, Box{}, 64000, 0);
    CHECK(c.size == std::array<int, 3>{40, 40, 40});
    // Anisotropic box: spacing stays (nearly) isotropic.
    const LatticeSpec a = size_for_ratio(LatticeKind::BCC, Box{{0, 0, 0}, {2, 2, 1}}, 20000, 0);
    const Vec3 h = a.step();
    CHECK(h[2] == Approx(h[0]).epsilon(0.1));
    CHECK(double(a.sample_count()) == Approx(20000).epsilon(0.1));
}

TEST_CASE("white noise: requested sigma, zero mean, reproducible by seed", "[resample]") {
    Volume v(parse_lattice_size(LatticeKind::BCC, "20x20x40", Box{}, 0));
    add_white_noise(v, 0.1, 9);
    double s = 0, s2 = 0;
    std::size_t n = 0;
    for (int c = 0; c < 2; ++c)
        for (float x : v.coset[c]) {
            s += x;
            s2 += double(x) * x;
            ++n;
        }
    CHECK(std::fabs(s / n) < 0.003);
    CHECK(std::sqrt(s2 / n) == Approx(0.1).epsilon(0.02));
    Volume w(v.spec);
    add_white_noise(w, 0.1, 9);
    CHECK(w.coset[1] == v.coset[1]);
    CHECK(v.coset[0] != v.coset[1]);  // cosets draw different numbers
    CHECK_THROWS_AS(add_white_noise(w, -1, 1), UsageError);
}

TEST_CASE("the coset-alternating pattern: primary 1, secondary 0, bcc only", "[resample]") {
    const Volume v = coset_alternating(parse_lattice_size(LatticeKind::BCC, "4x4x8", Box{}, 1));
    CHECK(v.bcc(0, 0, 0) == 1.0);
    CHECK(v.bcc(1, 1, 1) == 0.0);
    CHECK(v.bcc(-2, 4, 6) == 1.0);
    CHECK_THROWS_WITH(coset_alternating(parse_lattice_size(LatticeKind::CC, "4", Box{}, 0)), Catch::Contains("expected --lattice bcc"));
}
