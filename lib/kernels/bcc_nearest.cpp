#include <kernels/bcc_bsplines.h>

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

}  // namespace bcc
