// The prefilter's default boundary (lib/prefilter/prefilter.h, docs/DESIGN.md §prefilter): the samples
// extended past each face by their mirror image before the FFT, so that a scan whose faces
// differ (every MRI: a bias field, a neck cut at the bottom) comes back where it was at its
// faces too, not with the top wrapped into the bottom.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/io/holds_keys.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/lattice.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/util/error.h>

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
// f at every stored sample of s (padding included: the scan known beyond its faces); `scale`
// widens the head and the box about it with the texture kept, a scan of more samples of the
// same detail.
Volume mri_like(const LatticeSpec& s, double scale) {
    Volume v(s);
    const auto d = s.stored_dims();
    const int p = s.pad;
    for (int c = 0; c < s.coset_count(); ++c)
        for (int k = -p; k < d[2] - p; ++k)
            for (int j = -p; j < d[1] - p; ++j)
                for (int i = -p; i < d[0] - p; ++i) {
                    const Vec3 w = s.sample_world(c, i, j, k);
                    const Vec3 q{w[0] / scale, w[1] / scale, w[2] / scale};
                    const double z = q[2] + 0.35, tissue = std::exp(-(q[0] * q[0] + q[1] * q[1] + 1.5 * z * z) / 0.2);
                    const double texture = 12 * std::sin(21 * w[0] + 5 * w[1]) * std::cos(17 * w[1] - 9 * w[2]) +
                                           8 * std::sin(29 * w[2] + 13 * w[0] + 7 * w[1]);
                    const double bias = 0.8 + 0.35 * (q[2] + 0.8);
                    v.at(c, i, j, k) = float(5 + tissue * bias * (140 + texture));
                }
    v.holds = Holds::samples();
    return v;
}

