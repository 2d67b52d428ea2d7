// bccvol eval VOL --kernel K --function F [--samples N] [--seed S] [--form pp|b]
//   [--backend cpu|gl [--fetch nn|lin] [--gl auto|egl|osmesa] [--gl-device N] [--shader-dir D]] [--profile N] [--json]
//   [--force] [--allow-nonfinite]
// bccvol eval VOL --kernel K --at FILE|- [--form pp|b]: the reconstruction at given points
#include "commands.h"
#include "gl_options.h"
#include "open_volume.h"
#include "report.h"

#include <eval/error_stats.h>
#include <gl/eval_gl.h>
#include <util/error.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace bcc::cli {

namespace {

struct EvalArgs {
    VolumeInput input{VolumeUse::Reconstruct};
    std::string kernel, function = "ml", backend = "cpu", form = "pp", fetch = "nn", at;
    GlArgs gl;
    int profile = 0;
    unsigned long long samples = 100000, seed = 1;
    bool json = false;
};

// World points "x y z", one a line; blank lines and '#' comments are skipped.
std::vector<Vec3> read_points(const std::string& path) {
    std::ifstream file;
    if (path != "-") {
        file.open(path);
        if (!file) throw Error("cannot read points from '" + path + "'");
    }
    std::istream& in = path == "-" ? std::cin : file;
    std::vector<Vec3> pts;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        const std::string text = line.substr(0, line.find('#'));
        if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::istringstream s(text);
        std::string extra;
        Vec3 p;
        if (!(s >> p[0] >> p[1] >> p[2]) || (s >> extra))
            throw UsageError("--at " + path + ", line " + std::to_string(n) + ": expected 'x y z', given '" + line + "'");
        pts.push_back(p);
    }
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

EvalPlan check_args(const EvalArgs& a, const Kernel& k) {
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

Report eval_report(const EvalArgs& a, const Volume& v, const Kernel& k, const Function& f, const EvalPlan& p,
                   const EvalResult& r, const GlInfo* gl) {
    Report o;
    o.add("kernel", k.name).add("lattice", to_string(v.spec.kind)).add("size", v.spec.size_string());
    o.add("pad", v.spec.pad).add("form", to_string(p.opt.form)).add("backend", a.backend);
    o.add("function", f.name).add("coefficients", v.coefficients());
    o.add("samples", (unsigned long long)r.samples).add("seed", (unsigned long long)p.opt.seed);
    o.add("l1_mean", r.l1_mean).add("l1_std", r.l1_std).add("l2_mean", r.l2_mean).add("l2_std", r.l2_std);
    o.add("max_error", r.max_error).add("seconds", r.seconds).add("evals_per_second", r.evals_per_second);
    o.line("{kernel} on {lattice} {size} (pad {pad}, {coefficients}), {form}-form, {backend} backend, function {function}");
    if (gl) {
        o.add("fetch", to_string(p.fetch)).add("gl_renderer", gl->renderer).add("gl_path", gl->path);
        o.line("  {fetch} fetches, {gl_renderer} via {gl_path}");
    }
    o.line("  samples {samples} (seed {seed})");
    o.line("  L1: mu_1 = {l1_mean:%.6f}   sqrt(sigma_1) = {l1_std:%.6f}");
    o.line("  L2: mu_2 = {l2_mean:%.6f}   sqrt(sigma_2) = {l2_std:%.6f}");
    o.line("  max |f - f_r| = {max_error:%.6f}");
    o.line("  {seconds:%.3f} s, {evals_per_second:%.3g} evaluations/s");
    if (!r.profile.empty()) {
        o.literal("  error against distance from the nearest face of the box:");
        o.literal(printf_string("    %-19s %9s %12s %12s", "distance", "points", "mu_1", "mu_2"));
        o.list("profile", profile_report(r.profile));
    }
    return o;
}

void run(const EvalArgs& a) {
    const Kernel& k = find_kernel(a.kernel);
    const Function& f = find_function(a.function);
    const EvalPlan p = check_args(a, k);
    const Volume v = open_volume(a.input, k);
    if (!a.at.empty()) return print_values(v, k, p.opt.form, read_points(a.at));
    if (!p.gl) return print(eval_report(a, v, k, f, p, eval_cpu(v, k, f, p.opt), nullptr), a.json);
    const GlContext context = open_gl(a.gl);
    const EvalResult r = eval_gl(v, k, f, p.opt, p.fetch, shader_library(a.gl));
    print(eval_report(a, v, k, f, p, r, &context.info()), a.json);
}

}  // namespace

void add_eval(CLI::App& app) {
    auto a = std::make_shared<EvalArgs>();
    auto* s = app.add_subcommand("eval", "numerical error of a reconstruction against an analytic function");
    add_volume_input(*s, a->input, "volume", true);
    s->add_option("-k,--kernel", a->kernel, "kernel: " + kernel_names())->required();
    s->add_option("-f,--function", a->function, "analytic truth: " + function_names())->capture_default_str();
    s->add_option("-n,--samples", a->samples, "random points")->capture_default_str();
    s->add_option("--seed", a->seed, "seed of the point generator")->capture_default_str();
    s->add_option("--backend", a->backend, "cpu (double, TBB) or gl (the GLSL, float)")->capture_default_str();
    s->add_option("--form", a->form, "pp or b")->capture_default_str();
    s->add_option("--fetch", a->fetch, "gl: nn or lin texture fetches (Table 1)")->capture_default_str();
    add_gl_options(*s, a->gl, GlUse::Shaders, "gl: ");
    s->add_option("--profile", a->profile, "also L1/L2 error in N bins of distance from the box's nearest face (cpu)");
    s->add_option("--at", a->at, "instead of statistics: print 'x y z value' at the world points of FILE ('-': stdin), one 'x y z' a line");
    s->add_flag("--json", a->json, "one JSON object on stdout");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
