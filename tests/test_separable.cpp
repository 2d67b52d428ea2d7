// Separable resampling (resample/separable.h) against the general path: the kernel's 3-D
// pp-form evaluator at every target sample. Both must agree to 1e-6 of the value range on
// random data, edges, padding and clamping included, and the dispatch must take the
// separable path for every kernel that carries a tensor profile.
#include <bccvol/kernels/kernel.h>
#include <bccvol/kernels/tensor_bspline.h>
#include <bccvol/kernels/tensor_profile.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/separable.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace bcc;

namespace {

const char* const tensor_kernels[] = {"cc-nearest", "cc-trilinear", "cc-tricubic"};

LatticeSpec spec(LatticeKind kind, std::array<int, 3> size, const Box& box, int pad) {
    LatticeSpec s;
    s.kind = kind;
    s.size = size;
    s.box = box;
    s.pad = pad;
    validate_spec(s);
    return s;
}

// Uniform random samples in [-1, 1] at every stored position, padding included.
Volume random_cc(std::array<int, 3> size, const Box& box, int pad, unsigned seed) {
    Volume v(spec(LatticeKind::CC, size, box, pad));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (float& x : v.coset[0]) x = u(rng);
    return v;
}

// The largest difference between the two paths over every stored sample, relative to the
// source's value range (a target entirely outside the source is constant).
double relative_difference(const Volume& separable, const Volume& general, const Volume& src) {
    REQUIRE(separable.spec == general.spec);
    const auto [lo, hi] = std::minmax_element(src.coset[0].begin(), src.coset[0].end());
    REQUIRE(*hi > *lo);
    double diff = 0;
    for (int c = 0; c < general.spec.coset_count(); ++c) {
        REQUIRE(separable.coset[c].size() == general.coset[c].size());
        for (std::size_t i = 0; i < general.coset[c].size(); ++i)
            diff = std::max(diff, std::fabs(double(separable.coset[c][i]) - general.coset[c][i]));
    }
    return diff / (double(*hi) - *lo);
}

// One section per kernel and call: a REQUIRE stops that kernel on that target only. The
// section names the call, since same-named sections would run for the first call only.
void require_same_as_general(const Volume& src, const LatticeSpec& target) {
    for (const char* name : tensor_kernels)
        DYNAMIC_SECTION("kernel " << name << ", source " << src.spec.size_string() << " pad " << src.spec.pad
                                  << ", target " << to_string(target.kind) << " " << target.size_string() << " pad "
                                  << target.pad << " box " << target.box.to_string()) {
        const Kernel& k = find_kernel(name);
        REQUIRE(separable_applies(src, k));
        const std::uint64_t before = separable_resample_count();
        const Volume fast = resample_volume(src, k, target, nullptr);
        REQUIRE(separable_resample_count() == before + 1);
        const Volume general = resample_volume_pointwise(src, k, target);
        const double diff = relative_difference(fast, general, src);
        CHECK(diff <= 1e-6);
        CHECK(fast.meta.at("bccvol:source") == general.meta.at("bccvol:source"));
    }
}

const Box source_box{{-1.0, 0.5, 2.0}, {1.5, 2.0, 2.9}};

// The source box grown by `f` of its extent on the low side and `g` on the high side.
Box around(const Box& b, double f, double g) {
    Box o;
    for (int a = 0; a < 3; ++a) {
        const double e = b.hi[a] - b.lo[a];
        o.lo[a] = b.lo[a] - f * e;
        o.hi[a] = b.hi[a] + g * e;
    }
    return o;
}

}  // namespace

TEST_CASE("separable resampling: CC up and down equals the general path", "[resample][separable]") {
    const Volume src = random_cc({9, 7, 6}, source_box, 0, 1);
    require_same_as_general(src, spec(LatticeKind::CC, {17, 13, 11}, source_box, 0));  // up
    require_same_as_general(src, spec(LatticeKind::CC, {5, 4, 3}, source_box, 0));     // down
    require_same_as_general(src, spec(LatticeKind::CC, {9, 7, 6}, source_box, 0));     // same lattice
    require_same_as_general(src, spec(LatticeKind::CC, {23, 3, 8}, source_box, 0));    // mixed, odd
}

