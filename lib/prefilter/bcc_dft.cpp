#include <prefilter/bcc_dft.h>
#include <util/error.h>
#include <util/progress.h>

#include <cmath>
#include <vector>

namespace bcc {

namespace {

// w(k) = exp(-pi i (kx/Mx + ky/My + kz/Mz)), one table per axis.
struct Twiddle {
    std::vector<Complex> t[3];
    explicit Twiddle(const RealGrid& g) {
        const double pi = std::acos(-1.0);
        const int n[3] = {g.half_x(), g.dims()[1], g.dims()[2]};
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < n[a]; ++k) t[a].push_back(std::polar(1.0, -pi * double(k) / double(g.dims()[a])));
    }
};

void check_pair(const RealGrid& c0, const RealGrid& c1) {
    if (c0.dims() != c1.dims()) throw Error("BCC DFT: expected two cosets of equal dimensions");
}

void combine_row(const Twiddle& tw, int ky, int kz, Complex* a, Complex* b, int n) {
    const Complex wyz = tw.t[1][ky] * tw.t[2][kz];
    for (int kx = 0; kx < n; ++kx) {
        const Complex f0 = a[kx], wf1 = tw.t[0][kx] * wyz * b[kx];
        a[kx] = f0 + wf1;
        b[kx] = f0 - wf1;
    }
}

// The inverse of combine_row with the c2r normalization 1/|M| folded in.
void split_row(const Twiddle& tw, int ky, int kz, Complex* a, Complex* b, int n, double scale) {
    const Complex wyz = std::conj(tw.t[1][ky] * tw.t[2][kz]);
    const double s = 0.5 * scale;
    for (int kx = 0; kx < n; ++kx) {
        const Complex fa = a[kx], fb = b[kx];
        a[kx] = s * (fa + fb);
        b[kx] = s * std::conj(tw.t[0][kx]) * wyz * (fa - fb);
    }
}

}  // namespace

void bcc_forward(RealGrid& c0, RealGrid& c1) {
    check_pair(c0, c1);
    c0.forward();
    c1.forward();
    const Twiddle tw(c0);
    for_each_spectrum_row(c0.dims(), [&](int ky, int kz) {
        combine_row(tw, ky, kz, c0.spectrum_row(ky, kz), c1.spectrum_row(ky, kz), c0.half_x());
    });
}

void bcc_inverse(RealGrid& c0, RealGrid& c1) {
    check_pair(c0, c1);
    const Twiddle tw(c0);
    const double scale = 1.0 / double(c0.size());
    for_each_spectrum_row(c0.dims(), [&](int ky, int kz) {
        split_row(tw, ky, kz, c0.spectrum_row(ky, kz), c1.spectrum_row(ky, kz), c0.half_x(), scale);
    });
    c0.inverse();
    c1.inverse();
}

void bcc_filter(RealGrid& c0, RealGrid& c1, const BccRowFilter& fn, Progress& progress) {
    check_pair(c0, c1);
    c0.forward();
    progress.add(1);
    c1.forward();
    progress.add(1);
    // Combine, filter and split each row while it is in cache.
    const Twiddle tw(c0);
    const double scale = 1.0 / double(c0.size());
    const int n = c0.half_x();
    for_each_spectrum_row(c0.dims(), [&](int ky, int kz) {
        Complex* a = c0.spectrum_row(ky, kz);
        Complex* b = c1.spectrum_row(ky, kz);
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

}  // namespace bcc
