#pragma once
// Quasi-interpolation (docs/DESIGN.md §prefilter): instead of solving for interpolating coefficients
// (the FFT prefilter), one pass of a short discrete filter (quasi_filter.h) over the samples.
// Local (each coefficient reads its nearest neighbours; past the stored edge they are
// clamped per coset, the rule reconstruction uses, docs/DESIGN.md §lattices), no wrap-around, no
// division, in place: the extra memory is a few slices.
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/prefilter/quasi_filter.h>
#include <bccvol/util/progress.h>

#include <array>
#include <string>

namespace bcc {

// Filters the stored samples in place: cosets[c] holds coset c (x fastest, padding included,
// `dims` the stored dims of one coset; BCC 2 cosets, CC 1), in float or double (the sums are
// double either way). Slices go in order, each one's rows in parallel (TBB); the old values
// a later slice still reads are kept in a ring of z_reach(f) + 1 slices.
template <class T>
void quasi_filter(const QuasiFilter& f, LatticeKind kind, const std::array<int, 3>& dims, T* const* cosets,
                  ProgressSink* progress = nullptr);

// "quasi:<filter>": how info and plan name the method (bccvol:prefilter_method's text).
std::string method_string(const QuasiFilter& f);

// The float volume in place with the kernel's filter `filter` ("" = its default): v.holds
// becomes the kernel's coefficients made by QuasiPrefilter (the filter, its noise gain),
// replacing whatever it held, so no FFT parameter survives. Throws UsageError when the kernel has no such
// filter, Error when the lattice is not the kernel's. Returns the filter used.
const QuasiFilter& quasi_prefilter(Volume& v, const Kernel& k, const std::string& filter,
                                   ProgressSink* progress = nullptr);

}  // namespace bcc
