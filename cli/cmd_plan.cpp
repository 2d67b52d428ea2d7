// bccvol plan --target-error E [--metric l1|l2|rmse|max|psnr] [--function F | --reference SCAN]:
// which lattice, kernel and resolution reach an error with the fewest samples, which
// reconstructs fastest on the CPU, which renders the fastest frame, and how many samples
// BCC needs at that error against CC.
#include "commands.h"
#include "gl_options.h"
#include "numeric_options.h"
#include "progress_line.h"
#include "report.h"

#include <bccvol/eval/plan.h>
#include <bccvol/eval/plan_frames.h>
#include <bccvol/gl/frame_timer_gl.h>
#include <bccvol/io/format.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/progress.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

namespace bcc::cli {

namespace {

// The timed frame's side: a benchmark frame, not an image anyone keeps.
constexpr int kMaxPlanImage = 4096;

struct PlanArgs {
    double target = 0;
    std::string metric = "l2", function = "ml";
    unsigned long long samples = 20000, seed = 1;
    int pad = kDefaultPad;
    double max_samples = 16.8e6;
    bool json = false, quiet = false, frame = true, least_squares = true;
    int ls_iterations = PlanOptions{}.least_squares_iterations, dense = PlanOptions{}.least_squares_dense;
    GlArgs gl;
    std::string image = "256x256";
    // --reference: the scan, how it is reconstructed onto the candidates (resample's
    // default kernel), and how each candidate is measured against it.
    std::string reference, source_kernel = default_resample_kernel().name;
    unsigned long long points = 200000;
    double margin = 0, mask_above = 0;
    const CLI::Option *function_opt = nullptr, *samples_opt = nullptr, *max_opt = nullptr, *margin_opt = nullptr,
                      *mask_opt = nullptr, *points_opt = nullptr, *source_kernel_opt = nullptr, *dense_opt = nullptr;
};

std::string label(const PlanRow& r) { return candidate_label(r); }
std::string lattice_label(const PlanRow& r) { return std::string(to_string(r.spec.kind)) + " " + r.spec.size_string(); }

// The samples at the target error, or why there is no such number.
std::string at_target_text(const PlanRow& r) {
    if (std::isfinite(r.samples_at_target)) return printf_string("%.0f", r.samples_at_target);
    return r.reached ? "(met at the first size)" : "(not reached)";
}

// One candidate: a JSON line of its own, a row of the text table.
Report row_report(const PlanResult& p, const PlanOptions& o, std::size_t i, const PlanFrames* frames) {
    const PlanRow& r = p.rows[i];
    Report j;
    j.add("kernel", r.kernel->name).add("prefiltered", r.prefiltered).add("method", method_string(r));
    j.add("reached", r.reached);
    j.add("lattice", to_string(r.spec.kind)).add("size", r.spec.size_string());
    j.add("samples", (unsigned long long)r.spec.sample_count()).add("metric", to_string(o.metric));
    j.add("error", r.error).add("target", o.target).add("ns_per_eval", r.ns_per_eval);
    j.add("fewest_samples", p.fewest == int(i)).add("fastest", p.fastest == int(i));
    j.add("lattices_tried", r.lattices_tried).add("samples_at_target", r.samples_at_target);
    j.add("untouched", r.untouched);
    if (r.least_squares) j.add("least_squares", true).add("searched_up_to", r.searched_up_to);
    for (const EqualError& e : p.pairs)
        if (e.bcc == int(i)) j.add("compared_with", label(p.rows[e.cc])).add("bcc_over_cc", e.ratio);
    if (p.best.bcc == int(i) || p.best.cc == int(i))
        j.add(p.best.bcc == int(i) ? "best_bcc" : "best_cc", true).add("best_bcc_over_cc", p.best.ratio);
    std::string frame;
    if (frames && frames->rows[i].timed) {
        const PlanFrame& f = frames->rows[i];
        j.add("ms_per_frame", f.ms).add("frame_fetch", to_string(f.fetch));
        j.add("fastest_frame", frames->fastest == int(i)).add("gl_renderer", frames->renderer);
        frame = printf_string("%.1f (%s)", f.ms, to_string(f.fetch));
    }
    j.text("label", label(r)).text("lattice_size", lattice_label(r)).text("frame", frame);
    j.text("at_target", at_target_text(r));
    j.text("note", r.reached ? "" : "  (not reached up to this size)");
    j.line("  {label:%-32s} {lattice_size:%-18s} {samples:%10u} {error:%12.6g} {at_target:%12s} {ns_per_eval:%9.1f} "
           "{frame:%10s}{note}");
    return j;
}

const char* const kHowFunction =
    "how: for each kernel, the sample count was doubled from 4096 until the measured error met the\n"
    "target, then bisected four times between the last miss and the first hit (the error is taken to\n"
    "fall with resolution); ties in samples go to the lower error.";
const char* const kHowScan =
    "how: every candidate lattice is made from the scan as bccvol resample makes it (the resample kernel;\n"
    "a low-pass to the lattice's Nyquist zone when it is coarser than the scan, then the kernel's\n"
    "prefilter), prefiltered or quasi-interpolated where the row says so, and measured against the\n"
    "scan at its own grid points inside the box less the margin (eval --reference). For each kernel the\n"
    "sample count was doubled from 4096 until the error met the target, then bisected four times between\n"
    "the last miss and the first hit (the error is taken to fall with resolution); the lattices of the\n"
    "doubling are shared by every kernel of a lattice. Ties in samples go to the better error.";
const char* const kHowCommon =
    "candidates: every kernel on the samples; prefiltered (the exact prefilter, default epsilon and precision) where it\n"
    "does not interpolate; quasi-interpolated (prefilter --method quasi, its default filter) where it has a\n"
    "quasi filter; least squares (resample --filter least-squares --for K) for every kernel, searched after\n"
    "the others and only up to the fewest samples another candidate of its lattice needs (beyond that it can\n"
    "be neither its lattice's best nor the pick), each fit capped at --least-squares-iterations; a least-squares\n"
    "candidate is compared at equal error with its CC counterpart's least-squares one.\n"
    "'at target' is the sample count at exactly the target error, interpolated log-log (PSNR: linear in\n"
    "dB) between the last miss and the first hit; BCC/CC compares those counts. Speed is the measured CPU\n"
    "cost of one reconstruction on that lattice (200000 points, best of 3); the frame is bccvol render's\n"
    "default view of that lattice (iso at mid-range, median of 3 frames, the faster of NN and LIN fetches)\n"
    "on this machine's GL renderer (--no-frame skips it). The fastest reconstruction and frame are chosen among\n"
    "the candidates that meet the target, never the scan's own samples on its own grid (that is no conversion).\n"
    "The pick is the candidate with the fewest samples; its commands, pasted, make it and print its error.";

// BCC against CC at the target error: each BCC candidate against its registry counterpart,
// then the best of each lattice.
void add_equal_error(Report& t, const PlanResult& p) {
    t.literal("BCC/CC samples at the target error (BCC samples at target / CC samples at target):");
    for (const EqualError& e : p.pairs)
        t.literal(printf_string("  %-32s vs %-32s %s", label(p.rows[e.bcc]).c_str(), label(p.rows[e.cc]).c_str(),
                                std::isfinite(e.ratio) ? printf_string("%.3f", e.ratio).c_str() : "n/a (not bracketed)"));
    if (p.best.bcc >= 0 && p.best.cc >= 0)
        t.literal(printf_string("BCC/CC sample ratio at equal error: %.3f (%s, %.0f samples, against %s, %.0f samples)",
                                p.best.ratio, label(p.rows[p.best.bcc]).c_str(), p.rows[p.best.bcc].samples_at_target,
                                label(p.rows[p.best.cc]).c_str(), p.rows[p.best.cc].samples_at_target));
    else
        t.literal("BCC/CC sample ratio at equal error: n/a (a lattice has no candidate whose search bracketed the target)");
}

// A word the shell passes through unchanged, quoted when it needs to be.
std::string shell_word(const std::string& w) {
    if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:,+") ==
                          std::string::npos)
        return w;
    std::string q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The shortest text that reads back as x exactly.
std::string exact_number(double x) {
    for (int digits = 6; digits < 17; ++digits) {
        const std::string t = printf_string("%.*g", digits, x);
        if (std::strtod(t.c_str(), nullptr) == x) return t;
    }
    return printf_string("%.17g", x);
}

// The commands that make row r as plan made it and measure it as plan measured it: the
// same lattice (size, pad), the same resample kernel, prefilter (default epsilon) or quasi
// filter, and the same points, seed, margin and mask. Pasted, eval prints plan's error.
std::vector<std::string> pick_commands(const PlanArgs& a, const PlanOptions& o, const PlanRow& r) {
    const std::string samples = "plan-pick-samples.vdb", coefs = "plan-pick.vdb";
    const bool made = r.prefiltered || r.quasi || r.least_squares;
    const std::string lattice = printf_string("--lattice %s --size %s --pad %d", to_string(r.spec.kind),
                                              r.spec.size_string().c_str(), r.spec.pad);
    std::vector<std::string> out;
    if (r.least_squares) {
        // resample fits in one step, over the region eval measures: the same margin and mask.
        std::string ls = printf_string(" --filter least-squares --for %s --max-iterations %d", r.kernel->name,
                                       o.least_squares_iterations);
        if (a.reference.empty()) {
            out.push_back("bccvol resample --function " + shell_word(a.function) + " " + lattice + ls +
                          printf_string(" --dense %d", o.least_squares_dense) + " -o " + coefs);
        } else {
            if (a.margin_opt->count()) ls += " --margin " + exact_number(a.margin);
            if (a.mask_opt->count()) ls += " --mask-above " + exact_number(a.mask_above);
            out.push_back("bccvol resample " + shell_word(a.reference) + " " + lattice + " --kernel " + a.source_kernel + ls +
                          " -o " + coefs);
        }
    } else if (a.reference.empty())
        out.push_back("bccvol resample --function " + shell_word(a.function) + " " + lattice + " -o " + samples);
    else
        out.push_back("bccvol resample " + shell_word(a.reference) + " " + lattice + " --kernel " + a.source_kernel + " -o " +
                      samples);
    if (made && !r.least_squares)
        out.push_back("bccvol prefilter " + samples + " --kernel " + r.kernel->name +
                      (r.quasi ? std::string(" --method quasi --filter ") + r.quasi->name : std::string()) + " -o " + coefs);
    std::string eval = "bccvol eval " + (made ? coefs : samples) + " --kernel " + r.kernel->name;
    if (a.reference.empty()) {
        eval += printf_string(" --function %s --samples %llu --seed %llu", shell_word(a.function).c_str(),
                              (unsigned long long)o.eval_samples, (unsigned long long)o.seed);
    } else {
        eval += printf_string(" --reference %s --points %llu --seed %llu", shell_word(a.reference).c_str(), a.points,
                              (unsigned long long)o.seed);
        if (a.margin_opt->count()) eval += " --margin " + exact_number(a.margin);
        if (a.mask_opt->count()) eval += " --mask-above " + exact_number(a.mask_above);
    }
    out.push_back(eval);
    return out;
}

// Why the pick: what it meets, against what, and what it saves.
std::string pick_reason(const PlanResult& p, const PlanOptions& o, const PlanRow& r, double source_samples) {
    int met = 0;
    for (const PlanRow& x : p.rows) met += x.reached;
    std::string s = printf_string("pick: %s on %s: %s %.17g %s %g with %llu samples, the fewest of the %d candidates "
                                  "that meet the target",
                                  label(r).c_str(), lattice_label(r).c_str(), to_string(o.metric), r.error,
                                  higher_is_better(o.metric) ? ">=" : "<=", o.target,
                                  (unsigned long long)r.spec.sample_count(), met);
    if (source_samples > 0)
        s += printf_string(" (%.3g of the scan's %.0f samples)", double(r.spec.sample_count()) / source_samples,
                           source_samples);
    return s;
}

// The text: the table, then the choices and how they were made.
Report plan_report(const PlanArgs& a, const PlanSource& src, const PlanResult& p, const PlanOptions& o,
                   std::vector<Report> rows, const PlanFrames& frames, double source_samples) {
    Report t;
    const std::string per_eval = a.reference.empty()
                                     ? printf_string("%llu points per evaluation", (unsigned long long)o.eval_samples)
                                     : printf_string("at most %llu of its grid points per evaluation", a.points);
    t.literal(printf_string("target: %s %s %g on %s (pad %d, %s)", to_string(o.metric),
                            higher_is_better(o.metric) ? ">=" : "<=", o.target, src.describe().c_str(), o.pad,
                            per_eval.c_str()));
    t.literal(printf_string("  %-32s %-18s %10s %12s %12s %9s %10s", "kernel", "lattice", "samples", "error",
                            "at target", "ns/eval", a.frame ? "ms/frame" : ""));
    t.list("rows", std::move(rows));
    if (p.fewest < 0) {
        t.literal(printf_string("no kernel reaches the target up to %.3g samples (--max-samples)", o.max_samples));
        return t;
    }
    const PlanRow& few = p.rows[p.fewest];
    t.literal(pick_reason(p, o, few, source_samples));
    t.literal("  to make it and measure it (eval prints the error above):");
    for (const std::string& c : pick_commands(a, o, few)) t.literal("    " + c);
    t.literal(printf_string("fewest samples: %s on %s (%llu samples)", label(few).c_str(), lattice_label(few).c_str(),
                            (unsigned long long)few.spec.sample_count()));
    if (p.fastest >= 0) {
        const PlanRow& fast = p.rows[p.fastest];
        t.literal(printf_string("fastest reconstruction: %s on %s (%.1f ns per evaluation on this CPU)",
                                label(fast).c_str(), lattice_label(fast).c_str(), fast.ns_per_eval));
    } else {
        t.literal("fastest reconstruction: none but the untouched scan meets the target");
    }
    if (frames.fastest >= 0) {
        const PlanRow& ff = p.rows[frames.fastest];
        const PlanFrame& f = frames.rows[frames.fastest];
        t.literal(printf_string("fastest frame: %s on %s (%.1f ms per %s frame, %s fetches, on %s)", label(ff).c_str(),
                                lattice_label(ff).c_str(), f.ms, a.image.c_str(), to_string(f.fetch),
                                frames.renderer.c_str()));
    }
    add_equal_error(t, p);
    t.literal(a.reference.empty() ? kHowFunction : kHowScan);
    return t.literal(kHowCommon);
}

// --reference replaces --function and --samples; its own options need it.
void check_args(const PlanArgs& a) {
    if (a.reference.empty()) {
        for (const CLI::Option* o : {a.margin_opt, a.mask_opt, a.points_opt, a.source_kernel_opt})
            if (o->count()) throw UsageError(o->get_name() + " is for --reference SCAN: expected --reference with it");
        return;
    }
    if (a.dense_opt->count())
        throw UsageError("--dense is for --function (the sampling least squares fits): expected no --dense with --reference");
    if (a.function_opt->count())
        throw UsageError("--function and --reference are two sources: expected one of them, given both");
    if (a.samples_opt->count())
        throw UsageError("--samples counts random points for --function; with --reference give --points N");
    if (a.points == 0) throw UsageError("--points: expected at least 1, given 0");
}

PlanOptions options(const PlanArgs& a) {
    check_args(a);
    PlanOptions o;
    o.target = a.target;
    o.metric = parse_metric(a.metric);
    o.eval_samples = a.samples;
    o.seed = a.seed;
    o.pad = a.pad;
    o.max_samples = a.max_samples;
    o.least_squares = a.least_squares;
    o.least_squares_iterations = a.ls_iterations;
    o.least_squares_dense = a.dense;
    // The largest lattice tried must fit before the search, not after it (issue 17: 1e308
    // searched for 39 s at 3.85 GB first).
    if (a.max_opt->count())
        require_memory(8.0 * a.max_samples, "plan --max-samples " + printf_string("%.3g", a.max_samples),
                       "its largest lattice, 4 B a sample and as much again for the file's copy");
    // Every usage check before the search, which takes seconds to minutes.
    if (a.frame) {
        parse_image_size(a.image, "--image", kMaxPlanImage);
        parse_gl_backend(a.gl.backend);
    }
    if (!a.reference.empty()) find_kernel(a.source_kernel);
    return o;
}

// source_samples: the scan's sample count (0 for a function), for the pick's saving.
void run_plan(const PlanArgs& a, const PlanSource& src, PlanOptions o, double source_samples) {
    ProgressLine line("plan", "candidates", a.quiet);
    o.progress = &line;
    const PlanResult p = plan(src, o);
    line.end();
    o.progress = nullptr;
    PlanFrames frames;
    frames.rows.resize(p.rows.size());
    if (a.frame) {
        GlContext context = open_gl(a.gl);
        GlFrameTimer timer(std::move(context), shader_library(a.gl));
        PlanFrameOptions fo;
        std::tie(fo.width, fo.height) = parse_image_size(a.image, "--image", kMaxPlanImage);
        ProgressLine frame_line("plan: frames", "frames", a.quiet);
        fo.progress = &frame_line;
        frames = time_plan_frames(src, p, o, timer, fo);
    }
    std::vector<Report> rows;
    for (std::size_t i = 0; i < p.rows.size(); ++i) rows.push_back(row_report(p, o, i, a.frame ? &frames : nullptr));
    if (!a.json) return print(plan_report(a, src, p, o, std::move(rows), frames, source_samples), false);
    for (const Report& r : rows) print(r, true);
}

void run(const PlanArgs& a) {
    PlanOptions o = options(a);
    if (a.reference.empty()) return run_plan(a, FunctionSource(find_function(a.function), o.eval_samples, o.seed), o, 0);
    const Kernel& k = find_kernel(a.source_kernel);
    const Volume scan = read_volume(a.reference);
    ReferenceOptions ro;
    if (a.margin_opt->count()) ro.margin = a.margin;
    if (a.mask_opt->count()) ro.mask_above = a.mask_above;
    ro.points = a.points;
    ro.seed = a.seed;
    if (ro.margin && !(*ro.margin >= 0)) throw UsageError("--margin: expected a world distance >= 0");
    // No lattice beyond the scan's own sample count unless asked: that stores more than the scan.
    if (!a.max_opt->count()) o.max_samples = std::max(4096.0, double(scan.spec.sample_count()));
    const ScanSource src(scan, a.reference, k, ro);
    run_plan(a, src, o, double(scan.spec.sample_count()));
}

}  // namespace

void add_plan(CLI::App& app) {
    auto a = std::make_shared<PlanArgs>();
    auto* s = app.add_subcommand("plan", "the lattice, kernel and resolution that reach an error most cheaply");
    s->add_option("-e,--target-error", a->target, "the error to reach")->required()->check(real_in(0, Bound::Open, 0, Bound::None));
    s->add_option("-m,--metric", a->metric,
                  "l1 (mu_1), l2 (mu_2, the mean squared error), rmse, max, or psnr (--reference; higher is better)")
        ->capture_default_str();
    a->function_opt =
        s->add_option("-f,--function", a->function, "analytic function: " + function_names())->capture_default_str();
    a->samples_opt =
        s->add_option("-n,--samples", a->samples, "--function: random points per evaluation")
            ->capture_default_str()
            ->check(unsigned_in(1, 1'000'000'000, "points"));
    s->add_option("--seed", a->seed, "seed of the points (--function) or of the subset (--reference)")
        ->capture_default_str()
        ->check(unsigned_in(0));
    s->add_option("-r,--reference", a->reference,
                  "instead of --function: a cc scan (" + readable_formats(false) +
                      "); every candidate is made from it and measured against it");
    a->source_kernel_opt = s->add_option("--resample-kernel", a->source_kernel,
                                         "--reference: the kernel that reconstructs the scan onto each candidate")
                               ->capture_default_str();
    a->points_opt = s->add_option("--points", a->points,
                                  "--reference: scan grid points per evaluation, a seeded random subset")
                        ->capture_default_str()
                        ->check(unsigned_in(1, 1'000'000'000, "points"));
    a->margin_opt = s->add_option("--margin", a->margin,
                                  "--reference: world distance cut from each face (default: as eval --reference)")
                        ->check(real_in(0, Bound::Closed, 0, Bound::None, "world units"));
    a->mask_opt = s->add_option("--mask-above", a->mask_above, "--reference: only scan points with a value >= T")
                      ->check(finite_real());
    s->add_option("-p,--pad", a->pad, "padding of every lattice tried")
        ->capture_default_str()
        ->check(integer_in(0, 64, "samples"));
    a->max_opt = s->add_option("--max-samples", a->max_samples,
                               "the largest lattice tried (--reference: default the scan's sample count)")
                     ->capture_default_str()
                     ->check(real_in(4096, Bound::Closed, 0, Bound::None, "samples"));
    s->add_flag("!--no-least-squares", a->least_squares,
                "no least-squares candidates (each costs several fits; they are searched only up to the fewest samples "
                "another candidate of their lattice needs)");
    s->add_option("--least-squares-iterations", a->ls_iterations,
                  "the conjugate gradients' cap per least-squares fit (resample --max-iterations; with --reference the "
                  "exact separable solve of a cc tensor kernel needs none)")
        ->capture_default_str()
        ->check(integer_in(0, 100000, "iterations"));
    a->dense_opt = s->add_option("--dense", a->dense,
                                 "--function: least squares fits its cc sampling N times each lattice's resolution "
                                 "per axis (resample --dense)")
                       ->capture_default_str()
                       ->check(integer_in(1, 16, "per axis"));
    s->add_flag("!--no-frame", a->frame, "skip the rendered-frame timing (no GL needed)");
    s->add_option("--image", a->image, "image size of the timed frame, WxH")->capture_default_str();
    add_gl_options(*s, a->gl, GlUse::Shaders);
    s->add_flag("--json", a->json, "one JSON object per candidate");
    s->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
