#include <prefilter/kernel_spectrum.h>
#include <util/error.h>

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

KernelSpectrum::Row KernelSpectrum::row(int fy, int fz) const {
    Row r;
    r.s_ = this;
    r.sum_.assign(r_ + 1, 0.0);
    for (const Tap& t : taps_) r.sum_[t.q[0]] += t.weight * cosine(1, fy, t.q[1]) * cosine(2, fz, t.q[2]);
    return r;
}

double KernelSpectrum::Row::operator()(int fx) const {
    const double* c = &s_->cos_[0][std::size_t(fx) * (s_->r_ + 1)];
    double g = 0;
    for (int q = 0; q <= s_->r_; ++q) g += sum_[q] * c[q];
    return g;
}

}  // namespace bcc
