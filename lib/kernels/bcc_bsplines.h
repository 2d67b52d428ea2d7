#pragma once
// BCC kernels built from CC pieces: nearest (Voronoi cell) and the Csébfalvi-Hadwiger
// BCC B-splines (the same tensor B-spline on each coset, averaged).
#include <lattice/volume.h>

namespace bcc {
double bcc_nearest(const CosetView* cs, const Vec3& p);
double bcc_nearest_value(const Vec3& x);
double bcc_trilinear_pp(const CosetView* cs, const Vec3& p);
double bcc_trilinear_b(const CosetView* cs, const Vec3& p);
double bcc_trilinear_value(const Vec3& x);
double bcc_tricubic_pp(const CosetView* cs, const Vec3& p);
double bcc_tricubic_b(const CosetView* cs, const Vec3& p);
double bcc_tricubic_value(const Vec3& x);
}  // namespace bcc
