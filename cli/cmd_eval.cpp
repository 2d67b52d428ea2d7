// bccvol eval VOL --kernel K --function F [--samples N] [--seed S] [--form pp|b]
//   [--backend cpu|gl [--fetch nn|lin] [--gl auto|egl|osmesa] [--gl-device N] [--shader-dir D]] [--profile N] [--json]
//   [--force] [--allow-nonfinite]
// bccvol eval VOL --kernel K --reference REF [--margin M] [--mask-above T] [--points N [--seed S]] [--form pp|b]
//   [--profile N] [--json] [--force]: the error against a scan, at its own grid points
// bccvol eval VOL --kernel K --at FILE|- [--form pp|b]: the reconstruction at given points
#include "commands.h"
#include "gl_options.h"
#include "open_volume.h"
#include "numeric_options.h"
#include "report.h"

#include <bccvol/io/format.h>
#include <bccvol/io/input_file.h>
#include <bccvol/eval/error_stats.h>
#include <bccvol/eval/reference_error.h>
#include <bccvol/gl/eval_gl.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/util/echo.h>
#include <bccvol/util/error.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace bcc::cli {

namespace {

// Random or reference points per evaluation: far beyond any useful statistic, and each one
// costs memory (the points, their values) before the first is evaluated.
constexpr std::uint64_t kMaxPoints = 1'000'000'000;

struct EvalArgs {
    VolumeInput input{VolumeUse::Reconstruct};
    std::string kernel, function, backend = "cpu", form = "pp", fetch = "nn", at, reference;
    GlArgs gl;
    int profile = 0;
    unsigned long long samples = 100000, seed = 1, points = 0;
    double margin = 0, mask_above = 0;
    bool json = false;
    const CLI::Option *function_opt = nullptr, *samples_opt = nullptr, *margin_opt = nullptr, *mask_opt = nullptr,
                      *points_opt = nullptr;
};

// World points "x y z", one a line; blank lines and '#' comments are skipped. A file goes
// through the checked open (a FIFO, a device or a folder is one line at once, issue 17), and
// no line may pass 4 KiB, from a file or from standard input.
std::vector<Vec3> read_points(const std::string& path) {
    InputFile file;
    if (path != "-") file = open_input_file(path);
    std::FILE* in = path == "-" ? stdin : file.file.get();
    std::vector<Vec3> pts;
    std::string line;
    for (int n = 1; read_bounded_line(in, line, 4096, "--at " + echo(path) + ", line " + std::to_string(n)); ++n) {
        const std::string text = line.substr(0, line.find('#'));
        if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::istringstream s(text);
        std::string extra;
        Vec3 p;
        if (!(s >> p[0] >> p[1] >> p[2]) || (s >> extra))
            throw UsageError("--at " + echo(path) + ", line " + std::to_string(n) + ": expected 'x y z', given '" + echo(line) + "'");
        pts.push_back(p);
    }
    if (pts.empty()) throw UsageError("--at " + echo(path) + ": expected 'x y z' lines, given none");
    return pts;
}

// --at: values only, so a user (or a script) can probe a reconstruction where it matters.
void print_values(const Volume& v, const Kernel& k, Form form, const std::vector<Vec3>& pts) {
    const std::vector<double> val = reconstruct_cpu(v, k, form, pts);
    for (std::size_t j = 0; j < pts.size(); ++j)
        std::printf("%.17g %.17g %.17g %.17g\n", pts[j][0], pts[j][1], pts[j][2], val[j]);
}

std::vector<Report> profile_report(const std::vector<ProfileBin>& bins) {
    std::vector<Report> rows;
    for (const ProfileBin& b : bins) {
        Report r;
        r.add("distance_lo", b.distance_lo).add("distance_hi", b.distance_hi);
        r.add("points", (unsigned long long)b.points).add("l1_mean", b.l1_mean).add("l2_mean", b.l2_mean);
        r.line("    [{distance_lo:%7.4f}, {distance_hi:%7.4f}) {points:%9u} {l1_mean:%12.6g} {l2_mean:%12.6g}");
        rows.push_back(std::move(r));
    }
    return rows;
}

// What the run decided before the work: the form, the backend and its fetches.
struct EvalPlan {
    EvalOptions opt;
    bool gl = false;
    Fetch fetch = Fetch::NN;
};

// --reference replaces --function and --samples; its own options need it.
void check_reference_args(const EvalArgs& a) {
    if (a.reference.empty()) {
        for (const CLI::Option* o : {a.margin_opt, a.mask_opt, a.points_opt})
            if (o->count()) throw UsageError(o->get_name() + " is for --reference REF: expected --reference with it");
        // No silent truth: a statistic against a function nobody named measures nothing asked.
        if (!a.function_opt->count() && a.at.empty())
            throw UsageError("eval: expected the truth to measure against, --function F (" + function_names() +
                             ") or --reference SCAN; given neither");
        return;
    }
    if (a.function_opt->count())
        throw UsageError("--function and --reference are two truths: expected one of them, given both");
    if (a.samples_opt->count())
        throw UsageError("--samples counts random points for --function; with --reference give --points N (a subset of "
                         "the reference's grid points)");
    if (a.backend != "cpu") throw UsageError("--reference: expected --backend cpu (the GL backend is not offered here)");
    if (!a.at.empty()) throw UsageError("--at prints values, --reference statistics: expected one of them, given both");
    if (a.points_opt->count() && a.points == 0) throw UsageError("--points: expected at least 1, given 0");
}

EvalPlan check_args(const EvalArgs& a, const Kernel& k) {
    check_reference_args(a);
    EvalPlan p;
    p.opt.form = parse_form(a.form);
    p.opt.samples = a.samples;
    p.opt.seed = a.seed;
    p.opt.profile_bins = a.profile;
    if (a.backend != "cpu" && a.backend != "gl")
        throw UsageError("unknown backend '" + a.backend + "' (expected cpu or gl)");
    p.gl = a.backend == "gl";
    if (p.gl && a.profile) throw UsageError("--profile: expected --backend cpu (the GL backend returns statistics only)");
    if (!a.at.empty() && (p.gl || a.json || a.profile))
        throw UsageError("--at prints 'x y z value' lines from the CPU backend: expected no --backend gl, --json or --profile");
    p.fetch = parse_fetch(a.fetch);
    if (!p.gl && p.fetch != Fetch::NN) throw UsageError("--fetch lin is a texture fetch: expected --backend gl with it");
    if (p.gl) check_variant({k, p.opt.form, p.fetch});
    parse_gl_backend(a.gl.backend);
    return p;
}

// What both kinds of truth print first: the volume and how it is reconstructed.
Report head_report(const EvalArgs& a, const Volume& v, const Kernel& k, Form form) {
    Report o;
    o.add("kernel", k.name).add("lattice", to_string(v.spec.kind)).add("size", v.spec.size_string());
    o.add("pad", v.spec.pad).add("form", to_string(form)).add("backend", a.backend);
    return o;
}

// The statistics both print (values and their lines).
void add_statistics(Report& o, const EvalResult& r) {
    o.add("l1_mean", r.l1_mean).add("l1_std", r.l1_std).add("l2_mean", r.l2_mean).add("l2_std", r.l2_std);
    o.add("max_error", r.max_error);
    o.line("  L1: mu_1 = {l1_mean:%.6f}   sqrt(sigma_1) = {l1_std:%.6f}");
    o.line("  L2: mu_2 = {l2_mean:%.6f}   sqrt(sigma_2) = {l2_std:%.6f}");
    o.line("  max |f - f_r| = {max_error:%.6f}");
}

// Then the timing and the profile, last.
void add_timing(Report& o, const EvalResult& r) {
    o.add("seconds", r.seconds).add("evals_per_second", r.evals_per_second);
    o.line("  {seconds:%.3f} s, {evals_per_second:%.3g} evaluations/s");
    if (!r.profile.empty()) {
        o.literal("  error against distance from the nearest face of the box:");
        o.literal(printf_string("    %-19s %9s %12s %12s", "distance", "points", "mu_1", "mu_2"));
        o.list("profile", profile_report(r.profile));
    }
}

Report eval_report(const EvalArgs& a, const Volume& v, const Kernel& k, const Function& f, const EvalPlan& p,
                   const EvalResult& r, const GlInfo* gl) {
    Report o = head_report(a, v, k, p.opt.form);
    o.add("function", f.name).add("coefficients", v.holds.name());
    o.add("samples", (unsigned long long)r.samples).add("seed", (unsigned long long)p.opt.seed);
    o.line("{kernel} on {lattice} {size} (pad {pad}, {coefficients}), {form}-form, {backend} backend, function {function}");
    if (gl) {
        o.add("fetch", to_string(p.fetch)).add("gl_renderer", gl->renderer).add("gl_path", gl->path);
        o.line("  {fetch} fetches, {gl_renderer} via {gl_path}");
    }
    o.line("  samples {samples} (seed {seed})");
    add_statistics(o, r);
    add_timing(o, r);
    return o;
}

std::string psnr_text(double psnr) {
    if (std::isnan(psnr)) return "n/a (the reference is constant: no peak)";
    if (std::isinf(psnr)) return "inf dB (no error)";
    return printf_string("%.4f dB", psnr);
}

Report reference_report(const EvalArgs& a, const Volume& v, const Kernel& k, const EvalPlan& p,
                        const ReferenceResult& r) {
    const bool subset = r.stats.samples < r.eligible;
    Report o = head_report(a, v, k, p.opt.form);
    o.add("reference", a.reference).add("coefficients", v.holds.name());
    o.add("points", (unsigned long long)r.stats.samples).add("eligible_points", (unsigned long long)r.eligible);
    if (subset) o.add("seed", (unsigned long long)p.opt.seed);
    o.add("margin", r.margin).add("margin_default", r.default_margin);
    if (a.mask_opt->count()) o.add("mask_above", a.mask_above);
    o.line("{kernel} on {lattice} {size} (pad {pad}, {coefficients}), {form}-form, {backend} backend, reference {reference}");
    o.text("margin_how", r.default_margin ? printf_string(" (default: the kernel's support, %g lattice units, in world "
                                                           "units + one reference spacing)", k.support_radius)
                                          : std::string());
    o.line("  margin {margin:%g}{margin_how}");
    o.text("mask", a.mask_opt->count() ? printf_string(" with a value >= %g", a.mask_above) : std::string());
    o.text("subset", subset ? printf_string(" (a random subset, seed %llu)", (unsigned long long)p.opt.seed) : std::string());
    o.line("  points {points} of the {eligible_points} reference grid points inside the box less the margin{mask}{subset}");
    add_statistics(o, r.stats);
    o.add("rmse", r.rmse).add("psnr", r.psnr).add("peak", r.peak);
    o.text("psnr_text", psnr_text(r.psnr));
    o.line("  RMSE = {rmse:%.6g}   PSNR = {psnr_text} (peak: the reference's value range, {peak:%g})");
    add_timing(o, r.stats);
    return o;
}

ReferenceOptions reference_options(const EvalArgs& a, const EvalPlan& p) {
    ReferenceOptions o;
    if (a.margin_opt->count()) o.margin = a.margin;
    if (a.mask_opt->count()) o.mask_above = a.mask_above;
    o.points = a.points;
    o.seed = p.opt.seed;
    o.form = p.opt.form;
    o.profile_bins = p.opt.profile_bins;
    return o;
}

void run(const EvalArgs& a) {
    const Kernel& k = find_kernel(a.kernel);
    const EvalPlan p = check_args(a, k);
    if (!a.reference.empty()) {
        const Volume v = open_volume(a.input, k);
        const Volume ref = read_volume(a.reference);
        const Reference r = make_reference(ref, a.reference);
        return print(reference_report(a, v, k, p, eval_reference(v, k, r, reference_options(a, p))), a.json);
    }
    // The points before the volume: a bad line fails before the volume is read.
    const std::vector<Vec3> points = a.at.empty() ? std::vector<Vec3>() : read_points(a.at);
    if (!a.at.empty()) return print_values(open_volume(a.input, k), k, p.opt.form, points);
    const Function& f = find_function(a.function);
    const Volume v = open_volume(a.input, k);
    if (!p.gl) return print(eval_report(a, v, k, f, p, eval_cpu(v, k, f, p.opt), nullptr), a.json);
    const GlContext context = open_gl(a.gl);
    const EvalResult r = eval_gl(v, k, f, p.opt, p.fetch, shader_library(a.gl));
    print(eval_report(a, v, k, f, p, r, &context.info()), a.json);
}

}  // namespace

