#pragma once
// The linear and quintic box splines on the BCC lattice (Finkbeiner et al. 2010, §3.2;
// docs/DESIGN.md §kernels) and the 7-direction quartic (Kim 2013), in doubled-grid units
// (primary spacing 2). What the registry and the evaluators' callers need; the stencil
// internals (the focus sort, support points, gathers) are box_spline_detail.h, which only
// the box splines' own .cpp files and their tests include.
//
// In BCC coordinates p' = M^-1 p = ((x+y)/2, (x+z)/2, (y+z)/2), M = [xi1 xi2 xi3], the
// lattice is Z^3 and the directions become e1, e2, e3, -(1,1,1): the knot planes are
// p'_i in Z and p'_i - p'_j in Z, so both splines are one polynomial on each Kuhn
// tetrahedron. One sort of the fractional parts of p' (the "focus") names that
// tetrahedron and, for all neighbours at once, which piece of the kernel applies.
#include <bccvol/kernels/kernel.h>  // BlockFn, BCC_BLOCK_CLONES
#include <bccvol/lattice/volume.h>

#include <cstddef>

namespace bcc {

// Algorithm 1, linear, times 4 so that it interpolates (1 at the origin). Support:
// x+y <= 2 after abs and sort (L-inf half-width 2).
double bsp_linear(const Vec3& x);
// Algorithm 1, quintic, mu=1/960, nu=1/480, eta=1/240, with the corrected R2 = B+T2+T3.
// Support: x+y <= 4 after abs and sort (L-inf half-width 4). Not interpolating.
double bsp_quintic(const Vec3& x);
// The same with the paper's printed R2 (= B+T3): discontinuous across x+y=2; kept only
// so that the continuity test can show it fails.
double bsp_quintic_printed_r2(const Vec3& x);
// The quartic: directions (-1,1,1), (1,-1,1), (1,1,-1), (-1,-1,-1), (2,0,0), (0,2,0),
// (0,0,2), i.e. bsp_linear averaged over the cube [-1,1]^3; degree 4, C2, lattice sum 1.
// Support: |x_a| <= 3 and |x_a| + |x_b| <= 4 (L-inf half-width 3). Not interpolating:
// 3/8 at the origin, 1/16 at the 8 nearest and 1/48 at the 6 second-nearest points.
double bsp_quartic(const Vec3& x);

// Reconstructions at p (doubled grid) from BCC data in cs[0] (primary), cs[1] (secondary).
double bcc_linear_b(const CosetView* cs, const Vec3& p);    // sum of D_i bsp_linear(P_i - p), 4 points
double bcc_linear_pp(const CosetView* cs, const Vec3& p);   // barycentric on the tetrahedron of focus
double bcc_quintic_b(const CosetView* cs, const Vec3& p);   // sum of D_i bsp_quintic(P_i - p), 32 points
double bcc_quintic_pp(const CosetView* cs, const Vec3& p);  // the tetrahedron's polynomial, 32 fetches
double bcc_quartic_b(const CosetView* cs, const Vec3& p);   // sum of D_i bsp_quartic(P_i - p), 30 points
double bcc_quartic_pp(const CosetView* cs, const Vec3& p);  // per coset, tail masses times differences
// The pp-forms at blocks of points (BlockFn, kernel.h): the focus of every point of a block in
// one loop across points, then the gathers, then the polynomial in one loop across points
// (the same arithmetic as the scalar form, so the compiler's vector lanes are points).
void bcc_linear_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                         double* out);
void bcc_quintic_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                          double* out);
void bcc_quartic_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                          double* out);
// Their transposed forms (BlockTapsFn, kernel.h): the same gathers' indices, and the weights
// that the polynomials give each slot.
void bcc_linear_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                        std::ptrdiff_t* tap, double* weight);
void bcc_quintic_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                         std::ptrdiff_t* tap, double* weight);
void bcc_quartic_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                         std::ptrdiff_t* tap, double* weight);

}  // namespace bcc
