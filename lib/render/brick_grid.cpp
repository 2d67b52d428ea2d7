#include <bccvol/render/brick_grid.h>
#include <bccvol/util/error.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bcc {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The float GLSL reconstruction may leave the exact convex hull by rounding: its weights
// sum to 1 only to a few float ulps per term (the GLSL == CPU tests hold it to 1e-5 of
// the value range). The bound is widened by 1e-3 of the brick's largest magnitude, which
// costs skipping only where the iso-value lies that close to a brick's extreme.
constexpr double kFloatMargin = 1e-3;

// Stored offsets [first, last] (index + pad) of the samples of one coset, along one axis,
// whose lattice coordinate m i + c lies in [a, b]; clamped to the stored range like every
// fetch, so that a brick at the edge takes the edge samples the clamp repeats.
std::array<int, 2> window(double a, double b, int m, int c, int pad, int stored) {
    const int first = int(std::ceil((a - c) / m)), last = int(std::floor((b - c) / m));
    auto clamp = [&](int i) { return std::clamp(i + pad, 0, stored - 1); };
    return {clamp(first), clamp(last)};
}

struct Range {
    float lo = kInf, hi = -kInf;
    void add(float x) {
        if (!std::isfinite(x)) {
            lo = -kInf;
            hi = kInf;
            return;
        }
        lo = std::min(lo, x);
        hi = std::max(hi, x);
    }
    void add(const Range& r) {
        lo = std::min(lo, r.lo);
        hi = std::max(hi, r.hi);
    }
};

}  // namespace

BrickGrid build_brick_grid(const Volume& v, const Kernel& k, int brick_voxels) {
    check_lattice(k, v.spec, "the volume");
    if (brick_voxels < 1) throw UsageError("brick side: expected >= 1 voxel, given " + std::to_string(brick_voxels));
    const bool bcc = v.spec.kind == LatticeKind::BCC;
    const int m = bcc ? 2 : 1;  // lattice units between neighbours of one coset
    const std::array<int, 3> cd = v.spec.coset_dims(), n = v.spec.stored_dims();
    const int pad = v.spec.pad;
    BrickGrid g;
    g.brick = double(brick_voxels) * m;
    // The box spans lattice coordinates [0, m cd - 1] per axis (docs/DESIGN.md §lattices).
    for (int a = 0; a < 3; ++a) g.dims[a] = int(std::floor((m * cd[a] - 1) / g.brick)) + 1;
    const double reach = k.support_radius + 0.5;
    const std::size_t bricks = std::size_t(g.dims[0]) * g.dims[1] * g.dims[2];
    std::vector<Range> total(bricks);

    for (int c = 0; c < v.spec.coset_count(); ++c) {
        // Each brick's sample window per axis.
        std::array<std::vector<std::array<int, 2>>, 3> win;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < g.dims[a]; ++b)
                win[a].push_back(window(b * g.brick - reach, (b + 1) * g.brick + reach, m, bcc ? c : 0, pad, n[a]));
        const float* data = v.coset[c].data();
        // Separable: x windows of every stored row, then y windows, then z windows.
        std::vector<Range> rx(std::size_t(g.dims[0]) * n[1] * n[2]);
        tbb::parallel_for(tbb::blocked_range<int>(0, n[2]), [&](const tbb::blocked_range<int>& r) {
            for (int z = r.begin(); z < r.end(); ++z)
                for (int y = 0; y < n[1]; ++y) {
                    const float* row = data + (std::size_t(z) * n[1] + y) * n[0];
                    for (int bx = 0; bx < g.dims[0]; ++bx) {
                        Range& out = rx[(std::size_t(z) * n[1] + y) * g.dims[0] + bx];
                        for (int i = win[0][bx][0]; i <= win[0][bx][1]; ++i) out.add(row[i]);
                    }
                }
        });
        std::vector<Range> ry(std::size_t(g.dims[0]) * g.dims[1] * n[2]);
        tbb::parallel_for(tbb::blocked_range<int>(0, n[2]), [&](const tbb::blocked_range<int>& r) {
            for (int z = r.begin(); z < r.end(); ++z)
                for (int by = 0; by < g.dims[1]; ++by)
                    for (int bx = 0; bx < g.dims[0]; ++bx) {
                        Range& out = ry[(std::size_t(z) * g.dims[1] + by) * g.dims[0] + bx];
                        for (int y = win[1][by][0]; y <= win[1][by][1]; ++y)
                            out.add(rx[(std::size_t(z) * n[1] + y) * g.dims[0] + bx]);
                    }
        });
        tbb::parallel_for(tbb::blocked_range<int>(0, g.dims[2]), [&](const tbb::blocked_range<int>& r) {
            for (int bz = r.begin(); bz < r.end(); ++bz)
                for (int by = 0; by < g.dims[1]; ++by)
                    for (int bx = 0; bx < g.dims[0]; ++bx) {
                        Range& out = total[g.index(bx, by, bz)];
                        for (int z = win[2][bz][0]; z <= win[2][bz][1]; ++z)
                            out.add(ry[(std::size_t(z) * g.dims[1] + by) * g.dims[0] + bx]);
                    }
        });
    }

    g.lo.resize(bricks);
    g.hi.resize(bricks);
    for (std::size_t b = 0; b < bricks; ++b) {
        const double lo = total[b].lo, hi = total[b].hi;
        const double margin = kFloatMargin * std::max(std::fabs(lo), std::fabs(hi));
        // Outward to float: the bound must not shrink in the conversion.
        float flo = float(lo - margin), fhi = float(hi + margin);
        if (double(flo) > lo - margin) flo = std::nextafter(flo, -kInf);
        if (double(fhi) < hi + margin) fhi = std::nextafter(fhi, kInf);
        g.lo[b] = std::isfinite(lo) ? flo : -kInf;
        g.hi[b] = std::isfinite(hi) ? fhi : kInf;
    }
    return g;
}

