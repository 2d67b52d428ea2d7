#include <bccvol/prefilter/kernel_spectrum.h>
#include <bccvol/util/error.h>

#include <algorithm>
#include <cmath>

namespace bcc {

KernelSpectrum::KernelSpectrum(const Kernel& k, const std::array<int, 3>& period) {
    const int R = int(std::floor(k.support_radius));
    for (int w = 0; w <= R; ++w)
        for (int v = 0; v <= R; ++v)
            for (int u = 0; u <= R; ++u) {
                if (k.lattice == LatticeKind::BCC && !((u & 1) == (v & 1) && (v & 1) == (w & 1))) continue;
                const double x = k.value({double(u), double(v), double(w)});
                int orbit = 0;
                for (int sx : {1, -1})
                    for (int sy : {1, -1})
                        for (int sz : {1, -1}) {
                            const int q[3] = {sx * u, sy * v, sz * w};
                            if ((sx < 0 && !u) || (sy < 0 && !v) || (sz < 0 && !w)) continue;
                            if (std::fabs(k.value({double(q[0]), double(q[1]), double(q[2])}) - x) > 1e-12)
                                throw Error(std::string("prefilter: kernel '") + k.name +
                                            "' is not symmetric under axis reflections; expected a symmetric kernel");
                            ++orbit;
                        }
                if (x == 0.0) continue;
                taps_.push_back({{u, v, w}, orbit * x});
                dc_ += orbit * x;
                r_ = std::max({r_, u, v, w});
            }
    const double two_pi = 2.0 * std::acos(-1.0);
    for (int a = 0; a < 3; ++a) {
        const long n = period[a];
        cos_[a].resize(std::size_t(n) * (r_ + 1));
        for (long f = 0; f < n; ++f)
            for (int q = 0; q <= r_; ++q)  // reduced first, so that large f q keeps full accuracy
                cos_[a][std::size_t(f) * (r_ + 1) + q] = std::cos(two_pi * double((f * q) % n) / double(n));
    }
}

KernelSpectrum::Row KernelSpectrum::row_along(int axis, int f1, int f2) const {
    const int b1 = axis == 0 ? 1 : 0, b2 = axis == 2 ? 1 : 2;
    Row r;
    r.s_ = this;
    r.axis_ = axis;
    r.sum_.assign(r_ + 1, 0.0);
    for (const Tap& t : taps_) r.sum_[t.q[axis]] += t.weight * cosine(b1, f1, t.q[b1]) * cosine(b2, f2, t.q[b2]);
    return r;
}

double KernelSpectrum::Row::operator()(int f) const {
    const double* c = &s_->cos_[axis_][std::size_t(f) * (s_->r_ + 1)];
    double g = 0;
    for (int q = 0; q <= s_->r_; ++q) g += sum_[q] * c[q];
    return g;
}

}  // namespace bcc
