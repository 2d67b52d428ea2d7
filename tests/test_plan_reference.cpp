// plan against a scan (ScanSource): every candidate made from the scan and measured
// against it, and the BCC/CC sample ratio at the target error.
#include "test_helpers.h"

#include <eval/plan.h>
#include <prefilter/prefilter.h>
#include <resample/resample.h>
#include <resample/nyquist_zone.h>
#include <resample/resample_volume.h>
#include <util/error.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace bcc;

namespace {

// A synthetic scan: ML on an anisotropic CC grid (spacing 2/39 in x and y, 2/27 in z),
// so that the isotropic candidates do not repeat the scan's own grid.
Volume synthetic_scan() {
    const Function& ml = find_function("ml");
    return resample_function(ml, parse_lattice_size(LatticeKind::CC, "40x40x28", ml.box, 0), true);
}

ReferenceOptions scan_points() {
    ReferenceOptions o;
    o.points = 8000;
    return o;
}

}  // namespace

TEST_CASE("plan --reference: each kernel's smallest lattice meeting the target, measured against the scan",
          "[eval][plan][reference]") {
    const Volume scan = synthetic_scan();
    const ScanSource src(scan, "scan", find_kernel("cc-tricubic"), scan_points());
    PlanOptions o;
    o.metric = ErrorMetric::RMSE;
    o.target = 0.04;
    o.max_samples = double(scan.spec.sample_count());
    const PlanResult p = plan(src, o);
    REQUIRE(int(p.rows.size()) == test::plan_candidate_count());
    REQUIRE(p.fewest >= 0);
    int reached = 0, coarser_rows = 0, lowpassed = 0;
    for (const PlanRow& r : p.rows) {
        INFO(r.kernel->name << (r.prefiltered ? " prefiltered" : ""));
        REQUIRE(!r.trials.empty());
        CHECK(r.lattices_tried == int(r.trials.size()));
        CHECK(r.spec.kind == r.kernel->lattice);
        CHECK(r.spec.sample_count() <= std::uint64_t(o.max_samples * 1.05));
        if (!r.reached) {
            for (const PlanTrial& t : r.trials) CHECK(!(t.error <= o.target));
            CHECK(std::isnan(r.samples_at_target));
            continue;
        }
        ++reached;
        CHECK(r.error <= o.target);
        // The row's lattice is the smallest that met the target.
        for (const PlanTrial& t : r.trials)
            if (t.error <= o.target) CHECK(t.samples >= r.spec.sample_count());
        // Its error is what eval --reference measures on the candidate, made again.
        const Volume v = candidate_volume(src, r);
        CHECK(v.coefficients() == (r.prefiltered || r.quasi ? std::string(r.kernel->name) : std::string("samples")));
        if (r.quasi) CHECK(v.meta.at("bccvol:prefilter_method") == method_string(r));
        const double again = eval_reference(v, *r.kernel, make_reference(scan, "scan"), scan_points()).rmse;
        CHECK(again == Approx(r.error).epsilon(1e-12));
        // The candidate's samples are what `bccvol resample SCAN --kernel cc-tricubic` makes
        // (the default filter: a low-pass onto a coarser lattice; then the prefilter).
        const Volume made = src.samples(r.spec);
        const Volume resampled = resample_volume(scan, find_kernel("cc-tricubic"), r.spec, ResampleOptions{});
        const bool coarser = sample_density(r.spec) < sample_density(scan.spec) * (1 - 1e-9);
        lowpassed += coarser && made.meta.at("bccvol:filter").rfind("lowpass ", 0) == 0;
        coarser_rows += coarser;
        if (!coarser) CHECK(made.meta.at("bccvol:filter") == "point");
        CHECK(made.meta.at("bccvol:reconstruction").rfind("prefiltered for cc-tricubic", 0) == 0);
        for (int c = 0; c < made.spec.coset_count(); ++c) REQUIRE(made.coset[c] == resampled.coset[c]);
        // The count at the target lies between the bracketing miss and the hit.
        if (std::isfinite(r.samples_at_target)) {
            CHECK(r.samples_at_target <= double(r.spec.sample_count()) * (1 + 1e-12));
            CHECK(r.samples_at_target >= double(r.spec.sample_count()) / 2.0001);
        }
    }
    CHECK(reached >= 6);
    CHECK(coarser_rows > 0);
    CHECK(lowpassed == coarser_rows);
    // The pairs follow the registry's counterpart, and the ratio is the quotient of the
    // counts at the target.
    REQUIRE(!p.pairs.empty());
    for (const EqualError& e : p.pairs) {
        const PlanRow &b = p.rows[e.bcc], &c = p.rows[e.cc];
        CHECK(b.kernel->lattice == LatticeKind::BCC);
        CHECK(std::string(c.kernel->name) == b.kernel->cc_counterpart);
        // Made coefficients against made coefficients: a quasi row against the counterpart's
        // quasi row where it has one, else its prefiltered row.
        if (c.quasi) CHECK(b.quasi);
        else CHECK(c.prefiltered == ((b.prefiltered || b.quasi) && !c.kernel->interpolating));
        if (std::isfinite(e.ratio)) CHECK(e.ratio == Approx(b.samples_at_target / c.samples_at_target));
    }
    REQUIRE(p.best.bcc >= 0);
    REQUIRE(p.best.cc >= 0);
    for (const PlanRow& r : p.rows)
        if (std::isfinite(r.samples_at_target)) {
            const PlanRow& best = p.rows[r.kernel->lattice == LatticeKind::BCC ? p.best.bcc : p.best.cc];
            CHECK(best.samples_at_target <= r.samples_at_target);
        }
    CHECK(p.best.ratio == Approx(p.rows[p.best.bcc].samples_at_target / p.rows[p.best.cc].samples_at_target));
}

