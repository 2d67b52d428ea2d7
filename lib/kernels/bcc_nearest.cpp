#include <bccvol/kernels/bcc_bsplines.h>

#include <algorithm>
#include <cmath>

namespace bcc {

// The Voronoi cell of a BCC point is a truncated octahedron; the nearest point is the
// closer of the nearest primary (all even) and nearest secondary (all odd) candidates.
// Ties go to the primary coset, matching bcc_nearest_value.
double bcc_nearest(const CosetView* cs, const Vec3& p) {
    int e[3], o[3];
    double de = 0.0, dodd = 0.0;
    for (int a = 0; a < 3; ++a) {
        e[a] = 2 * int(std::floor(0.5 * p[a] + 0.5));
        o[a] = 2 * int(std::floor(0.5 * (p[a] - 1.0) + 0.5)) + 1;
        de += (p[a] - e[a]) * (p[a] - e[a]);
        dodd += (p[a] - o[a]) * (p[a] - o[a]);
    }
    if (de <= dodd) return bcc_fetch(cs, e[0], e[1], e[2]);
    return bcc_fetch(cs, o[0], o[1], o[2]);
}

// Indicator of the origin's Voronoi cell in doubled-grid units: |x_i| <= 1 (bisector to
// (2,0,0)) and |x|+|y|+|z| <= 3/2 (bisector to (1,1,1)).
double bcc_nearest_value(const Vec3& x) {
    const double ax = std::fabs(x[0]), ay = std::fabs(x[1]), az = std::fabs(x[2]);
    return (ax <= 1.0 && ay <= 1.0 && az <= 1.0 && ax + ay + az <= 1.5) ? 1.0 : 0.0;
}

// The transpose: the one sample bcc_nearest reads (the same candidates and tie rule),
// clamped as bcc_fetch clamps it.
void bcc_nearest_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                      std::ptrdiff_t* tap, double* weight) {
    const double* p[3] = {x, y, z};
    const std::ptrdiff_t size0 = std::ptrdiff_t(cs[0].n[0]) * cs[0].n[1] * cs[0].n[2];
    for (std::size_t j = 0; j < n; ++j) {
        int e[3], o[3];
        double de = 0.0, dodd = 0.0;
        for (int a = 0; a < 3; ++a) {
            e[a] = 2 * int(std::floor(0.5 * p[a][j] + 0.5));
            o[a] = 2 * int(std::floor(0.5 * (p[a][j] - 1.0) + 0.5)) + 1;
            de += (p[a][j] - e[a]) * (p[a][j] - e[a]);
            dodd += (p[a][j] - o[a]) * (p[a][j] - o[a]);
        }
        const int* u = de <= dodd ? e : o;
        const int c = u[0] & 1;
        const CosetView& v = cs[c];
        int q[3];
        for (int a = 0; a < 3; ++a) q[a] = std::clamp((u[a] - c) >> 1, v.lo, v.hi[a]) - v.lo;
        tap[j] = c * size0 + (std::ptrdiff_t(q[2]) * v.n[1] + q[1]) * v.n[0] + q[0];
        weight[j] = 1.0;
    }
}

}  // namespace bcc
