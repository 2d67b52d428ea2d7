#include <bccvol/kernels/cc_kernels.h>
#include <bccvol/kernels/tensor_bspline.h>

namespace bcc {
double cc_tricubic_pp(const CosetView* cs, const Vec3& p) { return tensor_pp<Cubic1D>(cs[0], p); }
double cc_tricubic_b(const CosetView* cs, const Vec3& p) { return tensor_b<Cubic1D>(cs[0], p); }
double cc_tricubic_value(const Vec3& x) { return tensor_value<Cubic1D>(x); }
void cc_tricubic_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                          double* out) {
    tensor_pp_block<Cubic1D>(cs[0], x, y, z, n, out);
}
void cc_tricubic_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                   std::ptrdiff_t* tap, double* weight) {
    tensor_pp_taps<Cubic1D>(cs[0], x, y, z, n, 0, 1.0, 0, tap, weight);
}

}  // namespace bcc
