#include <kernels/cc_kernels.h>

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

}  // namespace bcc
