#pragma once
// CC kernels: nearest, trilinear and tricubic (uniform cubic B-spline) on one grid.
#include <bccvol/lattice/volume.h>

#include <cstddef>

namespace bcc {
double cc_nearest(const CosetView* cs, const Vec3& p);
double cc_nearest_value(const Vec3& x);
double cc_trilinear_pp(const CosetView* cs, const Vec3& p);
double cc_trilinear_b(const CosetView* cs, const Vec3& p);
double cc_trilinear_value(const Vec3& x);
double cc_tricubic_pp(const CosetView* cs, const Vec3& p);
double cc_tricubic_b(const CosetView* cs, const Vec3& p);
double cc_tricubic_value(const Vec3& x);
// The pp-forms at blocks of points (BlockFn, kernel.h).
void cc_trilinear_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n, double* out);
void cc_tricubic_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n, double* out);
// Their transposed forms (BlockTapsFn, kernel.h).
void cc_nearest_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                     std::ptrdiff_t* tap, double* weight);
void cc_trilinear_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                          std::ptrdiff_t* tap, double* weight);
void cc_tricubic_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                         std::ptrdiff_t* tap, double* weight);
}  // namespace bcc
