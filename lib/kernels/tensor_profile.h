#pragma once
// The 1-D factor of a tensor-product CC kernel: what separable resampling needs to filter
// one axis at a time (lib/resample/separable.h). Per axis it yields the same first tap and
// weights as the kernel's 3-D pp-form evaluator, so both paths weight the same samples.
#include <cmath>

namespace bcc {

struct TensorProfile {
    int taps;          // samples weighted per axis
    int first_offset;  // first tap = floor(x + shift) + first_offset
    double shift;      // 0.5 for nearest (rounds half up), 0 for the B-splines
    void (*weights)(double t, double* w);  // taps weights at fraction t in [0, 1)

    // First tap index at CC index coordinate x; writes the taps weights to w.
    int taps_at(double x, double* w) const {
        const double s = x + shift;
        const double f = std::floor(s);
        weights(s - f, w);
        return int(f) + first_offset;
    }
};

extern const TensorProfile nearest_profile;  // cc-nearest
extern const TensorProfile linear_profile;   // cc-trilinear
extern const TensorProfile cubic_profile;    // cc-tricubic

}  // namespace bcc
