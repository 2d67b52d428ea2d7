// bccvol prefilter IN --kernel K [--method fft] [--epsilon E] [--lambda L] [--boundary reflect|clamp|periodic|mirror]
//                  [--precision double|single] [--force] [--report [--json]] [--quiet] -o OUT.vdb
// bccvol prefilter IN --kernel K --method quasi [--filter NAME] [--force] [--report [--json]] -o OUT.vdb
#include "commands.h"
#include "progress_line.h"
#include "open_volume.h"
#include "numeric_options.h"
#include "report.h"

#include <bccvol/io/format.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/util/error.h>

#include <cstdio>
#include <memory>

namespace bcc::cli {

namespace {

struct PrefilterArgs {
    VolumeInput input{VolumeUse::Prefilter};
    std::string kernel, boundary = to_string(PrefilterOptions{}.boundary), output, method = "fft", filter, precision, fft_plan;
    double epsilon = 0, lambda = 0;
    bool epsilon_given = false, lambda_given = false, boundary_given = false;
    bool report = false, json = false, quiet = false;
};

Report spectrum_report(const Kernel& k, const Volume& v, const PrefilterOptions& o, const SpectrumStats& s) {
    Report r;
    r.add("kernel", k.name).add("lattice", to_string(v.spec.kind)).add("size", v.spec.size_string());
    r.add("pad", v.spec.pad).add("method", to_string(Method::Fft)).add("precision", to_string(o.precision));
    r.add("boundary", to_string(o.boundary)).add("epsilon", o.epsilon).add("lambda", o.lambda);
    r.add("min_G", s.min_g).add("min_G_at", frequency_string(s.min_g_at)).add("max_G", s.max_g).add("G0", s.g0);
    r.add("min_G_eff", s.min_eff).add("condition", s.condition).add("noise_gain", s.noise_gain);
    r.add("admissible", s.admissible).text("min_G_eff_at", frequency_string(s.min_eff_at));
    r.line("{kernel} on {lattice} {size} (pad {pad}, {boundary} boundary), epsilon {epsilon}, lambda {lambda}");
    r.line("  min |G|    {min_G:%.6g} at frequency {min_G_at}");
    r.line("  max |G|    {max_G:%.6g} (G(0) = {G0:%.6g})");
    if (o.epsilon > 0) r.line("  min |G + epsilon G(0)|  {min_G_eff:%.6g} at frequency {min_G_eff_at}");
    r.line("  condition  {condition:%.6g}");
    r.line("  white-noise gain ||c||/||f|| = {noise_gain:%.6g}");
    if (!s.admissible) r.literal("  not admissible: the prefilter refuses without --epsilon > 0 or --lambda > 0");
    return r;
}

Report quasi_report(const Kernel& k, const Volume& v, const QuasiFilter& f) {
    Report r;
    r.add("kernel", k.name).add("lattice", to_string(v.spec.kind)).add("size", v.spec.size_string());
    r.add("pad", v.spec.pad).add("method", method_string(f)).add("filter", f.name).add("description", f.description);
    r.add("taps", int(f.taps.size())).add("noise_gain", noise_gain(f));
    r.line("{kernel} on {lattice} {size} (pad {pad}), quasi-interpolation filter {filter}: {description}");
    r.line("  {taps} taps, one pass, no spectrum, no division; past the edge clamped per coset");
    r.line("  white-noise gain ||c||/||f|| = {noise_gain:%.6g} (sqrt of the sum of the squared taps)");
    return r;
}

PrefilterOptions options(const PrefilterArgs& a, const Kernel& k) {
    PrefilterOptions o;
    o.method = parse_method(a.method);
    o.filter = a.filter.c_str();  // a outlives o
    if (o.method == Method::Quasi) {
        for (auto [given, name] : {std::pair{a.epsilon_given, "--epsilon"}, std::pair{a.lambda_given, "--lambda"},
                                   std::pair{a.boundary_given, "--boundary"},
                                   std::pair{!a.precision.empty(), "--precision"},
                                   std::pair{!a.fft_plan.empty(), "--fft-plan"}})
            if (given)
                throw UsageError(std::string(name) + " goes with --method fft; --method quasi is a fixed local filter");
    } else {
        o.epsilon = a.epsilon_given ? a.epsilon : default_epsilon(k);
        o.lambda = a.lambda;
        o.boundary = parse_boundary(a.boundary);
        o.precision = a.precision.empty() ? default_precision(k) : parse_precision(a.precision);
        if (!a.fft_plan.empty() && a.fft_plan != "estimate" && a.fft_plan != "measure")
            throw UsageError("--fft-plan: expected estimate or measure, given '" + a.fft_plan + "'");
        o.measure_fft = a.fft_plan == "measure";
        if (o.measure_fft && o.boundary == Boundary::Mirror)
            throw UsageError("--fft-plan goes with --boundary periodic; the mirror filter is recursive, not an FFT");
    }
    o.progress = step_progress(a.quiet);
    validate(k, o);
    if (a.json && !a.report) throw UsageError("--json goes with --report");
    if (a.report && !a.output.empty()) throw UsageError("--report writes nothing; expected no -o");
    if (!a.report && !k.interpolating && a.output.empty()) throw UsageError("prefilter: --output is required");
    if (!a.output.empty()) check_output(a.output, k.lattice);  // fail before the work, not after
    return o;
}

void run(const PrefilterArgs& a) {
    const Kernel& k = find_kernel(a.kernel);
    const PrefilterOptions o = options(a, k);
    Volume v = open_volume(a.input, k);
    if (o.method == Method::Quasi) {
        const QuasiFilter& f = quasi_filter_for(k, o.filter);
        if (a.report) return print(quasi_report(k, v, f), a.json);
        quasi_prefilter(v, k, f.name, step_progress(a.quiet));
        write_output(v, a.output, a.quiet);
        if (!a.quiet)
            std::fprintf(stderr, "wrote %s: %s coefficients by quasi-interpolation (%s), noise gain %.3g\n",
                         a.output.c_str(), k.name, f.name, noise_gain(f));
        return;
    }
    if (k.interpolating) {
        if (!a.quiet) std::fprintf(stderr, "%s interpolates already; no prefilter needed\n", k.name);
        if (a.output.empty()) return;
        v.holds = Holds::samples();  // whole: nothing of an earlier prefilter survives
        write_output(v, a.output, a.quiet);
        return;
    }
    if (a.report) return print(spectrum_report(k, v, o, spectrum_stats(k, v.spec.stored_dims(), o)), a.json);
    if (o.measure_fft && !a.quiet)
        std::fprintf(stderr, "measuring FFTW plans for %s (%s precision); later runs of this size reuse them\n",
                     v.spec.size_string().c_str(), to_string(o.precision));
    const SpectrumStats s = prefilter(v, k, o);
    write_output(v, a.output, a.quiet);
    if (!a.quiet)
        std::fprintf(stderr, "wrote %s: %s coefficients (%s precision), min |G| %.3g, condition %.3g, noise gain %.3g\n",
                     a.output.c_str(), k.name, to_string(o.precision), s.min_g, s.condition, s.noise_gain);
}

// The kernels whose row has the mirror_boundary trait, for --boundary's help.
std::string mirror_kernels() {
    std::string s;
    for (const Kernel& k : kernels())
        if (k.mirror_boundary) s += (s.empty() ? "" : ", ") + std::string(k.name);
    return s;
}

}  // namespace

void add_prefilter(CLI::App& app) {
    auto a = std::make_shared<PrefilterArgs>();
    auto* s = app.add_subcommand("prefilter",
                                 "coefficients for a kernel: generalized interpolation with FFTW (CC, BCC), or "
                                 "quasi-interpolation by a short filter");
    add_volume_input(*s, a->input, "volume of samples", true);
    s->add_option("-k,--kernel", a->kernel, "kernel: " + kernel_names())->required();
    s->add_option("--method", a->method,
                  "fft (generalized interpolation: reconstructs the samples) or quasi (a short local filter: "
                  "approximation order 4; kernels " + quasi_kernel_names() + ")")
        ->capture_default_str();
    std::string filters;
    for (const QuasiFilter& f : quasi_filters()) filters += std::string(filters.empty() ? "" : "; ") + f.name + ": " + f.description;
    s->add_option("--filter", a->filter, "with --method quasi: " + filters + " (default: the kernel's first)");
    auto* eps = s->add_option("--epsilon", a->epsilon,
                              "lift G by epsilon G(0) (default: the kernel's default_epsilon, " +
                                  nonzero_default_epsilons() + ", 0 otherwise)")
                   ->check(real_in(0, Bound::Closed, 1, Bound::Closed, "a fraction of G(0)"));
    auto* lambda = s->add_option("--lambda", a->lambda, "Tikhonov term: C = F G / (G^2 + lambda)")
                      ->capture_default_str()
                      ->check(real_in(0, Bound::Closed, 1, Bound::Closed, "G(0)^2 = 1"));
    auto* boundary =
        s->add_option("--boundary", a->boundary,
                      "reflect (the samples extended past each face by their mirror image before the FFT, so the "
                      "periodic seam falls outside the data; the output keeps the coefficients beyond the faces that "
                      "reconstruction reads as padding), clamp (the same, extended by each coset's edge value), "
                      "periodic (the FFT over the stored samples as they are, each face wrapping into the opposite "
                      "one: the paper's), or mirror (recursive, " +
                          mirror_kernels() + ")")
            ->capture_default_str();
    s->add_option("--precision", a->precision,
                  "double or single: the FFT's real type (default: the kernel's prefilter_precision in `bccvol "
                  "kernels --json`, single where it keeps every Table 4 entry within 1e-5 of double)");
    s->add_option("--fft-plan", a->fft_plan,
                  "estimate (default: FFTW's quick plans, or measured ones where saved wisdom has them) or measure "
                  "(time FFTW's candidate plans for this size first, seconds to a minute, and keep the fastest in "
                  "$XDG_CACHE_HOME/bccvol/fftw-wisdom-double|single, ~/.cache without XDG_CACHE_HOME, for every "
                  "later run)");
    s->add_flag("--report", a->report,
                "print min|G|, max|G|, condition and white-noise gain (quasi: the filter and its gain); write nothing");
    s->add_flag("--json", a->json, "with --report: one JSON object on stdout");
    s->add_option("-o,--output", a->output, "output volume " + writable_formats());
    s->add_flag("-q,--quiet", a->quiet, "no progress or summary on stderr");
    s->callback([a, eps, lambda, boundary] {
        a->epsilon_given = eps->count() > 0;
        a->lambda_given = lambda->count() > 0;
        a->boundary_given = boundary->count() > 0;
        run(*a);
    });
}

}  // namespace bcc::cli
