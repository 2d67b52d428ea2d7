// The registry's traits are data that scripts, the prefilter and the tests act on; each is
// checked here against what the kernel actually does, so a new row cannot state a trait
// its evaluators contradict. Nothing here names a kernel.
#include "test_helpers.h"

#include <bccvol/eval/precision_loss.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/kernels/reconstructor.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

using namespace bcc;
using namespace bcc::test;

TEST_CASE("registry rows are complete and consistent", "[kernels][traits]") {
    // Unique names are a property of the whole registry: one loop, not a section per row.
    std::set<std::string> names;
    for (const Kernel& k : kernels()) {
        REQUIRE(k.name != nullptr);
        CHECK(names.insert(k.name).second);
    }
    // One section per row: a REQUIRE that stops one row's checks leaves the others' run.
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        CHECK(std::string(k.name).rfind(std::string(to_string(k.lattice)) + "-", 0) == 0);  // "cc-..." / "bcc-..."
        CHECK(k.pp != nullptr);
        CHECK(k.bform != nullptr);
        CHECK(k.value != nullptr);
        REQUIRE(k.glsl != nullptr);
        CHECK(std::ifstream(std::string(BCCVOL_SOURCE_DIR) + "/shaders/" + k.glsl + ".glsl").good());
        CHECK(k.support_radius > 0);
        CHECK(k.points > 0);
        // One nearest-neighbour texture fetch per weighted lattice point; LIN merges them.
        CHECK(k.fetch_nn == k.points);
        CHECK(k.fetch_lin < k.fetch_nn);
        CHECK(k.continuity < std::max(k.degree, 1));
        CHECK((k.knots == kNoKnots) == (k.continuity < 0));
        const bool bcc_family = k.family == Family::BoxSpline || k.family == Family::TwoCosetBSpline ||
                                k.family == Family::CosineWeighted || k.family == Family::DcSpline;
        if (bcc_family) CHECK(k.lattice == LatticeKind::BCC);
        if (k.family == Family::TensorBSpline) CHECK(k.lattice == LatticeKind::CC);
        if (k.tensor) CHECK(k.lattice == LatticeKind::CC);  // axis-by-axis resampling of one CC grid
        CHECK(k.default_epsilon >= 0);
        if (k.interpolating) CHECK(k.default_epsilon == 0);
        if (k.lattice == LatticeKind::CC) {
            CHECK(std::string(k.cc_counterpart).empty());
            CHECK(k.alternating == Alternating::NotApplicable);
        } else {
            CHECK(k.alternating != Alternating::NotApplicable);
            const Kernel& cc = find_kernel(k.cc_counterpart);
            CHECK(cc.lattice == LatticeKind::CC);
            CHECK(cc.continuity == k.continuity);  // the sweeps compare like with like
        }
    }
}

TEST_CASE("fetch counts agree with the paper's Table 1 wherever the paper lists one", "[kernels][traits]") {
    std::ifstream in(std::string(BCCVOL_SOURCE_DIR) + "/scripts/paper/table1.csv");
    REQUIRE(in.good());
    std::string line;
    int rows = 0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("kernel,", 0) == 0) continue;
        std::stringstream s(line);
        std::string name, fetch, paper;
        std::getline(s, name, ',');
        std::getline(s, fetch, ',');
        std::getline(s, paper, ',');
        INFO(line);
        const Kernel& k = find_kernel(name);  // every kernel of the paper stays in the registry
        ++rows;
        if (paper == "n.a.") continue;  // the paper had no such variant; ours may
        CHECK((fetch == "nn" ? k.fetch_nn : k.fetch_lin) == std::stoi(paper));
    }
    CHECK(rows >= 12);
    CHECK_THROWS_WITH(find_kernel("bcc-cubic"), Catch::Contains("expected one of") && Catch::Contains(kernels()[0].name));
}

// A LIN fetch stands for w_a f(a) + w_b f(b) only where w_a, w_b >= 0 (t = w_b / (w_a +
// w_b) must lie in [0, 1]); the shaders merge the weights of the lattice points a kernel
// covers, so every kernel with LIN fetches must be non-negative wherever it is evaluated:
// every merged pair, on every polynomial piece. Random offsets over the support's cube,
// and offsets on the knot planes' grid, where pieces meet and round-off is largest.
TEST_CASE("a kernel with LIN fetches is non-negative everywhere on its support", "[kernels][traits]") {
    std::mt19937 rng(17);
    int checked = 0;
    for (const Kernel& k : kernels()) {
        if (k.fetch_lin == 0) continue;
        ++checked;  // outside the sections, so that every run counts the whole registry
        DYNAMIC_SECTION(k.name) {
            const double r = k.support_radius;
            std::uniform_real_distribution<double> u(-r, r);
            double lowest = 0, top = 0;
            for (int i = 0; i < 200000; ++i) {
                const double v = k.value({u(rng), u(rng), u(rng)});
                lowest = std::min(lowest, v);
                top = std::max(top, v);
            }
            const int n = int(8 * r);  // steps of 1/8: every knot plane is on this grid
            for (int x = -n; x <= n; ++x)
                for (int y = -n; y <= n; ++y)
                    for (int z = -n; z <= n; ++z) lowest = std::min(lowest, k.value({x / 8.0, y / 8.0, z / 8.0}));
            CHECK(top > 0);
            CHECK(lowest >= -1e-12 * top);
        }
    }
    CHECK(checked >= 3);
}

