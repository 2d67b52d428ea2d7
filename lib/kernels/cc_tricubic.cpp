#include <kernels/cc_kernels.h>
#include <kernels/tensor_bspline.h>

namespace bcc {
double cc_tricubic_pp(const CosetView* cs, const Vec3& p) { return tensor_pp<Cubic1D>(cs[0], p); }
double cc_tricubic_b(const CosetView* cs, const Vec3& p) { return tensor_b<Cubic1D>(cs[0], p); }
double cc_tricubic_value(const Vec3& x) { return tensor_value<Cubic1D>(x); }
}  // namespace bcc
