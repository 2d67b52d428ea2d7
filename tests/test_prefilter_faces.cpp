// The prefilter's default boundary (lib/prefilter/prefilter.h, docs/DESIGN.md §5): the samples
// extended past each face by their edge value before the FFT, so that a scan whose faces
// differ (every MRI: a bias field, a neck cut at the bottom) comes back where it was at its
// faces too, not with the top wrapped into the bottom.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <io/holds_keys.h>
#include <kernels/kernel.h>
#include <lattice/lattice.h>
#include <prefilter/prefilter.h>
#include <resample/resample.h>
#include <resample/resample_volume.h>
#include <util/error.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <regex>

using namespace bcc;

namespace {

// MRI-like: a head-shaped blob of textured tissue (texture of 3 to 6 samples a period, so that
// the interior error is a scan's, the BCC lattice at 0.7 cannot hold all of it, not float
// rounding) in dark air, under a multiplicative bias field that brightens it by 40% from
// bottom to top, cut by the bottom face as a neck is: the bottom face is tissue, the top one
// air, as in a head MRI. Values in [0, 254] as a uint8 scan holds them. (A bias that is
// additive, reaching every face, is the clamp's weak case: docs/results/2026-12-25-faces.md.)
Volume mri_like_scan() {
    const LatticeSpec s = parse_lattice_size(LatticeKind::CC, "41x41x33", Box{{-1, -1, -0.8}, {1, 1, 0.8}}, 0);
    Volume v(s);
    const auto d = s.stored_dims();
    for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
            for (int i = 0; i < d[0]; ++i) {
                const Vec3 p = s.sample_world(0, i, j, k);
                const double z = p[2] + 0.35, tissue = std::exp(-(p[0] * p[0] + p[1] * p[1] + 1.5 * z * z) / 0.2);
                const double texture = 12 * std::sin(21 * p[0] + 5 * p[1]) * std::cos(17 * p[1] - 9 * p[2]) +
                                       8 * std::sin(29 * p[2] + 13 * p[0] + 7 * p[1]);
                const double bias = 0.8 + 0.35 * (p[2] + 0.8);
                v.at(0, i, j, k) = float(5 + tissue * bias * (140 + texture));
            }
    v.holds = Holds::samples();
    return v;
}

struct FaceErrors {
    double rmse_all = 0, rmse_interior = 0, max_interior = 0;
    double out_lo = 0, out_hi = 0, in_lo = 0, in_hi = 0;
};

// back against scan at every scan sample; interior: farther than `margin` samples from each face.
FaceErrors compare(const Volume& scan, const Volume& back, int margin) {
    REQUIRE(back.spec.size == scan.spec.size);
    FaceErrors e;
    const auto n = scan.spec.size;
    double all = 0, inner = 0;
    long count = 0, inner_count = 0;
    e.in_lo = e.out_lo = 1e300;
    e.in_hi = e.out_hi = -1e300;
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                const double a = scan.at(0, i, j, k), b = back.at(0, i, j, k), d2 = (a - b) * (a - b);
                all += d2, ++count;
                e.in_lo = std::min(e.in_lo, a), e.in_hi = std::max(e.in_hi, a);
                e.out_lo = std::min(e.out_lo, b), e.out_hi = std::max(e.out_hi, b);
                const bool interior = std::min({i, j, k, n[0] - 1 - i, n[1] - 1 - j, n[2] - 1 - k}) >= margin;
                if (!interior) continue;
                inner += d2, ++inner_count;
                e.max_interior = std::max(e.max_interior, std::sqrt(d2));
            }
    e.rmse_all = std::sqrt(all / count);
    e.rmse_interior = std::sqrt(inner / inner_count);
    return e;
}

