#pragma once
// Shared test fixtures: small random volumes and the direct convolution sum
// sum_k D_k K(p - k) over every lattice point near p — the definition every evaluator
// (pp-form and B-form) must agree with.
#include <kernels/kernel.h>
#include <lattice/volume.h>

#include <cmath>
#include <functional>
#include <random>

namespace bcc::test {

inline Volume random_volume(LatticeKind kind, const std::string& size, int pad, unsigned seed) {
    Volume v(parse_lattice_size(kind, size, Box{}, pad));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int c = 0; c < v.spec.coset_count(); ++c)
        for (float& x : v.coset[c]) x = u(rng);
    return v;
}

inline void fill(Volume& v, const std::function<double(const Vec3&)>& f) {
    const auto d = v.spec.stored_dims();
    const int p = v.spec.pad;
    for (int c = 0; c < v.spec.coset_count(); ++c)
        for (int k = -p; k < d[2] - p; ++k)
            for (int j = -p; j < d[1] - p; ++j)
                for (int i = -p; i < d[0] - p; ++i) {
                    const Vec3 lat = v.spec.kind == LatticeKind::CC
                                         ? Vec3{double(i), double(j), double(k)}
                                         : Vec3{double(2 * i + c), double(2 * j + c), double(2 * k + c)};
                    v.at(c, i, j, k) = float(f(lat));
                }
}

// Calls visit(k) for every lattice point k (lattice coordinates) within radius r of p
// in the L-inf norm.
inline void for_lattice_points_near(LatticeKind kind, const Vec3& p, double r,
                                    const std::function<void(int, int, int)>& visit) {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = int(std::floor(p[a] - r)) - 1;
        hi[a] = int(std::ceil(p[a] + r)) + 1;
    }
    for (int w = lo[2]; w <= hi[2]; ++w)
        for (int v = lo[1]; v <= hi[1]; ++v)
            for (int u = lo[0]; u <= hi[0]; ++u) {
                if (kind == LatticeKind::BCC && !((u & 1) == (v & 1) && (v & 1) == (w & 1))) continue;
                visit(u, v, w);
            }
}

inline double fetch(const CosetView* cs, LatticeKind kind, int u, int v, int w) {
    return kind == LatticeKind::CC ? cs[0](u, v, w) : bcc_fetch(cs, u, v, w);
}

inline double direct_sum(const Kernel& k, const CosetView* cs, const Vec3& p) {
    double s = 0;
    for_lattice_points_near(k.lattice, p, k.support_radius, [&](int u, int v, int w) {
        s += k.value({p[0] - u, p[1] - v, p[2] - w}) * fetch(cs, k.lattice, u, v, w);
    });
    return s;
}

inline int points_in_support(const Kernel& k, const Vec3& p) {
    int n = 0;
    for_lattice_points_near(k.lattice, p, k.support_radius, [&](int u, int v, int w) {
        if (k.value({p[0] - u, p[1] - v, p[2] - w}) != 0.0) ++n;
    });
    return n;
}

// A random position inside the stored data of a volume (lattice coordinates).
inline Vec3 random_position(std::mt19937& rng, const LatticeSpec& s) {
    const Vec3 top = s.to_lattice(s.box.hi);
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<double>(0.0, top[a])(rng);
    return p;
}

}  // namespace bcc::test
