#pragma once
// Resampling a CC volume with a tensor-product kernel one axis at a time (x, then y, then
// z) instead of the full 3-D kernel at every target sample: into a CC target, or into each
// coset of a BCC target (a coset is itself a CC grid, offset by one doubled-grid step).
// Per axis the taps, weights and clamp-to-edge are the kernel's 3-D pp-form evaluator's,
// and the sums run in the same order in double precision, so both paths agree to rounding.
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/util/progress.h>

#include <cstdint>

namespace bcc {

// Whether resample_volume filters axis by axis: a CC source and a kernel that carries a
// 1-D profile (Kernel::tensor). The target lattice does not matter.
bool separable_applies(const Volume& src, const Kernel& k);

// Fills every stored sample of `out` (all cosets, padding included) from src through the
// kernel's profile; progress counts output slices. Precondition: separable_applies.
void resample_separable(const Volume& src, const Kernel& k, Volume& out, Progress& progress);

// How many volumes resample_separable has filled in this process (tests use it to see that
// the dispatch took this path and did not silently fall back to the general one).
std::uint64_t separable_resample_count();

}  // namespace bcc
