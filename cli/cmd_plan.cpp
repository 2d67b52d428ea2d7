// bccvol plan --target-error E [--metric l1|l2|max] [--function F]: which lattice, kernel
// and resolution reach an error with the fewest samples, which reconstructs fastest on the
// CPU, and which renders the fastest frame.
#include "commands.h"
#include "gl_options.h"
#include "report.h"

#include <eval/plan.h>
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
    GlArgs gl;
    std::string image = "256x256";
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
    const GlContext context = open_gl(a.gl);
    *renderer = context.info().renderer;
    int w = 0, h = 0;
    if (std::sscanf(a.image.c_str(), "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > 4096 || h > 4096)
        throw UsageError("--image: expected WxH (1..4096), given '" + a.image + "'");
    const ShaderLibrary lib = shader_library(a.gl);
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
std::string lattice_label(const PlanRow& r) { return std::string(to_string(r.spec.kind)) + " " + r.spec.size_string(); }

// One candidate: a JSON line of its own, a row of the text table.
Report row_report(const PlanResult& p, const PlanOptions& o, std::size_t i, const std::vector<Frame>* frames,
                  bool fastest_frame, const std::string& renderer) {
    const PlanRow& r = p.rows[i];
    Report j;
    j.add("kernel", r.kernel->name).add("prefiltered", r.prefiltered).add("reached", r.reached);
    j.add("lattice", to_string(r.spec.kind)).add("size", r.spec.size_string());
    j.add("samples", (unsigned long long)r.spec.sample_count()).add("metric", to_string(o.metric));
    j.add("error", r.error).add("target", o.target).add("ns_per_eval", r.ns_per_eval);
    j.add("fewest_samples", p.fewest == int(i)).add("fastest", p.fastest == int(i));
    std::string frame;
    if (frames && r.reached) {
        const Frame& f = (*frames)[i];
        j.add("ms_per_frame", f.ms).add("frame_fetch", to_string(f.fetch));
        j.add("fastest_frame", fastest_frame).add("gl_renderer", renderer);
        frame = printf_string("%.1f (%s)", f.ms, to_string(f.fetch));
    }
    j.text("label", label(r)).text("lattice_size", lattice_label(r)).text("frame", frame);
    j.text("note", r.reached ? "" : "  (not reached up to this size)");
    j.line("  {label:%-28s} {lattice_size:%-18s} {samples:%10u} {error:%12.6g} {ns_per_eval:%9.1f} {frame:%10s}{note}");
    return j;
}

const char* const kHow =
    "how: for each kernel, the sample count was doubled from 4096 until the measured error met the\n"
    "target, then bisected four times between the last miss and the first hit (the error is taken to\n"
    "fall with resolution); ties in samples go to the lower error. Speed is the measured CPU cost of\n"
    "one reconstruction on that lattice (200000 points, best of 3); the frame is bccvol render's default\n"
    "view of that lattice (iso at mid-range, median of 3 frames, the faster of NN and LIN fetches) on\n"
    "this machine's GL renderer (--no-frame skips it).";

// The text: the table, then the choices and how they were made.
Report plan_report(const PlanArgs& a, const Function& f, const PlanResult& p, const PlanOptions& o,
                   std::vector<Report> rows, const std::vector<Frame>& frames, int fastest_frame,
                   const std::string& renderer) {
    Report t;
    t.literal(printf_string("target: %s error <= %g on %s (pad %d, %llu points per evaluation)", to_string(o.metric),
                            o.target, f.name, o.pad, (unsigned long long)o.eval_samples));
    t.literal(printf_string("  %-28s %-18s %10s %12s %9s %10s", "kernel", "lattice", "samples", "error", "ns/eval",
                            a.frame ? "ms/frame" : ""));
    t.list("rows", std::move(rows));
    if (p.fewest < 0) {
        t.literal(printf_string("no kernel reaches the target up to %.3g samples (--max-samples)", o.max_samples));
        return t;
    }
    const PlanRow& few = p.rows[p.fewest];
    const PlanRow& fast = p.rows[p.fastest];
    t.literal(printf_string("fewest samples: %s on %s (%llu samples)", label(few).c_str(), lattice_label(few).c_str(),
                            (unsigned long long)few.spec.sample_count()));
    t.literal(printf_string("fastest reconstruction: %s on %s (%.1f ns per evaluation on this CPU)", label(fast).c_str(),
                            lattice_label(fast).c_str(), fast.ns_per_eval));
    if (fastest_frame >= 0) {
        const PlanRow& ff = p.rows[fastest_frame];
        t.literal(printf_string("fastest frame: %s on %s (%.1f ms per %s frame, %s fetches, on %s)", label(ff).c_str(),
                                lattice_label(ff).c_str(), frames[fastest_frame].ms, a.image.c_str(),
                                to_string(frames[fastest_frame].fetch), renderer.c_str()));
    }
    return t.literal(kHow);
}

PlanOptions options(const PlanArgs& a) {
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
    return o;
}

void run(const PlanArgs& a) {
    const PlanOptions o = options(a);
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
    std::vector<Report> rows;
    for (std::size_t i = 0; i < p.rows.size(); ++i)
        rows.push_back(row_report(p, o, i, a.frame ? &frames : nullptr, int(i) == fastest_frame, renderer));
    if (!a.json) return print(plan_report(a, f, p, o, std::move(rows), frames, fastest_frame, renderer), false);
    for (const Report& r : rows) print(r, true);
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
    add_gl_options(*s, a->gl, GlUse::Shaders);
    s->add_flag("--json", a->json, "one JSON object per candidate");
    s->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
