#include <kernels/bcc_cosine_weighted.h>
#include <kernels/tensor_bspline.h>

#include <cmath>

namespace bcc {

namespace {

// cos(pi x) with x first reduced to [-1, 1]: exact (+-1) at integers, so the kernel is
// exactly 0 and 1 at lattice points, and exactly even.
double cos_pi(double x) {
    constexpr double pi = 3.14159265358979323846;
    return std::cos(pi * (x - 2.0 * std::round(0.5 * x)));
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
