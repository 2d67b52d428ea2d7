#pragma once
// Resampling a volume source (docs/DESIGN.md §resample): the one entry point the CLI and the
// planner call. It follows the coefficient rule (kernels/coefficients.h) and, before the
// kernel's reconstruction is sampled at the target's positions:
//   - low-passes the source to the target's Nyquist zone (Filter::Lowpass; lowpass.h),
//   - prefilters samples for a kernel that does not interpolate (the library prefilter
//     with the kernel's default epsilon over the clamped extension, as `bccvol prefilter`
//     does by default), so that resampling onto the source's own lattice returns the source.
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/util/progress.h>

#include <string>

namespace bcc {

enum class Filter { Auto, Point, Lowpass };
const char* to_string(Filter f);             // "auto" | "point" | "lowpass"
Filter parse_filter(const std::string& s);   // "point" | "lowpass", else UsageError

// What Filter::Auto becomes: Lowpass when the target lattice has fewer samples per unit
// volume than the source (downsampling), Point otherwise.
Filter default_filter(const LatticeSpec& source, const LatticeSpec& target);

struct ResampleOptions {
    Filter filter = Filter::Auto;
    // Reconstruct whatever the source holds as it is: no prefilter, no coefficient check
    // (the paper's approximating rows; Teem's cubic:1,0).
    bool force = false;
    ProgressSink* progress = nullptr;        // the caller's (util/progress.h); null: silent
    std::string source_name = "the source";  // for messages: the file name
};

// Samples of src's reconstruction with k at every stored sample of `target`. Throws
// bcc::Error when src holds another kernel's coefficients (unless force), or non-finite
// samples that the low-pass or the prefilter would spread. Records bccvol:source (the
// chain of what was done), bccvol:filter and bccvol:reconstruction (docs/DESIGN.md §files).
// src is taken by value: the steps work in it, so a caller that moves it in saves a copy.
Volume resample_volume(Volume src, const Kernel& k, const LatticeSpec& target, const ResampleOptions& o);

}  // namespace bcc
