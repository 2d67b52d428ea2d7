// Support points of the box splines for a focus, and the gathers of their samples.
#include <bccvol/kernels/box_spline_detail.h>

#include <algorithm>
#include <cstddef>

namespace bcc {

namespace {

using Offset = std::array<std::int8_t, 3>;

// A stencil's points for each frame key and base parity pi. Point j is P0 + delta (P0 the
// frame's base lattice point); slot j lies on coset pi ^ (j & 1) (odd slots are on the
// other coset) at index floor(P0/2) + d, d = floor((delta + pi)/2), stored as d - lo, lo
// the smallest d of any slot.
template <std::size_t N, int K>
struct Stencil {
    Point3 delta[K][N] = {};
    Point3 d[K][2][N] = {};
    int lo = 0, hi = 0;

    constexpr explicit Stencil(const std::array<std::array<Point3, N>, K>& deltas) {
        for (int key = 0; key < K; ++key)
            for (std::size_t j = 0; j < N; ++j) {
                delta[key][j] = deltas[key][j];
                for (int pi = 0; pi < 2; ++pi)
                    for (int i = 0; i < 3; ++i) {
                        d[key][pi][j][i] = (delta[key][j][i] + pi) >> 1;
                        lo = std::min(lo, d[key][pi][j][i]);
                        hi = std::max(hi, d[key][pi][j][i]);
                    }
            }
        for (auto& per_key : d)
            for (auto& per_parity : per_key)
                for (Point3& q : per_parity)
                    for (int& x : q) x -= lo;
    }
};

// The box splines of the BCC frame (Focus): BCC coordinates m[order[i]] = s[j][i], delta = M m.
template <std::size_t N>
constexpr std::array<std::array<Point3, N>, 8> bcc_frame(const std::array<Offset, N>& s) {
    std::array<std::array<Point3, N>, 8> deltas{};
    for (int key = 0; key < 8; ++key)
        for (std::size_t j = 0; j < N; ++j) {
            Point3 m{};
            for (int i = 0; i < 3; ++i) m[kFocusOrder[key][i]] = s[j][i];
            deltas[key][j] = bcc_to_grid(m);
        }
    return deltas;
}

// The quartic's cube frame (CubeFocus): delta[order[i]] = sign[order[i]] s[j][i], for every
// sort key (bits 0-2) and reflection of axes 1 and 2 (bits 3, 4).
template <std::size_t N>
constexpr std::array<std::array<Point3, N>, 32> cube_frame(const std::array<Offset, N>& s) {
    std::array<std::array<Point3, N>, 32> deltas{};
    for (int key = 0; key < 32; ++key) {
        const Point3& order = kFocusOrder[key & 7];
        const int sign[3] = {1, key >> 3 & 1 ? -1 : 1, key >> 4 & 1 ? -1 : 1};
        for (std::size_t j = 0; j < N; ++j)
            for (int i = 0; i < 3; ++i) deltas[key][j][order[i]] = sign[order[i]] * s[j][i];
    }
    return deltas;
}

constexpr std::array<Offset, 4> kLinearStencil = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}}};
constexpr Stencil<4, 8> kLinear(bcc_frame(kLinearStencil));
constexpr Stencil<32, 8> kQuintic(bcc_frame(kQuinticStencil));
constexpr Stencil<30, 32> kQuartic(cube_frame(kQuarticStencil));

// Element offsets of a stencil for one pair of coset strides, rebuilt only when the
// strides change, so that a volume's evaluations pay one comparison.
template <std::size_t N, int K>
struct Offsets {
    int nx[2] = {-1, -1}, ny[2] = {-1, -1};
    std::ptrdiff_t off[K][2][N] = {};  // constant-initialised: no TLS guard

    const std::ptrdiff_t* get(const Stencil<N, K>& st, const CosetView* cs, int key, int pi) {
        refresh(st, cs);
        return off[key][pi];
    }

    void refresh(const Stencil<N, K>& st, const CosetView* cs) {
        if (nx[0] != cs[0].n[0] || ny[0] != cs[0].n[1] || nx[1] != cs[1].n[0] || ny[1] != cs[1].n[1]) {
            for (int c = 0; c < 2; ++c) {
                nx[c] = cs[c].n[0];
                ny[c] = cs[c].n[1];
            }
            for (int k = 0; k < K; ++k)
                for (int p = 0; p < 2; ++p)
                    for (std::size_t j = 0; j < N; ++j) {
                        const Point3& d = st.d[k][p][j];
                        const int c = p ^ (j & 1);
                        off[k][p][j] = (std::ptrdiff_t(d[2] + st.lo) * ny[c] + (d[1] + st.lo)) * nx[c] + (d[0] + st.lo);
                    }
        }
    }
};

bool inside(const CosetView& v, const Point3& b, int lo, int hi) {
    for (int i = 0; i < 3; ++i)
        if (b[i] + lo < v.lo || b[i] + hi > v.hi[i]) return false;
    return true;
}

