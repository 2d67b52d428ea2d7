// bccvol resample (INPUT [--kernel K] | --function F | --pattern P) --lattice cc|bcc
//                 (--size S | --samples-ratio R) [--pad P] [--noise SIGMA --seed S] -o OUT.vdb
#include "commands.h"

#include <functions/function.h>
#include <io/raw.h>
#include <io/volume_file.h>
#include <kernels/kernel.h>
#include <resample/resample.h>
#include <util/error.h>

#include <cstdio>
#include <memory>

namespace bcc::cli {

namespace {

struct ResampleArgs {
    std::string input, function, pattern, lattice = "cc", size, kernel = "cc-tricubic", box, output;
    double ratio = 0, noise = 0;
    unsigned long long seed = 1;
    int pad = 0;
    bool quiet = false, allow_nonfinite = false;
    std::string dims, type, spacing, endian = "little";
};

void run(const ResampleArgs& a) {
    const LatticeKind kind = parse_lattice(a.lattice);
    if (int(!a.input.empty()) + int(!a.function.empty()) + int(!a.pattern.empty()) != 1)
        throw UsageError("resample: expected exactly one source: an INPUT file, --function NAME or --pattern NAME");
    if (a.size.empty() == (a.ratio == 0))
        throw UsageError("resample: expected exactly one of --size or --samples-ratio");
    if (a.ratio < 0 || a.ratio > 64) throw UsageError("--samples-ratio: expected 0 < R <= 64, given " + std::to_string(a.ratio));
    if (a.pad < 0 || a.pad > 64) throw UsageError("--pad: expected 0..64, given " + std::to_string(a.pad));
    check_output(a.output);  // fail before the work, not after

    Volume out;
    if (!a.pattern.empty()) {
        if (a.pattern != "coset-alternating")
            throw UsageError("unknown pattern '" + a.pattern + "' (expected coset-alternating)");
        if (a.size.empty()) throw UsageError("--pattern: expected --size");
        out = coset_alternating(parse_lattice_size(kind, a.size, a.box.empty() ? Box{} : Box::parse(a.box), a.pad));
    } else if (!a.function.empty()) {
        const Function& f = find_function(a.function);
        const Box box = a.box.empty() ? f.box : Box::parse(a.box);
        if (a.size.empty())
            throw UsageError("--samples-ratio is relative to a source volume; for --function give --size");
        const LatticeSpec spec = parse_lattice_size(kind, a.size, box, a.pad);
        out = resample_function(f, spec, a.quiet);
    } else {
        std::unique_ptr<RawLayout> raw;
        if (!a.dims.empty() || !a.type.empty()) {
            if (a.dims.empty() || a.type.empty()) throw UsageError("raw input: expected both --dims and --type");
            raw = std::make_unique<RawLayout>(parse_raw_layout(a.dims, a.type, a.spacing.empty() ? "1" : a.spacing, a.endian));
        }
        const Volume src = read_volume(a.input, raw.get());
        if (!a.allow_nonfinite) check_finite(src, a.input);
        const Kernel& k = find_kernel(a.kernel);
        check_lattice(k, src.spec, "'" + a.input + "'");
        const Box box = a.box.empty() ? src.spec.box : Box::parse(a.box);
        const LatticeSpec spec = a.size.empty() ? size_for_ratio(kind, box, a.ratio * double(src.spec.sample_count()), a.pad)
                                                : parse_lattice_size(kind, a.size, box, a.pad);
        out = resample_volume(src, k, spec, a.quiet);
    }
    if (a.noise != 0) add_white_noise(out, a.noise, a.seed);
    out.meta["bccvol:coefficients"] = "samples";
    write_output(out, a.output);
    if (!a.quiet)
        std::fprintf(stderr, "wrote %s: %s %s, %llu samples (%llu stored with pad %d)\n", a.output.c_str(),
                     to_string(out.spec.kind), out.spec.size_string().c_str(),
                     (unsigned long long)out.spec.sample_count(), (unsigned long long)out.spec.stored_count(),
                     out.spec.pad);
}

}  // namespace

void add_resample(CLI::App& app) {
    auto a = std::make_shared<ResampleArgs>();
    auto* s = app.add_subcommand("resample", "sample an analytic function, or resample a CC volume, onto a CC or BCC lattice");
    s->add_option("input", a->input, "source CC volume (.vdb, .nrrd, .nhdr, or raw with --dims/--type)");
    s->add_option("-f,--function", a->function, "analytic source: " + function_names());
    s->add_option("-l,--lattice", a->lattice, "target lattice: cc or bcc")->capture_default_str();
    s->add_option("--pattern", a->pattern, "lattice pattern source: coset-alternating (bcc: primary 1, secondary 0)");
    s->add_option("-s,--size", a->size, "target size: cc n or nx x ny x nz; bcc paper notation nx x ny x nz (nz even)");
    s->add_option("--samples-ratio", a->ratio, "instead of --size: target samples / source samples (e.g. 0.7)");
    s->add_option("-p,--pad", a->pad, "extra samples of the source on every side of each coset")->capture_default_str();
    s->add_option("-k,--kernel", a->kernel, "CC kernel reconstructing a volume source")->capture_default_str();
    s->add_option("--box", a->box, "world box 'x0 y0 z0 x1 y1 z1' (default: the function's or the source's)");
    s->add_option("--dims", a->dims, "raw input: dimensions, e.g. 256x256x108");
    s->add_option("--type", a->type, "raw input: int8 uint8 int16 uint16 int32 uint32 float32 float64");
    s->add_option("--spacing", a->spacing, "raw input: spacing 'sx,sy,sz' or one number");
    s->add_option("--endian", a->endian, "raw input: little or big")->capture_default_str();
    s->add_option("--noise", a->noise, "add Gaussian white noise of this standard deviation to every sample");
    s->add_option("--seed", a->seed, "seed of the noise")->capture_default_str();
    s->add_flag("--allow-nonfinite", a->allow_nonfinite, "accept NaN/Inf samples in the source");
    s->add_option("-o,--output", a->output, "output volume (.vdb; .nrrd for cc)")->required();
    s->add_flag("-q,--quiet", a->quiet, "no progress or summary on stderr");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
