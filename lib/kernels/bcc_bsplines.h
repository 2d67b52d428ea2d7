#pragma once
// BCC kernels built from CC pieces: nearest (Voronoi cell) and the Csébfalvi-Hadwiger
// BCC B-splines (the same tensor B-spline on each coset, averaged).
#include <bccvol/lattice/volume.h>

#include <cstddef>

namespace bcc {
double bcc_nearest(const CosetView* cs, const Vec3& p);
double bcc_nearest_value(const Vec3& x);
double bcc_trilinear_pp(const CosetView* cs, const Vec3& p);
double bcc_trilinear_b(const CosetView* cs, const Vec3& p);
double bcc_trilinear_value(const Vec3& x);
double bcc_tricubic_pp(const CosetView* cs, const Vec3& p);
double bcc_tricubic_b(const CosetView* cs, const Vec3& p);
double bcc_tricubic_value(const Vec3& x);
// The pp-forms at blocks of points (BlockFn, kernel.h).
void bcc_trilinear_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n, double* out);
void bcc_tricubic_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n, double* out);
// Their transposed forms (BlockTapsFn, kernel.h).
void bcc_nearest_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                      std::ptrdiff_t* tap, double* weight);
void bcc_trilinear_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                           std::ptrdiff_t* tap, double* weight);
void bcc_tricubic_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                          std::ptrdiff_t* tap, double* weight);
}  // namespace bcc