void add_eval(CLI::App& app) {
    auto a = std::make_shared<EvalArgs>();
    auto* s = app.add_subcommand("eval", "numerical error of a reconstruction against an analytic function or a scan");
    add_volume_input(*s, a->input, "volume", true);
    s->add_option("-k,--kernel", a->kernel, "kernel: " + kernel_names())->required();
    a->function_opt =
        s->add_option("-f,--function", a->function, "analytic truth: " + function_names() + " (this or --reference)");
    a->samples_opt = s->add_option("-n,--samples", a->samples, "random points (--function)")
                       ->capture_default_str()
                       ->check(unsigned_in(2, 100'000'000, "points"));  // what eval_points takes
    s->add_option("--seed", a->seed, "seed of the point generator (--function; --reference with --points)")
        ->capture_default_str()
        ->check(unsigned_in(0));
    s->add_option("-r,--reference", a->reference,
                  "instead of --function: a cc scan (" + readable_formats(false) +
                      ") covering the volume's box; the error at its own grid points inside the box less --margin");
    a->margin_opt = s->add_option("--margin", a->margin,
                                  "--reference: world distance cut from each face (default: the kernel's support in "
                                  "world units + one reference spacing)")
                        ->check(real_in(0, Bound::Closed, 0, Bound::None, "world units"));
    a->mask_opt = s->add_option("--mask-above", a->mask_above, "--reference: only reference points with a value >= T")
                      ->check(finite_real());
    a->points_opt = s->add_option("--points", a->points,
                                  "--reference: a seeded random subset of N of its points (default: all)")
                        ->check(unsigned_in(1, kMaxPoints, "points"));
    s->add_option("--backend", a->backend, "cpu (double, TBB) or gl (the GLSL, float)")->capture_default_str();
    s->add_option("--form", a->form, "pp or b")->capture_default_str();
    s->add_option("--fetch", a->fetch, "gl: nn or lin texture fetches (Table 1)")->capture_default_str();
    add_gl_options(*s, a->gl, GlUse::Shaders, "gl: ");
    s->add_option("--profile", a->profile, "also L1/L2 error in N bins of distance from the box's nearest face (cpu)")
        ->check(integer_in(0, 10000, "bins"));
    s->add_option("--at", a->at, "instead of statistics: print 'x y z value' at the world points of FILE ('-': stdin), one 'x y z' a line");
    s->add_flag("--json", a->json, "one JSON object on stdout");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
