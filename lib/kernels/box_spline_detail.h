#pragma once
// The box splines' stencil internals (box_spline.h is their public face): the focus sort
// that names a point's tetrahedron, the support points in evaluation order, and the
// gathers, scalar and block. A new box spline adds its stencil here and its support and
// gathers in box_spline_support.cpp (docs/DESIGN.md §adding-a-kernel).
#include <bccvol/kernels/box_spline.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

namespace bcc {

using Point3 = std::array<int, 3>;

// p' = base + f with f in [0,1)^3; f[order[0]] >= f[order[1]] >= f[order[2]] are a >= b >= c.
// key = (f0<f1) | (f1<f2)<<1 | (f0<f2)<<2 names the order (3 and 4 cannot occur).
struct Focus {
    Point3 base;
    Point3 order;
    int key;
    double a, b, c;
};

inline constexpr Point3 kFocusOrder[8] = {{0, 1, 2}, {1, 0, 2}, {0, 2, 1}, {0, 1, 2},
                                          {0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

inline int floor_int(double x) {
    const int i = int(x);
    return i - (x < double(i));
}

// Branch-free: random positions make sort branches unpredictable.
inline Focus focus(const Vec3& p) {
    const double q[3] = {0.5 * (p[0] + p[1]), 0.5 * (p[0] + p[2]), 0.5 * (p[1] + p[2])};
    Focus fo;
    double f[3];
    for (int i = 0; i < 3; ++i) {
        fo.base[i] = floor_int(q[i]);
        f[i] = q[i] - fo.base[i];
    }
    fo.key = int(f[0] < f[1]) | int(f[1] < f[2]) << 1 | int(f[0] < f[2]) << 2;
    fo.order = kFocusOrder[fo.key];
    fo.a = f[fo.order[0]];
    fo.b = f[fo.order[1]];
    fo.c = f[fo.order[2]];
    return fo;
}

// BCC coordinates -> doubled grid: M m.
inline constexpr Point3 bcc_to_grid(const Point3& m) {
    return {m[0] + m[1] - m[2], m[0] - m[1] + m[2], -m[0] + m[1] + m[2]};
}

// The quintic's support on the canonical tetrahedron (a >= b >= c) is the 32 corners of
// the 7 unit cubes that the segment p' + s(1,1,1), |s| <= 1, crosses (BCC coordinates
// relative to the base). The map m -> (1,1,1) - (m2, m1, m0) is a symmetry of that
// tetrahedron (it sends (a,b,c) to (1-c, 1-b, 1-a)) and flips the coordinate-sum parity:
// slot 2k holds one of these even points, slot 2k+1 its image, on the other coset.
inline constexpr std::array<std::array<std::int8_t, 3>, 16> kQuinticEven = {{
    {-1, -1, 0}, {-1, 0, -1}, {0, -1, -1}, {0, 0, 0}, {0, 1, -1}, {0, 1, 1}, {1, -1, 0}, {1, 0, -1},
    {1, 0, 1},   {1, 1, 0},   {1, 1, 2},   {1, 2, 1}, {2, 0, 0},  {2, 1, 1}, {2, 2, 0},  {2, 2, 2},
}};

// Slot 2k: even[k]; slot 2k+1: its image (1,1,1) - (m2, m1, m0), on the other coset.
template <std::size_t M>
constexpr std::array<std::array<std::int8_t, 3>, 2 * M> with_images(const std::array<std::array<std::int8_t, 3>, M>& even) {
    std::array<std::array<std::int8_t, 3>, 2 * M> s{};
    for (std::size_t k = 0; k < M; ++k) {
        const auto& m = even[k];
        s[2 * k] = m;
        s[2 * k + 1] = {std::int8_t(1 - m[2]), std::int8_t(1 - m[1]), std::int8_t(1 - m[0])};
    }
    return s;
}

inline constexpr auto kQuinticStencil = with_images(kQuinticEven);

// Index of m in kQuinticStencil, -1 when absent.
constexpr int quintic_slot(int i, int j, int k) {
    for (int s = 0; s < 32; ++s)
        if (kQuinticStencil[s][0] == i && kQuinticStencil[s][1] == j && kQuinticStencil[s][2] == k) return s;
    return -1;
}

// The quartic's knot planes are those of the linear box spline and the axis planes x_a in Z,
// so its pieces are the tetrahedra of the doubled grid's unit cubes: the cube holding p
// has lattice points at two opposite corners; reflected so that they are (0,0,0) and
// (1,1,1) and sorted, p is at x >= y >= z in [0,1]^3 from `origin` (one of the two):
// p[order[i]] = origin[order[i]] + sign[order[i]] (x, y, z)[i]. key = sort key (as
// Focus::key) | axis 1 flipped << 3 | axis 2 flipped << 4 (axis 0 never is).
struct CubeFocus {
    Point3 origin;
    Point3 order;
    Point3 sign;
    int key;
    double x, y, z;
};

inline CubeFocus cube_focus(const Vec3& p) {
    CubeFocus fo;
    double u[3];
    int g[3];
    for (int i = 0; i < 3; ++i) g[i] = floor_int(p[i]);
    fo.origin[0] = g[0];
    fo.sign[0] = 1;
    u[0] = p[0] - g[0];
    for (int i = 1; i < 3; ++i) {
        // The lattice corner has every coordinate of g[0]'s parity.
        const int flip = (g[i] ^ g[0]) & 1;
        const double t = p[i] - g[i];
        fo.origin[i] = g[i] + flip;
        fo.sign[i] = 1 - 2 * flip;
        u[i] = flip ? 1.0 - t : t;
    }
    const int sort = int(u[0] < u[1]) | int(u[1] < u[2]) << 1 | int(u[0] < u[2]) << 2;
    fo.key = sort | (fo.sign[1] < 0) << 3 | (fo.sign[2] < 0) << 4;
    fo.order = kFocusOrder[sort];
    fo.x = u[fo.order[0]];
    fo.y = u[fo.order[1]];
    fo.z = u[fo.order[2]];
    return fo;
}

// Block paths: at most kBoxBlock points at a time, every per-point quantity an array over
// the block's points (structure of arrays), so that the loops over points vectorise.
inline constexpr std::size_t kBoxBlock = 64;


// Focus of a block of points, as focus(): base grid point P0 = M base, the frame key and
// a >= b >= c. The sorted values are picked by max / median / min, which select the same
// doubles as the scalar form's key order, without its table lookups.
struct FocusBlock {
    int p0[3][kBoxBlock];
    int key[kBoxBlock];
    double a[kBoxBlock], b[kBoxBlock], c[kBoxBlock];
};

inline double median3(double u, double v, double w) { return std::max(std::min(u, v), std::min(std::max(u, v), w)); }

inline void focus_block(const double* x, const double* y, const double* z, std::size_t n, FocusBlock& fb) {
    // Written out per axis, without branches or local arrays, so that it vectorises.
    for (std::size_t j = 0; j < n; ++j) {
        const double q0 = 0.5 * (x[j] + y[j]), q1 = 0.5 * (x[j] + z[j]), q2 = 0.5 * (y[j] + z[j]);
        const int m0 = floor_int(q0), m1 = floor_int(q1), m2 = floor_int(q2);
        const double f0 = q0 - m0, f1 = q1 - m1, f2 = q2 - m2;
        fb.key[j] = int(f0 < f1) | int(f1 < f2) << 1 | int(f0 < f2) << 2;
        fb.p0[0][j] = m0 + m1 - m2;
        fb.p0[1][j] = m0 - m1 + m2;
        fb.p0[2][j] = -m0 + m1 + m2;
        fb.a[j] = std::max(std::max(f0, f1), f2);
        fb.b[j] = median3(f0, f1, f2);
        fb.c[j] = std::min(std::min(f0, f1), f2);
    }
}

// cube_focus() of a block of points: the lattice corner (origin), the key and x >= y >= z.
struct CubeFocusBlock {
    int origin[3][kBoxBlock];
    int key[kBoxBlock];
    double x[kBoxBlock], y[kBoxBlock], z[kBoxBlock];
};

inline void cube_focus_block(const double* px, const double* py, const double* pz, std::size_t n,
                             CubeFocusBlock& fb) {
    // Branch-free (the reflection is a select: flip * (1 - t) + (1 - flip) * t is exactly
    // one of the two), so that it vectorises.
    for (std::size_t j = 0; j < n; ++j) {
        const int g0 = floor_int(px[j]), g1 = floor_int(py[j]), g2 = floor_int(pz[j]);
        const int flip1 = (g1 ^ g0) & 1, flip2 = (g2 ^ g0) & 1;
        const double t1 = py[j] - g1, t2 = pz[j] - g2, s1 = flip1, s2 = flip2;
        const double u0 = px[j] - g0;
        const double u1 = s1 * (1.0 - t1) + (1.0 - s1) * t1, u2 = s2 * (1.0 - t2) + (1.0 - s2) * t2;
        fb.origin[0][j] = g0;
        fb.origin[1][j] = g1 + flip1;
        fb.origin[2][j] = g2 + flip2;
        fb.key[j] = int(u0 < u1) | int(u1 < u2) << 1 | int(u0 < u2) << 2 | flip1 << 3 | flip2 << 4;
        fb.x[j] = std::max(std::max(u0, u1), u2);
        fb.y[j] = median3(u0, u1, u2);
        fb.z[j] = std::min(std::min(u0, u1), u2);
    }
}

// The quartic's 30 support points for x >= y >= z in [0,1]^3, doubled-grid offsets from the
// origin in the sorted frame. Even slots: the origin's coset, the 2x2x2 block of coset cells
// {0,2}^3 and its first neighbours (-2,0,0), (0,-2,0), (0,0,-2), (2,-2,0), (2,0,-2),
// (0,2,-2), (2,2,-2). The map m -> (1,1,1) - (m2, m1, m0) (the symmetry (x,y,z) -> (1-z,
// 1-y, 1-x) of the tetrahedron) takes them to the other coset: slot 2k+1 is slot 2k's image.
inline constexpr std::array<std::array<std::int8_t, 3>, 15> kQuarticEven = {{
    {0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {-2, 0, 0}, {0, -2, 0}, {0, 0, -2}, {2, 2, 0},
    {2, 0, 2}, {0, 2, 2}, {2, -2, 0}, {2, 0, -2}, {0, 2, -2}, {2, 2, 2}, {2, 2, -2},
}};

inline constexpr auto kQuarticStencil = with_images(kQuarticEven);

// Support points (doubled grid) in evaluation order: linear P1..P4 of Eq. (12) (BCC
// offsets 0, e_max, e_max+e_mid, (1,1,1)); quintic in kQuinticStencil order, mapped out
// of the sorted frame by the focus order; quartic in kQuarticStencil order from the origin.
std::array<Point3, 4> linear_support(const Focus& fo);
std::array<Point3, 32> quintic_support(const Focus& fo);
std::array<Point3, 30> quartic_support(const CubeFocus& fo);
// v[j] = the sample at support point j (bcc_fetch, clamp-to-edge); direct loads when the whole
// stencil is inside both cosets.
void linear_gather(const CosetView* cs, const Focus& fo, float* v);
void quintic_gather(const CosetView* cs, const Focus& fo, float* v);
void quartic_gather(const CosetView* cs, const CubeFocus& fo, float* v);
// The same for the n <= kBoxBlock points of a block: v[s * kBoxBlock + j] = sample at slot s
// of point j, the frame given by base grid point (p0[0][j], p0[1][j], p0[2][j]) and key[j].
void linear_gather_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, float* v);
void quintic_gather_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, float* v);
void quartic_gather_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, float* v);
// The flat indices of those samples (BlockTapsFn's), tap[s * kBoxBlock + j], clamped as the gathers.
void linear_taps_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, std::ptrdiff_t* tap);
void quintic_taps_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, std::ptrdiff_t* tap);
void quartic_taps_block(const CosetView* cs, const int (*origin)[kBoxBlock], const int* key, std::size_t n,
                        std::ptrdiff_t* tap);

}  // namespace bcc
