#include <bccvol/kernels/cc_kernels.h>

#include <algorithm>
#include <cmath>

namespace bcc {

// Round half up on every axis, so a point exactly between two samples takes the upper one
// and the kernel below is the matching half-open box.
double cc_nearest(const CosetView* cs, const Vec3& p) {
    return cs[0](int(std::floor(p[0] + 0.5)), int(std::floor(p[1] + 0.5)), int(std::floor(p[2] + 0.5)));
}

double cc_nearest_value(const Vec3& x) {
    for (double c : x)
        if (!(c >= -0.5 && c < 0.5)) return 0.0;
    return 1.0;
}

// The transpose: the one sample cc_nearest reads, clamped as the view clamps it.
void cc_nearest_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                     std::ptrdiff_t* tap, double* weight) {
    const CosetView& v = cs[0];
    for (std::size_t j = 0; j < n; ++j) {
        const int i = std::clamp(int(std::floor(x[j] + 0.5)), v.lo, v.hi[0]) - v.lo;
        const int jj = std::clamp(int(std::floor(y[j] + 0.5)), v.lo, v.hi[1]) - v.lo;
        const int k = std::clamp(int(std::floor(z[j] + 0.5)), v.lo, v.hi[2]) - v.lo;
        tap[j] = (std::ptrdiff_t(k) * v.n[1] + jj) * v.n[0] + i;
        weight[j] = 1.0;
    }
}

}  // namespace bcc
