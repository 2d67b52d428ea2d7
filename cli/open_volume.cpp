#include "open_volume.h"

#include <bccvol/io/format.h>
#include <bccvol/io/raw.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/kernels/coefficients.h>
#include <bccvol/util/error.h>

#include <memory>

namespace bcc::cli {

namespace {

bool allows_nonfinite(VolumeUse u) { return u != VolumeUse::Prefilter; }

const char* nonfinite_hint(VolumeUse u) {
    return allows_nonfinite(u) ? kAllowNonfiniteHint
                               : "the prefilter would spread a NaN or Inf over every coefficient";
}

// Whose reconstruction --kernel names, for a lattice mismatch: resample's kernel reads the
// source, not the target, which a user can easily take it for.
std::string kernel_role(VolumeUse u) {
    switch (u) {
        case VolumeUse::Resample: return "--kernel names the kernel that reconstructs the source, on its lattice";
        case VolumeUse::Prefilter: return "--kernel names the kernel the coefficients are for, on the input's lattice";
        case VolumeUse::Reconstruct: break;
    }
    return "--kernel names the kernel that reconstructs the input volume, on its lattice";
}

}  // namespace

CLI::Option* add_volume_input(CLI::App& s, VolumeInput& in, const std::string& what, bool required) {
    CLI::Option* o = s.add_option("input", in.path, what + " (" + readable_formats(in.use == VolumeUse::Resample) + ")");
    if (required) o->required();
    if (in.use == VolumeUse::Resample) {
        s.add_option("--dims", in.dims, "raw input: dimensions, e.g. 256x256x108");
        s.add_option("--type", in.type, "raw input: int8 uint8 int16 uint16 int32 uint32 float32 float64");
        s.add_option("--spacing", in.spacing, "raw input: spacing 'sx,sy,sz' or one number");
        s.add_option("--endian", in.endian, "raw input: little or big")->capture_default_str();
    }
    if (in.use == VolumeUse::Prefilter) s.add_flag("--force", in.force, "prefilter data that already hold coefficients");
    if (in.use == VolumeUse::Resample)
        s.add_flag("--force", in.force,
                   "reconstruct the source as it is: samples without the prefilter a non-interpolating kernel needs, "
                   "or another kernel's coefficients");
    if (in.use == VolumeUse::Reconstruct)
        s.add_flag("--force", in.force,
                   "reconstruct from whatever the file holds (samples for a non-interpolating kernel, or another "
                   "kernel's coefficients)");
    if (allows_nonfinite(in.use))
        s.add_flag("--allow-nonfinite", in.allow_nonfinite,
                   in.use == VolumeUse::Resample
                       ? "accept NaN/Inf samples in the source"
                       : "accept NaN/Inf samples (a reconstruction whose support reaches one is not finite)");
    return o;
}

Volume open_volume(const VolumeInput& in, const Kernel& k) {
    std::unique_ptr<RawLayout> raw;
    if (!in.dims.empty() || !in.type.empty()) {
        if (in.dims.empty() || in.type.empty()) throw UsageError("raw input: expected both --dims and --type");
        raw = std::make_unique<RawLayout>(parse_raw_layout(in.dims, in.type, in.spacing.empty() ? "1" : in.spacing, in.endian));
    }
    Volume v = read_volume(in.path, raw.get());
    try {
        check_lattice(k, v.spec, "'" + in.path + "'");
    } catch (const Error& e) {
        throw Error(std::string(e.what()) + " (" + kernel_role(in.use) + ")");
    }
    if (!in.allow_nonfinite) check_finite(v, in.path, nonfinite_hint(in.use));
    if (in.use == VolumeUse::Reconstruct) check_coefficients(v, k, in.path, in.force);
    if (in.use == VolumeUse::Prefilter && !v.holds.is_samples() && !in.force)
        throw Error("'" + in.path + "' holds coefficients for '" + v.holds.name() +
                    "', expected samples (use --force to prefilter them as samples)");
    return v;
}

}  // namespace bcc::cli
