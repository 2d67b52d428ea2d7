#include <bccvol/prefilter/bcc_shear.h>
#include <bccvol/util/progress.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace bcc {

std::optional<BccShear> bcc_shear(const std::array<int, 3>& m) {
    for (int s : {2, 1, 0}) {
        const int a1 = s == 0 ? 1 : 0, a2 = s == 2 ? 1 : 2;
        if (m[s] % m[a1] == 0 && m[s] % m[a2] == 0) return BccShear{s, a1, a2, m};
    }
    return std::nullopt;
}

namespace {

// Walks the sheared grid row by row (u1, u2) and, per row, the samples k = 2m + c in
// blocks of m: the row's writes stay contiguous, and the reads are kBlock runs per coset
// that advance together along a1 (contiguous in the coset when a1 is x). fn(grid value,
// sample) moves one value either way.
constexpr int kBlock = 16;

template <class T, class Fn>
void for_each_pair(const BccShear& sh, RealGridT<T>& g, float* const cosets[2], Fn&& fn) {
    const auto& d = sh.cosets;
    const std::size_t stride[3] = {1, std::size_t(d[0]), std::size_t(d[0]) * d[1]};
    const int n1 = d[sh.a1], n2 = d[sh.a2], ns = d[sh.axis];
    const std::size_t s1 = stride[sh.a1], s2 = stride[sh.a2], ss = stride[sh.axis];
    tbb::parallel_for(tbb::blocked_range<int>(0, n2), [&](const tbb::blocked_range<int>& range) {
        for (int u2 = range.begin(); u2 != range.end(); ++u2)
            for (int m0 = 0; m0 < ns; m0 += kBlock) {
                const int m1 = std::min(ns, m0 + kBlock);
                // Per m: the offset of (u1 = 0) and where u1 + m wraps past M_a1.
                std::size_t base[kBlock];
                int wrap_at[kBlock];
                for (int m = m0; m < m1; ++m) {
                    const int i1 = m % n1, i2 = (u2 + m) % n2;
                    base[m - m0] = std::size_t(i1) * s1 + std::size_t(i2) * s2 + std::size_t(m) * ss;
                    wrap_at[m - m0] = n1 - i1;
                }
                const std::size_t back = std::size_t(n1) * s1;
                for (int u1 = 0; u1 < n1; ++u1) {
                    T* row = g.row(u1, u2);
                    for (int b = 0; b < m1 - m0; ++b) {
                        const std::size_t at = base[b] + std::size_t(u1) * s1 - (u1 >= wrap_at[b] ? back : 0);
                        const int k = 2 * (m0 + b);
                        fn(row[k], cosets[0][at]);
                        fn(row[k + 1], cosets[1][at]);
                    }
                }
            }
    });
}

}  // namespace

template <class T>
void bcc_shear_filter(const BccShear& sh, float* coset0, float* coset1,
                      const typename NonDeduced<ShearRowFilterT<T>>::type& fn, Progress& progress) {
    float* const cosets[2] = {coset0, coset1};
    RealGridT<T> g(sh.grid(), typename RealGridT<T>::Uninitialized{});
    for_each_pair(sh, g, cosets, [](T& grid, float& sample) { grid = T(sample); });
    progress.add(1);
    load_fft_wisdom<T>(progress.sink());
    g.forward();
    progress.add(1);
    const int ns = sh.cosets[sh.axis], period = 2 * ns;
    const int q1 = ns / sh.cosets[sh.a1], q2 = ns / sh.cosets[sh.a2];
    const int n = g.half_x();
    for_each_spectrum_row(g.dims(), [&](int rho1, int rho2) {
        // rho1 q1 + rho2 q2 < 2 M_s: one subtraction reduces it.
        const int shift = (period - (rho1 * q1 + rho2 * q2)) % period;
        fn(rho1, rho2, shift, g.spectrum_row(rho1, rho2), n);
    });
    progress.add(1);
    g.inverse();
    progress.add(1);
    const T scale = T(1.0 / double(g.size()));
    for_each_pair(sh, g, cosets, [scale](T& grid, float& sample) { sample = float(grid * scale); });
    progress.add(1);
}

template void bcc_shear_filter<double>(const BccShear&, float*, float*, const ShearRowFilterT<double>&, Progress&);
template void bcc_shear_filter<float>(const BccShear&, float*, float*, const ShearRowFilterT<float>&, Progress&);

}  // namespace bcc
