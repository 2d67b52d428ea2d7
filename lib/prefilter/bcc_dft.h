#pragma once
// The exact DFT of a periodic BCC lattice from two coset FFTs (Alim & Möller; docs/DESIGN.md §prefilter),
// at the cost of a CC FFT of the same number of samples and with no zero-embedding.
//
// Coset c holds the doubled-grid points p = 2n + c(1,1,1), n in [0,M) (M = coset dims), so
// the lattice has period N = 2M. With F(xi) = sum_p f(p) exp(-2 pi i sum_a xi_a p_a / N_a)
// and F0, F1 the cosets' own DFTs:
//   F(k)          = F0(k) + w(k) F1(k),   w(k) = exp(-2 pi i (kx/Nx + ky/Ny + kz/Nz)),
//   F(k + Mx e_x) = F0(k) - w(k) F1(k),
// because a shift by Mx e_x leaves the primary phases alone and negates w. The frequencies
// k and k + Mx e_x, k in [0,M), are all 2|M| distinct BCC frequencies: xi and xi' give the
// same character on the lattice iff xi - xi' = (jx Mx, jy My, jz Mz) with jx+jy+jz even.
// Only FFTW's half spectrum kx = 0..Mx/2 is kept; the rest follows by Hermitian symmetry.
#include <bccvol/prefilter/real_grid.h>

#include <functional>

namespace bcc {

// Templates over the grids' real type (double or float: real_grid.h), instantiated for both.
// After bcc_forward, spectrum_row(ky,kz)[kx] of c0 is F(k) and of c1 is F(k + Mx e_x).
template <class T>
void bcc_forward(RealGridT<T>& c0, RealGridT<T>& c1);
// The inverse of bcc_forward, normalized: the samples come back.
template <class T>
void bcc_inverse(RealGridT<T>& c0, RealGridT<T>& c1);

// Filters a BCC signal in the frequency domain in one pass over the spectrum: transform,
// fn(ky, kz, a, b, n) on each row with a[kx] = F(k) and b[kx] = F(k + Mx e_x), kx < n,
// transform back (normalized). Progress advances once per transform and once
// for the spectrum pass (5 in all).
template <class T>
using BccRowFilterT = std::function<void(int ky, int kz, std::complex<T>* a, std::complex<T>* b, int n)>;
using BccRowFilter = BccRowFilterT<double>;
template <class T>
void bcc_filter(RealGridT<T>& c0, RealGridT<T>& c1, const typename NonDeduced<BccRowFilterT<T>>::type& fn,
                Progress& progress);

}  // namespace bcc
