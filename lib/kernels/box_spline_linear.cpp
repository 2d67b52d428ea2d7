// Linear box spline (Finkbeiner et al. 2010, §3.2.1): B-form and pp-form.
#include <bccvol/kernels/box_spline_detail.h>

#include <cmath>
#include <utility>

namespace bcc {

double bsp_linear(const Vec3& p) {
    double x = std::fabs(p[0]), y = std::fabs(p[1]), z = std::fabs(p[2]);
    if (x < y) std::swap(x, y);
    if (y < z) std::swap(y, z);
    if (x < y) std::swap(x, y);
    if (x + y > 2.0) return 0.0;
    return 1.0 - 0.5 * (x + y);  // the printed (2-(x+y))/8 times 4: 1 at the origin
}

double bcc_linear_b(const CosetView* cs, const Vec3& p) {
    const Focus fo = focus(p);
    const std::array<Point3, 4> pts = linear_support(fo);
    float v[4];
    linear_gather(cs, fo, v);
    double sum = 0.0;
    for (int j = 0; j < 4; ++j) sum += v[j] * bsp_linear({pts[j][0] - p[0], pts[j][1] - p[1], pts[j][2] - p[2]});
    return sum;
}

// Eq. (12): barycentric interpolation on the tetrahedron of focus.
double bcc_linear_pp(const CosetView* cs, const Vec3& p) {
    const Focus fo = focus(p);
    float v[4];
    linear_gather(cs, fo, v);
    const double d0 = v[0], d1 = v[1], d2 = v[2], d3 = v[3];
    return d0 + fo.a * (d1 - d0) + fo.b * (d2 - d1) + fo.c * (d3 - d2);
}

BCC_BLOCK_CLONES
void bcc_linear_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                         double* out) {
    FocusBlock fb;
    alignas(64) float v[4 * kBoxBlock];
    for (std::size_t j0 = 0; j0 < n; j0 += kBoxBlock) {
        const std::size_t m = std::min(kBoxBlock, n - j0);
        focus_block(x + j0, y + j0, z + j0, m, fb);
        linear_gather_block(cs, fb.p0, fb.key, m, v);
        for (std::size_t j = 0; j < m; ++j) {
            const double d0 = v[j], d1 = v[kBoxBlock + j], d2 = v[2 * kBoxBlock + j], d3 = v[3 * kBoxBlock + j];
            out[j0 + j] = d0 + fb.a[j] * (d1 - d0) + fb.b[j] * (d2 - d1) + fb.c[j] * (d3 - d2);
        }
    }
}

// The transpose of the barycentric form: d0 (1-a) + d1 (a-b) + d2 (b-c) + d3 c.
void bcc_linear_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                        std::ptrdiff_t* tap, double* weight) {
    static_assert(kBoxBlock == kTapBlock, "the taps' layout is the gathers'");
    FocusBlock fb{};  // value-initialised: n may be 0
    focus_block(x, y, z, n, fb);
    linear_taps_block(cs, fb.p0, fb.key, n, tap);
    for (std::size_t j = 0; j < n; ++j) {
        weight[j] = 1.0 - fb.a[j];
        weight[kTapBlock + j] = fb.a[j] - fb.b[j];
        weight[2 * kTapBlock + j] = fb.b[j] - fb.c[j];
        weight[3 * kTapBlock + j] = fb.c[j];
    }
}

}  // namespace bcc
