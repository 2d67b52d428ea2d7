#pragma once
// Sampled data on a lattice: one dense float array per coset (x fastest), padding
// included, what the values are (holds.h) and the provenance that travels with the file.
#include <bccvol/lattice/holds.h>
#include <bccvol/lattice/lattice.h>
#include <bccvol/lattice/world_frame.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace bcc {

// Read-only view of one coset with clamp-to-edge addressing in the coset's own index
// range [-pad, dims-1+pad] (docs/DESIGN.md §lattices). Cheap to copy; used in every evaluator.
struct CosetView {
    const float* data = nullptr;
    int lo = 0;                    // -pad
    std::array<int, 3> hi{0, 0, 0};  // dims-1+pad
    std::array<int, 3> n{0, 0, 0};   // stored dims
    double operator()(int i, int j, int k) const {
        i = std::clamp(i, lo, hi[0]);
        j = std::clamp(j, lo, hi[1]);
        k = std::clamp(k, lo, hi[2]);
        return data[(std::size_t(k - lo) * n[1] + std::size_t(j - lo)) * n[0] + std::size_t(i - lo)];
    }
};

// How the file a volume was read from stored its samples: what an export "like" that file
// (resample --like) writes unless told otherwise. Readers set it; no writer reads it.
struct StoredSamples {
    std::string type = "float32";  // uint8, int16, ... as io/raw.h names them
    double slope = 0, inter = 0;   // NIfTI scl_slope/scl_inter; slope 0: unscaled
};

struct Volume {
    LatticeSpec spec;
    std::vector<float> coset[2];
    WorldFrame frame;      // box coordinates -> the source's scanner space (identity: none)
    StoredSamples stored;
    // Samples or whose coefficients, made how: what the coefficient rule checks (DESIGN.md §kernels). A step
    // that changes it assigns a whole new value.
    Holds holds;
    // Provenance, recorded and never decided on: bccvol:source, bccvol:filter,
    // bccvol:reconstruction, bccvol:command, bccvol:version and any key of a file that
    // bccvol does not model (docs/formats.md).
    std::map<std::string, std::string> meta;

    // Allocates zeroed storage for spec (checks the size against available memory).
    explicit Volume(const LatticeSpec& s);
    Volume() = default;

    std::size_t index(int i, int j, int k) const;  // unclamped, in [-pad, dims-1+pad]
    float& at(int c, int i, int j, int k) { return coset[c][index(i, j, k)]; }
    float at(int c, int i, int j, int k) const { return coset[c][index(i, j, k)]; }
    CosetView view(int c) const;

    // BCC sample at doubled-grid integer coordinate (all even or all odd), clamped.
    double bcc(int u, int v, int w) const;
};

inline double bcc_fetch(const CosetView* cs, int u, int v, int w) {
    const int c = u & 1;  // also right for negative u (two's complement)
    return cs[c]((u - c) >> 1, (v - c) >> 1, (w - c) >> 1);
}

}  // namespace bcc
