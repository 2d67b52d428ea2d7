#pragma once
// The range of a volume's stored values, over the samples inside the box and over the whole
// stored grid with its padding: bccvol info's "value range" (JSON min/max, min_with_pad/
// max_with_pad, nonfinite) and the range render and plan take the default iso-value in.
// Non-finite values (NaN, infinities) are counted, never ranged: a range holding one would
// have no middle.
#include <bccvol/lattice/volume.h>

#include <cstdint>
#include <limits>

namespace bcc {

struct ValueRange {
    // The finite values' extremes; lo = +inf and hi = -inf when there is none.
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    std::uint64_t nonfinite = 0;  // values left out: NaN, +-inf
    bool empty() const { return !(lo <= hi); }
};

struct VolumeRange {
    ValueRange inside;    // the samples of the lattice itself, pad 0
    ValueRange with_pad;  // every stored value, what a reconstruction near a face reads too
};

VolumeRange value_range(const Volume& v);

}  // namespace bcc
