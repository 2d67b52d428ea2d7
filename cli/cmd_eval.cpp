// bccvol eval VOL --kernel K --function F [--samples N] [--seed S] [--form pp|b] [--json]
#include "commands.h"
#include "json.h"

#include <eval/error_stats.h>
#include <io/volume_file.h>
#include <kernels/coefficients.h>
#include <util/error.h>

#include <cstdio>
#include <memory>

namespace bcc::cli {

namespace {

struct EvalArgs {
    std::string input, kernel, function = "ml", backend = "cpu", form = "pp";
    unsigned long long samples = 100000, seed = 1;
    bool json = false, force = false;
};

void run(const EvalArgs& a) {
    const Kernel& k = find_kernel(a.kernel);
    const Function& f = find_function(a.function);
    EvalOptions opt;
    opt.form = parse_form(a.form);
    opt.samples = a.samples;
    opt.seed = a.seed;
    if (a.backend == "gl") throw UsageError("--backend gl is not yet implemented (expected cpu)");
    if (a.backend != "cpu") throw UsageError("unknown backend '" + a.backend + "' (expected cpu or gl)");
    const Volume v = read_volume(a.input);
    check_lattice(k, v.spec, "'" + a.input + "'");
    check_finite(v, a.input);
    check_coefficients(v, k, a.input, a.force);
    const EvalResult r = eval_cpu(v, k, f, opt);
    if (a.json) {
        JsonObject o;
        o.add("kernel", k.name).add("lattice", to_string(v.spec.kind)).add("size", v.spec.size_string());
        o.add("pad", v.spec.pad).add("form", to_string(opt.form)).add("backend", a.backend);
        o.add("function", f.name).add("coefficients", v.coefficients());
        o.add("samples", (unsigned long long)r.samples).add("seed", (unsigned long long)opt.seed);
        o.add("l1_mean", r.l1_mean).add("l1_std", r.l1_std).add("l2_mean", r.l2_mean).add("l2_std", r.l2_std);
        o.add("max_error", r.max_error).add("seconds", r.seconds).add("evals_per_second", r.evals_per_second);
        std::printf("%s\n", o.str().c_str());
        return;
    }
    std::printf("%s on %s %s (pad %d, %s), %s-form, %s backend, function %s\n", k.name, to_string(v.spec.kind),
                v.spec.size_string().c_str(), v.spec.pad, v.coefficients().c_str(), to_string(opt.form),
                a.backend.c_str(), f.name);
    std::printf("  samples %llu (seed %llu)\n", (unsigned long long)r.samples, (unsigned long long)opt.seed);
    std::printf("  L1: mu_1 = %.6f   sqrt(sigma_1) = %.6f\n", r.l1_mean, r.l1_std);
    std::printf("  L2: mu_2 = %.6f   sqrt(sigma_2) = %.6f\n", r.l2_mean, r.l2_std);
    std::printf("  max |f - f_r| = %.6f\n", r.max_error);
    std::printf("  %.3f s, %.3g evaluations/s\n", r.seconds, r.evals_per_second);
}

}  // namespace

void add_eval(CLI::App& app) {
    auto a = std::make_shared<EvalArgs>();
    auto* s = app.add_subcommand("eval", "numerical error of a reconstruction against an analytic function");
    s->add_option("input", a->input, "volume (.vdb, .nrrd)")->required();
    s->add_option("-k,--kernel", a->kernel, "kernel: " + kernel_names())->required();
    s->add_option("-f,--function", a->function, "analytic truth: " + function_names())->capture_default_str();
    s->add_option("-n,--samples", a->samples, "random points")->capture_default_str();
    s->add_option("--seed", a->seed, "seed of the point generator")->capture_default_str();
    s->add_option("--backend", a->backend, "cpu (gl: with the render issue)")->capture_default_str();
    s->add_option("--form", a->form, "pp or b")->capture_default_str();
    s->add_flag("--json", a->json, "one JSON object on stdout");
    s->add_flag("--force", a->force, "reconstruct from whatever the file holds (samples for a non-interpolating kernel, or another kernel's coefficients)");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
