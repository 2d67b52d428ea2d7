#include <bccvol/prefilter/recursive_bspline.h>
#include <bccvol/util/error.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstddef>
#include <vector>

namespace bcc {

namespace {

const double kPole = std::sqrt(3.0) - 2.0;
const double kGain = (1.0 - kPole) * (1.0 - 1.0 / kPole);  // 6
// Beyond this many terms z^k is below double precision: the causal start needs no more.
const int kHorizon = int(std::ceil(std::log(1e-17) / std::log(std::fabs(kPole))));

// Filters `width` adjacent lines at once: element i of line l is at x[l + i * step], so the
// inner loops run over contiguous memory for the y and z axes.
template <class T>
void filter_lines(T* x, int n, std::ptrdiff_t step, int width) {
    const double z = kPole;
    if (n < 2) return;
    auto at = [&](int i) { return x + i * step; };
    std::vector<double> start(width);
    if (n > kHorizon) {
        // c+(0) = sum_k z^k f(k), truncated where the terms vanish.
        double zk = 1.0;
        for (int i = 0; i < kHorizon; ++i, zk *= z)
            for (int l = 0; l < width; ++l) start[l] += zk * at(i)[l];
    } else {
        // Exact for the mirror extension of period 2n-2.
        double zk = z, z2k = std::pow(z, n - 1);
        const double iz = 1.0 / z;
        for (int l = 0; l < width; ++l) start[l] = at(0)[l] + z2k * at(n - 1)[l];
        z2k *= z2k * iz;
        for (int i = 1; i < n - 1; ++i, zk *= z, z2k *= iz)
            for (int l = 0; l < width; ++l) start[l] += (zk + z2k) * at(i)[l];
        for (int l = 0; l < width; ++l) start[l] /= 1.0 - zk * zk;
    }
    for (int l = 0; l < width; ++l) at(0)[l] = kGain * start[l];
    for (int i = 1; i < n; ++i)
        for (int l = 0; l < width; ++l) at(i)[l] = kGain * at(i)[l] + z * at(i - 1)[l];
    // Anti-causal start for the mirror extension (c-(n-1) from c+(n-1), c+(n-2)).
    for (int l = 0; l < width; ++l) at(n - 1)[l] = (z / (z * z - 1.0)) * (at(n - 1)[l] + z * at(n - 2)[l]);
    for (int i = n - 2; i >= 0; --i)
        for (int l = 0; l < width; ++l) at(i)[l] = z * (at(i + 1)[l] - at(i)[l]);
}

}  // namespace

template <class T>
void cubic_bspline_prefilter_mirror(RealGridT<T>& g) {
    // The recursions run on the grid's own rows; a grid of external samples has none.
    if (g.external()) throw Error("mirror prefilter: expected a grid that holds its samples, given external ones");
    const auto d = g.dims();
    const std::ptrdiff_t pitch = 2 * g.half_x(), slice = pitch * d[1];
    // x: each row alone; y: the rows of a slice together; z: one row of every slice together.
    tbb::parallel_for(tbb::blocked_range<int>(0, d[1] * d[2]), [&](const tbb::blocked_range<int>& r) {
        for (int s = r.begin(); s != r.end(); ++s) filter_lines(g.row(s % d[1], s / d[1]), d[0], 1, 1);
    });
    tbb::parallel_for(tbb::blocked_range<int>(0, d[2]), [&](const tbb::blocked_range<int>& r) {
        for (int k = r.begin(); k != r.end(); ++k) filter_lines(g.row(0, k), d[1], pitch, d[0]);
    });
    tbb::parallel_for(tbb::blocked_range<int>(0, d[1]), [&](const tbb::blocked_range<int>& r) {
        for (int j = r.begin(); j != r.end(); ++j) filter_lines(g.row(j, 0), d[2], slice, d[0]);
    });
}

template void cubic_bspline_prefilter_mirror<double>(RealGrid&);
template void cubic_bspline_prefilter_mirror<float>(RealGridF&);

}  // namespace bcc
