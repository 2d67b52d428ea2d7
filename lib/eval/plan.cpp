#include <bccvol/eval/plan.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/progress.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <utility>

namespace bcc {

namespace {

// A lattice tried: its volume is kept so that the one chosen is timed without being
// resampled and prefiltered again.
struct Trial {
    LatticeSpec spec;
    double error = 0;
    std::shared_ptr<const Volume> volume;
};

// The source's samples on each lattice tried, shared by every candidate on that lattice:
// the doubling sizes are the same for every kernel of a lattice, so a scan is
// reconstructed onto each of them once, not once per kernel. Kept up to a memory cap.
class SampleCache {
public:
    explicit SampleCache(const PlanSource& src)
        : src_(src), cap_(std::min<std::uint64_t>(1ULL << 30, memory_budget() / 8)) {}

    std::shared_ptr<const Volume> get(const LatticeSpec& spec) {
        const std::string key = std::string(to_string(spec.kind)) + " " + spec.size_string() + " " +
                                std::to_string(spec.pad);
        if (auto it = map_.find(key); it != map_.end()) return it->second;
        auto v = std::make_shared<const Volume>(src_.samples(spec));
        const std::uint64_t bytes = 4 * spec.stored_count();
        if (bytes_ + bytes <= cap_) {
            map_.emplace(key, v);
            bytes_ += bytes;
        }
        return v;
    }

private:
    const PlanSource& src_;
    std::uint64_t cap_, bytes_ = 0;
    std::map<std::string, std::shared_ptr<const Volume>> map_;
};

// How a candidate's coefficients are made from the samples.
struct Variant {
    bool prefiltered = false;
    const QuasiFilter* quasi = nullptr;
    bool least_squares = false;
    bool samples() const { return !prefiltered && !quasi && !least_squares; }
};

// diagnostics: the caller's warnings and cancellation (DiagnosticsOf its sink), not its
// progress line, which counts candidates.
void coefficients_for(Volume& v, const Kernel& k, const Variant& how, ProgressSink* diagnostics) {
    if (how.quasi) {
        quasi_prefilter(v, k, how.quasi->name, diagnostics);
        return;
    }
    // As `bccvol prefilter --kernel K` makes them by default (epsilon and precision from the
    // registry), so that the pick's printed commands make what was measured.
    PrefilterOptions po;
    po.epsilon = default_epsilon(k);
    po.precision = default_precision(k);
    po.progress = diagnostics;
    prefilter(v, k, po);
}

// The candidates of a kernel: its samples, the exact prefilter unless it interpolates (its
// prefilter would be the identity), and its default quasi filter where the registry names one.
// Least squares is not among them: plan() searches it after them (PlanOptions::least_squares).
std::vector<Variant> variants(const Kernel& k) {
    std::vector<Variant> out{{}};
    if (!k.interpolating) out.push_back({true, nullptr});
    if (const auto qs = quasi_filters_of(k); !qs.empty()) out.push_back({false, qs.front()});
    return out;
}

std::string variant_label(const Kernel& k, const Variant& how) {
    if (how.least_squares) return std::string(k.name) + " (least squares)";
    if (how.quasi) return std::string(k.name) + " (quasi " + how.quasi->name + ")";
    return std::string(k.name) + (how.prefiltered ? " (prefiltered)" : " (samples)");
}

// Where the search stands, for PlanOptions::progress.
struct Tally {
    const PlanOptions& opt;
    std::uint64_t done = 0, total = 0;
    void tell(const std::string& what) const {
        check_cancelled(opt.progress);  // between candidates: plan's steps report no Progress
        if (opt.progress) opt.progress->update(done, total, what);
    }
};

Trial measure(const PlanSource& src, SampleCache& cache, const Kernel& k, const Variant& how, double samples,
              const PlanOptions& opt, const Tally& tally) {
    Trial t;
    t.spec = size_for_ratio(k.lattice, src.box(), samples, opt.pad);
    if (how.least_squares) {
        DiagnosticsOf diagnostics(opt.progress);
        try {
            t.volume = std::make_shared<const Volume>(
                src.least_squares(t.spec, k, plan_least_squares_options(opt, &diagnostics), opt.least_squares_dense));
        } catch (const UsageError&) {
            throw;
        } catch (const Cancelled&) {
            throw;
        } catch (const Error&) {
            // More unknowns than the region's points (a lattice near a scan's own size):
            // not measurable there, as a lattice with no point left inside the margin.
            t.error = std::nan("");
            tally.tell(variant_label(k, how) + " " + t.spec.size_string());
            return t;
        }
        t.error = src.error(*t.volume, k, opt.metric);
        tally.tell(variant_label(k, how) + " " + t.spec.size_string());
        return t;
    }
    t.volume = cache.get(t.spec);
    if (!how.samples()) {
        auto v = std::make_shared<Volume>(*t.volume);
        DiagnosticsOf diagnostics(opt.progress);
        coefficients_for(*v, k, how, &diagnostics);
        t.volume = std::move(v);
    }
    t.error = src.error(*t.volume, k, opt.metric);
    tally.tell(variant_label(k, how) + " " + t.spec.size_string());
    return t;
}

// The reconstruction cost on the chosen lattice: 200000 points uniform in the box (the
// eval points of seed 1), best of three (the machine is shared).
double ns_per_eval(const Box& box, const Kernel& k, const Volume& v) {
    std::vector<Vec3> x(200000);
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = eval_point(1, j, box);
    double best = 1e300;
    for (int i = 0; i < 3; ++i) {
        double secs = 0;
        reconstruct_cpu(v, k, Form::PP, x, &secs);
        best = std::min(best, secs);
    }
    return best > 0 ? 1e9 * best / double(x.size()) : 0;
}

// a better than b in metric m (NaN is worse than anything).
bool better(double a, double b, ErrorMetric m) {
    if (std::isnan(b)) return !std::isnan(a);
    return higher_is_better(m) ? a > b : a < b;
}

// Doubling the sample count until the target is met, then bisecting (in log samples)
// between the last miss and the first hit: the error is taken to fall with resolution.
// `max_samples`: the largest lattice tried (opt.max_samples, or less for least squares).
PlanRow search(const PlanSource& src, SampleCache& cache, const Kernel& k, const Variant& how, const PlanOptions& opt,
               double max_samples, const Tally& tally) {
    PlanRow row;
    row.kernel = &k;
    row.prefiltered = how.prefiltered;
    row.quasi = how.quasi;
    row.least_squares = how.least_squares;
    row.searched_up_to = max_samples;
    auto tried = [&](const Trial& t) {
        ++row.lattices_tried;
        row.trials.push_back({t.spec.sample_count(), t.error});
        return meets(t.error, opt.target, opt.metric);
    };
    double lo = 0, hi = 0;
    Trial best;
    for (double n = std::min(4096.0, max_samples);;) {
        Trial t = measure(src, cache, k, how, n, opt, tally);
        const bool hit = tried(t);
        // An unmeasurable lattice (NaN) does not displace a measured one as the row's answer.
        if (hit || !std::isnan(t.error) || !best.volume) best = std::move(t);
        if (hit) {
            hi = n;
            break;
        }
        lo = n;
        // The largest lattice is tried too, unless the last doubling came within 25% of it.
        if (2 * n <= max_samples * 1.0001)
            n *= 2;
        else if (max_samples > 1.25 * n)
            n = max_samples;
        else
            break;
    }
    row.reached = hi > 0;
    for (int it = 0; row.reached && it < opt.bisections && lo > 0; ++it) {
        const double mid = std::sqrt(lo * hi);
        Trial t = measure(src, cache, k, how, mid, opt, tally);
        if (tried(t)) {
            hi = mid;
            best = std::move(t);
        } else {
            lo = mid;
        }
    }
    row.spec = best.spec;
    row.error = best.error;
    row.untouched = how.samples() && src.is_source_grid(row.spec);
    // A least-squares search whose every lattice was unmeasurable has no volume to time.
    row.ns_per_eval = best.volume ? ns_per_eval(src.box(), k, *best.volume) : 0;
    // The bracket: the largest miss below the lattice chosen.
    row.samples_at_target = std::nan("");
    if (row.reached) {
        const PlanTrial* miss = nullptr;
        for (const PlanTrial& t : row.trials)
            if (t.samples < row.spec.sample_count() && !meets(t.error, opt.target, opt.metric) &&
                (!miss || t.samples > miss->samples))
                miss = &t;
        if (miss)
            row.samples_at_target = samples_at_error(double(miss->samples), miss->error,
                                                     double(row.spec.sample_count()), row.error, opt.target, opt.metric);
    }
    return row;
}

void rank(PlanResult& res, const PlanOptions& opt) {
    for (int i = 0; i < int(res.rows.size()); ++i) {
        const PlanRow& r = res.rows[i];
        if (!r.reached) continue;
        // Fewest samples; on a tie, the better error.
        const PlanRow* f0 = res.fewest < 0 ? nullptr : &res.rows[res.fewest];
        if (!f0 || r.spec.sample_count() < f0->spec.sample_count() ||
            (r.spec.sample_count() == f0->spec.sample_count() && better(r.error, f0->error, opt.metric)))
            res.fewest = i;
        if (!r.untouched && (res.fastest < 0 || r.ns_per_eval < res.rows[res.fastest].ns_per_eval)) res.fastest = i;
    }
}

double ratio_of(const PlanResult& res, int bcc, int cc) {
    if (bcc < 0 || cc < 0) return std::nan("");
    return res.rows[bcc].samples_at_target / res.rows[cc].samples_at_target;  // NaN propagates
}

// The row of kernel c made as asked (quasi: any of its quasi rows), -1 when none.
int row_of(const PlanResult& res, const Kernel& c, bool prefiltered, bool quasi, bool least_squares = false) {
    for (int j = 0; j < int(res.rows.size()); ++j)
        if (res.rows[j].kernel == &c && res.rows[j].prefiltered == prefiltered && bool(res.rows[j].quasi) == quasi &&
            res.rows[j].least_squares == least_squares)
            return j;
    return -1;
}

// The BCC/CC comparisons at equal error, pairs by the registry's cc_counterpart.
void compare_lattices(PlanResult& res) {
    const int n = int(res.rows.size());
    for (int i = 0; i < n; ++i) {
        const PlanRow& b = res.rows[i];
        if (b.kernel->lattice != LatticeKind::BCC || !*b.kernel->cc_counterpart) continue;
        const Kernel& c = find_kernel(b.kernel->cc_counterpart);
        // Least squares against least squares: both the best their kernel's space holds.
        if (b.least_squares) {
            if (const int j = row_of(res, c, false, false, true); j >= 0) res.pairs.push_back({i, j, ratio_of(res, i, j)});
            continue;
        }
        int j = b.quasi ? row_of(res, c, false, true) : -1;
        if (j < 0) j = row_of(res, c, (b.prefiltered || b.quasi) && !c.interpolating, false);
        if (j >= 0) res.pairs.push_back({i, j, ratio_of(res, i, j)});
    }
    for (int i = 0; i < n; ++i) {
        const PlanRow& r = res.rows[i];
        if (!std::isfinite(r.samples_at_target)) continue;
        int& slot = r.kernel->lattice == LatticeKind::BCC ? res.best.bcc : res.best.cc;
        if (slot < 0 || r.samples_at_target < res.rows[slot].samples_at_target) slot = i;
    }
    res.best.ratio = ratio_of(res, res.best.bcc, res.best.cc);
}

}  // namespace

double samples_at_error(double n0, double e0, double n1, double e1, double target, ErrorMetric m) {
    // The error's scale in which it is taken to be linear in log samples.
    auto s = [m](double e) { return higher_is_better(m) ? e : std::log(e); };
    const double s0 = s(e0), s1 = s(e1), st = s(target);
    if (!std::isfinite(s0) || !std::isfinite(s1) || !std::isfinite(st) || s0 == s1) return n1;
    const double t = std::clamp((st - s0) / (s1 - s0), 0.0, 1.0);
    return std::exp(std::log(n0) + t * (std::log(n1) - std::log(n0)));
}

LeastSquaresOptions plan_least_squares_options(const PlanOptions& opt, ProgressSink* diagnostics) {
    LeastSquaresOptions lo;
    lo.max_iterations = opt.least_squares_iterations;
    lo.progress = diagnostics;
    return lo;
}

Volume candidate_volume(const PlanSource& src, const PlanRow& row, const PlanOptions& opt) {
    DiagnosticsOf diagnostics(opt.progress);
    if (row.least_squares)
        return src.least_squares(row.spec, *row.kernel, plan_least_squares_options(opt, &diagnostics),
                                 opt.least_squares_dense);
    Volume v = src.samples(row.spec);
    const Variant how{row.prefiltered, row.quasi};
    if (!how.samples()) coefficients_for(v, *row.kernel, how, &diagnostics);
    return v;
}

std::string method_string(const PlanRow& row) {
    if (row.least_squares) return "least-squares";
    if (row.quasi) return method_string(*row.quasi);
    return row.prefiltered ? "fft" : "samples";
}

std::string candidate_label(const PlanRow& row) {
    return variant_label(*row.kernel, {row.prefiltered, row.quasi, row.least_squares});
}

int plan_candidate_total(bool least_squares) {
    int n = 0;
    for (const Kernel& k : kernels()) n += int(variants(k).size()) + int(least_squares);
    return n;
}

Volume candidate_volume(const Function& f, const PlanRow& row, const PlanOptions& opt) {
    return candidate_volume(FunctionSource(f, 2, 1), row, opt);
}

PlanResult plan(const PlanSource& src, const PlanOptions& opt) {
    if (!std::isfinite(opt.target) || (!higher_is_better(opt.metric) && !(opt.target > 0)))
        throw UsageError("--target-error: expected a positive number, given " + std::to_string(opt.target));
    if (opt.bisections < 0 || opt.bisections > 20)
        throw UsageError("bisections: expected 0..20, given " + std::to_string(opt.bisections));
    if (opt.least_squares && (opt.least_squares_iterations < 0 || opt.least_squares_dense < 1))
        throw UsageError("least squares: expected iterations >= 0 and dense >= 1, given " +
                         std::to_string(opt.least_squares_iterations) + " and " + std::to_string(opt.least_squares_dense));
    src.check_metric(opt.metric);
    PlanResult res;
    SampleCache cache(src);
    Tally tally{opt, 0, std::uint64_t(plan_candidate_total(opt.least_squares))};
    std::vector<std::vector<PlanRow>> by_kernel(kernels().size());
    for (std::size_t i = 0; i < kernels().size(); ++i)
        for (const Variant& how : variants(kernels()[i])) {
            tally.tell(variant_label(kernels()[i], how));
            by_kernel[i].push_back(search(src, cache, kernels()[i], how, opt, opt.max_samples, tally));
            ++tally.done;
        }
    if (opt.least_squares) {
        // A fit costs several solves per lattice: only the sizes where it can win are
        // searched, up to the fewest samples another candidate of its lattice reaches with.
        std::map<LatticeKind, double> cap;
        for (const auto& rows : by_kernel)
            for (const PlanRow& r : rows)
                if (r.reached) {
                    auto [it, fresh] = cap.emplace(r.kernel->lattice, double(r.spec.sample_count()));
                    if (!fresh) it->second = std::min(it->second, double(r.spec.sample_count()));
                }
        for (std::size_t i = 0; i < kernels().size(); ++i) {
            const Kernel& k = kernels()[i];
            const Variant how{false, nullptr, true};
            tally.tell(variant_label(k, how));
            const auto c = cap.find(k.lattice);
            by_kernel[i].push_back(
                search(src, cache, k, how, opt, c == cap.end() ? opt.max_samples : std::min(opt.max_samples, c->second), tally));
            ++tally.done;
        }
    }
    for (auto& rows : by_kernel)
        for (PlanRow& r : rows) res.rows.push_back(std::move(r));
    tally.tell("");
    rank(res, opt);
    compare_lattices(res);
    return res;
}

PlanResult plan(const Function& f, const PlanOptions& opt) {
    return plan(FunctionSource(f, opt.eval_samples, opt.seed), opt);
}

}  // namespace bcc
