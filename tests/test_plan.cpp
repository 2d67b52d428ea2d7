#include <eval/plan.h>
#include <resample/resample.h>
#include <util/error.h>

#include <catch2/catch.hpp>

using namespace bcc;

TEST_CASE("plan finds, per kernel, a lattice meeting the target and ranks them", "[eval][plan]") {
    PlanOptions o;
    o.target = 2e-3;
    o.metric = ErrorMetric::L2;
    o.eval_samples = 4000;
    o.max_samples = 3e5;
    const PlanResult p = plan(find_function("ml"), o);
    // Every kernel on samples + the non-interpolating ones prefiltered.
    std::size_t rows = 0;
    for (const Kernel& k : kernels()) rows += k.interpolating ? 1 : 2;
    REQUIRE(p.rows.size() == rows);
    REQUIRE(p.fewest >= 0);
    int reached = 0;
    for (const PlanRow& r : p.rows) {
        INFO(r.kernel->name << (r.prefiltered ? " prefiltered" : ""));
        CHECK(!(r.prefiltered && r.kernel->interpolating));
        if (!r.reached) continue;
        ++reached;
        CHECK(r.error <= o.target);
        CHECK(r.ns_per_eval > 0);
        CHECK(r.spec.sample_count() >= p.rows[p.fewest].spec.sample_count());
        CHECK(r.ns_per_eval >= p.rows[p.fastest].ns_per_eval);
        // The lattice just below the chosen one (half the samples) must miss, unless the
        // chosen one is the smallest tried: the search returns the smallest it saw.
        if (r.spec.sample_count() > 8192) {
            EvalOptions eo;
            eo.samples = o.eval_samples;
            Volume v = resample_function(find_function("ml"), size_for_ratio(r.kernel->lattice, Box{}, r.spec.sample_count() / 2.2, o.pad), true);
            if (!r.prefiltered) CHECK(eval_cpu(v, *r.kernel, find_function("ml"), eo).l2_mean > o.target);
        }
    }
    CHECK(reached >= 6);
    CHECK_THROWS_AS(plan(find_function("ml"), PlanOptions{-1}), UsageError);
}
