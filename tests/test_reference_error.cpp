// eval against a reference volume (lib/eval/reference_error): the error at the reference's
// own grid points, checked on known cases and against the analytic error it stands in for.
#include "test_helpers.h"

#include <bccvol/eval/reference_error.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <tuple>

using namespace bcc;

namespace {

// Mean |R[a - b]| and sqrt(mean R[a - b]^2) over the points x: the reconstruction, with k,
// of the difference of two volumes on one lattice.
struct Spread {
    double l1 = 0, rms = 0;
};
Spread spread(const Volume& a, const Volume& b, const Kernel& k, const std::vector<Vec3>& x) {
    Volume d = a;
    for (int c = 0; c < d.spec.coset_count(); ++c)
        for (std::size_t j = 0; j < d.coset[c].size(); ++j) d.coset[c][j] = a.coset[c][j] - b.coset[c][j];
    const std::vector<double> r = reconstruct_cpu(d, k, Form::PP, x);
    Spread s;
    for (double v : r) {
        s.l1 += std::fabs(v) / r.size();
        s.rms += v * v / r.size();
    }
    s.rms = std::sqrt(s.rms);
    return s;
}

// A CC "scan" over [0,4]^3 with 5 points per axis whose value is the x index (0..4).
Volume index_ramp() {
    Box b;
    b.lo = {0, 0, 0};
    b.hi = {4, 4, 4};
    Volume v(parse_lattice_size(LatticeKind::CC, "5", b, 0));
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 5; ++i) v.at(0, i, j, k) = float(i);
    return v;
}

}  // namespace