TEST_CASE("the default epsilon is nonzero exactly where the spectrum has a zero", "[kernels][traits][prefilter]") {
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        if (k.interpolating) continue;
        const std::array<int, 3> dims = k.lattice == LatticeKind::CC ? std::array<int, 3>{8, 8, 8}
                                                                     : std::array<int, 3>{4, 4, 4};
        PrefilterOptions none;
        none.boundary = Boundary::Periodic;
        const bool singular = !spectrum_stats(k, dims, none).admissible;
        CHECK(singular == (k.default_epsilon > 0));
        PrefilterOptions def;
        def.boundary = Boundary::Periodic;
        def.epsilon = default_epsilon(k);
        CHECK(def.epsilon == k.default_epsilon);
        CHECK(spectrum_stats(k, dims, def).admissible);
    }
}

TEST_CASE("the alternating trait is what the kernel makes of the coset-alternating pattern", "[kernels][traits]") {
    const LatticeSpec spec = parse_lattice_size(LatticeKind::BCC, "8x8x16", Box{}, 0);
    const Volume alt = coset_alternating(spec);
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        if (k.lattice != LatticeKind::BCC) continue;
        const Reconstructor rec(alt, k, Form::PP);
        std::mt19937 rng(31);
        double lo = 1e300, hi = -1e300;
        for (int t = 0; t < 500; ++t) {
            const double f = rec.fn(rec.cs, random_position(rng, spec));
            lo = std::min(lo, f);
            hi = std::max(hi, f);
        }
        if (k.alternating == Alternating::Constant)
            CHECK(hi - lo < 1e-9);
        else
            CHECK(hi - lo > 0.1);
    }
}

TEST_CASE("a mirror-boundary kernel samples to the cubic B-spline the recursive filter inverts", "[kernels][traits][prefilter]") {
    const double b[3] = {1.0 / 6, 2.0 / 3, 1.0 / 6};  // beta3 at -1, 0, 1
    int mirror = 0;
    for (const Kernel& k : kernels()) {
        mirror += k.mirror_boundary;  // outside the sections, so that every run counts the whole registry
        DYNAMIC_SECTION(k.name) {
            if (!k.mirror_boundary) {
                CHECK_THROWS_AS(validate(k, PrefilterOptions{0, 0, Boundary::Mirror, nullptr}), UsageError);
                continue;
            }
            CHECK(k.lattice == LatticeKind::CC);
            CHECK_NOTHROW(validate(k, PrefilterOptions{0, 0, Boundary::Mirror, nullptr}));
            double worst = 0;
            for (int z = -2; z <= 2; ++z)
                for (int y = -2; y <= 2; ++y)
                    for (int x = -2; x <= 2; ++x) {
                        const bool in = std::abs(x) <= 1 && std::abs(y) <= 1 && std::abs(z) <= 1;
                        const double expect = in ? b[x + 1] * b[y + 1] * b[z + 1] : 0.0;
                        worst = std::max(worst, std::fabs(k.value({double(x), double(y), double(z)}) - expect));
                    }
            CHECK(worst < 1e-15);
        }
    }
    CHECK(mirror >= 1);
}

TEST_CASE("the prefilter precision is single exactly where every Table 4 entry stays within 1e-5 of double",
          "[kernels][traits][prefilter][precision]") {
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        if (k.interpolating) {
            CHECK(k.prefilter_precision == Precision::Double);  // no prefilter: the neutral value
            continue;
        }
        double worst = 0;
        for (const PrecisionLoss& l : table4_precision_loss(k)) {
            INFO("pad " << l.pad << ": max relative difference " << l.max_relative);
            CHECK(l.max_relative > 0);  // the single path really differs
            worst = std::max(worst, l.max_relative);
        }
        INFO("worst " << worst);
        CHECK((worst <= kTable4PrecisionBound) == (k.prefilter_precision == Precision::Single));
    }
    CHECK_THROWS_WITH(parse_precision("half"), "unknown precision 'half' (expected double or single)");
    CHECK(parse_precision(to_string(Precision::Single)) == Precision::Single);
    CHECK(parse_precision(to_string(Precision::Double)) == Precision::Double);
}