// The issue's round trip: the scan to BCC at 0.7 of its samples (pad 0, resample's defaults),
// prefiltered for bcc-quintic, reconstructed back onto the scan's grid.
FaceErrors bcc_round_trip(const Volume& scan, Boundary boundary) {
    const Kernel& cubic = find_kernel("cc-tricubic");
    const Kernel& quintic = find_kernel("bcc-quintic");
    const LatticeSpec bcc = size_for_ratio(LatticeKind::BCC, scan.spec.box, 0.7 * double(scan.spec.sample_count()), 0);
    Volume v = resample_volume(scan, cubic, bcc, ResampleOptions{});
    PrefilterOptions o;
    o.epsilon = default_epsilon(quintic);
    o.boundary = boundary;
    prefilter(v, quintic, o);
    const Volume back = resample_volume(v, quintic, scan.spec, ResampleOptions{});
    // The margin: the quintic's support (4 doubled-grid units) in scan samples, and one more.
    const int margin = int(std::ceil(quintic.support_radius * bcc.step()[0] / scan.spec.step()[0])) + 1;
    return compare(scan, back, margin);
}

}  // namespace

TEST_CASE("prefilter faces: a scan to BCC 0.7 and back keeps its range by default, periodic wraps the faces",
          "[prefilter][faces]") {
    const Volume scan = mri_like_scan();
    const FaceErrors c = bcc_round_trip(scan, Boundary::Clamp);
    const FaceErrors p = bcc_round_trip(scan, Boundary::Periodic);
    INFO("clamp: RMSE " << c.rmse_all << " whole, " << c.rmse_interior << " interior (max " << c.max_interior
                        << "), values " << c.out_lo << " to " << c.out_hi << " from " << c.in_lo << " to " << c.in_hi);
    INFO("periodic: RMSE " << p.rmse_all << " whole, " << p.rmse_interior << " interior, values " << p.out_lo << " to "
                           << p.out_hi);
    // The interior does not see the boundary either way: the same reconstruction there.
    CHECK(c.rmse_interior == Approx(p.rmse_interior).epsilon(0.01));
    // Periodic: the bottom (tissue) wraps into the top (air), the issue's damage.
    CHECK(p.rmse_all > 1.15 * p.rmse_interior);
    CHECK((p.out_lo < p.in_lo - p.max_interior || p.out_hi > p.in_hi + p.max_interior));
    // Clamp: no value outside the input's range by more than the interior's largest error,
    // and most of the face error gone. Not the issue's 1.15x of the interior RMSE on this small
    // smooth volume (measured 2.1x: clamping the neck's gradient is an error of one step of
    // it; a face layer is 15% of 41x41x33, 3% of the CT head, which meets 1.15x: 0.997x).
    CHECK(c.out_lo >= c.in_lo - c.max_interior);
    CHECK(c.out_hi <= c.in_hi + c.max_interior);
    CHECK(c.rmse_all < 0.25 * p.rmse_all);
}

TEST_CASE("prefilter faces: on CC every sample interpolates, faces included, the reach kept as padding",
          "[prefilter][faces]") {
    const Volume scan = mri_like_scan();
    const Kernel& k = find_kernel("cc-tricubic");
    Volume c = scan;
    prefilter(c, k, PrefilterOptions{});
    CHECK(c.spec.pad == coefficient_reach(k));
    CHECK(c.spec.size == scan.spec.size);
    CHECK(holds_keys(c.holds).at("bccvol:boundary") == "clamp");
    const Volume back = resample_volume(c, k, scan.spec, ResampleOptions{});
    // Exact interpolation to float rounding at every sample (range 200): the faces too.
    const FaceErrors e = compare(scan, back, 0);
    CHECK(e.max_interior < 2e-3);
    // Periodic: the faces are where its error is.
    Volume p = scan;
    PrefilterOptions periodic;
    periodic.boundary = Boundary::Periodic;
    prefilter(p, k, periodic);
    CHECK(p.spec.pad == 0);
    CHECK(compare(scan, resample_volume(p, k, scan.spec, ResampleOptions{}), 0).max_interior > 1);
}

