#pragma once
// A periodic BCC lattice as one CC grid, sheared (docs/DESIGN.md §prefilter), so that a BCC filter
// costs one real FFT of an even-length axis instead of two coset FFTs with an odd one.
//
// Pick an axis s and call the other two a1 < a2. With coset dims M and M_a1, M_a2 dividing
// M_s, the doubled-grid points
//   x_a1 = 2 u1 + k,  x_a2 = 2 u2 + k,  x_s = k,   u1 < M_a1, u2 < M_a2, k < 2 M_s,
// are every point of the 2M-periodic BCC lattice once: k's period 2M_s moves x_a1 by a
// multiple of 2M_a1 because M_a1 divides M_s. The point's sample is coset k mod 2 at index
// ((u1 + m) mod M_a1, (u2 + m) mod M_a2, m) along (a1, a2, s), m = k div 2. On the (u1, u2, k)
// grid the BCC DFT F(xi) = sum_x f(x) exp(-2 pi i sum_a xi_a x_a / 2M_a) is a plain CC DFT:
// the grid frequency (rho1, rho2, r) is
//   xi_a1 = rho1,  xi_a2 = rho2,  xi_s = r - rho1 M_s/M_a1 - rho2 M_s/M_a2  (mod 2M_s).
// FFTW's half spectrum along k keeps r = 0..M_s; the rest is Hermitian, and a real filter
// even in xi keeps it so.
//
// Why: FFTW's real transforms halve the fastest axis, and the cosets' (203 in the
// benchmark's BCC 203x203x406) is odd, which FFTW serves with its slow generic code; the
// sheared k axis is always even. bccvol-bench-prefilter measures both (docs/results/2026-12-19-prefilter.md).
#include <bccvol/prefilter/real_grid.h>

#include <array>
#include <optional>

namespace bcc {

struct BccShear {
    int axis;                    // s
    int a1, a2;                  // the other two, a1 < a2
    std::array<int, 3> cosets;   // M, the coset dims (x fastest)
    // The sheared grid's dims, its fastest axis first: (2 M_s, M_a1, M_a2).
    std::array<int, 3> grid() const { return {2 * cosets[axis], cosets[a1], cosets[a2]}; }
};

// The shear for coset dims M: the axis s (z, then y, then x, which keep the gathers'
// inner loops contiguous) whose M_s the other two divide, or nothing (then the two-coset
// DFT of bcc_dft.h serves).
std::optional<BccShear> bcc_shear(const std::array<int, 3>& coset_dims);

// Filters a BCC signal held as two float cosets (dims sh.cosets, x fastest, no padding):
// gathers them into the sheared grid in precision T, transforms, calls fn(xi1, xi2, shift,
// a, n) on every spectrum row, where a[r] = F(xi) with xi_a1 = xi1, xi_a2 = xi2 and
// xi_s = (r + shift) mod 2M_s, r < n, transforms back and writes the result, normalized,
// over the cosets. The working memory is the sheared grid alone (2 M_s + 2 reals a row).
// Progress advances 5 times: gather, forward, spectrum pass, inverse, scatter.
template <class T>
using ShearRowFilterT = std::function<void(int xi1, int xi2, int shift, std::complex<T>* a, int n)>;
template <class T>
void bcc_shear_filter(const BccShear& sh, float* coset0, float* coset1,
                      const typename NonDeduced<ShearRowFilterT<T>>::type& fn, Progress& progress);

}  // namespace bcc
