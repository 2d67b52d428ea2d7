#pragma once
// function → lattice and lattice → lattice. Samples are taken at the target's world
// positions, padding included (docs/DESIGN.md §lattices: --pad samples the source outside the box).
#include <bccvol/functions/function.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/util/progress.h>

namespace bcc {

// Progress goes to `progress` (null: silent), here and below.
Volume resample_function(const Function& f, const LatticeSpec& target, ProgressSink* progress = nullptr);
// Reconstructs src with kernel k (pp-form) at every target sample, from whatever src holds:
// the last step of resample_volume(src, k, target, ResampleOptions) (resample_volume.h),
// which applies the coefficient rule, the filter and the prefilter first; call that one.
// Axis by axis where the kernel is a tensor product on a CC source (resample/separable.h),
// else pointwise.
Volume resample_volume(const Volume& src, const Kernel& k, const LatticeSpec& target, ProgressSink* progress);
// The general path: the kernel's 3-D pp-form evaluator at each target sample in turn (for
// every kernel; the reference the separable path is tested against).
Volume resample_volume_pointwise(const Volume& src, const Kernel& k, const LatticeSpec& target,
                                 ProgressSink* progress = nullptr);

// Adds Gaussian white noise of standard deviation sigma to every stored sample; sample
// (c,i,j,k) gets normal number (its storage position) of stream `seed`.
void add_white_noise(Volume& v, double sigma, std::uint64_t seed);

// The paper's alternating BCC example (§2): primary coset 1, secondary 0. Box splines
// reconstruct the oscillation; BCC B-splines, a constant.
Volume coset_alternating(const LatticeSpec& bcc);

// The lattice of `kind` over `box` whose sample count is closest to target_samples, with
// (nearly) the same spacing on every axis: the one sizing behind resample's --total-samples
// (N) and --samples-ratio (R × the source's samples), and plan's candidates.
LatticeSpec size_for_ratio(LatticeKind kind, const Box& box, double target_samples, int pad);

}  // namespace bcc
