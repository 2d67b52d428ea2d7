// bccvol prefilter IN --kernel K [--epsilon E] [--lambda L] [--boundary periodic|mirror]
//                  [--force] [--report [--json]] [--quiet] -o OUT.vdb
#include "commands.h"
#include "open_volume.h"
#include "report.h"

#include <io/format.h>
#include <kernels/kernel.h>
#include <prefilter/prefilter.h>
#include <util/error.h>

#include <cstdio>
#include <memory>

namespace bcc::cli {

namespace {

struct PrefilterArgs {
    VolumeInput input{VolumeUse::Prefilter};
    std::string kernel, boundary = "periodic", output;
    double epsilon = 0, lambda = 0;
    bool epsilon_given = false, report = false, json = false, quiet = false;
};

Report spectrum_report(const Kernel& k, const Volume& v, const PrefilterOptions& o, const SpectrumStats& s) {
    Report r;
    r.add("kernel", k.name).add("lattice", to_string(v.spec.kind)).add("size", v.spec.size_string());
    r.add("pad", v.spec.pad).add("boundary", to_string(o.boundary)).add("epsilon", o.epsilon).add("lambda", o.lambda);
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

PrefilterOptions options(const PrefilterArgs& a, const Kernel& k) {
    PrefilterOptions o;
    o.epsilon = a.epsilon_given ? a.epsilon : default_epsilon(k);
    o.lambda = a.lambda;
    o.boundary = parse_boundary(a.boundary);
    o.quiet = a.quiet;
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
    if (k.interpolating) {
        if (!a.quiet) std::fprintf(stderr, "%s interpolates already; no prefilter needed\n", k.name);
        if (a.output.empty()) return;
        v.meta["bccvol:coefficients"] = "samples";
        write_output(v, a.output);
        return;
    }
    if (a.report) return print(spectrum_report(k, v, o, spectrum_stats(k, v.spec.stored_dims(), o)), a.json);
    const SpectrumStats s = prefilter(v, k, o);
    write_output(v, a.output);
    if (!a.quiet)
        std::fprintf(stderr, "wrote %s: %s coefficients, min |G| %.3g, condition %.3g, noise gain %.3g\n",
                     a.output.c_str(), k.name, s.min_g, s.condition, s.noise_gain);
}

}  // namespace

void add_prefilter(CLI::App& app) {
    auto a = std::make_shared<PrefilterArgs>();
    auto* s = app.add_subcommand("prefilter", "generalized interpolation with FFTW (CC, BCC): coefficients for a kernel");
    add_volume_input(*s, a->input, "volume of samples", true);
    s->add_option("-k,--kernel", a->kernel, "kernel: " + kernel_names())->required();
    auto* eps = s->add_option("--epsilon", a->epsilon,
                              "lift G by epsilon G(0) (default 0.01 for the BCC B-splines, 0 otherwise)");
    s->add_option("--lambda", a->lambda, "Tikhonov term: C = F G / (G^2 + lambda)")->capture_default_str();
    s->add_option("--boundary", a->boundary, "periodic (FFT), or mirror (recursive, cc-tricubic)")->capture_default_str();
    s->add_flag("--report", a->report, "print min|G|, max|G|, condition and white-noise gain; write nothing");
    s->add_flag("--json", a->json, "with --report: one JSON object on stdout");
    s->add_option("-o,--output", a->output, "output volume " + writable_formats());
    s->add_flag("-q,--quiet", a->quiet, "no progress or summary on stderr");
    s->callback([a, eps] {
        a->epsilon_given = eps->count() > 0;
        run(*a);
    });
}

}  // namespace bcc::cli