// Near the edge: per coset and axis, the clamped element offsets of b + d, then three
// lookups a point. Kept out of line so that the common path stays small.
// The span of the table is the stencil's own (a template argument), so a wider stencil
// gets a wider table instead of overrunning a fixed one.
template <std::size_t N, int K, const Stencil<N, K>& st>
[[gnu::noinline]] void gather_clamped(const CosetView& even, const CosetView& odd, const Point3& b, const Point3* d,
                                      float* v) {
    constexpr int kSpan = st.hi - st.lo + 1;
    std::ptrdiff_t off[2][3][kSpan];
    for (int c = 0; c < 2; ++c) {
        const CosetView& cv = c ? odd : even;
        const std::ptrdiff_t stride[3] = {1, cv.n[0], std::ptrdiff_t(cv.n[0]) * cv.n[1]};
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < kSpan; ++k)
                off[c][i][k] = (std::clamp(b[i] + st.lo + k, cv.lo, cv.hi[i]) - cv.lo) * stride[i];
    }
    for (std::size_t j = 0; j < N; j += 2) {
        v[j] = even.data[off[0][0][d[j][0]] + off[0][1][d[j][1]] + off[0][2][d[j][2]]];
        const Point3& q = d[j + 1];
        v[j + 1] = odd.data[off[1][0][q[0]] + off[1][1][q[1]] + off[1][2][q[2]]];
    }
}

// v[j] = the sample at stencil point j of frame `key` at base point p0, clamp-to-edge; inside
// both cosets, direct loads at precomputed offsets.
template <std::size_t N, int K, const Stencil<N, K>& st>
void gather(Offsets<N, K>& table, const CosetView* cs, const Point3& p0, int key, float* v) {
    const int pi = p0[0] & 1;
    const Point3 b{(p0[0] - pi) >> 1, (p0[1] - pi) >> 1, (p0[2] - pi) >> 1};
    const CosetView& even = cs[pi];
    const CosetView& odd = cs[pi ^ 1];
    if (!inside(even, b, st.lo, st.hi) || !inside(odd, b, st.lo, st.hi))
        return gather_clamped<N, K, st>(even, odd, b, st.d[key][pi], v);
    const std::ptrdiff_t* off = table.get(st, cs, key, pi);
    const auto origin = [&](const CosetView& cv) {
        return cv.data + ((std::ptrdiff_t(b[2] - cv.lo) * cv.n[1] + (b[1] - cv.lo)) * cv.n[0] + (b[0] - cv.lo));
    };
    const float* e = origin(even);
    const float* o = origin(odd);
    for (std::size_t j = 0; j < N; j += 2) {
        v[j] = e[off[j]];
        v[j + 1] = o[off[j + 1]];
    }
}

// The base points b whose whole stencil lies inside both cosets (inside()): every b[i] in
// [lo_b, hi_b[i]], one unsigned comparison an axis; a volume too small for any whole
// stencil takes the clamped path everywhere. Found once a block by the gathers and taps.
struct WholeStencils {
    int lo_b;
    unsigned span[3];
    bool none = false;
    WholeStencils(const CosetView* cs, int st_lo, int st_hi) : lo_b(std::max(cs[0].lo, cs[1].lo) - st_lo) {
        for (int i = 0; i < 3; ++i) {
            const int hi_b = std::min(cs[0].hi[i], cs[1].hi[i]) - st_hi;
            none |= hi_b < lo_b;
            span[i] = unsigned(hi_b - lo_b);
        }
    }
    bool inside(const Point3& b) const {
        return !none && unsigned(b[0] - lo_b) <= span[0] && unsigned(b[1] - lo_b) <= span[1] &&
               unsigned(b[2] - lo_b) <= span[2];
    }
};

// gather() for the points of a block, into v[s * kBoxBlock + j]: the stride check, the
// thread-local table and the bounds are found once a block; near an edge, the clamped path
// of the scalar gather.
template <std::size_t N, int K, const Stencil<N, K>& st>
void gather_block(Offsets<N, K>& table, const CosetView* cs, const int (*p0)[kBoxBlock], const int* key,
                  std::size_t n, float* v) {
    table.refresh(st, cs);
    const WholeStencils whole(cs, st.lo, st.hi);
    const std::ptrdiff_t (*off)[2][N] = table.off;
    for (std::size_t j = 0; j < n; ++j) {
        const int pi = p0[0][j] & 1;
        const Point3 b{(p0[0][j] - pi) >> 1, (p0[1][j] - pi) >> 1, (p0[2][j] - pi) >> 1};
        const CosetView& even = cs[pi];
        const CosetView& odd = cs[pi ^ 1];
        if (!whole.inside(b)) {
            float w[N];
            gather_clamped<N, K, st>(even, odd, b, st.d[key[j]][pi], w);
            for (std::size_t s = 0; s < N; ++s) v[s * kBoxBlock + j] = w[s];
            continue;
        }
        const std::ptrdiff_t* o = off[key[j]][pi];
        const auto origin = [&](const CosetView& cv) {
            return cv.data + ((std::ptrdiff_t(b[2] - cv.lo) * cv.n[1] + (b[1] - cv.lo)) * cv.n[0] + (b[0] - cv.lo));
        };
        const float* e = origin(even);
        const float* d = origin(odd);
        float* vj = v + j;
#pragma GCC unroll 32
        for (std::size_t s = 0; s < N; s += 2) {
            vj[s * kBoxBlock] = e[o[s]];
            vj[(s + 1) * kBoxBlock] = d[o[s + 1]];
        }
    }
}

