#pragma once
// function → lattice and lattice → lattice. Samples are taken at the target's world
// positions, padding included (DESIGN.md §2: --pad samples the source outside the box).
#include <functions/function.h>
#include <kernels/kernel.h>
#include <lattice/volume.h>

namespace bcc {

Volume resample_function(const Function& f, const LatticeSpec& target, bool quiet);
// Reconstructs src with kernel k (pp-form) at every target sample.
Volume resample_volume(const Volume& src, const Kernel& k, const LatticeSpec& target, bool quiet);

// The lattice of `kind` over `box` whose sample count is closest to ratio × source_samples,
// with (nearly) the same spacing on every axis.
LatticeSpec size_for_ratio(LatticeKind kind, const Box& box, double target_samples, int pad);

}  // namespace bcc
