#include <kernels/bcc_bsplines.h>
#include <kernels/tensor_bspline.h>

namespace bcc {
double bcc_tricubic_pp(const CosetView* cs, const Vec3& p) { return bcc_tensor<Cubic1D, tensor_pp<Cubic1D>>(cs, p); }
double bcc_tricubic_b(const CosetView* cs, const Vec3& p) { return bcc_tensor<Cubic1D, tensor_b<Cubic1D>>(cs, p); }
double bcc_tricubic_value(const Vec3& x) { return bcc_tensor_value<Cubic1D>(x); }
}  // namespace bcc
