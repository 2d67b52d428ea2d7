// bccvol resample (INPUT [--kernel K] [--filter point|lowpass] [--force] | --function F | --pattern P)
//                 [--filter least-squares --for K [--margin M] [--mask-above V] [--dense N]]
//                 --lattice cc|bcc (--size S | --samples-ratio R | --total-samples N) [--pad P]
//                 [--noise SIGMA --seed S] -o OUT.vdb
//         bccvol resample INPUT --like SCAN [--output-type T] [--compress] -o OUT.nii.gz (SCAN's grid and frame)
#include "commands.h"
#include "progress_line.h"
#include "open_volume.h"
#include "numeric_options.h"

#include <bccvol/functions/function.h>
#include <bccvol/io/format.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/io/vdb_transform.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/resample/least_squares.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/util/error.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

namespace bcc::cli {

namespace {

// Gaussian draws here stay within 9 sigma (the largest a 53-bit uniform gives Box-Muller),
// so sigma up to this leaves every noisy float sample finite, with 40x to spare.
constexpr double kMaxNoise = 1e36;

struct ResampleArgs {
    VolumeInput input{VolumeUse::Resample};
    std::string function, pattern, lattice = "cc", size, kernel = default_resample_kernel().name, box, output, filter,
        for_kernel, like, type;
    bool compress = false;
    const CLI::Option *kernel_opt = nullptr, *lattice_opt = nullptr, *pad_opt = nullptr;
    double ratio = 0, total = 0, noise = 0, margin = 0, mask_above = 0;
    // Least squares stops at 1e-4 of |A^T b| or 30 iterations, not the library's 1e-6 / 300:
    // the RMSE moves by 0.2% past it on the CT head, and each iteration costs about a
    // prefilter (docs/results/2026-12-25-least-squares.md, third round).
    int dense = 4, max_iterations = 30;
    double tolerance = 1e-4;
    unsigned long long seed = 1;
    int pad = kDefaultPad;
    bool quiet = false;
    const CLI::Option *ratio_opt = nullptr, *total_opt = nullptr, *margin_opt = nullptr, *mask_opt = nullptr,
                      *dense_opt = nullptr;
    bool least_squares() const { return filter == "least-squares"; }
};

void check_like_args(const ResampleArgs& a) {
    if (a.input.path.empty()) throw UsageError("--like SCAN resamples a volume: expected an INPUT file");
    if (!a.size.empty() || a.ratio_opt->count() || a.total_opt->count() || !a.box.empty() || a.lattice_opt->count() ||
        a.pad_opt->count())
        throw UsageError("--like SCAN takes SCAN's lattice, size, box and frame: expected none of --lattice, --size, "
                         "--samples-ratio, --total-samples, --box or --pad with it");
}

void check_args(const ResampleArgs& a, LatticeKind kind) {
    if (int(!a.input.path.empty()) + int(!a.function.empty()) + int(!a.pattern.empty()) != 1)
        throw UsageError("resample: expected exactly one source: an INPUT file, --function NAME or --pattern NAME");
    if (!a.type.empty()) check_output_type(a.type);
    if (!a.like.empty()) check_like_args(a);
    const bool ratio = a.ratio_opt->count() > 0, total = a.total_opt->count() > 0;
    if (a.like.empty() && int(!a.size.empty()) + int(ratio) + int(total) != 1)
        throw UsageError("resample: expected exactly one of --size, --samples-ratio or --total-samples");
    if (ratio && a.input.path.empty())
        throw UsageError("--samples-ratio is relative to a source volume; for --function or --pattern give --size or --total-samples");
    if (a.least_squares()) {
        if (a.for_kernel.empty())
            throw UsageError("--filter least-squares: expected --for K, the kernel whose coefficients to fit");
        if (!a.pattern.empty()) throw UsageError("--filter least-squares is for a volume or function source, not --pattern");
        if (a.dense_opt->count() && a.function.empty())
            throw UsageError("--dense is for a --function source (a volume source is fitted at its own grid points)");
        if (a.input.force) throw UsageError("--force does not apply to --filter least-squares (it fits the samples)");
    } else {
        for (const CLI::Option* o : {a.margin_opt, a.mask_opt, a.dense_opt})
            if (o->count()) throw UsageError(o->get_name() + " is for --filter least-squares");
        if (!a.for_kernel.empty()) throw UsageError("--for is for --filter least-squares");
    }
    if (!a.filter.empty() && !a.least_squares() && parse_filter(a.filter) == Filter::Lowpass && a.input.path.empty())
        throw UsageError("--filter lowpass is for a volume source: a function or pattern is sampled at every target "
                         "position as it is (expected --filter point or none)");
    check_output(a.output, kind);  // fail before the work, not after
    WriteOptions o;
    o.type = a.type;
    o.compress = a.compress;
    check_write_options(a.output, o);
}

// The kernel IN's coefficients are for; for samples, the registry's first kernel on IN's
// lattice that does not interpolate (resample prefilters the samples for it, as for the
// default, default_resample_kernel()).
const Kernel& like_kernel(const ResampleArgs& a, const Volume& src) {
    if (a.kernel_opt->count()) return find_kernel(a.kernel);
    if (!src.holds.is_samples()) return find_kernel(src.holds.kernel);
    for (const Kernel& k : kernels())
        if (k.lattice == src.spec.kind && !k.interpolating) return k;
    return find_kernel(a.kernel);
}

// SCAN's box in IN's box coordinates: the two frames must differ by a positive scale and a
// shift per axis (the same scan, or one resampled from it), so that the grid stays axis-aligned.
Box box_in_source(const Volume& scan, const Volume& src, const std::string& like) {
    const WorldFrame s = scan.frame.to_ras(), f = src.frame.to_ras();
    const Vec3 lo = f.inverse(s.apply(scan.spec.box.lo)), hi = f.inverse(s.apply(scan.spec.box.hi));
    for (int a = 0; a < 3; ++a) {
        Vec3 e{0, 0, 0};
        e[a] = scan.spec.box.hi[a] - scan.spec.box.lo[a];
        const Vec3 d = f.inverse(s.apply({scan.spec.box.lo[0] + e[0], scan.spec.box.lo[1] + e[1], scan.spec.box.lo[2] + e[2]}));
        for (int b = 0; b < 3; ++b)
            if (b != a && std::fabs(d[b] - lo[b]) > 1e-6 * std::fabs(hi[a] - lo[a]))
                throw Error("--like '" + like + "': its frame is rotated or permuted against the input's; expected "
                            "the same axes (scanner frames " + s.affine_string() + " and " + f.affine_string() + ")");
        if (!(hi[a] > lo[a]))
            throw Error("--like '" + like + "': its axis " + std::to_string(a) + " runs the other way from the "
                        "input's; expected the same axis directions");
    }
    return Box{lo, hi};
}

Volume resample_like(const ResampleArgs& a, WriteOptions& wo) {
    const Volume scan = read_volume(a.like);
    if (scan.spec.kind != LatticeKind::CC) throw Error("--like '" + a.like + "': expected a cc scan, given bcc");
    Volume src = read_volume(a.input.path);
    const Kernel& k = like_kernel(a, src);
    VolumeInput in = a.input;
    src = open_volume(in, k);
    LatticeSpec spec = scan.spec;
    spec.pad = 0;
    spec.box = box_in_source(scan, src, a.like);
    ResampleOptions o;
    o.filter = a.filter.empty() ? Filter::Auto : parse_filter(a.filter);
    o.force = a.input.force;
    o.progress = step_progress(a.quiet);
    o.source_name = a.input.path;
    Volume out = resample_volume(std::move(src), k, spec, o);
    out.spec.box = scan.spec.box;  // the same points, in SCAN's box coordinates
    out.frame = scan.frame;
    if (wo.type.empty()) {
        const std::string t = scan.stored.type;
        wo.type = t == "uint8" || t == "int16" || t == "uint16" ? t : "float32";
    }
    if (wo.type == scan.stored.type) {
        wo.slope = scan.stored.slope;
        wo.inter = scan.stored.inter;
    }
    return out;
}

// The target lattice over `box` from whichever sizing option was given; `source_samples`
// is what --samples-ratio is relative to.
// A VDB output's transform is checked here, before the work, not at write time.
LatticeSpec target_spec(const ResampleArgs& a, LatticeKind kind, const Box& box, double source_samples) {
    LatticeSpec s = !a.size.empty() ? parse_lattice_size(kind, a.size, box, a.pad)
                                    : size_for_ratio(kind, box, a.total_opt->count() ? a.total : a.ratio * source_samples, a.pad);
    const VolumeFormat* f = format_by_extension(a.output, true);
    if (f && std::strcmp(f->name, "VDB") == 0) check_vdb_transform(s, WorldFrame{}, a.output);
    return s;
}

Box box_or(const ResampleArgs& a, const Box& dflt) { return a.box.empty() ? dflt : Box::parse(a.box); }

Volume resample(const ResampleArgs& a, LatticeKind kind) {
    if (!a.pattern.empty()) {
        if (a.pattern != "coset-alternating")
            throw UsageError("unknown pattern '" + a.pattern + "' (expected coset-alternating)");
        return coset_alternating(target_spec(a, kind, box_or(a, Box{}), 0));
    }
    LeastSquaresOptions lo;
    if (a.margin_opt->count()) lo.margin = a.margin;
    if (a.mask_opt->count()) lo.mask_above = a.mask_above;
    lo.max_iterations = a.max_iterations;
    lo.tolerance = a.tolerance;
    lo.progress = step_progress(a.quiet);
    if (!a.function.empty()) {
        const Function& f = find_function(a.function);
        if (a.least_squares())
            return least_squares_function(f, find_kernel(a.for_kernel), target_spec(a, kind, box_or(a, f.box), 0), a.dense,
                                          lo, nullptr);
        return resample_function(f, target_spec(a, kind, box_or(a, f.box), 0), step_progress(a.quiet));
    }
    const Kernel& k = find_kernel(a.kernel);
    Volume src = open_volume(a.input, k);
    const LatticeSpec spec = target_spec(a, kind, box_or(a, src.spec.box), double(src.spec.sample_count()));
    if (a.least_squares()) return least_squares_volume(src, k, find_kernel(a.for_kernel), spec, lo, a.input.path, nullptr);
    ResampleOptions o;
    o.filter = a.filter.empty() ? Filter::Auto : parse_filter(a.filter);
    o.force = a.input.force;
    o.progress = step_progress(a.quiet);
    o.source_name = a.input.path;
    return resample_volume(std::move(src), k, spec, o);
}

void run(const ResampleArgs& a) {
    const LatticeKind kind = a.like.empty() ? parse_lattice(a.lattice) : LatticeKind::CC;
    check_args(a, kind);
    WriteOptions wo;
    wo.type = a.type;
    wo.compress = a.compress;
    Volume out = a.like.empty() ? resample(a, kind) : resample_like(a, wo);
    if (a.noise != 0) {
        add_white_noise(out, a.noise, a.seed);
        // The range of --noise keeps sigma times any draw finite; a sample near the float
        // limit could still overflow, and no file gets an Inf it was not asked for.
        if (!a.input.allow_nonfinite) check_finite(out, a.output, "--noise " + number_text(a.noise) + " took samples past the float range");
    }
    const std::uint64_t clamped = write_output(out, a.output, wo, a.quiet);
    if (clamped)  // reported even with --quiet: values were changed
        std::fprintf(stderr, "bccvol: warning: %s: %llu samples clamped to the %s range\n", a.output.c_str(),
                     (unsigned long long)clamped, wo.type.c_str());
    if (a.quiet) return;
    std::fprintf(stderr, "wrote %s: %s %s, %llu samples (%llu stored with pad %d)\n", a.output.c_str(),
                 to_string(out.spec.kind), out.spec.size_string().c_str(), (unsigned long long)out.spec.sample_count(),
                 (unsigned long long)out.spec.stored_count(), out.spec.pad);
    auto filter = out.meta.find("bccvol:filter"), rec = out.meta.find("bccvol:reconstruction");
    if (filter != out.meta.end() && rec != out.meta.end())
        std::fprintf(stderr, "  filter %s; %s\n", filter->second.c_str(), rec->second.c_str());
}

}  // namespace

void add_resample(CLI::App& app) {
    auto a = std::make_shared<ResampleArgs>();
    auto* s = app.add_subcommand("resample", "sample an analytic function, or resample a CC or BCC volume, onto a CC or BCC lattice");
    add_volume_input(*s, a->input, "source volume, cc or bcc", false);
    s->add_option("-f,--function", a->function, "analytic source: " + function_names());
    a->lattice_opt = s->add_option("-l,--lattice", a->lattice, "target lattice: cc or bcc")->capture_default_str();
    s->add_option("--pattern", a->pattern, "lattice pattern source: coset-alternating (bcc: primary 1, secondary 0)");
    s->add_option("-s,--size", a->size, "target size: cc n or nx x ny x nz; bcc paper notation nx x ny x nz (nz even)");
    a->ratio_opt = s->add_option("--samples-ratio", a->ratio,
                                 "instead of --size, for a volume source: target samples / source samples (e.g. 0.7)")
                       ->check(real_in(0, Bound::Open, 64, Bound::Closed));
    a->total_opt = s->add_option("--total-samples", a->total,
                                 "instead of --size, for any source: the lattice with about N samples (cc n^3 or bcc "
                                 "nx x ny x nz, the same spacing on every axis, as --samples-ratio picks)")
                       ->type_name("N")
                       ->check(real_in(8, Bound::Closed, 0, Bound::None, "samples"));
    a->pad_opt = s->add_option("-p,--pad", a->pad, "extra samples of the source on every side of each coset")
        ->capture_default_str()
        ->check(integer_in(0, 64, "samples"));
    a->kernel_opt = s->add_option("-k,--kernel", a->kernel,
                  "kernel reconstructing a volume source, on its lattice (samples are prefiltered for a kernel that "
                  "does not interpolate, unless --force): " + kernel_names())
        ->capture_default_str();
    s->add_option("--filter", a->filter,
                  "volume source: point (sample the reconstruction) or lowpass (first remove what the target's "
                  "Nyquist zone cannot hold); default lowpass when the target has fewer samples per unit volume "
                  "than the source, else point")
        ->type_name("point|lowpass|least-squares");
    s->add_option("--for", a->for_kernel,
                  "--filter least-squares: the kernel on the target lattice whose coefficients minimise the squared "
                  "error at the source's grid points in eval --reference's region: " + kernel_names());
    a->margin_opt = s->add_option("--margin", a->margin,
                                  "--filter least-squares: world distance cut from every face of the target's box "
                                  "(default: as eval --reference, the kernel's support plus one source spacing; 0 for a function)")
                        ->check(real_in(0, Bound::Closed, 0, Bound::None, "world units"));
    a->mask_opt = s->add_option("--mask-above", a->mask_above,
                                "--filter least-squares: fit only source points whose value is >= V (as eval --reference)")
                      ->type_name("V");
    a->dense_opt = s->add_option("--dense", a->dense,
                                 "--filter least-squares with --function: fit its samples on a cc grid N times the "
                                 "target's resolution per axis")
                       ->capture_default_str()
                       ->check(integer_in(1, 16, "per axis"));
    s->add_option("--max-iterations", a->max_iterations, "--filter least-squares: the conjugate gradients' iteration cap")
        ->capture_default_str()
        ->check(integer_in(0, 100000, "iterations"));
    s->add_option("--tolerance", a->tolerance,
                  "--filter least-squares: stop when the normal equations' residual is this fraction of |A^T b|")
        ->capture_default_str()
        ->check(real_in(0, Bound::Open, 1, Bound::Open));
    s->add_option("--box", a->box, "world box 'x0 y0 z0 x1 y1 z1' (default: the function's, the source's, or -1..1 for a pattern)");
    s->add_option("--noise", a->noise, "add Gaussian white noise of this standard deviation to every sample")
        ->check(real_in(0, Bound::Closed, kMaxNoise, Bound::Closed));
    s->add_option("--seed", a->seed, "seed of the noise")->capture_default_str()->check(unsigned_in(0));
    s->add_option("--like", a->like,
                  "target = this scan's grid (lattice, size, box, world frame) and, unless --output-type, its sample type; "
                  "the kernel is the one INPUT's coefficients are for (for samples, the first non-interpolating "
                  "kernel on INPUT's lattice, prefiltered for)")
        ->type_name("SCAN");
    s->add_option("--output-type", a->type,
                  "sample type of the output (.nrrd, .nii; .vdb keeps float grids of the rounded values): rounded and "
                  "clamped, the clamped count reported; "
                  "default float32 (with --like: the scan's)")
        ->type_name(output_type_names());
    s->add_flag("--compress", a->compress, "NRRD: gzip encoding; VDB: OpenVDB's zlib compression (.nii.gz compresses by name)");
    s->add_option("-o,--output", a->output, "output volume " + writable_formats())->required();
    s->add_flag("-q,--quiet", a->quiet, "no progress or summary on stderr");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
