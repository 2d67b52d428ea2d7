#include "test_helpers.h"

#include <bccvol/io/holds_keys.h>
#include <bccvol/eval/plan.h>
#include <bccvol/eval/plan_frames.h>
#include <bccvol/lattice/value_range.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <map>
#include <string>
#include <vector>

using namespace bcc;

namespace {

// A FrameTimer with known times: per kernel and fetch, from a table; every call recorded.
struct FakeTimer final : FrameTimer {
    struct Call {
        const Kernel* kernel;
        Fetch fetch;
        Scene scene;
        int frames;
        ValueRange range;  // of the volume it was given, with its padding
    };
    std::map<std::pair<const Kernel*, Fetch>, double> ms;
    std::vector<Call> calls;
    double frame_ms(const Volume& v, const Kernel& k, Fetch fetch, const Scene& scene, int frames) override {
        calls.push_back({&k, fetch, scene, frames, value_range(v).with_pad});
        return ms.at({&k, fetch});
    }
    std::string renderer() const override { return "fake renderer"; }
};

}  // namespace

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
    // One plan for every kernel's section: Catch reruns the case from its top for each.
    static const PlanResult p = plan(ml, o);
    REQUIRE(int(p.rows.size()) == test::plan_candidate_count(false));
    int quasi_kernels = 0;
    for (const Kernel& k : kernels()) quasi_kernels += !quasi_filters_of(k).empty();
    CHECK(quasi_kernels > 0);  // else the sections below are vacuous
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        const auto filters = quasi_filters_of(k);
        std::vector<const PlanRow*> q;
        for (const PlanRow& r : p.rows)
            if (r.kernel == &k && r.quasi) q.push_back(&r);
        REQUIRE(q.size() == (filters.empty() ? 0u : 1u));
        if (q.empty()) continue;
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
}

