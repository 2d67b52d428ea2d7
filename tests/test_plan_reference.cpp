// plan against a scan (ScanSource): every candidate made from the scan and measured
// against it, and the BCC/CC sample ratio at the target error.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/io/holds_keys.h>
#include <bccvol/eval/plan.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/nyquist_zone.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <regex>
#include <sstream>

using namespace bcc;

namespace {

// A synthetic scan: ML on an anisotropic CC grid (spacing 2/39 in x and y, 2/27 in z),
// so that the isotropic candidates do not repeat the scan's own grid.
Volume synthetic_scan() {
    const Function& ml = find_function("ml");
    return resample_function(ml, parse_lattice_size(LatticeKind::CC, "40x40x28", ml.box, 0));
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
    o.least_squares = false;  // its candidates: test_plan_least_squares.cpp
    const PlanResult p = plan(src, o);
    REQUIRE(int(p.rows.size()) == test::plan_candidate_count(false));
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
        CHECK(v.holds.name() == (r.prefiltered || r.quasi ? std::string(r.kernel->name) : std::string("samples")));
        if (r.quasi) CHECK(holds_keys(v.holds).at("bccvol:prefilter_method") == method_string(r));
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
    o.least_squares = false;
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

namespace {

// A scan of 16^3 samples over ml's box: the doubling starts at 4096 samples, so every CC
// kernel's first lattice is the scan's own grid.
Volume cube_scan() {
    const Function& ml = find_function("ml");
    return resample_function(ml, parse_lattice_size(LatticeKind::CC, "16x16x16", ml.box, 0));
}

}  // namespace

TEST_CASE("plan reports progress to the caller's sink and never chooses the untouched scan as fastest",
          "[eval][plan][reference]") {
    const Volume scan = cube_scan();
    ReferenceOptions ro;
    ro.points = 1000;
    const ScanSource src(scan, "scan", find_kernel("cc-tricubic"), ro);
    bcc::test::UpdateRecorder rec;
    PlanOptions o;
    o.metric = ErrorMetric::RMSE;
    o.target = 10;  // every candidate meets it on its first lattice
    o.max_samples = 4096;
    o.least_squares = false;  // 4096 unknowns and more for 4096 scan points: nothing to fit
    o.progress = &rec;
    const PlanResult p = plan(src, o);
    // Progress: one total, done never falling, ending at the total; every line under way
    // names its candidate's variant.
    REQUIRE(!rec.updates.empty());
    std::uint64_t trials = 0;
    for (const PlanRow& r : p.rows) trials += r.trials.size();
    CHECK(rec.updates.size() >= trials + p.rows.size());
    for (std::size_t i = 0; i < rec.updates.size(); ++i) {
        const auto& u = rec.updates[i];
        CHECK(u.total == std::uint64_t(plan_candidate_total(false)));
        CHECK(u.done <= u.total);
        if (i) CHECK(u.done >= rec.updates[i - 1].done);
        if (!u.what.empty())
            CHECK((u.what.find("(samples)") != std::string::npos || u.what.find("(prefiltered)") != std::string::npos ||
                   u.what.find("(quasi ") != std::string::npos || u.what.find("(least squares)") != std::string::npos));
    }
    CHECK(rec.updates.back().done == rec.updates.back().total);
    // Labels tell every variant of a kernel apart.
    for (std::size_t i = 0; i < p.rows.size(); ++i)
        for (std::size_t j = i + 1; j < p.rows.size(); ++j) CHECK(candidate_label(p.rows[i]) != candidate_label(p.rows[j]));
    // Untouched: exactly the rows of samples on the scan's own grid.
    int untouched = 0;
    for (const PlanRow& r : p.rows) {
        INFO(candidate_label(r));
        REQUIRE(r.reached);
        const bool own = r.spec.kind == LatticeKind::CC && r.spec.size == scan.spec.size && r.spec.box == scan.spec.box;
        CHECK(r.untouched == (own && !r.prefiltered && !r.quasi));
        untouched += r.untouched;
    }
    REQUIRE(untouched > 0);
    REQUIRE(p.fastest >= 0);
    CHECK(!p.rows[p.fastest].untouched);
    for (const PlanRow& r : p.rows)
        if (!r.untouched) CHECK(r.ns_per_eval >= p.rows[p.fastest].ns_per_eval);
}

namespace {

// The value of a number key in one JSON line.
double json_number(const std::string& json, const std::string& key) {
    std::smatch m;
    const std::regex re("\"" + key + "\": ?([-+0-9.eEinfa]+)");
    REQUIRE(std::regex_search(json, m, re));
    return std::stod(m[1]);
}

// What `eval --json` calls each plan metric.
std::string eval_key(const std::string& metric) {
    if (metric == "l1") return "l1_mean";
    if (metric == "l2") return "l2_mean";
    if (metric == "max") return "max_error";
    return metric;  // rmse, psnr
}

// Runs plan, then the commands it printed for its pick (in the temporary folder, as a user
// pastes them), and checks that the last one, eval, measures plan's error.
void check_pick_commands(const test::TempDir& t, const std::string& plan_args, const std::string& metric) {
    const test::Run r = test::bccvol(t, "plan " + plan_args + " --metric " + metric + " --no-frame -q");
    REQUIRE(r.code == 0);
    std::smatch m;
    REQUIRE(std::regex_search(r.out, m, std::regex("pick: .*: " + metric + " ([-+0-9.e]+) ")));
    const double plan_error = std::stod(m[1]);
    std::vector<std::string> commands;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("    bccvol ", 0) == 0) commands.push_back(line.substr(std::string("    bccvol ").size()));
    INFO(r.out);
    REQUIRE(commands.size() >= 2);
    REQUIRE(commands.back().rfind("eval ", 0) == 0);
    for (std::size_t i = 0; i + 1 < commands.size(); ++i) {
        INFO(commands[i]);
        REQUIRE(test::bccvol(t, commands[i] + " -q", "cd '" + t.path + "' && ").code == 0);
    }
    const test::Run e = test::bccvol(t, commands.back() + " --json", "cd '" + t.path + "' && ");
    INFO(commands.back() << "\n" << e.err);
    REQUIRE(e.code == 0);
    CHECK(json_number(e.out, eval_key(metric)) == Approx(plan_error).epsilon(1e-9).margin(0));
}

}  // namespace

TEST_CASE("cli: plan's pick comes with the commands that make it, and pasted they measure its error",
          "[cli][plan][reference]") {
    const test::TempDir t;
    // A scan on an anisotropic grid, then plan against it, with a margin and the default one.
    REQUIRE(test::bccvol(t, "resample --function ml --lattice cc --size 24x24x16 -q -o '" + (t / "scan.nrrd") + "'").code == 0);
    // Least squares aside (its pick: test_plan_least_squares.cpp), so that these picks are made
    // by the other methods.
    check_pick_commands(t, "--reference '" + (t / "scan.nrrd") + "' --target-error 0.05 --points 3000 --seed 3 --no-least-squares", "rmse");
    check_pick_commands(t, "--reference '" + (t / "scan.nrrd") + "' --target-error 0.12 --points 3000 --margin 0.1 --no-least-squares", "max");
    // An analytic source: the function's random points, the same count and seed.
    check_pick_commands(t, "--function ml --target-error 3e-3 --samples 2000 --seed 5 --max-samples 100000 --no-least-squares", "l2");
}
