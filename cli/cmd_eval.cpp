// bccvol eval VOL --kernel K --function F [--samples N] [--seed S] [--form pp|b]
//   [--backend cpu|gl [--fetch nn|lin] [--gl auto|egl|osmesa] [--gl-device N] [--shader-dir D]] [--profile N] [--json]
// bccvol eval VOL --kernel K --at FILE|- [--form pp|b]: the reconstruction at given points
#include "commands.h"
#include <util/json.h>

#include <eval/error_stats.h>
#include <gl/context.h>
#include <gl/eval_gl.h>
#include <io/volume_file.h>
#include <kernels/coefficients.h>
#include <util/error.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace bcc::cli {

namespace {

struct EvalArgs {
    std::string input, kernel, function = "ml", backend = "cpu", form = "pp";
    std::string fetch = "nn", gl = "auto", shader_dir, at;
    int gl_device = -1, profile = 0;
    unsigned long long samples = 100000, seed = 1;
    bool json = false, force = false;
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

std::string profile_json(const std::vector<ProfileBin>& bins) {
    std::string s = "[";
    for (std::size_t b = 0; b < bins.size(); ++b) {
        JsonObject o;
        o.add("distance_lo", bins[b].distance_lo).add("distance_hi", bins[b].distance_hi);
        o.add("points", (unsigned long long)bins[b].points).add("l1_mean", bins[b].l1_mean).add("l2_mean", bins[b].l2_mean);
        s += (b ? ", " : "") + o.str();
    }
    return s + "]";
}

void print_profile(const std::vector<ProfileBin>& bins) {
    std::printf("  error against distance from the nearest face of the box:\n");
    std::printf("    %-19s %9s %12s %12s\n", "distance", "points", "mu_1", "mu_2");
    for (const ProfileBin& b : bins)
        std::printf("    [%7.4f, %7.4f) %9llu %12.6g %12.6g\n", b.distance_lo, b.distance_hi,
                    (unsigned long long)b.points, b.l1_mean, b.l2_mean);
}

void run(const EvalArgs& a) {
    const Kernel& k = find_kernel(a.kernel);
    const Function& f = find_function(a.function);
    EvalOptions opt;
    opt.form = parse_form(a.form);
    opt.samples = a.samples;
    opt.seed = a.seed;
    opt.profile_bins = a.profile;
    if (a.backend != "cpu" && a.backend != "gl")
        throw UsageError("unknown backend '" + a.backend + "' (expected cpu or gl)");
    const bool gl = a.backend == "gl";
    if (gl && a.profile) throw UsageError("--profile: expected --backend cpu (the GL backend returns statistics only)");
    if (!a.at.empty() && (gl || a.json || a.profile))
        throw UsageError("--at prints 'x y z value' lines from the CPU backend: expected no --backend gl, --json or --profile");
    const Fetch fetch = parse_fetch(a.fetch);
    if (!gl && fetch != Fetch::NN) throw UsageError("--fetch lin is a texture fetch: expected --backend gl with it");
    if (gl) check_variant({k, opt.form, fetch});
    const GlBackend gl_backend = parse_gl_backend(a.gl);
    const Volume v = read_volume(a.input);
    check_lattice(k, v.spec, "'" + a.input + "'");
    check_finite(v, a.input);
    check_coefficients(v, k, a.input, a.force);
    if (!a.at.empty()) {
        print_values(v, k, opt.form, read_points(a.at));
        return;
    }
    EvalResult r;
    GlInfo gl_info;
    if (gl) {
        const GlContext context = create_context(gl_backend, a.gl_device);
        gl_info = context.info();
        r = eval_gl(v, k, f, opt, fetch, ShaderLibrary(a.shader_dir));
    } else {
        r = eval_cpu(v, k, f, opt);
    }
    if (a.json) {
        JsonObject o;
        o.add("kernel", k.name).add("lattice", to_string(v.spec.kind)).add("size", v.spec.size_string());
        o.add("pad", v.spec.pad).add("form", to_string(opt.form)).add("backend", a.backend);
        o.add("function", f.name).add("coefficients", v.coefficients());
        o.add("samples", (unsigned long long)r.samples).add("seed", (unsigned long long)opt.seed);
        o.add("l1_mean", r.l1_mean).add("l1_std", r.l1_std).add("l2_mean", r.l2_mean).add("l2_std", r.l2_std);
        o.add("max_error", r.max_error).add("seconds", r.seconds).add("evals_per_second", r.evals_per_second);
        if (gl) o.add("fetch", to_string(fetch)).add("gl_renderer", gl_info.renderer).add("gl_path", gl_info.path);
        if (!r.profile.empty()) o.raw("profile", profile_json(r.profile));
        std::printf("%s\n", o.str().c_str());
        return;
    }
    std::printf("%s on %s %s (pad %d, %s), %s-form, %s backend, function %s\n", k.name, to_string(v.spec.kind),
                v.spec.size_string().c_str(), v.spec.pad, v.coefficients().c_str(), to_string(opt.form),
                a.backend.c_str(), f.name);
    if (gl)
        std::printf("  %s fetches, %s via %s\n", to_string(fetch), gl_info.renderer.c_str(), gl_info.path.c_str());
    std::printf("  samples %llu (seed %llu)\n", (unsigned long long)r.samples, (unsigned long long)opt.seed);
    std::printf("  L1: mu_1 = %.6f   sqrt(sigma_1) = %.6f\n", r.l1_mean, r.l1_std);
    std::printf("  L2: mu_2 = %.6f   sqrt(sigma_2) = %.6f\n", r.l2_mean, r.l2_std);
    std::printf("  max |f - f_r| = %.6f\n", r.max_error);
    std::printf("  %.3f s, %.3g evaluations/s\n", r.seconds, r.evals_per_second);
    if (!r.profile.empty()) print_profile(r.profile);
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
    s->add_option("--backend", a->backend, "cpu (double, TBB) or gl (the GLSL, float)")->capture_default_str();
    s->add_option("--form", a->form, "pp or b")->capture_default_str();
    s->add_option("--fetch", a->fetch, "gl: nn or lin texture fetches (Table 1)")->capture_default_str();
    s->add_option("--gl", a->gl, "gl: auto (EGL device, EGL surfaceless, OSMesa), egl or osmesa")
        ->capture_default_str();
    s->add_option("--gl-device", a->gl_device, "gl: EGL device index (-1: hardware first)")->capture_default_str();
    s->add_option("--shader-dir", a->shader_dir, "gl: read shaders from this folder instead of the embedded ones");
    s->add_option("--profile", a->profile, "also L1/L2 error in N bins of distance from the box's nearest face (cpu)");
    s->add_option("--at", a->at, "instead of statistics: print 'x y z value' at the world points of FILE ('-': stdin), one 'x y z' a line");
    s->add_flag("--json", a->json, "one JSON object on stdout");
    s->add_flag("--force", a->force, "reconstruct from whatever the file holds (samples for a non-interpolating kernel, or another kernel's coefficients)");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