// The transpose of gather_block: tap[s * kBoxBlock + j] = the flat index (coset c's stored
// index + c x coset 0's stored count) of the sample that gather_block reads into slot s of
// point j, clamped the same way.
template <std::size_t N, int K, const Stencil<N, K>& st>
void taps_block(Offsets<N, K>& table, const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n,
                std::ptrdiff_t* tap) {
    table.refresh(st, cs);
    const std::ptrdiff_t base[2] = {0, std::ptrdiff_t(cs[0].n[0]) * cs[0].n[1] * cs[0].n[2]};
    const WholeStencils whole(cs, st.lo, st.hi);
    const auto origin = [&](const CosetView& cv, const Point3& b) {
        return (std::ptrdiff_t(b[2] - cv.lo) * cv.n[1] + (b[1] - cv.lo)) * cv.n[0] + (b[0] - cv.lo);
    };
    for (std::size_t j = 0; j < n; ++j) {
        const int pi = p0[0][j] & 1;
        const Point3 b{(p0[0][j] - pi) >> 1, (p0[1][j] - pi) >> 1, (p0[2][j] - pi) >> 1};
        if (!whole.inside(b)) {
            const Point3* d = st.d[key[j]][pi];
            for (std::size_t s = 0; s < N; ++s) {
                const int c = pi ^ int(s & 1);
                const CosetView& cv = cs[c];
                Point3 q;
                for (int i = 0; i < 3; ++i) q[i] = std::clamp(b[i] + st.lo + d[s][i], cv.lo, cv.hi[i]);
                tap[s * kBoxBlock + j] = base[c] + origin(cv, q);
            }
            continue;
        }
        const std::ptrdiff_t* o = table.off[key[j]][pi];
        const std::ptrdiff_t e = base[pi] + origin(cs[pi], b), d = base[pi ^ 1] + origin(cs[pi ^ 1], b);
        for (std::size_t s = 0; s < N; s += 2) {
            tap[s * kBoxBlock + j] = e + o[s];
            tap[(s + 1) * kBoxBlock + j] = d + o[s + 1];
        }
    }
}

template <std::size_t N, int K>
std::array<Point3, N> support(const Stencil<N, K>& st, const Point3& p0, int key) {
    std::array<Point3, N> pts;
    for (std::size_t j = 0; j < N; ++j) {
        const Point3& d = st.delta[key][j];
        pts[j] = {p0[0] + d[0], p0[1] + d[1], p0[2] + d[2]};
    }
    return pts;
}

thread_local Offsets<4, 8> linear_offsets;
thread_local Offsets<32, 8> quintic_offsets;
thread_local Offsets<30, 32> quartic_offsets;

}  // namespace

std::array<Point3, 4> linear_support(const Focus& fo) { return support(kLinear, bcc_to_grid(fo.base), fo.key); }
std::array<Point3, 32> quintic_support(const Focus& fo) { return support(kQuintic, bcc_to_grid(fo.base), fo.key); }
std::array<Point3, 30> quartic_support(const CubeFocus& fo) { return support(kQuartic, fo.origin, fo.key); }
void linear_gather(const CosetView* cs, const Focus& fo, float* v) {
    gather<4, 8, kLinear>(linear_offsets, cs, bcc_to_grid(fo.base), fo.key, v);
}
void quintic_gather(const CosetView* cs, const Focus& fo, float* v) {
    gather<32, 8, kQuintic>(quintic_offsets, cs, bcc_to_grid(fo.base), fo.key, v);
}
void quartic_gather(const CosetView* cs, const CubeFocus& fo, float* v) {
    gather<30, 32, kQuartic>(quartic_offsets, cs, fo.origin, fo.key, v);
}

void linear_gather_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, float* v) {
    gather_block<4, 8, kLinear>(linear_offsets, cs, p0, key, n, v);
}
void quintic_gather_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, float* v) {
    gather_block<32, 8, kQuintic>(quintic_offsets, cs, p0, key, n, v);
}
void quartic_gather_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, float* v) {
    gather_block<30, 32, kQuartic>(quartic_offsets, cs, p0, key, n, v);
}
void linear_taps_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, std::ptrdiff_t* tap) {
    taps_block<4, 8, kLinear>(linear_offsets, cs, p0, key, n, tap);
}
void quintic_taps_block(const CosetView* cs, const int (*p0)[kBoxBlock], const int* key, std::size_t n, std::ptrdiff_t* tap) {
    taps_block<32, 8, kQuintic>(quintic_offsets, cs, p0, key, n, tap);
}
void quartic_taps_block(const CosetView* cs, const int (*origin)[kBoxBlock], const int* key, std::size_t n,
                        std::ptrdiff_t* tap) {
    taps_block<30, 32, kQuartic>(quartic_offsets, cs, origin, key, n, tap);
}

}  // namespace bcc
