// The quintic box spline's 32 support points for a focus, and their gather.
#include <kernels/box_spline.h>

#include <cstddef>

namespace bcc {

namespace {

// Stencil offset j out of the sorted frame (m[order[i]] = stencil[i]), in the doubled grid.
Point3 quintic_delta(const Point3& order, int j) {
    Point3 m{};
    for (int i = 0; i < 3; ++i) m[order[i]] = kQuinticStencil[j][i];
    return bcc_to_grid(m);
}

struct Deltas {
    Point3 d[8][32];
    Deltas() {
        for (int key = 0; key < 8; ++key)
            for (int j = 0; j < 32; ++j) d[key][j] = quintic_delta(kFocusOrder[key], j);
    }
};
const Deltas kDeltas;

// Linear element offsets of the stencil for one pair of coset strides. The base point
// P0 = M base has parity pi; point P0 + delta lies in coset (pi + parity(delta)) & 1 at
// index floor(P0/2) + floor((delta + pi)/2). Rebuilt only when the strides change, so
// a volume's evaluations pay one comparison.
struct Offsets {
    int nx[2] = {-1, -1}, ny[2] = {-1, -1};
    std::ptrdiff_t off[8][2][32];

    void build(const CosetView* cs) {
        for (int c = 0; c < 2; ++c) {
            nx[c] = cs[c].n[0];
            ny[c] = cs[c].n[1];
        }
        for (int key = 0; key < 8; ++key)
            for (int pi = 0; pi < 2; ++pi)
                for (int j = 0; j < 32; ++j) {
                    const Point3& d = kDeltas.d[key][j];
                    const int c = (pi + d[0]) & 1;
                    const int i = (d[0] + pi) >> 1, k = (d[1] + pi) >> 1, l = (d[2] + pi) >> 1;
                    off[key][pi][j] = (std::ptrdiff_t(l) * ny[c] + k) * nx[c] + i;
                }
    }
    bool matches(const CosetView* cs) const {
        return nx[0] == cs[0].n[0] && ny[0] == cs[0].n[1] && nx[1] == cs[1].n[0] && ny[1] == cs[1].n[1];
    }
};

// floor((delta + pi)/2) spans [-2, 3] on every axis.
bool inside(const CosetView& v, const Point3& b) {
    for (int i = 0; i < 3; ++i)
        if (b[i] - 2 < v.lo || b[i] + 3 > v.hi[i]) return false;
    return true;
}

}  // namespace

std::array<Point3, 32> quintic_support(const Focus& fo) {
    const Point3 p0 = bcc_to_grid(fo.base);
    std::array<Point3, 32> pts;
    for (int j = 0; j < 32; ++j) {
        const Point3& d = kDeltas.d[fo.key][j];
        pts[j] = {p0[0] + d[0], p0[1] + d[1], p0[2] + d[2]};
    }
    return pts;
}

void quintic_gather(const CosetView* cs, const Focus& fo, double* v) {
    const Point3 p0 = bcc_to_grid(fo.base);
    const int pi = p0[0] & 1;
    const Point3 b{(p0[0] - pi) >> 1, (p0[1] - pi) >> 1, (p0[2] - pi) >> 1};
    if (!inside(cs[0], b) || !inside(cs[1], b)) {
        const Point3* d = kDeltas.d[fo.key];
        for (int j = 0; j < 32; ++j) v[j] = bcc_fetch(cs, p0[0] + d[j][0], p0[1] + d[j][1], p0[2] + d[j][2]);
        return;
    }
    thread_local Offsets table;
    if (!table.matches(cs)) table.build(cs);
    const std::ptrdiff_t* off = table.off[fo.key][pi];
    const float* base[2];
    for (int c = 0; c < 2; ++c) {
        const CosetView& cv = cs[c];
        base[c] = cv.data + ((std::ptrdiff_t(b[2] - cv.lo) * cv.n[1] + (b[1] - cv.lo)) * cv.n[0] + (b[0] - cv.lo));
    }
    // The first 16 stencil points share the base point's coset.
    const float* even = base[pi];
    const float* odd = base[pi ^ 1];
    for (int j = 0; j < 16; ++j) v[j] = even[off[j]];
    for (int j = 16; j < 32; ++j) v[j] = odd[off[j]];
}

}  // namespace bcc
