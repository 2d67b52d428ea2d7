#pragma once
// The ideal low-pass behind `resample --filter lowpass` (docs/DESIGN.md §9): every
// frequency of a volume's samples outside a Nyquist zone is removed, in place, so that
// sampling the result on the zone's lattice does not alias. Double precision with FFTW.
//   CC volumes: the 3D DCT-I (FFTW REDFT00) over the stored samples, padding included,
//     i.e. the DFT of their whole-sample even extension. The zone is mirror-symmetric in
//     every axis, so the mask is exact in that basis; opposite faces never meet, and the
//     working copy is one double per sample.
//   BCC volumes: the same even extension (mirrored at the first and last sample of every
//     axis, which maps each coset onto itself), built explicitly: one period of it, 2M-1
//     samples per coset and axis for M stored, through the exact two-coset DFT
//     (prefilter/bcc_dft.h). Exact too, but the working copy is 8 times the CC one.
#include <lattice/volume.h>
#include <resample/nyquist_zone.h>

#include <cstdint>

namespace bcc {

struct LowpassStats {
    std::uint64_t frequencies = 0;  // the transform's frequencies (half spectrum for BCC)
    std::uint64_t removed = 0;      // how many of them the zone removed
};

// Throws bcc::Error before allocating when the double working copy does not fit in
// available memory. Progress on stderr (a terminal) unless quiet.
LowpassStats lowpass(Volume& v, const NyquistZone& zone, bool quiet);

}  // namespace bcc
