#pragma once
// Empty-space skipping (docs/DESIGN.md §render): a coarse grid of bricks over the volume's box,
// each with bounds on every value the kernel can reconstruct inside it, and the class of
// each brick for one scene: whether a ray must sample it or may step over it knowing the
// answer. No GL here; lib/render/ray_caster_gl.cpp uploads the classes as a 3-D texture.
//
// The bound. A reconstruction is f(p) = sum_k c_k K(p - k) over the lattice points k with
// |p - k|_inf < support_radius (the registry's field). Every kernel of the registry is
// nonnegative and a partition of unity (tests/test_brick_grid.cpp checks both over the registry),
// so f(p) is a convex combination of those c_k and lies in [min c_k, max c_k] over them,
// whatever the coefficients are (prefiltered ones overshoot the data, and the bound still
// holds: it is on the coefficients). A brick's bound is therefore the range of the stored
// coefficients within support_radius + 1/2 of the brick (clamped per coset to the stored
// range, as every fetch is), widened by a float margin. The extra half lattice unit covers
// sample positions that float arithmetic puts just outside the brick a ray is in.
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/render/transfer_function.h>

#include <array>
#include <cstddef>
#include <vector>

namespace bcc {

// Brick side in voxels (CC spacing, BCC coset spacing: 4 voxels = 8 doubled-grid units).
// Measured on llvmpipe (docs/DESIGN.md §render): 4 was as fast as 3 and 6 and faster than 2 and 8.
constexpr int kBrickVoxels = 4;

struct BrickGrid {
    double brick = 0;                // side, lattice units; brick b covers [b, b+1] * brick per axis
    std::array<int, 3> dims{0, 0, 0};  // bricks per axis, covering the box's lattice extent
    std::vector<float> lo, hi;       // per brick, x fastest: every reconstruction inside is in [lo, hi]
                                     // (-inf, +inf where a non-finite sample is within reach)
    std::size_t size() const { return lo.size(); }
    std::size_t index(int i, int j, int k) const { return (std::size_t(k) * dims[1] + j) * dims[0] + i; }
};

// The grid for reconstructing v with k (TBB over slices). Throws Error for the wrong lattice.
BrickGrid build_brick_grid(const Volume& v, const Kernel& k, int brick_voxels = kBrickVoxels);

// What a ray may know about a brick without sampling it (the shader's constants).
enum class BrickClass : unsigned char {
    March = 0,  // sample it
    Below = 1,  // every value is below the iso-value; with a transfer function: fully transparent
    Above = 2,  // every value is at or above the iso-value
};

// Iso-surface: the sign of value - iso is known where the bound lies on one side of iso.
std::vector<BrickClass> classify_iso(const BrickGrid& g, double iso);
// Transfer function, looked up as the shader does in `table` (RGBA, `entries` equally spaced
// from the first point's value to the last's, linear between, clamped): Below where the
// opacity of every entry the brick's range can blend is zero.
std::vector<BrickClass> classify_transfer(const BrickGrid& g, const TransferFunction& tf, int entries);

std::size_t count_skippable(const std::vector<BrickClass>& c);

// How far a ray may jump from a brick, for the shader: the largest r (at most kMaxSkipRadius)
// such that every brick within L-inf distance r of it (r bricks on every side; bricks beyond
// the grid do not count, no ray goes there) has its class; 0 for March bricks. A ray in a
// skippable brick then skips to where it leaves that cube of (2r + 1)^3 bricks, in one step:
// the air around a scan costs a few steps per ray, not one per brick.
constexpr int kMaxSkipRadius = 15;
std::vector<int> skip_radius(const BrickGrid& g, const std::vector<BrickClass>& c);

}  // namespace bcc
