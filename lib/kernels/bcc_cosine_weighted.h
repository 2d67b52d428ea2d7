#pragma once
// Cosine-weighted B-splines on BCC (Csébfalvi, TVCG 2013): the tensor B-spline of each
// coset on its own grid, blended by W(x) = 1/2 + (1/6)(cos(pi x) + cos(pi y) + cos(pi z))
// (doubled grid; W = 1 on the primary coset, 0 on the secondary) instead of averaged:
//   f(x) = W(x) T0(x) + (1 - W(x)) T1(x).
// Since cos(pi (x - k)) = +-cos(pi x) for k on the primary / secondary coset, this is one
// kernel for both cosets: psi(d) = phi(d / 2) W(d), phi the CC tensor B-spline. Trilinear
// (CWLB) interpolates as it is; tricubic (CWCB) through the prefilter, which decouples
// into one CC cubic B-spline prefilter per coset, since psi vanishes at the other
// coset's points.
#include <bccvol/lattice/volume.h>

namespace bcc {
double bcc_cwlb_pp(const CosetView* cs, const Vec3& p);
double bcc_cwlb_b(const CosetView* cs, const Vec3& p);
double bcc_cwlb_value(const Vec3& x);
double bcc_cwcb_pp(const CosetView* cs, const Vec3& p);
double bcc_cwcb_b(const CosetView* cs, const Vec3& p);
double bcc_cwcb_value(const Vec3& x);
}  // namespace bcc