// Done when (issue 10): a scan of ML, downsampled by point sampling, measured with
// eval --reference, agrees with eval --function ml within what the dense lattice explains.
//
// The scan S is ML at the points of a dense CC lattice (129^3, spacing h = 2/128), in
// float. IN_D is S's trilinear reconstruction point-sampled onto a coarse lattice L (what
// resampling a scan does); IN_f is ML sampled on L (what eval --function is run on). R is
// the reconstruction with the kernel (linear in the data: a prefilter too). Write e(x) for
// |truth - R[IN](x)|. The region is the box less h/2, so that its scan points are the
// midpoints of the M = 127^3 equal cells tiling it, and eval --function draws its N random
// points in the same region.
//
// (1) Points only. eval --reference of IN_D averages e at the M grid points, with S's value
//     as the truth; eval --function of IN_D averages e at N random points with ML as the
//     truth. S differs from ML by float rounding, rho = max |S - f| (measured, ~3e-8), so
//     each e moves by at most rho (mu_2: at most rho (2 max + rho)). What is left is two
//     estimates of one integral: Monte Carlo, whose error is sqrt(sigma)/sqrt(N) for the
//     population std sqrt(sigma) that eval reports, and the midpoint rule on M points,
//     allowed the same for its M points (a grid incommensurate with L samples e's
//     structure at the scale of L's cells at least as evenly as random points). At 4
//     standard errors:
//         |mu_ref(IN_D) - mu_fun(IN_D)| <= rho + 4 sqrt(sigma) (1/sqrt(N) + 1/sqrt(M)).
//     The dense lattice's own error does not enter here: the reference is compared at its
//     own points, where its samples are the truth.
// (2) The dense lattice's own error. IN_D - IN_f = delta is S's trilinear error against ML
//     at L's points (the dense reference's own reconstruction error, measured against ML
//     here). R is linear, so R[IN_D] - R[IN_f] = R[delta] and, pointwise,
//     |e_D - e_f| <= |R[delta]|: over the same N points
//         |mu1_fun(IN_D) - mu1_fun(IN_f)| <= mean |R[delta]| = eps1,
//         |rmse_fun(IN_D) - rmse_fun(IN_f)| <= sqrt(mean R[delta]^2) = eps_rms  (Minkowski).
// (3) Together, by the triangle inequality: |mu1_ref(IN_D) - mu1_fun(IN_f)| <= (1) + eps1.
// Measured: (1) 3e-5 to 1e-4 against bounds of 2.5e-4 to 3.2e-4; (2) 1.5e-3 to 2.0e-3
// against 1.9e-3 to 2.9e-3. A reference grid misplaced by half a scan spacing moves mu_ref
// by about 5e-3 (tried: it fails (1) and (3)); the direct check below, the statistics at
// this test's own grid points, catches any misplacement at all.
TEST_CASE("eval --reference on a scan of ML agrees with eval --function within the dense lattice's error",
          "[eval][reference]") {
    const Function& ml = find_function("ml");
    const int n = 129;
    const Volume scan = resample_function(ml, parse_lattice_size(LatticeKind::CC, std::to_string(n), ml.box, 0));
    const Reference ref = make_reference(scan, "scan");
    const double h = 2.0 / (n - 1);
    Function region_ml = ml;
    region_ml.box = inner_box(ml.box, h / 2);
    // The region's scan points, indices 1..n-2 on each axis, placed here and not by the library.
    std::vector<Vec3> grid;
    std::vector<double> grid_truth;
    double rho = 0;
    for (int k = 1; k < n - 1; ++k)
        for (int j = 1; j < n - 1; ++j)
            for (int i = 1; i < n - 1; ++i) {
                const Vec3 x{-1 + i * h, -1 + j * h, -1 + k * h};
                grid.push_back(x);
                grid_truth.push_back(scan.at(0, i, j, k));
                rho = std::max(rho, std::fabs(grid_truth.back() - ml.value(x)));
            }
    const double M = double(grid.size());
    CHECK(rho < 1e-7);

    struct Case {
        const char *size, *kernel;
        LatticeKind kind;
        bool prefilter;
    };
    for (const Case& c : {Case{"40", "cc-trilinear", LatticeKind::CC, false},
                          Case{"31x31x62", "bcc-linear", LatticeKind::BCC, false},
                          Case{"31x31x62", "bcc-quintic", LatticeKind::BCC, true}}) {
        INFO(c.kernel << " on " << c.size);
        const Kernel& k = find_kernel(c.kernel);
        const LatticeSpec spec = parse_lattice_size(c.kind, c.size, ml.box, 0);
        Volume in_d = resample_volume(scan, find_kernel("cc-trilinear"), spec, nullptr);
        Volume in_f = resample_function(ml, spec);
        if (c.prefilter) {
            prefilter(in_d, k, PrefilterOptions{0, 0, Boundary::Periodic});
            prefilter(in_f, k, PrefilterOptions{0, 0, Boundary::Periodic});
        }
        ReferenceOptions ro;
        ro.margin = h / 2;
        const ReferenceResult r = eval_reference(in_d, k, ref, ro);
        REQUIRE(r.stats.samples == grid.size());
        REQUIRE(r.eligible == grid.size());

        // The definition, at this test's own grid points.
        const EvalResult direct = error_statistics(grid_truth, reconstruct_cpu(in_d, k, Form::PP, grid), 0);
        CHECK(r.stats.l1_mean == Approx(direct.l1_mean).epsilon(1e-12));
        CHECK(r.stats.l2_mean == Approx(direct.l2_mean).epsilon(1e-12));
        CHECK(r.stats.max_error == Approx(direct.max_error).epsilon(1e-12));
        CHECK(r.rmse == Approx(std::sqrt(direct.l2_mean)).epsilon(1e-12));

        EvalOptions eo;
        eo.samples = 200000;
        const double N = double(eo.samples);
        const EvalResult fun_d = eval_cpu(in_d, k, region_ml, eo);
        const EvalResult fun_f = eval_cpu(in_f, k, region_ml, eo);
        std::vector<Vec3> random_points(eo.samples);
        for (std::size_t j = 0; j < random_points.size(); ++j) random_points[j] = eval_point(eo.seed, j, region_ml.box);
        const Spread dense = spread(in_d, in_f, k, random_points);

        const double se = 1 / std::sqrt(N) + 1 / std::sqrt(M);
        const double points1 = rho + 4 * fun_d.l1_std * se;
        const double points2 = rho * (2 * fun_d.max_error + rho) + 4 * fun_d.l2_std * se;
        CHECK(std::fabs(r.stats.l1_mean - fun_d.l1_mean) <= points1);   // (1)
        CHECK(std::fabs(r.stats.l2_mean - fun_d.l2_mean) <= points2);   // (1), mu_2
        CHECK(std::fabs(fun_d.l1_mean - fun_f.l1_mean) <= dense.l1 + 1e-12);  // (2)
        CHECK(std::fabs(std::sqrt(fun_d.l2_mean) - std::sqrt(fun_f.l2_mean)) <= dense.rms + 1e-12);
        CHECK(std::fabs(r.stats.l1_mean - fun_f.l1_mean) <= points1 + dense.l1);  // (3)
        // The bound must mean something: well below the error itself.
        CHECK(points1 + dense.l1 < 0.25 * fun_f.l1_mean);
    }
}

