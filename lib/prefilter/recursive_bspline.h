#pragma once
// The classical cubic B-spline prefilter (Unser; Thévenaz et al. 2000) with mirror
// boundaries: per axis a causal and an anti-causal first-order recursion with the pole
// z = sqrt(3) - 2 and the gain 6, so that sum_k c_k beta3(j - k) = f_j with c extended by
// whole-sample symmetry (c_{-k} = c_k, c_{n-1+k} = c_{n-1-k}). No FFT, no periodic seam.
#include <bccvol/prefilter/real_grid.h>

namespace bcc {

// In place on the samples of g (the spatial layout, not a spectrum); the recursions compute
// in double and store in the grid's type (double or float, both instantiated).
template <class T>
void cubic_bspline_prefilter_mirror(RealGridT<T>& g);

}  // namespace bcc
