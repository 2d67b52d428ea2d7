// bccvol plan --target-error E [--metric l1|l2|max] [--function F]: which lattice, kernel
// and resolution reach an error with the fewest samples, which reconstructs fastest on the
// CPU, and which renders the fastest frame.
#include "commands.h"
#include <util/json.h>

#include <eval/plan.h>
#include <gl/context.h>
#include <render/camera.h>
#include <render/ray_caster_gl.h>
#include <util/error.h>
#include <util/progress.h>

#include <cstdio>
#include <memory>
#include <vector>

namespace bcc::cli {

namespace {

struct PlanArgs {
    double target = 0;
    std::string metric = "l2", function = "ml";
    unsigned long long samples = 20000, seed = 1;
    int pad = 4;
    double max_samples = 16.8e6;
    bool json = false, quiet = false, frame = true;
    std::string gl = "auto", image = "256x256";
};

// A rendered frame per candidate that reaches the target: the orbit view of bccvol
// render's default, iso at the middle of the coefficients' range, median of 3 frames, the
// faster of the kernel's NN and LIN variants. Only on the renderer at hand.
struct Frame {
    double ms = 0;
    Fetch fetch = Fetch::NN;
};

std::vector<Frame> time_frames(const Function& f, const PlanResult& p, const PlanArgs& a, std::string* renderer) {
    std::vector<Frame> out(p.rows.size());
    const GlContext context = create_context(parse_gl_backend(a.gl));
    *renderer = context.info().renderer;
    int w = 0, h = 0;
    if (std::sscanf(a.image.c_str(), "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > 4096 || h > 4096)
        throw UsageError("--image: expected WxH (1..4096), given '" + a.image + "'");
    const ShaderLibrary lib;
    for (std::size_t i = 0; i < p.rows.size(); ++i) {
        const PlanRow& r = p.rows[i];
        if (!r.reached) continue;
        if (!a.quiet && Progress::stderr_is_terminal()) std::fprintf(stderr, "plan: frame for %s\n", r.kernel->name);
        const Volume v = candidate_volume(f, r);
        Scene s;
        s.width = w;
        s.height = h;
        s.camera = orbit_camera(30, 25, framing_distance(v.spec.box, 30), 30, box_center(v.spec.box));
        const auto range = value_range(v);
        s.iso = 0.5 * (range[0] + range[1]);
        out[i].ms = 1e300;
        for (Fetch fetch : {Fetch::NN, Fetch::LIN}) {
            if (fetch == Fetch::LIN && r.kernel->fetch_lin == 0) continue;
            GlRayCaster caster(v, {*r.kernel, Form::PP, fetch}, s, lib);
            const double ms = 1e3 * caster.median_frame_seconds(3);
            if (ms < out[i].ms) out[i] = {ms, fetch};
        }
    }
    return out;
}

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
    std::vector<Frame> frames(p.rows.size());
    std::string renderer;
    int fastest_frame = -1;
    if (a.frame) {
        frames = time_frames(f, p, a, &renderer);
        for (int i = 0; i < int(p.rows.size()); ++i)
            if (p.rows[i].reached && (fastest_frame < 0 || frames[i].ms < frames[fastest_frame].ms)) fastest_frame = i;
    }
    if (a.json) {
        for (const PlanRow& r : p.rows) {
            JsonObject j;
            j.add("kernel", r.kernel->name).add("prefiltered", r.prefiltered).add("reached", r.reached);
            j.add("lattice", to_string(r.spec.kind)).add("size", r.spec.size_string());
            j.add("samples", (unsigned long long)r.spec.sample_count()).add("metric", to_string(o.metric));
            j.add("error", r.error).add("target", o.target).add("ns_per_eval", r.ns_per_eval);
            j.add("fewest_samples", p.fewest >= 0 && &p.rows[p.fewest] == &r);
            j.add("fastest", p.fastest >= 0 && &p.rows[p.fastest] == &r);
            const int i = int(&r - &p.rows[0]);
            if (a.frame && r.reached) {
                j.add("ms_per_frame", frames[i].ms).add("frame_fetch", to_string(frames[i].fetch));
                j.add("fastest_frame", i == fastest_frame).add("gl_renderer", renderer);
            }
            std::printf("%s\n", j.str().c_str());
        }
        return;
    }
    std::printf("target: %s error <= %g on %s (pad %d, %llu points per evaluation)\n", to_string(o.metric), o.target,
                f.name, o.pad, (unsigned long long)o.eval_samples);
    std::printf("  %-28s %-18s %10s %12s %9s %10s\n", "kernel", "lattice", "samples", "error", "ns/eval",
                a.frame ? "ms/frame" : "");
    for (std::size_t i = 0; i < p.rows.size(); ++i) {
        const PlanRow& r = p.rows[i];
        const std::string lat = std::string(to_string(r.spec.kind)) + " " + r.spec.size_string();
        std::string frame;
        if (a.frame && r.reached) {
            char b[48];
            std::snprintf(b, sizeof b, "%.1f (%s)", frames[i].ms, to_string(frames[i].fetch));
            frame = b;
        }
        std::printf("  %-28s %-18s %10llu %12.6g %9.1f %10s%s\n", label(r).c_str(), lat.c_str(),
                    (unsigned long long)r.spec.sample_count(), r.error, r.ns_per_eval, frame.c_str(),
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
    if (fastest_frame >= 0) {
        const PlanRow& ff = p.rows[fastest_frame];
        std::printf("fastest frame: %s on %s %s (%.1f ms per %s frame, %s fetches, on %s)\n", label(ff).c_str(),
                    to_string(ff.spec.kind), ff.spec.size_string().c_str(), frames[fastest_frame].ms, a.image.c_str(),
                    to_string(frames[fastest_frame].fetch), renderer.c_str());
    }
    std::printf("how: for each kernel, the sample count was doubled from 4096 until the measured error met the\n"
                "target, then bisected four times between the last miss and the first hit (the error is taken to\n"
                "fall with resolution); ties in samples go to the lower error. Speed is the measured CPU cost of\n"
                "one reconstruction on that lattice (200000 points, best of 3); the frame is bccvol render's default\n"
                "view of that lattice (iso at mid-range, median of 3 frames, the faster of NN and LIN fetches) on\n"
                "this machine's GL renderer (--no-frame skips it).\n");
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
    s->add_flag("!--no-frame", a->frame, "skip the rendered-frame timing (no GL needed)");
    s->add_option("--image", a->image, "image size of the timed frame, WxH")->capture_default_str();
    s->add_option("--gl", a->gl, "auto, egl or osmesa")->capture_default_str();
    s->add_flag("--json", a->json, "one JSON object per candidate");
    s->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
