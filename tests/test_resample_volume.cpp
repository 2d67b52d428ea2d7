// Resampling a volume source (lib/resample/resample_volume.h, docs/DESIGN.md §resample): the
// coefficient rule, the prefilter that keeps an identity resample exact, the filter choice
// and what the metadata says was done.
#include "test_helpers.h"

#include <bccvol/functions/function.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/nyquist_zone.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace bcc;
using bcc::test::random_volume;

namespace {

const double kPi = 3.14159265358979323846;

double max_difference(const Volume& a, const Volume& b) {
    REQUIRE(a.spec == b.spec);
    double m = 0;
    for (int c = 0; c < a.spec.coset_count(); ++c)
        for (std::size_t i = 0; i < a.coset[c].size(); ++i)
            m = std::max(m, double(std::fabs(a.coset[c][i] - b.coset[c][i])));
    return m;
}

ResampleOptions forced() {
    ResampleOptions o;
    o.force = true;
    return o;
}

}  // namespace

TEST_CASE("an identity resample returns the source: prefiltered for a kernel that does not interpolate", "[resample]") {
    struct Case {
        const char* kernel;
        const char* size;
        int pad;
    } cases[] = {{"cc-tricubic", "20x17x15", 0}, {"cc-tricubic", "9x12x10", 2}, {"bcc-quintic", "8x7x12", 0},
                 {"bcc-quintic", "7x6x10", 1}};
    for (const Case& c : cases) {
        INFO(c.kernel << " " << c.size << " pad " << c.pad);
        const Kernel& k = find_kernel(c.kernel);
        // Random samples in [-1,1]: the hardest data for the prefilter, the faces included.
        const Volume src = random_volume(k.lattice, c.size, c.pad, 3);
        const Volume out = resample_volume(src, k, src.spec, ResampleOptions{});
        // Float coefficients (rounded to 2^-24 of |c|, |c| at most 27 |f| for the cubic
        // B-spline's inverse) and a float result.
        CHECK(max_difference(out, src) < 30 * std::ldexp(1.0, -24));
        CHECK(out.meta.at("bccvol:filter") == "point");
        CHECK(out.meta.at("bccvol:reconstruction") == std::string("prefiltered for ") + c.kernel + " (epsilon 0)");
        // What --force keeps: the approximating reconstruction of the samples, visibly not them.
        CHECK(max_difference(resample_volume(src, k, src.spec, forced()), src) > 0.1);
    }
}

TEST_CASE("the coefficient rule: own coefficients as stored, another kernel's refused unless --force", "[resample]") {
    const Kernel& cubic = find_kernel("cc-tricubic");
    const Volume samples = random_volume(LatticeKind::CC, "10x9x8", 1, 5);
    const LatticeSpec target = parse_lattice_size(LatticeKind::BCC, "7x6x12", Box{}, 0);
    ResampleOptions point;
    point.filter = Filter::Point;

    // Coefficients for the kernel itself: reconstructed as they are, not prefiltered again.
    Volume coef = samples;
    prefilter(coef, cubic, PrefilterOptions{0, 0, Boundary::Periodic});
    const Volume own = resample_volume(coef, cubic, target, point);
    CHECK(max_difference(own, resample_volume(coef, cubic, target, nullptr)) == 0);
    CHECK(own.meta.at("bccvol:reconstruction") == "cc-tricubic coefficients as stored");

    // Another kernel's coefficients: refused with the rule's message; --force takes them.
    const Kernel& linear = find_kernel("cc-trilinear");
    ResampleOptions named = point;
    named.source_name = "scan.vdb";
    CHECK_THROWS_WITH(resample_volume(coef, linear, target, named),
                      Catch::Contains("'scan.vdb' holds coefficients for cc-tricubic") && Catch::Contains("--force"));
    ResampleOptions force_point = forced();
    force_point.filter = Filter::Point;
    const Volume taken = resample_volume(coef, linear, target, force_point);
    CHECK(max_difference(taken, resample_volume(coef, linear, target, nullptr)) == 0);
    CHECK(taken.meta.at("bccvol:reconstruction") == "--force: cc-tricubic coefficients reconstructed as they are");

    // Samples: an interpolating kernel takes them as they are, so does --force for the cubic.
    const Volume interp = resample_volume(samples, linear, target, point);
    CHECK(max_difference(interp, resample_volume(samples, linear, target, nullptr)) == 0);
    CHECK(interp.meta.at("bccvol:reconstruction") == "samples (cc-trilinear interpolates)");
    const Volume approx = resample_volume(samples, cubic, target, force_point);
    CHECK(max_difference(approx, resample_volume(samples, cubic, target, nullptr)) == 0);
    CHECK(approx.meta.at("bccvol:reconstruction") == "--force: samples reconstructed as they are");
    CHECK(max_difference(resample_volume(samples, cubic, target, point), approx) > 0.05);

    // The lattice is the kernel's, whatever else.
    CHECK_THROWS_WITH(resample_volume(samples, find_kernel("bcc-linear"), target, named), Catch::Contains("scan.vdb"));
}

