// bccvol plan --target-error E [--metric l1|l2|max] [--function F]: which lattice, kernel
// and resolution reach an error with the fewest samples, and which reconstructs fastest.
#include "commands.h"
#include <util/json.h>

#include <eval/plan.h>
#include <util/error.h>

#include <cstdio>
#include <memory>

namespace bcc::cli {

namespace {

struct PlanArgs {
    double target = 0;
    std::string metric = "l2", function = "ml";
    unsigned long long samples = 20000, seed = 1;
    int pad = 4;
    double max_samples = 16.8e6;
    bool json = false, quiet = false;
};

std::string label(const PlanRow& r) { return std::string(r.kernel->name) + (r.prefiltered ? " (prefiltered)" : ""); }

void run(const PlanArgs& a) {
    PlanOptions o;
    o.target = a.target;
    o.metric = parse_metric(a.metric);
    o.eval_samples = a.samples;
    o.seed = a.seed;
    o.pad = a.pad;
    o.max_samples = a.max_samples;
    o.quiet = a.quiet;
    if (a.pad < 0 || a.pad > 64) throw UsageError("--pad: expected 0..64, given " + std::to_string(a.pad));
    if (!(a.max_samples >= 4096)) throw UsageError("--max-samples: expected at least 4096");
    const Function& f = find_function(a.function);
    const PlanResult p = plan(f, o);
    if (a.json) {
        for (const PlanRow& r : p.rows) {
            JsonObject j;
            j.add("kernel", r.kernel->name).add("prefiltered", r.prefiltered).add("reached", r.reached);
            j.add("lattice", to_string(r.spec.kind)).add("size", r.spec.size_string());
            j.add("samples", (unsigned long long)r.spec.sample_count()).add("metric", to_string(o.metric));
            j.add("error", r.error).add("target", o.target).add("ns_per_eval", r.ns_per_eval);
            j.add("fewest_samples", p.fewest >= 0 && &p.rows[p.fewest] == &r);
            j.add("fastest", p.fastest >= 0 && &p.rows[p.fastest] == &r);
            std::printf("%s\n", j.str().c_str());
        }
        return;
    }
    std::printf("target: %s error <= %g on %s (pad %d, %llu points per evaluation)\n", to_string(o.metric), o.target,
                f.name, o.pad, (unsigned long long)o.eval_samples);
    std::printf("  %-28s %-18s %10s %12s %9s\n", "kernel", "lattice", "samples", "error", "ns/eval");
    for (const PlanRow& r : p.rows) {
        const std::string lat = std::string(to_string(r.spec.kind)) + " " + r.spec.size_string();
        std::printf("  %-28s %-18s %10llu %12.6g %9.1f%s\n", label(r).c_str(), lat.c_str(),
                    (unsigned long long)r.spec.sample_count(), r.error, r.ns_per_eval,
                    r.reached ? "" : "  (not reached up to this size)");
    }
    if (p.fewest < 0) {
        std::printf("no kernel reaches the target up to %.3g samples (--max-samples)\n", o.max_samples);
        return;
    }
    const PlanRow& few = p.rows[p.fewest];
    const PlanRow& fast = p.rows[p.fastest];
    std::printf("fewest samples: %s on %s %s (%llu samples)\n", label(few).c_str(), to_string(few.spec.kind),
                few.spec.size_string().c_str(), (unsigned long long)few.spec.sample_count());
    std::printf("fastest reconstruction: %s on %s %s (%.1f ns per evaluation on this CPU)\n", label(fast).c_str(),
                to_string(fast.spec.kind), fast.spec.size_string().c_str(), fast.ns_per_eval);
    std::printf("how: for each kernel, the sample count was doubled from 4096 until the measured error met the\n"
                "target, then bisected four times between the last miss and the first hit (the error is taken to\n"
                "fall with resolution); ties in samples go to the lower error. Speed is the measured CPU cost of\n"
                "one reconstruction on that lattice (200000 points, best of 3); a frame costs about pixels x\n"
                "steps x that, and scripts/table3.sh measures the GLSL frame rate.\n");
}

}  // namespace

void add_plan(CLI::App& app) {
    auto a = std::make_shared<PlanArgs>();
    auto* s = app.add_subcommand("plan", "the lattice, kernel and resolution that reach an error most cheaply");
    s->add_option("-e,--target-error", a->target, "the error to reach")->required();
    s->add_option("-m,--metric", a->metric, "l1 (mu_1), l2 (mu_2) or max")->capture_default_str();
    s->add_option("-f,--function", a->function, "analytic function: " + function_names())->capture_default_str();
    s->add_option("-n,--samples", a->samples, "random points per evaluation")->capture_default_str();
    s->add_option("--seed", a->seed, "seed of the point generator")->capture_default_str();
    s->add_option("-p,--pad", a->pad, "padding of every lattice tried")->capture_default_str();
    s->add_option("--max-samples", a->max_samples, "the largest lattice tried")->capture_default_str();
    s->add_flag("--json", a->json, "one JSON object per candidate");
    s->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