Volume mri_like_scan(double scale = 1) {
    const int n = int(std::lround(40 * scale)) + 1, nz = int(std::lround(32 * scale)) + 1;
    const std::string size = std::to_string(n) + "x" + std::to_string(n) + "x" + std::to_string(nz);
    return mri_like(parse_lattice_size(LatticeKind::CC, size, Box{{-scale, -scale, -0.8 * scale}, {scale, scale, 0.8 * scale}}, 0), scale);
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

TEST_CASE("prefilter faces: a scan to BCC 0.7 and back is as good at its faces as inside by default, periodic wraps them",
          "[prefilter][faces]") {
    // 41x41x33 (a face layer is most of it) and the same head twice as many samples across.
    for (const double scale : {1.0, 2.0}) {
        const Volume scan = mri_like_scan(scale);
        INFO(scan.spec.size_string());
        const FaceErrors r = bcc_round_trip(scan, PrefilterOptions{}.boundary);
        const FaceErrors c = bcc_round_trip(scan, Boundary::Clamp);
        const FaceErrors p = bcc_round_trip(scan, Boundary::Periodic);
        INFO("reflect: RMSE " << r.rmse_all << " whole, " << r.rmse_interior << " interior (max " << r.max_interior
                              << "), values " << r.out_lo << " to " << r.out_hi << " from " << r.in_lo << " to " << r.in_hi);
        INFO("clamp: RMSE " << c.rmse_all << " whole, values " << c.out_lo << " to " << c.out_hi);
        INFO("periodic: RMSE " << p.rmse_all << " whole, values " << p.out_lo << " to " << p.out_hi);
        // The interior does not see the boundary: the same reconstruction there.
        CHECK(r.rmse_interior == Approx(p.rmse_interior).epsilon(0.01));
        CHECK(r.rmse_interior == Approx(c.rmse_interior).epsilon(0.01));
        // The issue's criterion, by default: whole-volume RMSE at most 1.15x the interior's, and
        // no value outside the input's range by more than the interior's largest error.
        CHECK(r.rmse_all <= 1.15 * r.rmse_interior);
        CHECK(r.out_lo >= r.in_lo - r.max_interior);
        CHECK(r.out_hi <= r.in_hi + r.max_interior);
        // Clamping each coset to its edge puts a coset-alternating step beyond the neck's face:
        // more face error than the mirror (measured 2.1x the interior's at 41x41x33).
        CHECK(c.rmse_all > r.rmse_all);
        // Periodic: the bottom (tissue) wraps into the top (air), the issue's damage.
        CHECK(p.rmse_all > 1.15 * p.rmse_interior);
        CHECK((p.out_lo < p.in_lo - p.max_interior || p.out_hi > p.in_hi + p.max_interior));
    }
}

TEST_CASE("prefilter faces: the reflected extension is the samples at the mirrored positions, on both cosets",
          "[prefilter][faces]") {
    for (const char* size : {"7x6x10", "6x5x8"}) {
        for (const LatticeKind kind : {LatticeKind::BCC, LatticeKind::CC}) {
            for (const int pad : {0, 2}) {
                INFO(size << " " << to_string(kind) << " pad " << pad);
                const Box box{{-1, -0.5, 0}, {1, 1.5, 3}};
                const LatticeSpec s = parse_lattice_size(kind, size, box, pad);
                // A field without symmetry, so that any misplaced sample shows.
                auto f = [](const Vec3& q) { return std::sin(3 * q[0] + 1) + 2 * q[1] * q[1] + std::exp(0.3 * q[2]) * q[0]; };
                Volume v(s);
                const auto d = s.stored_dims();
                for (int c = 0; c < s.coset_count(); ++c)
                    for (int k = -pad; k < d[2] - pad; ++k)
                        for (int j = -pad; j < d[1] - pad; ++j)
                            for (int i = -pad; i < d[0] - pad; ++i) v.at(c, i, j, k) = float(f(s.sample_world(c, i, j, k)));
                // The mirror planes: the outermost stored lattice planes, of either coset.
                Vec3 lo, hi;
                for (int a = 0; a < 3; ++a) {
                    lo[a] = s.sample_world(0, -pad, -pad, -pad)[a];
                    hi[a] = s.sample_world(s.coset_count() - 1, d[0] - 1 - pad, d[1] - 1 - pad, d[2] - 1 - pad)[a];
                }
                const int extra = 9;  // more than the stored dims: mirrored more than once
                const Volume e = extended(v, extra, Boundary::Reflect);
                const auto ed = e.spec.stored_dims();
                const int ep = e.spec.pad;
                double worst = 0;
                for (int c = 0; c < s.coset_count(); ++c)
                    for (int k = -ep; k < ed[2] - ep; ++k)
                        for (int j = -ep; j < ed[1] - ep; ++j)
                            for (int i = -ep; i < ed[0] - ep; ++i) {
                                Vec3 q = e.spec.sample_world(c, i, j, k);
                                for (int a = 0; a < 3; ++a) {
                                    const double w = hi[a] - lo[a];
                                    double r = std::fmod(q[a] - lo[a], 2 * w);
                                    if (r < 0) r += 2 * w;
                                    q[a] = lo[a] + (r > w ? 2 * w - r : r);
                                }
                                worst = std::max(worst, std::fabs(e.at(c, i, j, k) - f(q)));
                            }
                CHECK(worst < 1e-5);
                // Clamp gives each coset its own edge value, as the coset view reads it.
                const Volume cl = extended(v, 3, Boundary::Clamp);
                CHECK(cl.at(0, -3 - pad, 0, 0) == v.at(0, -pad, 0, 0));
            }
        }
    }
    CHECK_THROWS_WITH(extended(Volume(parse_lattice_size(LatticeKind::CC, "4", Box{{0, 0, 0}, {1, 1, 1}}, 0)), 2,
                               Boundary::Periodic),
                      Catch::Contains("expected reflect or clamp"));
}

TEST_CASE("prefilter faces: on CC every sample interpolates, faces included, the reach kept as padding",
          "[prefilter][faces]") {
    const Volume scan = mri_like_scan();
    const Kernel& k = find_kernel("cc-tricubic");
    Volume c = scan;
    prefilter(c, k, PrefilterOptions{});
    CHECK(c.spec.pad == coefficient_reach(k));
    CHECK(c.spec.size == scan.spec.size);
    CHECK(holds_keys(c.holds).at("bccvol:boundary") == "reflect");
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

TEST_CASE("prefilter faces: the default is resample's in-run prefilter, and keeps a wider pad as given",
          "[prefilter][faces]") {
    for (const char* name : {"cc-tricubic", "bcc-quintic"}) {
        INFO(name);
        const Kernel& k = find_kernel(name);
        const bool bcc = k.lattice == LatticeKind::BCC;
        const Volume samples = test::random_volume(k.lattice, bcc ? "10x10x20" : "12x11x10", 0, 7);
        // resample prefilters samples for k itself, over the same mirrored extension.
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
    CHECK(parse_boundary("reflect") == Boundary::Reflect);
    CHECK_THROWS_WITH(parse_boundary("wrap"), Catch::Contains("expected reflect, clamp, periodic or mirror"));
}

TEST_CASE("cli: prefilter's boundary is reflect unless asked, mirror on BCC is one line, plan and resample share a pad",
          "[prefilter][faces][cli]") {
    test::TempDir t;
    REQUIRE(test::bccvol(t, "resample --function ml --lattice bcc --size 8x8x16 -q -o " + t / "b.vdb").code == 0);
    REQUIRE(test::bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic -q -o " + t / "c.vdb").code == 0);
    test::Run r = test::bccvol(t, "info " + t / "c.vdb --json");
    CHECK_THAT(r.out, Catch::Contains("\"bccvol:boundary\": \"reflect\"") && Catch::Contains("\"pad\": 2"));
    REQUIRE(test::bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic --boundary clamp -q -o " + t / "k.vdb").code == 0);
    CHECK_THAT(test::bccvol(t, "info " + t / "k.vdb --json").out, Catch::Contains("\"bccvol:boundary\": \"clamp\""));
    REQUIRE(test::bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic --boundary periodic -q -o " + t / "p.vdb")
                .code == 0);
    r = test::bccvol(t, "info " + t / "p.vdb --json");
    CHECK_THAT(r.out, Catch::Contains("\"bccvol:boundary\": \"periodic\"") && Catch::Contains("\"pad\": 0"));
    r = test::bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic --boundary mirror -q -o " + t / "m.vdb");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected --kernel cc-tricubic, given bcc-quintic (the default, reflect, keeps the "
                                      "faces for every kernel)"));
    CHECK(test::lines(r.err) == 1);
    CHECK(t.files() == std::vector<std::string>{"b.vdb", "c.vdb", "k.vdb", "p.vdb"});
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

namespace {

// The six face slabs of `margin` samples and the interior, of back against scan.
struct FaceTable {
    double face[6] = {0, 0, 0, 0, 0, 0};  // x-, x+, y-, y+, z-, z+
    double interior = 0, whole = 0;
};

FaceTable face_table(const Volume& scan, const Volume& back, int margin) {
    FaceTable t;
    const auto n = scan.spec.size;
    double s[6] = {0, 0, 0, 0, 0, 0}, in = 0, all = 0;
    long c[6] = {0, 0, 0, 0, 0, 0}, ic = 0, ac = 0;
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                const double d = scan.at(0, i, j, k) - back.at(0, i, j, k), d2 = d * d;
                const int dist[6] = {i, n[0] - 1 - i, j, n[1] - 1 - j, k, n[2] - 1 - k};
                bool inner = true;
                for (int f = 0; f < 6; ++f)
                    if (dist[f] < margin) s[f] += d2, ++c[f], inner = false;
                if (inner) in += d2, ++ic;
                all += d2, ++ac;
            }
    for (int f = 0; f < 6; ++f) t.face[f] = std::sqrt(s[f] / c[f]);
    t.interior = std::sqrt(in / ic);
    t.whole = std::sqrt(all / ac);
    return t;
}

}  // namespace

// The per-face, per-step table of docs/results/2026-12-25-faces2.md: not a check, a measurement.
TEST_CASE("prefilter faces: per-face table of the round trip's steps", "[.faces-table]") {
    const Kernel& cubic = find_kernel("cc-tricubic");
    const Kernel& quintic = find_kernel("bcc-quintic");
    for (const double scale : {1.0, 2.0}) {
        const Volume scan = mri_like_scan(scale);
        const LatticeSpec bcc0 = size_for_ratio(LatticeKind::BCC, scan.spec.box, 0.7 * double(scan.spec.sample_count()), 0);
        const int margin = int(std::ceil(quintic.support_radius * bcc0.step()[0] / scan.spec.step()[0])) + 1;
        std::printf("\nscan %s, BCC %s, margin %d\n", scan.spec.size_string().c_str(), bcc0.size_string().c_str(), margin);
        std::printf("%-66s %7s %7s %7s %7s %7s %7s | %7s %7s %6s %6s\n", "variant", "x-", "x+", "y-", "y+", "z-", "z+",
                    "inner", "whole", "ratio", "at 5");
        auto row = [&](const char* name, const Volume& back) {
            const FaceTable t = face_table(scan, back, margin), t5 = face_table(scan, back, 5);
            std::printf("%-66s", name);
            for (double f : t.face) std::printf(" %7.4f", f);
            std::printf(" | %7.4f %7.4f %6.3f %6.3f\n", t.interior, t.whole, t.whole / t.interior, t5.whole / t5.interior);
        };
        PrefilterOptions o;
        o.epsilon = default_epsilon(quintic);
        auto back = [&](Volume v, Boundary b) {
            PrefilterOptions q = o;
            q.boundary = b;
            prefilter(v, quintic, q);
            return resample_volume(v, quintic, scan.spec, ResampleOptions{});
        };
        const Volume a0 = resample_volume(scan, cubic, bcc0, ResampleOptions{});
        LatticeSpec bcc4 = bcc0, scan_pad = scan.spec, bcc_ext = bcc0;
        bcc4.pad = 4;
        scan_pad.pad = 8;  // the scan itself known beyond its faces: step A sees no face
        bcc_ext.pad = prefilter_extension(quintic);
        const Volume known = mri_like(scan_pad, scale);
        for (const Boundary b : {Boundary::Reflect, Boundary::Clamp}) {
            const std::string n = std::string(", BCC prefilter ") + to_string(b);
            row(("A the round trip: resample pad 0" + n).c_str(), back(a0, b));
            row(("B resample to BCC pad 4 (the scan's cubic beyond)" + n).c_str(),
                back(resample_volume(scan, cubic, bcc4, ResampleOptions{}), b));
            row(("C scan known beyond, resample pad 0" + n).c_str(), back(resample_volume(known, cubic, bcc0, ResampleOptions{}), b));
            row(("E BCC = f at the BCC points, pad 0" + n).c_str(), back(mri_like(bcc0, scale), b));
        }
        row("A' the round trip, BCC prefilter periodic", back(a0, Boundary::Periodic));
        row("D scan known beyond, resample to BCC pad ext", back(resample_volume(known, cubic, bcc_ext, ResampleOptions{}), Boundary::Reflect));
        row("F BCC = f at the BCC points and beyond (pad ext)", back(mri_like(bcc_ext, scale), Boundary::Reflect));
    }
}