TEST_CASE("the default filter: lowpass onto fewer samples per unit volume, point otherwise", "[resample]") {
    const Box box{{0, 0, 0}, {2, 1, 1}};
    const LatticeSpec scan = parse_lattice_size(LatticeKind::CC, "41x21x21", box, 0);
    auto pick = [&](LatticeKind kind, const std::string& size, int pad = 0) {
        return default_filter(scan, parse_lattice_size(kind, size, box, pad));
    };
    CHECK(pick(LatticeKind::CC, "41x21x21") == Filter::Point);     // itself
    CHECK(pick(LatticeKind::CC, "41x21x21", 3) == Filter::Point);  // padding is not density
    CHECK(pick(LatticeKind::CC, "40x21x21") == Filter::Lowpass);   // one plane fewer
    CHECK(pick(LatticeKind::CC, "81x41x41") == Filter::Point);     // finer
    // BCC density 1/(4 hx hy hz): 17x9x18 (h = 2/33, 1/17, 1/17) has 6.7 times fewer samples
    // per unit volume than the scan (1/0.05^3), 40x20x40 (h = 2/79, 1/39, 1/39) 1.9 times more.
    CHECK(pick(LatticeKind::BCC, "17x9x18") == Filter::Lowpass);
    CHECK(pick(LatticeKind::BCC, "40x20x40") == Filter::Point);
    // A BCC source (density 1760) onto CC 20x10x10 (770) and 40x20x20 (7040).
    const LatticeSpec b = parse_lattice_size(LatticeKind::BCC, "20x10x20", box, 0);
    CHECK(sample_density(b) == Approx(0.25 / (2.0 / 39 * 1.0 / 19 * 1.0 / 19)));
    CHECK(default_filter(b, parse_lattice_size(LatticeKind::CC, "20x10x10", box, 0)) == Filter::Lowpass);
    CHECK(default_filter(b, parse_lattice_size(LatticeKind::CC, "40x20x20", box, 0)) == Filter::Point);
    CHECK(parse_filter("lowpass") == Filter::Lowpass);
    CHECK_THROWS_AS(parse_filter("gauss"), UsageError);
}

TEST_CASE("lowpass removes what the coarser lattice would alias, point aliases it", "[resample]") {
    // CC 33^3 over [0,1]^3 holding 0.5 + cos(20 pi x): beyond the Nyquist frequency 16 pi of
    // CC 17^3, whose samples (every second one of the source) see it as cos(12 pi x).
    const Box unit{{0, 0, 0}, {1, 1, 1}};
    Volume src(parse_lattice_size(LatticeKind::CC, "33", unit, 0));
    bcc::test::fill(src, [](const Vec3& p) { return 0.5 + std::cos(20 * kPi * p[0] / 32) + std::cos(6 * kPi * p[1] / 32); });
    src.meta["bccvol:source"] = "test";
    const LatticeSpec target = parse_lattice_size(LatticeKind::CC, "17", unit, 0);
    const Kernel& linear = find_kernel("cc-trilinear");
    const Volume low = resample_volume(src, linear, target, ResampleOptions{});  // the default
    ResampleOptions point;
    point.filter = Filter::Point;
    const Volume pt = resample_volume(src, linear, target, point);
    double low_err = 0, point_err = 0;
    for (int k = 0; k < 17; ++k)
        for (int j = 0; j < 17; ++j)
            for (int i = 0; i < 17; ++i) {
                const double kept = 0.5 + std::cos(6 * kPi * j / 16);  // the wave below Nyquist
                low_err = std::max(low_err, std::fabs(low.at(0, i, j, k) - kept));
                point_err = std::max(point_err, std::fabs(pt.at(0, i, j, k) - kept));
            }
    CHECK(low_err < 2e-6);
    CHECK(point_err > 0.99);
    CHECK(low.meta.at("bccvol:filter") == "lowpass cube");
    CHECK(low.meta.at("bccvol:source") == "test low-passed to the cube of cc 17x17x17 and reconstructed with cc-trilinear on cc 33x33x33");
    CHECK(pt.meta.at("bccvol:source") == "test reconstructed with cc-trilinear on cc 33x33x33");
    // Both steps, for a kernel that needs its prefilter, onto BCC.
    const Volume both = resample_volume(src, find_kernel("cc-tricubic"), parse_lattice_size(LatticeKind::BCC, "9x9x18", unit, 0),
                                        ResampleOptions{});
    CHECK(both.meta.at("bccvol:source") ==
          "test low-passed to the rhombic dodecahedron of bcc 9x9x18, prefiltered for cc-tricubic (epsilon 0) and "
          "reconstructed with cc-tricubic on cc 33x33x33");
    CHECK(both.meta.at("bccvol:filter") == "lowpass rhombic-dodecahedron");
}

TEST_CASE("non-finite samples: the low-pass and the prefilter refuse them, naming the way around", "[resample]") {
    Volume src = random_volume(LatticeKind::CC, "12", 0, 9);
    src.at(0, 3, 4, 5) = std::nanf("");
    const LatticeSpec coarse = parse_lattice_size(LatticeKind::CC, "8", Box{}, 0);
    ResampleOptions o;
    o.source_name = "nan.vdb";
    CHECK_THROWS_WITH(resample_volume(src, find_kernel("cc-tricubic"), coarse, o),
                      Catch::Contains("nan.vdb: 1 non-finite sample") && Catch::Contains("--filter point") &&
                          Catch::Contains("--force"));
    o.filter = Filter::Point;
    CHECK_THROWS_WITH(resample_volume(src, find_kernel("cc-tricubic"), coarse, o),
                      Catch::Contains("--force") && !Catch::Contains("--filter point"));
    const Volume ok = resample_volume(src, find_kernel("cc-trilinear"), coarse, o);
    CHECK(ok.meta.at("bccvol:filter") == "point");
}
