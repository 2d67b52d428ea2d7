// plan's least-squares candidates (issue 19): beside every kernel's other variants, never
// worse than them on the same lattice, and their pick's printed command makes what was measured.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/eval/plan.h>
#include <bccvol/resample/resample.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <regex>
#include <sstream>

using namespace bcc;

namespace {

// ML on an anisotropic CC grid: enough points (22528) that a 4096-sample lattice and its
// padding are fewer unknowns than the region holds.
Volume scan_32() {
    const Function& ml = find_function("ml");
    return resample_function(ml, parse_lattice_size(LatticeKind::CC, "32x32x22", ml.box, 0), nullptr);
}

}  // namespace

TEST_CASE("plan's least-squares rows: one per kernel, never worse than its other rows on the same lattice",
          "[eval][plan][least-squares]") {
    const Volume scan = scan_32();
    ReferenceOptions ro;
    ro.points = 0;  // every point of the region: eval's error is least squares' own objective
    const ScanSource src(scan, "scan", find_kernel("cc-tricubic"), ro);
    PlanOptions o;
    o.metric = ErrorMetric::L2;
    o.target = 1e-12;  // met by nothing: every candidate measures the same lattices
    o.max_samples = 4096;
    o.bisections = 0;
    // Enough to beat every other variant here; the default row (the start) is beaten at any cap,
    // since conjugate gradients lower the objective from it at every step.
    o.least_squares_iterations = 40;
    // One plan (several fits a kernel) for every kernel's section: Catch reruns the case from
    // its top for each.
    static const PlanResult p = plan(src, o);
    REQUIRE(int(p.rows.size()) == test::plan_candidate_count());
    REQUIRE(int(p.rows.size()) == plan_candidate_total());
    // The fit does something: most other rows are beaten, on the same lattice, by more than
    // rounding (a total over the kernels, so counted here rather than in their sections).
    int strictly_better = 0;
    for (const PlanRow& l : p.rows)
        if (l.least_squares)
            for (const PlanRow& r : p.rows)
                if (r.kernel == l.kernel && !r.least_squares)
                    for (const PlanTrial& lt : l.trials)
                        for (const PlanTrial& t : r.trials)
                            strictly_better += t.samples == lt.samples && std::isfinite(t.error) &&
                                               lt.error < t.error * (1 - 1e-3);
    CHECK(strictly_better >= int(kernels().size()));
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        std::vector<const PlanRow*> ls, other;
        for (const PlanRow& r : p.rows)
            if (r.kernel == &k) (r.least_squares ? ls : other).push_back(&r);
        REQUIRE(ls.size() == 1);
        const PlanRow& l = *ls[0];
        CHECK(method_string(l) == "least-squares");
        CHECK(candidate_label(l) == std::string(k.name) + " (least squares)");
        CHECK((!l.prefiltered && !l.quasi && !l.untouched));
        CHECK(l.searched_up_to <= o.max_samples);
        int compared = 0;
        for (const PlanTrial& lt : l.trials)
            for (const PlanRow* r : other)
                for (const PlanTrial& t : r->trials)
                    if (t.samples == lt.samples && std::isfinite(t.error)) {
                        INFO(candidate_label(*r) << " at " << t.samples << " samples: " << t.error << " against "
                                                 << lt.error);
                        REQUIRE(std::isfinite(lt.error));
                        // The minimum over all coefficient sets, up to the coefficients' float rounding.
                        CHECK(lt.error <= t.error * (1 + 1e-5));
                        ++compared;
                    }
        CHECK(compared >= 1);
    }
}

TEST_CASE("cli: plan picks least squares, prints the resample --filter least-squares command, and it measures the "
          "pick's error",
          "[cli][plan][least-squares]") {
    const test::TempDir t;
    REQUIRE(test::bccvol(t, "resample --function ml --lattice cc --size 32x32x22 -q -o '" + (t / "scan.nrrd") + "'").code ==
            0);
    const test::Run r = test::bccvol(
        t, "plan --reference '" + (t / "scan.nrrd") + "' --target-error 0.05 --metric rmse --points 3000 --no-frame -q");
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    std::smatch m;
    REQUIRE(std::regex_search(r.out, m, std::regex("pick: (\\S+) \\(least squares\\) on .*: rmse ([-+0-9.e]+) ")));
    const std::string kernel = m[1];
    const double plan_error = std::stod(m[2]);
    std::vector<std::string> commands;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("    bccvol ", 0) == 0) commands.push_back(line.substr(std::string("    bccvol ").size()));
    REQUIRE(commands.size() == 2);
    CHECK_THAT(commands[0], Catch::Contains("resample ") && Catch::Contains(" --filter least-squares --for " + kernel));
    REQUIRE(test::bccvol(t, commands[0] + " -q", "cd '" + t.path + "' && ").code == 0);
    const test::Run e = test::bccvol(t, commands[1] + " --json", "cd '" + t.path + "' && ");
    REQUIRE(e.code == 0);
    REQUIRE(std::regex_search(e.out, m, std::regex("\"rmse\": ?([-+0-9.eE]+)")));
    CHECK(std::stod(m[1]) == Approx(plan_error).epsilon(1e-9).margin(0));
    // JSON: the least-squares rows say so, one per kernel (one lattice each, to be quick).
    const test::Run j = test::bccvol(t, "plan --reference '" + (t / "scan.nrrd") +
                                            "' --target-error 0.05 --metric rmse --points 3000 --max-samples 4096 --no-frame --json -q");
    REQUIRE(j.code == 0);
    int ls_rows = 0;
    for (std::size_t at = 0; (at = j.out.find("\"method\": \"least-squares\"", at)) != std::string::npos; ++at) ++ls_rows;
    CHECK(ls_rows == int(kernels().size()));
    CHECK_THAT(j.out, Catch::Contains("\"least_squares\": true") && Catch::Contains("\"searched_up_to\""));
    // --dense is the function's; least squares can be left out.
    const test::Run d = test::bccvol(t, "plan --reference '" + (t / "scan.nrrd") + "' --target-error 0.05 --dense 3 --no-frame -q");
    CHECK(d.code == 2);
    CHECK_THAT(d.err, Catch::Contains("--dense is for --function"));
}
