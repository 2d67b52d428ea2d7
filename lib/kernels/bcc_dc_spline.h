#pragma once
// DC-spline on BCC (Domonkos & Csébfalvi, VMV 2010): trilinear interpolation on the
// doubled grid, after a discrete filter fills in its non-BCC points. The unit cube holding
// x has BCC points at two opposite corners (one per coset); each of the other six corners
// is the mean of its two axis-adjacent BCC neighbours (same coset, one step either side
// along the one axis whose parity differs). As a kernel: psi(d) = L(d) + (1/2) sum over
// the six unit axis vectors e of L(d - e), L the trilinear hat of the doubled grid.
// Interpolating, C0, 8 lattice points per evaluation.
#include <bccvol/lattice/volume.h>

namespace bcc {
double bcc_dc_pp(const CosetView* cs, const Vec3& p);
double bcc_dc_b(const CosetView* cs, const Vec3& p);
double bcc_dc_value(const Vec3& x);
}  // namespace bcc