TEST_CASE("separable resampling: CC -> BCC equals the general path on both cosets", "[resample][separable]") {
    const Volume src = random_cc({11, 8, 9}, source_box, 0, 2);
    require_same_as_general(src, spec(LatticeKind::BCC, {7, 5, 10}, source_box, 0));
    require_same_as_general(src, spec(LatticeKind::BCC, {13, 9, 18}, source_box, 0));
    // nz = 2: each coset is a single z slice.
    require_same_as_general(src, spec(LatticeKind::BCC, {4, 3, 2}, source_box, 0));
}

TEST_CASE("separable resampling: source and target padding", "[resample][separable]") {
    // The source's padding samples hold their own (random) values: taps reach into them
    // and clamp at the padded edge, not at the box.
    const Volume src = random_cc({8, 7, 5}, source_box, 2, 3);
    require_same_as_general(src, spec(LatticeKind::CC, {12, 9, 7}, source_box, 3));
    require_same_as_general(src, spec(LatticeKind::BCC, {6, 5, 8}, source_box, 2));
    const Volume unpadded = random_cc({8, 7, 5}, source_box, 0, 4);
    require_same_as_general(unpadded, spec(LatticeKind::CC, {12, 9, 7}, source_box, 4));
    require_same_as_general(unpadded, spec(LatticeKind::BCC, {6, 5, 8}, source_box, 1));
}

TEST_CASE("separable resampling: targets beyond the source box clamp to its edge", "[resample][separable]") {
    const Volume src = random_cc({7, 6, 5}, source_box, 1, 5);
    // Beyond on every side, more than a kernel's support: whole planes of clamped taps.
    require_same_as_general(src, spec(LatticeKind::CC, {19, 15, 13}, around(source_box, 0.6, 0.8), 0));
    require_same_as_general(src, spec(LatticeKind::BCC, {9, 8, 12}, around(source_box, 0.3, 0.1), 2));
    // Entirely outside, and a crop strictly inside.
    Box outside = source_box;
    for (int a = 0; a < 3; ++a) {
        outside.lo[a] = source_box.hi[a] + 1.0;
        outside.hi[a] = source_box.hi[a] + 2.0;
    }
    require_same_as_general(src, spec(LatticeKind::CC, {4, 5, 3}, outside, 0));
    require_same_as_general(src, spec(LatticeKind::CC, {10, 9, 11}, around(source_box, -0.2, -0.3), 1));
}

TEST_CASE("separable resampling: the smallest legal axes", "[resample][separable]") {
    // A CC axis has at least 2 samples; with 2 every tap of the cubic clamps.
    const Volume src = random_cc({2, 3, 2}, source_box, 0, 6);
    require_same_as_general(src, spec(LatticeKind::CC, {5, 2, 7}, source_box, 0));
    require_same_as_general(src, spec(LatticeKind::BCC, {2, 2, 2}, source_box, 1));
    const Volume padded = random_cc({2, 2, 2}, source_box, 1, 7);
    require_same_as_general(padded, spec(LatticeKind::CC, {3, 4, 2}, around(source_box, 0.5, 0.5), 2));
}

TEST_CASE("separable resampling: a realistic size, threaded over many slabs", "[resample][separable]") {
    // Enough output slices for several chunks per thread, so chunk edges (where a chunk
    // re-filters the source slices its predecessor held) are exercised.
    const Volume src = random_cc({40, 33, 29}, source_box, 1, 8);
    require_same_as_general(src, spec(LatticeKind::CC, {61, 50, 97}, around(source_box, 0.05, 0.02), 1));
    require_same_as_general(src, spec(LatticeKind::BCC, {30, 25, 58}, source_box, 0));
}

