// Quintic box spline: Algorithm 1 of Finkbeiner et al. 2010 and the B-form (Eq. 11).
#include <bccvol/kernels/box_spline_detail.h>

#include <cmath>
#include <utility>

namespace bcc {

namespace {

// The pieces of Eqs. (7)-(10) times 960 (mu = 1/960, nu = 2/960, eta = 4/960), on the
// fundamental domain x >= y >= z >= 0.
double cube(double t) { return t * t * t; }
double piece_b(double x, double y, double z) {
    return cube(x + y - 4) * (-3 * x * y - 5 * z * z + 2 * x + 2 * y + 20 * z + x * x + y * y - 24);
}
double piece_t2(double x, double y, double z) {
    return 2 * cube(x + z - 2) * (x * x - 9 * x - 3 * x * z + 10 * y - 5 * y * y + 14 + 11 * z + z * z);
}
double piece_t3(double x, double y, double z) {
    return 2 * cube(y + z - 2) * (46 - 30 * x - z - y + 3 * z * y + 5 * x * x - y * y - z * z);
}
double piece_t4(double x, double y, double z) {
    return 4 * cube(x + y - 2) * (x * x + x - 3 * x * y - 5 * z * z + y * y + y - 6);
}
double piece_r3a(double x, double y, double z) {
    return cube(x + y - 4) * (-x * x + 8 * x + 3 * x * y - y * y + 5 * z * z - 16 - 12 * y);
}

template <bool PrintedR2>
double algorithm1(const Vec3& p) {
    double x = std::fabs(p[0]), y = std::fabs(p[1]), z = std::fabs(p[2]);
    if (x < y) std::swap(x, y);
    if (y < z) std::swap(y, z);
    if (x < y) std::swap(x, y);
    double r;
    if (x + y > 4)
        return 0.0;
    else if (x + y < 2)
        r = piece_b(x, y, z) + piece_t2(x, y, z) + piece_t3(x, y, z) - piece_t4(x, y, z);
    else if (x + z < 2)
        // The printed R2 drops T2, which makes the kernel jump across x+y=2.
        r = piece_b(x, y, z) + (PrintedR2 ? 0.0 : piece_t2(x, y, z)) + piece_t3(x, y, z);
    else if (y + z < 2)
        r = x - z > 2 ? piece_r3a(x, y, z) : piece_b(x, y, z) + piece_t3(x, y, z);
    else
        r = piece_b(x, y, z);
    return r * (1.0 / 960.0);
}

}  // namespace

double bsp_quintic(const Vec3& x) { return algorithm1<false>(x); }
double bsp_quintic_printed_r2(const Vec3& x) { return algorithm1<true>(x); }

double bcc_quintic_b(const CosetView* cs, const Vec3& p) {
    const Focus fo = focus(p);
    const std::array<Point3, 32> pts = quintic_support(fo);
    float v[32];
    quintic_gather(cs, fo, v);
    double sum = 0.0;
    for (int j = 0; j < 32; ++j) sum += v[j] * bsp_quintic({pts[j][0] - p[0], pts[j][1] - p[1], pts[j][2] - p[2]});
    return sum;
}

}  // namespace bcc
