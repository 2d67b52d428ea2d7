#include <bccvol/prefilter/bcc_dft.h>
#include <bccvol/util/error.h>
#include <bccvol/util/progress.h>

#include <cmath>
#include <vector>

namespace bcc {

namespace {

// w(k) = exp(-pi i (kx/Mx + ky/My + kz/Mz)), one table per axis, computed in double and
// rounded once to the grid's type.
template <class T>
struct Twiddle {
    std::vector<std::complex<T>> t[3];
    explicit Twiddle(const RealGridT<T>& g) {
        const double pi = std::acos(-1.0);
        const int n[3] = {g.half_x(), g.dims()[1], g.dims()[2]};
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < n[a]; ++k)
                t[a].push_back(std::complex<T>(std::polar(1.0, -pi * double(k) / double(g.dims()[a]))));
    }
};

template <class T>
void check_pair(const RealGridT<T>& c0, const RealGridT<T>& c1) {
    if (c0.dims() != c1.dims()) throw Error("BCC DFT: expected two cosets of equal dimensions");
}

// x y, and conj(x) y, written out: std::complex's operator* checks for NaN and calls a
// library routine (Annex G), which keeps these loops scalar and costs more than the
// arithmetic; the values here are finite.
template <class T>
std::complex<T> mul(const std::complex<T>& x, const std::complex<T>& y) {
    return {x.real() * y.real() - x.imag() * y.imag(), x.real() * y.imag() + x.imag() * y.real()};
}
template <class T>
std::complex<T> conj_mul(const std::complex<T>& x, const std::complex<T>& y) {
    return {x.real() * y.real() + x.imag() * y.imag(), x.real() * y.imag() - x.imag() * y.real()};
}

template <class T>
void combine_row(const Twiddle<T>& tw, int ky, int kz, std::complex<T>* a, std::complex<T>* b, int n) {
    const std::complex<T> wyz = mul(tw.t[1][ky], tw.t[2][kz]);
    for (int kx = 0; kx < n; ++kx) {
        const std::complex<T> f0 = a[kx], wf1 = mul(mul(tw.t[0][kx], wyz), b[kx]);
        a[kx] = f0 + wf1;
        b[kx] = f0 - wf1;
    }
}

// The inverse of combine_row with the c2r normalization 1/|M| folded in.
template <class T>
void split_row(const Twiddle<T>& tw, int ky, int kz, std::complex<T>* a, std::complex<T>* b, int n, double scale) {
    const std::complex<T> wyz = mul(tw.t[1][ky], tw.t[2][kz]);
    const T s = T(0.5 * scale);
    for (int kx = 0; kx < n; ++kx) {
        const std::complex<T> fa = a[kx], fb = b[kx];
        a[kx] = s * (fa + fb);
        b[kx] = s * conj_mul(mul(tw.t[0][kx], wyz), fa - fb);
    }
}

}  // namespace

template <class T>
void bcc_forward(RealGridT<T>& c0, RealGridT<T>& c1) {
    check_pair(c0, c1);
    c0.forward();
    c1.forward();
    const Twiddle<T> tw(c0);
    for_each_spectrum_row(c0.dims(), [&](int ky, int kz) {
        combine_row(tw, ky, kz, c0.spectrum_row(ky, kz), c1.spectrum_row(ky, kz), c0.half_x());
    });
}

template <class T>
void bcc_inverse(RealGridT<T>& c0, RealGridT<T>& c1) {
    check_pair(c0, c1);
    const Twiddle<T> tw(c0);
    const double scale = 1.0 / double(c0.size());
    for_each_spectrum_row(c0.dims(), [&](int ky, int kz) {
        split_row(tw, ky, kz, c0.spectrum_row(ky, kz), c1.spectrum_row(ky, kz), c0.half_x(), scale);
    });
    c0.inverse();
    c1.inverse();
}

template <class T>
void bcc_filter(RealGridT<T>& c0, RealGridT<T>& c1, const typename NonDeduced<BccRowFilterT<T>>::type& fn,
                Progress& progress) {
    check_pair(c0, c1);
    load_fft_wisdom<T>(progress.sink());
    c0.forward();
    progress.add(1);
    c1.forward();
    progress.add(1);
    // Combine, filter and split each row while it is in cache.
    const Twiddle<T> tw(c0);
    const double scale = 1.0 / double(c0.size());
    const int n = c0.half_x();
    for_each_spectrum_row(c0.dims(), [&](int ky, int kz) {
        std::complex<T>* a = c0.spectrum_row(ky, kz);
        std::complex<T>* b = c1.spectrum_row(ky, kz);
        combine_row(tw, ky, kz, a, b, n);
        fn(ky, kz, a, b, n);
        split_row(tw, ky, kz, a, b, n, scale);
    });
    progress.add(1);
    c0.inverse();
    progress.add(1);
    c1.inverse();
    progress.add(1);
}

template void bcc_forward<double>(RealGrid&, RealGrid&);
template void bcc_forward<float>(RealGridF&, RealGridF&);
template void bcc_inverse<double>(RealGrid&, RealGrid&);
template void bcc_inverse<float>(RealGridF&, RealGridF&);
template void bcc_filter<double>(RealGrid&, RealGrid&, const BccRowFilterT<double>&, Progress&);
template void bcc_filter<float>(RealGridF&, RealGridF&, const BccRowFilterT<float>&, Progress&);

}  // namespace bcc
