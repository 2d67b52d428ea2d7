#include <eval/plan.h>
#include <prefilter/prefilter.h>
#include <resample/resample.h>
#include <util/error.h>
#include <util/progress.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <cstdio>

namespace bcc {

ErrorMetric parse_metric(const std::string& s) {
    if (s == "l1") return ErrorMetric::L1;
    if (s == "l2") return ErrorMetric::L2;
    if (s == "max") return ErrorMetric::Max;
    throw UsageError("unknown metric '" + s + "' (expected l1, l2 or max)");
}

const char* to_string(ErrorMetric m) { return m == ErrorMetric::L1 ? "l1" : m == ErrorMetric::L2 ? "l2" : "max"; }

namespace {

double metric_of(const EvalResult& r, ErrorMetric m) {
    return m == ErrorMetric::L1 ? r.l1_mean : m == ErrorMetric::L2 ? r.l2_mean : r.max_error;
}

// A lattice tried: its volume is kept so that the one chosen is timed without being
// resampled and prefiltered again.
struct Trial {
    LatticeSpec spec;
    double error = 0;
    Volume volume;
};

Volume make_volume(const Function& f, const Kernel& k, bool prefiltered, const LatticeSpec& spec) {
    Volume v = resample_function(f, spec, true);
    if (prefiltered) {
        PrefilterOptions po;
        po.epsilon = default_epsilon(k);
        prefilter(v, k, po);
    }
    return v;
}

Trial measure(const Function& f, const Kernel& k, bool prefiltered, double samples, const PlanOptions& opt) {
    Trial t;
    t.spec = size_for_ratio(k.lattice, f.box, samples, opt.pad);
    t.volume = make_volume(f, k, prefiltered, t.spec);
    EvalOptions eo;
    eo.samples = opt.eval_samples;
    eo.seed = opt.seed;
    t.error = metric_of(eval_cpu(t.volume, k, f, eo), opt.metric);
    return t;
}

// The reconstruction cost on the chosen lattice: enough points to time, best of three
// (the machine is shared).
double ns_per_eval(const Function& f, const Kernel& k, const Volume& v) {
    EvalOptions eo;
    eo.samples = 200000;
    double best = 0;
    for (int i = 0; i < 3; ++i) best = std::max(best, eval_cpu(v, k, f, eo).evals_per_second);
    return best > 0 ? 1e9 / best : 0;
}

// Doubling the sample count until the target is met, then bisecting (in log samples)
// between the last miss and the first hit: the error is taken to fall with resolution.
PlanRow search(const Function& f, const Kernel& k, bool prefiltered, const PlanOptions& opt) {
    PlanRow row;
    row.kernel = &k;
    row.prefiltered = prefiltered;
    double lo = 0, hi = 0;
    Trial best;
    for (double n = 4096; n <= opt.max_samples * 1.0001; n *= 2) {
        Trial t = measure(f, k, prefiltered, n, opt);
        ++row.lattices_tried;
        const bool hit = t.error <= opt.target;
        best = std::move(t);
        if (hit) {
            hi = n;
            break;
        }
        lo = n;
    }
    if (hi == 0) {
        row.spec = best.spec;
        row.error = best.error;
        row.ns_per_eval = ns_per_eval(f, k, best.volume);
        return row;
    }
    row.reached = true;
    for (int it = 0; it < 4 && lo > 0; ++it) {
        const double mid = std::sqrt(lo * hi);
        Trial t = measure(f, k, prefiltered, mid, opt);
        ++row.lattices_tried;
        if (t.error <= opt.target) {
            hi = mid;
            best = std::move(t);
        } else {
            lo = mid;
        }
    }
    row.spec = best.spec;
    row.error = best.error;
    row.ns_per_eval = ns_per_eval(f, k, best.volume);
    return row;
}

}  // namespace

Volume candidate_volume(const Function& f, const PlanRow& row) {
    return make_volume(f, *row.kernel, row.prefiltered, row.spec);
}

PlanResult plan(const Function& f, const PlanOptions& opt) {
    if (!(opt.target > 0) || !std::isfinite(opt.target))
        throw UsageError("--target-error: expected a positive number, given " + std::to_string(opt.target));
    PlanResult res;
    for (const Kernel& k : kernels())
        for (bool pre : {false, true}) {
            if (pre && k.interpolating) continue;  // its prefilter is the identity
            if (!opt.quiet && Progress::stderr_is_terminal())
                std::fprintf(stderr, "plan: %s%s\n", k.name, pre ? " (prefiltered)" : "");
            res.rows.push_back(search(f, k, pre, opt));
        }
    for (int i = 0; i < int(res.rows.size()); ++i) {
        const PlanRow& r = res.rows[i];
        if (!r.reached) continue;
        // Fewest samples; on a tie, the lower error.
        const PlanRow* f0 = res.fewest < 0 ? nullptr : &res.rows[res.fewest];
        if (!f0 || r.spec.sample_count() < f0->spec.sample_count() ||
            (r.spec.sample_count() == f0->spec.sample_count() && r.error < f0->error))
            res.fewest = i;
        if (res.fastest < 0 || r.ns_per_eval < res.rows[res.fastest].ns_per_eval) res.fastest = i;
    }
    return res;
}

}  // namespace bcc
