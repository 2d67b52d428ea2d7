#pragma once
// The exact least-squares fit of a tensor-product kernel's coefficients on a CC target to the
// samples of a CC scan over a box of its grid points (issue 19; docs/DESIGN.md §resample). The
// reconstruction at scan point p is sum c_ijk phi(x_p - i) phi(y_p - j) phi(z_p - k), so the
// system matrix is A_z (x) A_y (x) A_x, with banded 1-D A_a (the box's points along axis a by the
// target's stored coefficients along a) holding the taps and weights the separable resampler
// uses (lib/resample/separable.cpp), the coset view's clamp-to-edge folded in: a tap beyond the
// stored range adds its weight to the edge coefficient. Every stored coefficient, padding
// included, is an unknown (the evaluator reads padded samples as they are, and clamps only past
// them). With lambda = 0 the solution is pinv(A_a) applied along each axis (minimum norm where a
// coefficient is unconstrained); with lambda > 0 it is (A^T A + lambda I)^-1 (A^T b + lambda
// prior), exact through each 1-D Gram's eigendecomposition. The library writes nothing.
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>

#include <array>
#include <vector>

namespace bcc {

// Whether the exact separable solve applies: a CC scan of samples, a CC target, a kernel with
// a 1-D profile (Kernel::tensor), and no mask.
bool separable_least_squares_applies(const Volume& scan, const Kernel& k, const LatticeSpec& target, bool masked);

struct SeparableLeastSquaresReport {
    double residual_rms = 0;              // over the box's points: RMS of reconstruction - scan
    double relative_normal_residual = 0;  // |A^T (A c - b) + lambda (c - prior)| / |A^T b + lambda prior|
};

// Coefficients of k on `target` (padding included) minimising the squared error of k's
// reconstruction at the scan's grid points with index in [lo, hi] (inclusive, per axis; clamped
// to the scan's stored range, padding included, as eval --reference's region is), plus lambda |c - prior|^2. lambda >= 0; `prior` has the spec of
// target, null for 0. `report` may be null. Throws Error when the solve does not apply, the box
// is empty or lambda is negative. The result's meta is empty: the caller describes it.
// weak > 0 (with a prior) pulls the coefficients the box sees weakly toward it, axis by axis:
// each 1-D Gram G_a gains weak x its largest diagonal entry on the coefficients whose diagonal
// is below weak_below of it, and the solve is (x)G'_a (c - prior) = A^T (b - A prior) (plus
// lambda), so a coefficient seen only by kernel tails along some axis no longer takes whatever
// helps the fit (the CG path's pull, DESIGN §resample, in a form the Kronecker structure keeps).
Volume least_squares_separable(const Volume& scan, const Kernel& k, const LatticeSpec& target,
                               const std::array<int, 3>& lo, const std::array<int, 3>& hi, const Volume* prior,
                               double lambda, SeparableLeastSquaresReport* report, double weak = 0,
                               double weak_below = 0);
// The same coefficients in double precision (storage order, padding included), before the
// result's rounding to float: for tests and callers that go on computing with them.
std::vector<double> least_squares_separable_values(const Volume& scan, const Kernel& k, const LatticeSpec& target,
                                                   const std::array<int, 3>& lo, const std::array<int, 3>& hi,
                                                   const Volume* prior, double lambda,
                                                   SeparableLeastSquaresReport* report, double weak = 0,
                                                   double weak_below = 0);

}  // namespace bcc