TEST_CASE("plan's frames: the faster of the variants the registry row has, per reached candidate, in render's default "
          "scene",
          "[eval][plan]") {
    const FunctionSource src(find_function("ml"), 2, 1);
    const PlanOptions o;
    PlanResult p;
    FakeTimer timer;
    const Kernel* fastest_kernel = nullptr;  // given a LIN frame faster than every other
    for (std::size_t i = 0; i < kernels().size(); ++i) {
        const Kernel& k = kernels()[i];
        PlanRow r;
        r.kernel = &k;
        r.prefiltered = !k.interpolating;  // the frame is of the candidate's coefficients
        r.reached = true;
        r.spec = size_for_ratio(k.lattice, src.box(), 1000, o.pad);
        p.rows.push_back(r);
        timer.ms[{&k, Fetch::NN}] = 10.0 + double(i);
        if (k.fetch_lin > 0) {
            timer.ms[{&k, Fetch::LIN}] = i % 2 ? 40.0 + double(i) : 5.0 + double(i);
            fastest_kernel = &k;
        }
    }
    REQUIRE(fastest_kernel);
    timer.ms[{fastest_kernel, Fetch::LIN}] = 1.0;
    // Neither a candidate that misses the target nor the source's own grid has a frame.
    PlanRow missed = p.rows[0], untouched = p.rows[1];
    missed.reached = false;
    untouched.untouched = true;
    untouched.prefiltered = false;
    p.rows.insert(p.rows.begin() + 1, missed);
    p.rows.push_back(untouched);
    bcc::test::UpdateRecorder sink;
    PlanFrameOptions fo;
    fo.width = 40;
    fo.height = 30;
    fo.progress = &sink;
    const PlanFrames f = time_plan_frames(src, p, o, timer, fo);
    REQUIRE(f.rows.size() == p.rows.size());
    CHECK(f.renderer == "fake renderer");
    std::size_t call = 0, timed = 0;
    int lin_wins = 0, nn_wins = 0, nn_only = 0;
    for (std::size_t i = 0; i < p.rows.size(); ++i) {
        const PlanRow& r = p.rows[i];
        INFO(candidate_label(r) << (r.reached ? "" : ", not reached") << (r.untouched ? ", untouched" : ""));
        CHECK(f.rows[i].timed == (r.reached && !r.untouched));
        if (!f.rows[i].timed) continue;
        // Timed in the order of the rows, NN then LIN, LIN only where the registry has it.
        std::vector<Fetch> asked;
        for (; call < timer.calls.size() && timer.calls[call].kernel == r.kernel; ++call) {
            const FakeTimer::Call& c = timer.calls[call];
            asked.push_back(c.fetch);
            CHECK(c.frames == 3);
            CHECK(c.scene.width == 40);
            CHECK(c.scene.height == 30);
            // render's default camera and iso, for the candidate's own volume.
            const Volume v = candidate_volume(src, r, o);
            const Camera cam = default_camera(v.spec.box);
            CHECK(c.scene.camera.eye == cam.eye);
            CHECK(c.scene.camera.target == cam.target);
            CHECK(c.scene.camera.up == cam.up);
            CHECK(c.scene.camera.fov_deg == cam.fov_deg);
            CHECK(c.range.lo == value_range(v).with_pad.lo);
            CHECK(c.range.hi == value_range(v).with_pad.hi);
            CHECK(c.range.lo < c.range.hi);
            CHECK(c.scene.iso == 0.5 * (c.range.lo + c.range.hi));
            CHECK(c.scene.skip);
        }
        const std::vector<Fetch> expect =
            r.kernel->fetch_lin > 0 ? std::vector<Fetch>{Fetch::NN, Fetch::LIN} : std::vector<Fetch>{Fetch::NN};
        CHECK(asked == expect);
        const double nn = timer.ms.at({r.kernel, Fetch::NN});
        const auto lin = timer.ms.find({r.kernel, Fetch::LIN});
        if (lin == timer.ms.end()) {
            ++nn_only;
            CHECK(f.rows[i].fetch == Fetch::NN);
            CHECK(f.rows[i].ms == nn);
        } else if (lin->second < nn) {
            ++lin_wins;
            CHECK(f.rows[i].fetch == Fetch::LIN);
            CHECK(f.rows[i].ms == lin->second);
        } else {
            ++nn_wins;
            CHECK(f.rows[i].fetch == Fetch::NN);
            CHECK(f.rows[i].ms == nn);
        }
        // The progress names the candidate under way, counted among the timed ones only.
        if (timed < sink.updates.size()) {
            CHECK(sink.updates[timed].done == timed);
            CHECK(sink.updates[timed].what == candidate_label(r));
        }
        ++timed;
    }
    CHECK(call == timer.calls.size());  // nothing timed for the skipped rows
    CHECK(sink.updates.size() == timed);
    for (const bcc::test::UpdateRecorder::Update& u : sink.updates) CHECK(u.total == timed);
    // Each branch above ran, else the property is vacuous for it.
    CHECK(lin_wins > 0);
    CHECK(nn_wins > 0);
    CHECK(nn_only > 0);
    REQUIRE(f.fastest >= 0);
    CHECK(p.rows[f.fastest].kernel == fastest_kernel);
    CHECK(f.rows[f.fastest].fetch == Fetch::LIN);
    CHECK(f.rows[f.fastest].ms == 1.0);
    // A caller that cancels: no frame is timed after it said so.
    struct Cancelling final : ProgressSink {
        void update(std::uint64_t, std::uint64_t, const std::string&) override {}
        bool cancelled() const override { return true; }
    } cancel;
    FakeTimer stopped = timer;
    stopped.calls.clear();
    fo.progress = &cancel;
    CHECK_THROWS_AS(time_plan_frames(src, p, o, stopped, fo), Cancelled);
    CHECK(stopped.calls.empty());
    // Nothing reached: nothing timed, no fastest frame.
    for (PlanRow& r : p.rows) r.reached = false;
    FakeTimer idle;
    const PlanFrames none = time_plan_frames(src, p, o, idle);
    CHECK(none.fastest == -1);
    CHECK(idle.calls.empty());
    CHECK(none.renderer == "fake renderer");
}