TEST_CASE("plan --reference: PSNR is higher-is-better", "[eval][plan][reference]") {
    const Volume scan = synthetic_scan();
    const ScanSource src(scan, "scan", find_kernel("cc-trilinear"), scan_points());
    PlanOptions o;
    o.metric = ErrorMetric::PSNR;
    o.target = 27;  // dB over the scan's range: an RMSE of about 0.045
    o.max_samples = double(scan.spec.sample_count());
    o.bisections = 2;
    const PlanResult p = plan(src, o);
    int reached = 0;
    for (const PlanRow& r : p.rows) {
        INFO(r.kernel->name << (r.prefiltered ? " prefiltered" : ""));
        if (!r.reached) continue;
        ++reached;
        CHECK(r.error >= o.target);
        // The last miss below it had a lower PSNR.
        for (const PlanTrial& t : r.trials)
            if (t.samples < r.spec.sample_count()) CHECK(!(t.error >= o.target));
    }
    CHECK(reached >= 4);
    // A function has no peak; a constant scan neither.
    CHECK_THROWS_AS(plan(find_function("ml"), o), UsageError);
    Volume flat(scan.spec);
    CHECK_THROWS_WITH(plan(ScanSource(flat, "flat", find_kernel("cc-trilinear"), scan_points()), o),
                      Catch::Contains("constant"));
}

TEST_CASE("samples_at_error interpolates log-log between a miss and a hit (PSNR in dB)", "[eval][plan]") {
    // An error falling as n^-1: 1e-2 at 1000, 1e-3 at 10000; 3e-3 lies at 10000/3.
    CHECK(samples_at_error(1000, 1e-2, 10000, 1e-3, 3e-3, ErrorMetric::L2) == Approx(10000.0 / 3));
    // PSNR 20 dB at 1000 and 30 dB at 10000: 25 dB half way in log samples.
    CHECK(samples_at_error(1000, 20, 10000, 30, 25, ErrorMetric::PSNR) == Approx(std::sqrt(1e7)));
    // An exact hit (error 0) has no logarithm: the hit itself.
    CHECK(samples_at_error(1000, 1e-2, 2000, 0, 1e-3, ErrorMetric::L1) == 2000);
}
