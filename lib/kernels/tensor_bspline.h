#pragma once
// Separable B-splines on a CC grid: the machinery shared by the CC B-splines and the
// Csébfalvi-Hadwiger BCC B-splines (the same tensor B-spline on each coset, averaged).
// pp-form: per-axis weights once per evaluation. B-form: the 3D kernel evaluated afresh
// at each neighbour, as a direct convolution sum would.
#include <bccvol/kernels/kernel.h>  // kTapBlock
#include <bccvol/lattice/volume.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace bcc {

// Degree-1 B-spline (hat), support [-1,1].
struct Linear1D {
    static constexpr int taps = 2;
    static constexpr int first_offset = 0;  // first tap = floor(x) + first_offset
    static void weights(double t, double* w) {
        w[0] = 1.0 - t;
        w[1] = t;
    }
    static double value(double x) {
        x = std::fabs(x);
        return x < 1.0 ? 1.0 - x : 0.0;
    }
};

// Uniform cubic B-spline, support [-2,2]; not interpolating (value 2/3 at 0).
struct Cubic1D {
    static constexpr int taps = 4;
    static constexpr int first_offset = -1;
    static void weights(double t, double* w) {
        const double s = 1.0 - t, t2 = t * t, t3 = t2 * t;
        w[0] = s * s * s / 6.0;
        w[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
        w[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
        w[3] = t3 / 6.0;
    }
    static double value(double x) {
        x = std::fabs(x);
        if (x < 1.0) return (4.0 - 6.0 * x * x + 3.0 * x * x * x) / 6.0;
        if (x < 2.0) {
            const double s = 2.0 - x;
            return s * s * s / 6.0;
        }
        return 0.0;
    }
};

template <class K>
double tensor_pp(const CosetView& v, const Vec3& q) {
    int i0[3];
    double w[3][K::taps];
    for (int a = 0; a < 3; ++a) {
        const double f = std::floor(q[a]);
        i0[a] = int(f) + K::first_offset;
        K::weights(q[a] - f, w[a]);
    }
    double sum = 0.0;
    for (int k = 0; k < K::taps; ++k) {
        double sj = 0.0;
        for (int j = 0; j < K::taps; ++j) {
            double si = 0.0;
            for (int i = 0; i < K::taps; ++i) si += w[0][i] * v(i0[0] + i, i0[1] + j, i0[2] + k);
            sj += w[1][j] * si;
        }
        sum += w[2][k] * sj;
    }
    return sum;
}

// tensor_pp at a block of points (x, y, z: coordinates in v's index space). The same weights and the same order of
// summation as tensor_pp, so the same doubles; what the block saves is the call, and the
// clamp of every fetch: the clamped index offsets are found once per axis and point.
template <class K>
void tensor_pp_block(const CosetView& v, const double* x, const double* y, const double* z, std::size_t n,
                     double* out) {
    constexpr std::size_t B = 64;
    constexpr int T = K::taps;
    int i0[3][B];
    double w[3][T][B];
    const double* q[3] = {x, y, z};
    const std::ptrdiff_t stride[3] = {1, v.n[0], std::ptrdiff_t(v.n[0]) * v.n[1]};
    for (std::size_t j0 = 0; j0 < n; j0 += B) {
        const std::size_t m = std::min(B, n - j0);
        for (int a = 0; a < 3; ++a)
            for (std::size_t j = 0; j < m; ++j) {
                // floor as an int: the same double as std::floor for |q| < 2^31, without the call.
                const double qa = q[a][j0 + j];
                const int i = int(qa) - (qa < double(int(qa)));
                i0[a][j] = i + K::first_offset;
                double wt[T];
                K::weights(qa - i, wt);
                for (int t = 0; t < T; ++t) w[a][t][j] = wt[t];
            }
        for (std::size_t j = 0; j < m; ++j) {
            std::ptrdiff_t off[3][T];
            for (int a = 0; a < 3; ++a)
                for (int t = 0; t < T; ++t) off[a][t] = (std::clamp(i0[a][j] + t, v.lo, v.hi[a]) - v.lo) * stride[a];
            double sum = 0.0;
            for (int k = 0; k < T; ++k) {
                double sj = 0.0;
                for (int jj = 0; jj < T; ++jj) {
                    const float* row = v.data + off[2][k] + off[1][jj];
                    double si = 0.0;
                    for (int i = 0; i < T; ++i) si += w[0][i][j] * double(row[off[0][i]]);
                    sj += w[1][jj][j] * si;
                }
                sum += w[2][k][j] * sj;
            }
            out[j0 + j] = sum;
        }
    }
}

// The transpose of tensor_pp_block (BlockTapsFn's layout, kernel.h): the T^3 clamped
// fetches' flat indices (plus `base`, the coset's offset) from tap slot `first` on, and
// scale w_x w_y w_z as their weights.
template <class K>
void tensor_pp_taps(const CosetView& v, const double* x, const double* y, const double* z, std::size_t n,
                    std::ptrdiff_t base, double scale, std::size_t first, std::ptrdiff_t* tap, double* weight) {
    constexpr std::size_t B = kTapBlock;
    constexpr int T = K::taps;
    const double* q[3] = {x, y, z};
    const std::ptrdiff_t stride[3] = {1, v.n[0], std::ptrdiff_t(v.n[0]) * v.n[1]};
    for (std::size_t j = 0; j < n; ++j) {
        std::ptrdiff_t off[3][T];
        double w[3][T];
        for (int a = 0; a < 3; ++a) {
            const double qa = q[a][j];
            const int i = int(qa) - (qa < double(int(qa)));
            K::weights(qa - i, w[a]);
            for (int t = 0; t < T; ++t)
                off[a][t] = (std::clamp(i + K::first_offset + t, v.lo, v.hi[a]) - v.lo) * stride[a];
        }
        std::size_t t = first;
        for (int k = 0; k < T; ++k)
            for (int jj = 0; jj < T; ++jj) {
                const double wjk = scale * w[2][k] * w[1][jj];
                for (int i = 0; i < T; ++i, ++t) {
                    tap[t * B + j] = base + off[2][k] + off[1][jj] + off[0][i];
                    weight[t * B + j] = wjk * w[0][i];
                }
            }
    }
}

template <class K>
double tensor_b(const CosetView& v, const Vec3& q) {
    int i0[3];
    for (int a = 0; a < 3; ++a) i0[a] = int(std::floor(q[a])) + K::first_offset;
    double sum = 0.0;
    for (int k = i0[2]; k < i0[2] + K::taps; ++k)
        for (int j = i0[1]; j < i0[1] + K::taps; ++j)
            for (int i = i0[0]; i < i0[0] + K::taps; ++i)
                sum += K::value(q[0] - i) * K::value(q[1] - j) * K::value(q[2] - k) * v(i, j, k);
    return sum;
}

template <class K>
double tensor_value(const Vec3& x) {
    return K::value(x[0]) * K::value(x[1]) * K::value(x[2]);
}

// BCC B-splines: coset c holds the points 2i + c of the doubled grid, so its own index
// coordinate is (p - c) / 2; the reconstruction is the mean of the two cosets'.
template <class K, double (*Eval)(const CosetView&, const Vec3&)>
double bcc_tensor(const CosetView* cs, const Vec3& p) {
    const Vec3 q0{0.5 * p[0], 0.5 * p[1], 0.5 * p[2]};
    const Vec3 q1{0.5 * (p[0] - 1.0), 0.5 * (p[1] - 1.0), 0.5 * (p[2] - 1.0)};
    return 0.5 * (Eval(cs[0], q0) + Eval(cs[1], q1));
}

// bcc_tensor at a block of points: each coset's tensor_pp_block in its own index coordinates,
// averaged as the scalar form does.
template <class K>
void bcc_tensor_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                      double* out) {
    constexpr std::size_t B = 64;
    double q[3][B];
    const double* p[3] = {x, y, z};
    for (std::size_t j0 = 0; j0 < n; j0 += B) {
        const std::size_t m = std::min(B, n - j0);
        double t0[B];
        for (int a = 0; a < 3; ++a)
            for (std::size_t j = 0; j < m; ++j) q[a][j] = 0.5 * p[a][j0 + j];
        tensor_pp_block<K>(cs[0], q[0], q[1], q[2], m, t0);
        for (int a = 0; a < 3; ++a)
            for (std::size_t j = 0; j < m; ++j) q[a][j] = 0.5 * (p[a][j0 + j] - 1.0);
        tensor_pp_block<K>(cs[1], q[0], q[1], q[2], m, out + j0);
        for (std::size_t j = 0; j < m; ++j) out[j0 + j] = 0.5 * (t0[j] + out[j0 + j]);
    }
}

// The transpose of bcc_tensor_block: coset 0's taps, then coset 1's, each weight 1/2.
template <class K>
void bcc_tensor_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                     std::ptrdiff_t* tap, double* weight) {
    constexpr std::size_t B = kTapBlock;
    constexpr std::size_t T3 = std::size_t(K::taps) * K::taps * K::taps;
    double q[3][B] = {};
    const double* p[3] = {x, y, z};
    for (int a = 0; a < 3; ++a)
        for (std::size_t j = 0; j < n; ++j) q[a][j] = 0.5 * p[a][j];
    tensor_pp_taps<K>(cs[0], q[0], q[1], q[2], n, 0, 0.5, 0, tap, weight);
    for (int a = 0; a < 3; ++a)
        for (std::size_t j = 0; j < n; ++j) q[a][j] = 0.5 * (p[a][j] - 1.0);
    const std::ptrdiff_t base = std::ptrdiff_t(cs[0].n[0]) * cs[0].n[1] * cs[0].n[2];
    tensor_pp_taps<K>(cs[1], q[0], q[1], q[2], n, base, 0.5, T3, tap, weight);
}

// Kernel attached to one lattice point, in doubled-grid units (weight 1/2: two cosets).
template <class K>
double bcc_tensor_value(const Vec3& x) {
    return 0.5 * tensor_value<K>({0.5 * x[0], 0.5 * x[1], 0.5 * x[2]});
}

}  // namespace bcc