std::vector<BrickClass> classify_iso(const BrickGrid& g, double iso) {
    std::vector<BrickClass> c(g.size(), BrickClass::March);
    for (std::size_t b = 0; b < g.size(); ++b) {
        if (g.hi[b] < iso) c[b] = BrickClass::Below;
        else if (g.lo[b] > iso) c[b] = BrickClass::Above;
    }
    return c;
}

std::vector<BrickClass> classify_transfer(const BrickGrid& g, const TransferFunction& tf, int entries) {
    const std::vector<float> table = tf.table(entries);
    // nonzero[i]: how many of entries 0..i-1 have a nonzero opacity, so that a run is checked in O(1).
    std::vector<int> nonzero(entries + 1, 0);
    for (int i = 0; i < entries; ++i) nonzero[i + 1] = nonzero[i] + (table[4 * std::size_t(i) + 3] != 0.0f);
    const double v0 = tf.points.front().value, v1 = tf.points.back().value;
    // The entry position of a value, as the shader computes it; one entry either side for
    // the linear blend and float rounding.
    auto entry = [&](double v) { return std::clamp((v - v0) / (v1 - v0), 0.0, 1.0) * (entries - 1); };
    std::vector<BrickClass> c(g.size(), BrickClass::March);
    for (std::size_t b = 0; b < g.size(); ++b) {
        if (!std::isfinite(g.lo[b]) || !std::isfinite(g.hi[b])) continue;
        const int first = std::max(0, int(std::floor(entry(g.lo[b]))) - 1);
        const int last = std::min(entries - 1, int(std::ceil(entry(g.hi[b]))) + 1);
        if (nonzero[last + 1] - nonzero[first] == 0) c[b] = BrickClass::Below;
    }
    return c;
}

namespace {

// One pass of the separable L-inf distance transform along axis a: d(p) = min over q on p's
// line of max(|p - q|, in(q)), over the window |p - q| <= cap (beyond it the result is capped).
std::vector<int> chessboard_pass(const std::vector<int>& in, const std::array<int, 3>& n, int a, int cap) {
    std::vector<int> out(in.size());
    const std::size_t stride = a == 0 ? 1 : a == 1 ? std::size_t(n[0]) : std::size_t(n[0]) * n[1];
    for (int z = 0; z < n[2]; ++z)
        for (int y = 0; y < n[1]; ++y)
            for (int x = 0; x < n[0]; ++x) {
                const int p[3] = {x, y, z};
                const std::size_t i = (std::size_t(z) * n[1] + y) * n[0] + x;
                int best = cap;
                for (int q = std::max(0, p[a] - cap); q <= std::min(n[a] - 1, p[a] + cap); ++q)
                    best = std::min(best, std::max(std::abs(q - p[a]), in[i + (std::ptrdiff_t(q) - p[a]) * std::ptrdiff_t(stride)]));
                out[i] = best;
            }
    return out;
}

}  // namespace

std::vector<int> skip_radius(const BrickGrid& g, const std::vector<BrickClass>& c) {
    std::vector<int> r(c.size(), 0);
    const int cap = kMaxSkipRadius + 1;
    for (BrickClass k : {BrickClass::Below, BrickClass::Above}) {
        // Distance to the nearest brick of another class.
        std::vector<int> d(c.size());
        for (std::size_t b = 0; b < c.size(); ++b) d[b] = c[b] == k ? cap : 0;
        for (int a = 0; a < 3; ++a) d = chessboard_pass(d, g.dims, a, cap);
        for (std::size_t b = 0; b < c.size(); ++b)
            if (c[b] == k) r[b] = std::min(kMaxSkipRadius, d[b] - 1);
    }
    return r;
}

std::size_t count_skippable(const std::vector<BrickClass>& c) {
    return std::size_t(std::count_if(c.begin(), c.end(), [](BrickClass b) { return b != BrickClass::March; }));
}

}  // namespace bcc
