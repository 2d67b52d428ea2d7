#include "test_helpers.h"

#include <bccvol/io/holds_keys.h>
#include <bccvol/eval/plan.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

using namespace bcc;

TEST_CASE("plan finds, per kernel, a lattice meeting the target and ranks them", "[eval][plan]") {
    PlanOptions o;
    o.target = 2e-3;
    o.metric = ErrorMetric::L2;
    o.eval_samples = 4000;
    o.max_samples = 3e5;
    o.least_squares = false;  // its candidates: test_plan_least_squares.cpp, at smaller sizes
    const PlanResult p = plan(find_function("ml"), o);
    REQUIRE(int(p.rows.size()) == test::plan_candidate_count(false));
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
            Volume v = resample_function(find_function("ml"), size_for_ratio(r.kernel->lattice, Box{}, r.spec.sample_count() / 2.2, o.pad));
            if (!r.prefiltered) CHECK(eval_cpu(v, *r.kernel, find_function("ml"), eo).l2_mean > o.target);
        }
    }
    CHECK(reached >= 6);
    CHECK_THROWS_AS(plan(find_function("ml"), PlanOptions{-1}), UsageError);
}

TEST_CASE("plan tries quasi-interpolation exactly for the kernels whose registry row has a quasi filter",
          "[eval][plan][quasi]") {
    PlanOptions o;
    o.target = 3e-3;
    o.metric = ErrorMetric::L2;
    o.eval_samples = 2000;
    o.max_samples = 4e4;
    o.bisections = 1;
    o.least_squares = false;
    const Function& ml = find_function("ml");
    const PlanResult p = plan(ml, o);
    REQUIRE(int(p.rows.size()) == test::plan_candidate_count(false));
    int quasi_rows = 0;
    for (const Kernel& k : kernels()) {
        INFO(k.name);
        const auto filters = quasi_filters_of(k);
        std::vector<const PlanRow*> q;
        for (const PlanRow& r : p.rows)
            if (r.kernel == &k && r.quasi) q.push_back(&r);
        REQUIRE(q.size() == (filters.empty() ? 0u : 1u));
        if (q.empty()) continue;
        ++quasi_rows;
        const PlanRow& r = *q[0];
        CHECK(!r.prefiltered);
        CHECK(r.quasi == filters.front());  // the kernel's default filter
        CHECK(method_string(r) == std::string("quasi:") + filters.front()->name);
        // Its error is that of the samples on its lattice quasi-interpolated by hand.
        Volume v = resample_function(ml, r.spec);
        quasi_prefilter(v, k, "");
        EvalOptions eo;
        eo.samples = o.eval_samples;
        eo.seed = o.seed;
        CHECK(eval_cpu(v, k, ml, eo).l2_mean == Approx(r.error).epsilon(1e-12));
        const Volume c = candidate_volume(ml, r);
        CHECK(holds_keys(c.holds).at("bccvol:prefilter_method") == method_string(r));
        // Compared with the CC counterpart's made coefficients (it has no quasi filter here).
        if (*k.cc_counterpart) {
            int pairs = 0;
            for (const EqualError& e : p.pairs)
                if (&p.rows[e.bcc] == &r) {
                    ++pairs;
                    const PlanRow& cc = p.rows[e.cc];
                    CHECK(std::string(cc.kernel->name) == k.cc_counterpart);
                    CHECK(bool(cc.quasi) == !quasi_filters_of(*cc.kernel).empty());
                    if (!cc.quasi) CHECK(cc.prefiltered == !cc.kernel->interpolating);
                }
            CHECK(pairs == 1);
        }
    }
    CHECK(quasi_rows > 0);  // else the check above is vacuous
}