TEST_CASE("eval_reference: statistics, PSNR, mask and margin on a known case", "[eval][reference]") {
    const Volume ramp = index_ramp();  // value i at x = i
    const Reference ref = make_reference(ramp, "ramp");
    CHECK(ref.peak == 4);
    Volume zero(ramp.spec);  // reconstructs 0 everywhere
    const Kernel& nn = find_kernel("cc-nearest");
    ReferenceOptions o;
    o.margin = 0;
    ReferenceResult r = eval_reference(zero, nn, ref, o);
    // Every one of the 125 points, e = i: mu_1 = 2, mu_2 = (0+1+4+9+16)/5 = 6, max 4.
    CHECK(r.stats.samples == 125);
    CHECK(r.stats.l1_mean == Approx(2));
    CHECK(r.stats.l2_mean == Approx(6));
    CHECK(r.stats.max_error == Approx(4));
    CHECK(r.stats.l1_std == Approx(std::sqrt(2.0)));  // mean i^2 - 2^2 = 2
    CHECK(r.rmse == Approx(std::sqrt(6.0)));
    CHECK(r.psnr == Approx(10 * std::log10(16.0 / 6.0)));
    CHECK(!r.default_margin);

    // The mask keeps the reference points with a value >= 3: x = 3 and 4, 50 points.
    o.mask_above = 3;
    r = eval_reference(zero, nn, ref, o);
    CHECK(r.stats.samples == 50);
    CHECK(r.stats.l1_mean == Approx(3.5));
    o.mask_above.reset();

    // A margin of 1 leaves the inner 3^3 points (x = 1..3): mu_1 = 2, mu_2 = 14/3.
    o.margin = 1;
    r = eval_reference(zero, nn, ref, o);
    CHECK(r.stats.samples == 27);
    CHECK(r.stats.l2_mean == Approx(14.0 / 3));

    // The default margin: support 0.5 lattice units x step 1, plus one reference step 1.
    o.margin.reset();
    r = eval_reference(zero, nn, ref, o);
    CHECK(r.default_margin);
    CHECK(r.margin == Approx(1.5));
    CHECK(r.stats.samples == 1);  // only x = 2 lies in [1.5, 2.5]
    CHECK(default_margin(find_kernel("cc-tricubic"), ramp.spec, ramp.spec) == Approx(3.0));  // 2 x 1 + 1
    // For a BCC volume the lattice unit is the doubled grid: bcc-quintic, 4 units of 0.5.
    const LatticeSpec bcc = parse_lattice_size(LatticeKind::BCC, "5x5x10", ramp.spec.box, 0);
    CHECK(default_margin(find_kernel("bcc-quintic"), bcc, ramp.spec) == Approx(4 * 4.0 / 9 + 1));

    // Exact reconstruction: PSNR infinite; a constant reference has no peak: NaN.
    o.margin = 0;
    CHECK(std::isinf(eval_reference(ramp, nn, ref, o).psnr));
    const Reference flat = make_reference(zero, "flat");
    CHECK(flat.peak == 0);
    CHECK(std::isnan(eval_reference(ramp, nn, flat, o).psnr));
    CHECK(std::isnan(psnr_db(1, 0)));

    // Nothing left in the region: one error naming the margin.
    o.margin = 2.5;
    CHECK_THROWS_WITH(eval_reference(zero, nn, ref, o), Catch::Contains("margin 2.5") && Catch::Contains("no grid point"));
    o.margin = -1;
    CHECK_THROWS_AS(eval_reference(zero, nn, ref, o), UsageError);
}

