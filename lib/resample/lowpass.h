#pragma once
// The ideal low-pass behind `resample --filter lowpass` (docs/DESIGN.md §resample): every
// frequency of a volume's samples outside a Nyquist zone is removed, in place, so that
// sampling the result on the zone's lattice does not alias. Double precision with FFTW.
//   CC volumes: per axis a DCT over the stored samples, padding included, i.e. the DFT
//     of their even extension: DCT-I (FFTW REDFT00; mirrored at the first and last
//     sample, period 2(n-1)) or DCT-II there and DCT-III back (REDFT10/01; mirrored half a
//     sample beyond them, period 2n), whichever transform size FFTW does faster
//     (lowpass_half_sample). The zone is mirror-symmetric in every axis, so the mask is
//     exact in either basis; opposite faces never meet, and the working copy is one double
//     per sample.
//   BCC volumes: the same even extension (mirrored at the first and last sample of every
//     axis, which maps each coset onto itself), built explicitly: one period of it, 2M-1
//     samples per coset and axis for M stored, through the exact two-coset DFT
//     (prefilter/bcc_dft.h). Exact too, but the working copy is 8 times the CC one.
#include <bccvol/util/progress.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/resample/nyquist_zone.h>

#include <cstdint>

namespace bcc {

struct LowpassStats {
    std::uint64_t frequencies = 0;  // the transform's frequencies (half spectrum for BCC)
    std::uint64_t removed = 0;      // how many of them the zone removed
};

// Whether an axis of n CC samples takes the half-sample extension (DCT-II/III) rather
// than the whole-sample one (DCT-I): when n has a smaller largest prime factor than n - 1
// (256 and 108 of the CT head: 255 = 3*5*17, 107 prime), and for n = 1.
bool lowpass_half_sample(int n);

// Throws bcc::Error before allocating when the double working copy does not fit in
// available memory. Progress goes to `progress` (null: silent).
LowpassStats lowpass(Volume& v, const NyquistZone& zone, ProgressSink* progress = nullptr);

}  // namespace bcc
