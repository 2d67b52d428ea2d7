#pragma once
// Shared test fixtures: small random volumes and the direct convolution sum
// sum_k D_k K(p - k) over every lattice point near p — the definition every evaluator
// (pp-form and B-form) must agree with.
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/util/progress.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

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

// Every update a step sends, as the CLI's progress line would get it.
struct UpdateRecorder final : ProgressSink {
    struct Update {
        std::uint64_t done, total;
        std::string what;
    };
    std::vector<Update> updates;
    void update(std::uint64_t done, std::uint64_t total, const std::string& what) override {
        updates.push_back({done, total, what});
    }
};

// The coefficients a kernel reconstructs the samples v with: v itself for an interpolating
// kernel, else v prefiltered (periodic, the kernel's default epsilon, as the paper's tables).
inline Volume periodic_coefficients(Volume v, const Kernel& k) {
    if (!k.interpolating) {
        PrefilterOptions o;
        o.boundary = Boundary::Periodic;
        o.epsilon = default_epsilon(k);
        prefilter(v, k, o);
    }
    return v;
}

// The candidates bccvol plan tries (lib/eval/plan.cpp): every kernel on the samples, each
// non-interpolating one prefiltered too, each with a quasi filter quasi-interpolated, and
// (unless least_squares is false) each fitted by least squares.
inline int plan_candidate_count(bool least_squares = true) {
    int n = 0;
    for (const Kernel& k : kernels()) n += (k.interpolating ? 1 : 2) + (*k.quasi_filters ? 1 : 0) + int(least_squares);
    return n;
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

// One family of knot planes: normal . x in spacing * Z (lattice coordinates).
struct KnotPlane {
    Vec3 normal;
    double spacing;
};

// The plane families a registry knot bit set names (kernel.h, KnotPlanes).
inline std::vector<KnotPlane> knot_planes(unsigned knots) {
    std::vector<KnotPlane> out;
    if (knots & kAxisKnots)
        for (int a = 0; a < 3; ++a) {
            Vec3 n{0, 0, 0};
            n[a] = 1;
            out.push_back({n, 1.0});
        }
    if (knots & kDiagonalKnots)
        for (int a = 0; a < 3; ++a)
            for (int b = a + 1; b < 3; ++b)
                for (double sgn : {1.0, -1.0}) {
                    Vec3 n{0, 0, 0};
                    n[a] = 1;
                    n[b] = sgn;
                    out.push_back({n, 2.0});
                }
    return out;
}

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// x moved along the normal onto the nearest plane of the family.
inline Vec3 onto_nearest_plane(const KnotPlane& kp, const Vec3& x) {
    const double c = dot(kp.normal, x), n2 = dot(kp.normal, kp.normal);
    const double shift = (c - kp.spacing * std::round(c / kp.spacing)) / n2;
    return {x[0] - shift * kp.normal[0], x[1] - shift * kp.normal[1], x[2] - shift * kp.normal[2]};
}

// x + t * normal / |normal|.
inline Vec3 along(const Vec3& x, const Vec3& normal, double t) {
    const double s = t / std::sqrt(dot(normal, normal));
    return {x[0] + s * normal[0], x[1] + s * normal[1], x[2] + s * normal[2]};
}

// Distance from x to the nearest plane of every family but `own` (x lies on one of own's).
inline double distance_to_other_planes(const std::vector<KnotPlane>& planes, const Vec3& x, const KnotPlane& own) {
    double d = 1e300;
    for (const KnotPlane& kp : planes) {
        if (&kp == &own) continue;
        const double c = dot(kp.normal, x);
        d = std::min(d, std::fabs(c - kp.spacing * std::round(c / kp.spacing)) / std::sqrt(dot(kp.normal, kp.normal)));
    }
    return d;
}

// Whether the kernel is piecewise polynomial of the row's degree, so that a fit of that
// degree recovers its derivatives exactly. The cosine-weighted family is not: on each
// piece it is a polynomial of the row's degree times the analytic weight W (kernel.h).
inline bool polynomial_pieces(const Kernel& k) { return k.family != Family::CosineWeighted; }

// The derivatives of orders 0..deg at t = 0 of the degree-deg polynomial through
// f(x + j h n/|n|), j = 0..deg: exact when f is one polynomial on that segment.
inline std::vector<double> derivatives_along(double (*f)(const Vec3&), const Vec3& x, const Vec3& normal, double h,
                                             int deg) {
    const int m = deg + 1;
    // Vandermonde in s = t / h (nodes 0..deg), solved by Gaussian elimination.
    std::vector<std::vector<double>> a(m, std::vector<double>(m + 1));
    for (int j = 0; j < m; ++j) {
        double p = 1;
        for (int i = 0; i < m; ++i, p *= j) a[j][i] = p;
        a[j][m] = f(along(x, normal, j * h));
    }
    for (int c = 0; c < m; ++c) {
        int piv = c;
        for (int r = c + 1; r < m; ++r)
            if (std::fabs(a[r][c]) > std::fabs(a[piv][c])) piv = r;
        std::swap(a[c], a[piv]);
        for (int r = 0; r < m; ++r) {
            if (r == c) continue;
            const double q = a[r][c] / a[c][c];
            for (int i = c; i <= m; ++i) a[r][i] -= q * a[c][i];
        }
    }
    std::vector<double> d(m);
    double fact = 1, hp = 1;
    for (int i = 0; i < m; ++i, fact *= i, hp *= h) d[i] = fact * (a[i][m] / a[i][i]) / hp;
    return d;
}

}  // namespace bcc::test
