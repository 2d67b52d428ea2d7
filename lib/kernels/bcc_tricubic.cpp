#include <bccvol/kernels/bcc_bsplines.h>
#include <bccvol/kernels/tensor_bspline.h>

namespace bcc {
double bcc_tricubic_pp(const CosetView* cs, const Vec3& p) { return bcc_tensor<Cubic1D, tensor_pp<Cubic1D>>(cs, p); }
double bcc_tricubic_b(const CosetView* cs, const Vec3& p) { return bcc_tensor<Cubic1D, tensor_b<Cubic1D>>(cs, p); }
double bcc_tricubic_value(const Vec3& x) { return bcc_tensor_value<Cubic1D>(x); }
void bcc_tricubic_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                           double* out) {
    bcc_tensor_block<Cubic1D>(cs, x, y, z, n, out);
}
void bcc_tricubic_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                   std::ptrdiff_t* tap, double* weight) {
    bcc_tensor_taps<Cubic1D>(cs, x, y, z, n, tap, weight);
}

}  // namespace bcc
