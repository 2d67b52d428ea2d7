// The cosine-weighted B-splines (lib/kernels/bcc_cosine_weighted) against their definition,
// written here independently of the evaluators (the registry-wide properties are in
// test_kernels.cpp), and the cosine-weighted tricubic's prefilter against one CC cubic
// B-spline prefilter per coset, into which it decouples. The DC-spline: test_bcc_dc_spline.cpp.
#include "test_helpers.h"

#include <bccvol/functions/function.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace bcc;
using namespace bcc::test;

namespace {

const double kPi = std::acos(-1.0);

// The published weight with its parameter at 1, as Csébfalvi writes it.
double weight(const Vec3& x) {
    return 0.5 + (std::cos(kPi * x[0]) + std::cos(kPi * x[1]) + std::cos(kPi * x[2])) / 6.0;
}

std::vector<RealGrid> random_cosets(const std::array<int, 3>& d, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<RealGrid> g;
    for (int c = 0; c < 2; ++c) {
        g.emplace_back(d);
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) g[c](i, j, k) = u(rng);
    }
    return g;
}

}  // namespace

TEST_CASE("cosine-weighted B-splines are W T0 + (1 - W) T1, T_i the CC B-spline of coset i", "[kernels][weighted]") {
    const Volume v = random_volume(LatticeKind::BCC, "7x7x14", 1, 41);
    const CosetView cs[2] = {v.view(0), v.view(1)};
    for (const auto& [name, cc_name] : {std::pair{"bcc-cwlb", "cc-trilinear"}, std::pair{"bcc-cwcb", "cc-tricubic"}}) {
        INFO(name);
        const Kernel& k = find_kernel(name);
        const Kernel& cc = find_kernel(cc_name);
        std::mt19937 rng(43);
        double worst = 0;
        for (int t = 0; t < 20000; ++t) {
            Vec3 p = random_position(rng, v.spec);
            if (t % 4 == 0)
                for (double& x : p) x = x * 1.3 - 2.0;  // beyond the data too: each coset clamps alone
            const double w = weight(p);
            const double t0 = cc.pp(&cs[0], {0.5 * p[0], 0.5 * p[1], 0.5 * p[2]});
            const double t1 = cc.pp(&cs[1], {0.5 * (p[0] - 1), 0.5 * (p[1] - 1), 0.5 * (p[2] - 1)});
            const double expect = w * t0 + (1 - w) * t1;
            worst = std::max({worst, std::fabs(k.pp(cs, p) - expect), std::fabs(k.bform(cs, p) - expect)});
        }
        CHECK(worst < 1e-12);
    }
}

TEST_CASE("bcc-cwcb sampled on the lattice is the CC cubic B-spline on its own coset, 0 on the other",
          "[kernels][weighted][prefilter]") {
    const Kernel& k = find_kernel("bcc-cwcb");
    const Kernel& cc = find_kernel("cc-tricubic");
    double worst = 0;
    int nonzero = 0;
    for_lattice_points_near(LatticeKind::BCC, {0, 0, 0}, k.support_radius, [&](int u, int v, int w) {
        const bool primary = (u & 1) == 0;
        const double expect = primary ? cc.value({0.5 * u, 0.5 * v, 0.5 * w}) : 0.0;
        const double got = k.value({double(u), double(v), double(w)});
        worst = std::max(worst, std::fabs(got - expect));
        nonzero += got != 0.0;
    });
    CHECK(worst < 1e-15);
    CHECK(nonzero == 27);
}

TEST_CASE("bcc-cwcb's BCC prefilter is a periodic CC cubic B-spline prefilter of each coset", "[weighted][prefilter]") {
    const Kernel& k = find_kernel("bcc-cwcb");
    const Kernel& cc = find_kernel("cc-tricubic");
    PrefilterOptions o;
    o.boundary = Boundary::Periodic;
    o.epsilon = default_epsilon(k);
    CHECK(o.epsilon == 0);  // nothing to stabilize: exact generalized interpolation
    for (const std::array<int, 3>& d : {std::array<int, 3>{8, 6, 5}, std::array<int, 3>{7, 9, 4}}) {
        INFO(d[0] << "x" << d[1] << "x" << d[2] << " per coset");
        const std::vector<RealGrid> f = random_cosets(d, 59);
        std::vector<RealGrid> bcc = random_cosets(d, 59);
        prefilter(k, bcc, o);
        double worst = 0, changed = 0;
        for (int c = 0; c < 2; ++c) {
            std::vector<RealGrid> both = random_cosets(d, 59), one;
            one.push_back(std::move(both[c]));
            prefilter(cc, one, PrefilterOptions{0, 0, Boundary::Periodic});
            for (int kk = 0; kk < d[2]; ++kk)
                for (int j = 0; j < d[1]; ++j)
                    for (int i = 0; i < d[0]; ++i) {
                        worst = std::max(worst, std::fabs(bcc[c](i, j, kk) - one[0](i, j, kk)));
                        changed = std::max(changed, std::fabs(bcc[c](i, j, kk) - f[c](i, j, kk)));
                    }
        }
        CHECK(worst < 1e-10);
        CHECK(changed > 0.1);  // the prefilter did something to compare
    }
}

TEST_CASE("prefiltered bcc-cwcb interpolates the samples through the registry's pp-form", "[weighted][prefilter]") {
    const Kernel& k = find_kernel("bcc-cwcb");
    // Pad 2 (coset cells) covers the kernel's reach, so every sample inside the box is
    // reconstructed from stored coefficients alone: no wrap-around, no clamping.
    const LatticeSpec spec = parse_lattice_size(LatticeKind::BCC, "8x7x12", Box{}, 2);
    const Volume f = resample_function(find_function("ml"), spec);
    Volume c = f;
    PrefilterOptions o;
    o.boundary = Boundary::Periodic;
    o.epsilon = default_epsilon(k);
    const SpectrumStats st = prefilter(c, k, o);
    const CosetView cs[2] = {c.view(0), c.view(1)};
    const auto d = spec.coset_dims();
    double worst = 0, worst_raw = 0;
    for (int s = 0; s < 2; ++s)
        for (int kk = 0; kk < d[2]; ++kk)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) {
                    const Vec3 q{double(2 * i + s), double(2 * j + s), double(2 * kk + s)};
                    worst = std::max(worst, std::fabs(k.pp(cs, q) - f.at(s, i, j, kk)));
                    const CosetView raw[2] = {f.view(0), f.view(1)};
                    worst_raw = std::max(worst_raw, std::fabs(k.pp(raw, q) - f.at(s, i, j, kk)));
                }
    // Float coefficients: their rounding, amplified at most by the condition number.
    CHECK(worst < 2e-7 * st.condition);
    CHECK(worst_raw > 1e-2);  // without the prefilter it does not interpolate
}