TEST_CASE("separable resampling is chosen by the kernel's data, for CC sources only", "[resample][separable]") {
    const Volume cc = random_cc({6, 6, 6}, Box{}, 0, 9);
    Volume bcc(spec(LatticeKind::BCC, {5, 5, 10}, Box{}, 0));
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        // Exactly the CC tensor-product kernels carry a profile.
        const bool tensor = std::find_if(std::begin(tensor_kernels), std::end(tensor_kernels), [&](const char* n) {
                                return std::string(n) == k.name;
                            }) != std::end(tensor_kernels);
        CHECK((k.tensor != nullptr) == tensor);
        const Volume& src = k.lattice == LatticeKind::CC ? cc : bcc;
        CHECK(separable_applies(src, k) == tensor);
        const std::uint64_t before = separable_resample_count();
        resample_volume(src, k, spec(LatticeKind::CC, {4, 4, 4}, Box{}, 0), nullptr);
        CHECK(separable_resample_count() == before + (tensor ? 1 : 0));
    }
    // A descriptor without a profile takes the general path even for a CC kernel.
    Kernel plain = find_kernel("cc-tricubic");
    plain.tensor = nullptr;
    CHECK_FALSE(separable_applies(cc, plain));
    const std::uint64_t before = separable_resample_count();
    const Volume v = resample_volume(cc, plain, spec(LatticeKind::CC, {5, 5, 5}, Box{}, 0), nullptr);
    CHECK(separable_resample_count() == before);
    const double diff = relative_difference(resample_volume(cc, find_kernel("cc-tricubic"), v.spec, nullptr), v, cc);
    CHECK(diff <= 1e-6);
}

TEST_CASE("a tensor profile's taps and weights are the kernel itself", "[resample][separable][kernels]") {
    // Independent of the pp-form code: the product of the 1-D weights at each tap equals
    // the registry's kernel function at that offset, and no lattice point outside the taps
    // has weight.
    std::mt19937 rng(10);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (const char* name : tensor_kernels) DYNAMIC_SECTION(name) {
        const Kernel& k = find_kernel(name);
        REQUIRE(k.tensor != nullptr);
        const TensorProfile& p = *k.tensor;
        REQUIRE(p.taps >= 1);
        REQUIRE(p.taps <= 64);
        for (int trial = 0; trial < 300; ++trial) {
            // Include exact lattice points and half-way points, where nearest rounds.
            Vec3 q{u(rng), u(rng), u(rng)};
            if (trial % 3 == 1)
                for (double& c : q) c = std::round(c);
            if (trial % 3 == 2)
                for (double& c : q) c = std::floor(c) + 0.5;
            int first[3];
            std::vector<double> w[3];
            for (int a = 0; a < 3; ++a) {
                w[a].resize(std::size_t(p.taps));
                first[a] = p.taps_at(q[a], w[a].data());
            }
            double sum = 0;
            for (int kk = first[2] - 3; kk < first[2] + p.taps + 3; ++kk)
                for (int jj = first[1] - 3; jj < first[1] + p.taps + 3; ++jj)
                    for (int ii = first[0] - 3; ii < first[0] + p.taps + 3; ++ii) {
                        const int t[3] = {ii - first[0], jj - first[1], kk - first[2]};
                        double expected = 1;
                        for (int a = 0; a < 3; ++a)
                            expected *= (t[a] >= 0 && t[a] < p.taps) ? w[a][std::size_t(t[a])] : 0.0;
                        const double value = k.value({q[0] - ii, q[1] - jj, q[2] - kk});
                        REQUIRE(expected == Approx(value).margin(1e-14));
                        sum += expected;
                    }
            CHECK(sum == Approx(1.0).margin(1e-13));
        }
    }
}

TEST_CASE("separable resampling: a tap count without its own specialisation", "[resample][separable]") {
    // The cubic B-spline written as 6 taps (a zero weight each side) takes the loop for any
    // tap count; it must give the 4-tap kernel's general-path result.
    static const TensorProfile wide{6, Cubic1D::first_offset - 1, 0.0, [](double t, double* w) {
                                        w[0] = w[5] = 0.0;
                                        Cubic1D::weights(t, w + 1);
                                    }};
    Kernel k = find_kernel("cc-tricubic");
    k.tensor = &wide;
    const Volume src = random_cc({9, 6, 7}, source_box, 1, 11);
    for (const LatticeSpec& target : {spec(LatticeKind::CC, {14, 5, 12}, around(source_box, 0.2, 0.3), 2),
                                      spec(LatticeKind::BCC, {6, 5, 8}, source_box, 1)}) {
        const std::uint64_t before = separable_resample_count();
        const Volume fast = resample_volume(src, k, target, nullptr);
        REQUIRE(separable_resample_count() == before + 1);
        const double diff = relative_difference(fast, resample_volume_pointwise(src, k, target), src);
        CHECK(diff <= 1e-6);
    }
}