TEST_CASE("prefilter faces: clamp is resample's in-run prefilter, and keeps a wider pad as given",
          "[prefilter][faces]") {
    for (const char* name : {"cc-tricubic", "bcc-quintic"}) {
        INFO(name);
        const Kernel& k = find_kernel(name);
        const bool bcc = k.lattice == LatticeKind::BCC;
        const Volume samples = test::random_volume(k.lattice, bcc ? "10x10x20" : "12x11x10", 0, 7);
        // resample prefilters samples for k itself, over the same clamped extension.
        const Volume in_run = resample_volume(samples, k, samples.spec, ResampleOptions{});
        Volume c = samples;
        PrefilterOptions o;
        o.epsilon = default_epsilon(k);
        prefilter(c, k, o);
        const Volume after = resample_volume(c, k, samples.spec, ResampleOptions{});
        double m = 0;
        for (int s = 0; s < samples.spec.coset_count(); ++s)
            for (std::size_t i = 0; i < samples.coset[s].size(); ++i) {
                m = std::max(m, double(std::fabs(in_run.coset[s][i] - after.coset[s][i])));
                // Without a stabilizer the faces interpolate like the rest.
                if (o.epsilon == 0) CHECK(std::fabs(after.coset[s][i] - samples.coset[s][i]) < 1e-3);
            }
        CHECK(m == 0);
        // A volume padded wider than the reach keeps its own pad.
        Volume wide = test::random_volume(k.lattice, bcc ? "6x6x12" : "6", coefficient_reach(k) + 3, 8);
        prefilter(wide, k, o);
        CHECK(wide.spec.pad == coefficient_reach(k) + 3);
    }
    // The grid core has no room to extend: it says so instead of filtering periodically.
    std::vector<RealGrid> g = load_cosets(test::random_volume(LatticeKind::CC, "6", 0, 9));
    CHECK_THROWS_WITH(prefilter(find_kernel("cc-tricubic"), g, PrefilterOptions{}),
                      Catch::Contains("expected Boundary::Periodic or Mirror"));
    CHECK(parse_boundary("clamp") == Boundary::Clamp);
    CHECK_THROWS_WITH(parse_boundary("wrap"), Catch::Contains("expected clamp, periodic or mirror"));
}

TEST_CASE("cli: prefilter's boundary is clamp unless asked, mirror on BCC is one line, plan and resample share a pad",
          "[prefilter][faces][cli]") {
    test::TempDir t;
    REQUIRE(test::bccvol(t, "resample --function ml --lattice bcc --size 8x8x16 -q -o " + t / "b.vdb").code == 0);
    REQUIRE(test::bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic -q -o " + t / "c.vdb").code == 0);
    test::Run r = test::bccvol(t, "info " + t / "c.vdb --json");
    CHECK_THAT(r.out, Catch::Contains("\"bccvol:boundary\": \"clamp\"") && Catch::Contains("\"pad\": 2"));
    REQUIRE(test::bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic --boundary periodic -q -o " + t / "p.vdb")
                .code == 0);
    r = test::bccvol(t, "info " + t / "p.vdb --json");
    CHECK_THAT(r.out, Catch::Contains("\"bccvol:boundary\": \"periodic\"") && Catch::Contains("\"pad\": 0"));
    r = test::bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic --boundary mirror -q -o " + t / "m.vdb");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected --kernel cc-tricubic, given bcc-quintic (the default, clamp, keeps the "
                                      "faces for every kernel)"));
    CHECK(test::lines(r.err) == 1);
    CHECK(t.files() == std::vector<std::string>{"b.vdb", "c.vdb", "p.vdb"});
    // The --pad default printed by both helps is the one constant.
    const std::regex pad(R"(--pad INT:0\.\.64=(\d+) )");
    for (const char* c : {"resample", "plan"}) {
        INFO(c);
        const std::string help = test::bccvol(t, std::string(c) + " --help").out;
        std::smatch m;
        REQUIRE(std::regex_search(help, m, pad));
        CHECK(std::stoi(m[1]) == kDefaultPad);
    }
}
