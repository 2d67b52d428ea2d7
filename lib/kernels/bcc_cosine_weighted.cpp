#include <bccvol/kernels/bcc_cosine_weighted.h>
#include <bccvol/kernels/tensor_bspline.h>

#include <array>
#include <cmath>

namespace bcc {

namespace {

// (-1)^n / (2n)!, n = 0..10: the Taylor series of cos in z = t^2.
constexpr std::array<double, 11> cos_taylor() {
    std::array<double, 11> k{};
    double f = 1.0;
    for (int n = 0; n <= 10; ++n) {
        if (n > 0) f /= -double((2 * n - 1) * (2 * n));
        k[n] = f;
    }
    return k;
}
constexpr std::array<double, 11> kCosTaylor = cos_taylor();

// cos(pi x): x reduced to a in [0, 1/2] by periodicity, evenness and
// cos(pi a) = -cos(pi (1 - a)), then the series to (pi a)^20, whose remainder is below
// (pi/2)^22 / 22! < 2e-17: std::cos's accuracy without its call (three per evaluation
// were most of what the weight added). Exact (+-1) at integers, so the kernel is exactly
// 0 and 1 at lattice points, and exactly even.
double cos_pi(double x) {
    constexpr double pi = 3.14159265358979323846;
    double a = std::fabs(x - 2.0 * std::floor(0.5 * x + 0.5));  // in [0, 1]
    const bool flip = a > 0.5;
    if (flip) a = 1.0 - a;
    const double z = (pi * a) * (pi * a);
    double c = 0.0;
    for (int n = 10; n >= 0; --n) c = c * z + kCosTaylor[n];
    return flip ? -c : c;
}

// Written as a sum over 6 so that W is exactly 1 and 0 on the two cosets.
double cosine_weight(const Vec3& x) { return (3.0 + cos_pi(x[0]) + cos_pi(x[1]) + cos_pi(x[2])) / 6.0; }

template <class K>
double cw_value(const Vec3& d) {
    return tensor_value<K>({0.5 * d[0], 0.5 * d[1], 0.5 * d[2]}) * cosine_weight(d);
}

// pp-form: the cosines once per point, separable weights per coset.
template <class K>
double cw_pp(const CosetView* cs, const Vec3& p) {
    const double w = cosine_weight(p);
    const Vec3 q0{0.5 * p[0], 0.5 * p[1], 0.5 * p[2]};
    const Vec3 q1{0.5 * (p[0] - 1.0), 0.5 * (p[1] - 1.0), 0.5 * (p[2] - 1.0)};
    return w * tensor_pp<K>(cs[0], q0) + (1.0 - w) * tensor_pp<K>(cs[1], q1);
}

// B-form: the kernel psi, cosines included, afresh at each of the coset taps.
template <class K>
double cw_b(const CosetView* cs, const Vec3& p) {
    double sum = 0.0;
    for (int c = 0; c < 2; ++c) {
        int i0[3];
        for (int a = 0; a < 3; ++a) i0[a] = int(std::floor(0.5 * (p[a] - c))) + K::first_offset;
        for (int k = i0[2]; k < i0[2] + K::taps; ++k)
            for (int j = i0[1]; j < i0[1] + K::taps; ++j)
                for (int i = i0[0]; i < i0[0] + K::taps; ++i)
                    sum += cw_value<K>({p[0] - (2 * i + c), p[1] - (2 * j + c), p[2] - (2 * k + c)}) * cs[c](i, j, k);
    }
    return sum;
}

}  // namespace

double bcc_cwlb_pp(const CosetView* cs, const Vec3& p) { return cw_pp<Linear1D>(cs, p); }
double bcc_cwlb_b(const CosetView* cs, const Vec3& p) { return cw_b<Linear1D>(cs, p); }
double bcc_cwlb_value(const Vec3& x) { return cw_value<Linear1D>(x); }
double bcc_cwcb_pp(const CosetView* cs, const Vec3& p) { return cw_pp<Cubic1D>(cs, p); }
double bcc_cwcb_b(const CosetView* cs, const Vec3& p) { return cw_b<Cubic1D>(cs, p); }
double bcc_cwcb_value(const Vec3& x) { return cw_value<Cubic1D>(x); }

}  // namespace bcc
