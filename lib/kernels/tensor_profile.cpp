#include <bccvol/kernels/tensor_bspline.h>
#include <bccvol/kernels/tensor_profile.h>

namespace bcc {

namespace {
void nearest_weights(double, double* w) { w[0] = 1.0; }
}  // namespace

// The B-spline weights are tensor_bspline.h's, the ones cc_trilinear_pp / cc_tricubic_pp use.
const TensorProfile nearest_profile{1, 0, 0.5, nearest_weights};
const TensorProfile linear_profile{Linear1D::taps, Linear1D::first_offset, 0.0, Linear1D::weights};
const TensorProfile cubic_profile{Cubic1D::taps, Cubic1D::first_offset, 0.0, Cubic1D::weights};

}  // namespace bcc