TEST_CASE("eval_reference: a seeded subset of exactly N reference points", "[eval][reference]") {
    const Function& ml = find_function("ml");
    const Volume scan = resample_function(ml, parse_lattice_size(LatticeKind::CC, "30", ml.box, 0));
    ReferenceOptions o;
    std::uint64_t eligible = 0;
    const EvalPoints all = reference_points(scan, scan.spec.box, o, &eligible);
    CHECK(eligible == 27000);
    CHECK(all.x.size() == 27000);
    o.points = 1000;
    const EvalPoints a = reference_points(scan, scan.spec.box, o), b = reference_points(scan, scan.spec.box, o);
    o.seed = 2;
    const EvalPoints c = reference_points(scan, scan.spec.box, o);
    REQUIRE(a.x.size() == 1000);
    REQUIRE(c.x.size() == 1000);
    CHECK(a.x == b.x);
    CHECK(a.x != c.x);
    // Each point is a grid point with its own value, none twice, spread over the box.
    std::set<std::tuple<double, double, double>> seen;
    double mean_z = 0;
    for (std::size_t j = 0; j < a.x.size(); ++j) {
        const Vec3 lat = scan.spec.to_lattice(a.x[j]);
        const int i = int(std::lround(lat[0])), jj = int(std::lround(lat[1])), k = int(std::lround(lat[2]));
        CHECK(std::fabs(lat[0] - i) < 1e-9);
        CHECK(a.truth[j] == scan.at(0, i, jj, k));
        seen.insert({a.x[j][0], a.x[j][1], a.x[j][2]});
        mean_z += a.x[j][2] / a.x.size();
    }
    CHECK(seen.size() == 1000);
    CHECK(std::fabs(mean_z) < 0.1);  // uniform over z in [-1, 1]: sd of the mean ~0.018
    // More points than there are: all of them.
    o.points = 100000;
    CHECK(reference_points(scan, scan.spec.box, o).x.size() == 27000);
}

TEST_CASE("eval_reference refuses a reference that is not a cc scan of samples covering the volume", "[eval][reference]") {
    const Function& ml = find_function("ml");
    const Volume in = resample_function(ml, parse_lattice_size(LatticeKind::CC, "10", ml.box, 0));
    const Kernel& k = find_kernel("cc-trilinear");
    Box small = ml.box;
    small.hi = {0.5, 1, 1};
    const Volume part = resample_function(ml, parse_lattice_size(LatticeKind::CC, "10", small, 0));
    CHECK_THROWS_WITH(eval_reference(in, k, make_reference(part, "part.nrrd"), {}),
                      Catch::Contains("'part.nrrd' spans [-1, 0.5] x [-1, 1] x [-1, 1]") &&
                          Catch::Contains("cover the volume's box [-1, 1] x [-1, 1] x [-1, 1]"));
    // Padding counts: its samples lie outside the box and cover the rest.
    const Volume padded = resample_function(ml, parse_lattice_size(LatticeKind::CC, "9", small, 4));
    CHECK_NOTHROW(check_covers(padded.spec, in.spec, "padded"));
    const Volume bcc = resample_function(ml, parse_lattice_size(LatticeKind::BCC, "4x4x8", ml.box, 0));
    CHECK_THROWS_WITH(make_reference(bcc, "b.vdb"), Catch::Contains("expected a cc volume"));
    Volume coeffs = in;
    prefilter(coeffs, find_kernel("cc-tricubic"), PrefilterOptions{0, 0, Boundary::Periodic});
    CHECK_THROWS_WITH(make_reference(coeffs, "q.vdb"), Catch::Contains("holds coefficients for cc-tricubic") &&
                                                          Catch::Contains("expected samples"));
    Volume nan = in;
    nan.at(0, 3, 3, 3) = std::nanf("");
    CHECK_THROWS_WITH(make_reference(nan, "nan.vdb"), Catch::Contains("non-finite"));
}
