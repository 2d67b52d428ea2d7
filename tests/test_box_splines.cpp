// The BCC box splines: Algorithm 1 (with the corrected R2) against an independent
// reference, its symmetry, support and smoothness across every region boundary, and the
// pp-form against the B-form; the quartic's stencil, frames and prefilter facts (its kernel
// against the generic evaluator: test_box_spline_generic.cpp).
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/io/holds_keys.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/kernels/box_spline_detail.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/prefilter/prefilter.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <vector>

using namespace bcc;

namespace {

const int kPoints = 100000;

// BCC data over a vector, padded by NaN guards so that any read outside the coset shows.
struct BccData {
    static constexpr int kGuard = 4096;
    std::vector<float> store[2];
    CosetView cs[2];

    // f(u,v,w) at doubled-grid points; coset index range [-pad, dims-1+pad].
    BccData(const Point3& dims, int pad, const std::function<double(int, int, int)>& f) {
        const Point3 n{dims[0] + 2 * pad, dims[1] + 2 * pad, dims[2] + 2 * pad};
        for (int c = 0; c < 2; ++c) {
            store[c].assign(std::size_t(n[0]) * n[1] * n[2] + 2 * kGuard, std::numeric_limits<float>::quiet_NaN());
            float* d = store[c].data() + kGuard;
            for (int k = 0; k < n[2]; ++k)
                for (int j = 0; j < n[1]; ++j)
                    for (int i = 0; i < n[0]; ++i)
                        d[(std::size_t(k) * n[1] + j) * n[0] + i] =
                            float(f(2 * (i - pad) + c, 2 * (j - pad) + c, 2 * (k - pad) + c));
            cs[c] = CosetView{d, -pad, {dims[0] - 1 + pad, dims[1] - 1 + pad, dims[2] - 1 + pad}, n};
        }
    }
};

BccData random_bcc(const Point3& dims, int pad, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    return BccData(dims, pad, [&](int, int, int) { return u(rng); });
}

Vec3 random_point(std::mt19937& rng, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    return {u(rng), u(rng), u(rng)};
}

// Every BCC point within L-inf distance r + 1 of p.
template <class F>
void for_bcc_points_near(const Vec3& p, double r, F visit) {
    test::for_lattice_points_near(LatticeKind::BCC, p, r, [&](int u, int v, int w) { visit(Point3{u, v, w}); });
}

// The convolution sum of Eq. (11) over every lattice point near p, clamped fetches.
double direct_sum(KernelFn k, double radius, const CosetView* cs, const Vec3& p) {
    double s = 0;
    for_bcc_points_near(p, radius, [&](const Point3& q) {
        s += k({q[0] - p[0], q[1] - p[1], q[2] - p[2]}) * bcc_fetch(cs, q[0], q[1], q[2]);
    });
    return s;
}

Vec3 to_bcc(const Vec3& x) { return {0.5 * (x[0] + x[1]), 0.5 * (x[0] + x[2]), 0.5 * (x[1] + x[2])}; }
Vec3 to_grid(const Vec3& m) { return {m[0] + m[1] - m[2], m[0] - m[1] + m[2], -m[0] + m[1] + m[2]}; }

// --- The independent reference: in BCC coordinates the quintic's directions are
// e1,e1,e2,e2,e3,e3,d,d, so it is the trilinear B-spline (centred hats) smoothed by a
// centred hat along (1,1,1): no shift, and unit integrals give the lattice sum 1.
// Integrated exactly: on each piece between breakpoints the integrand has degree <= 4.
double hat(double t) { return std::max(0.0, 1.0 - std::fabs(t)); }

template <class F>
double integrate_diagonal(std::vector<double> breaks, F integrand) {
    static const double node[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
    static const double weight[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    breaks.push_back(-1.0);
    breaks.push_back(0.0);
    breaks.push_back(1.0);
    std::sort(breaks.begin(), breaks.end());
    double sum = 0;
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
        const double lo = std::max(breaks[i], -1.0), hi = std::min(breaks[i + 1], 1.0);
        if (hi <= lo) continue;
        for (int g = 0; g < 3; ++g) {
            const double s = 0.5 * (lo + hi) + 0.5 * (hi - lo) * node[g];
            sum += 0.5 * (hi - lo) * weight[g] * hat(s) * integrand(s);
        }
    }
    return sum;
}

double quintic_reference(const Vec3& x) {
    const Vec3 q = to_bcc(x);
    std::vector<double> breaks;
    for (double qi : q)
        for (int k = -1; k <= 1; ++k) breaks.push_back(qi + k);
    return integrate_diagonal(breaks, [&](double s) { return hat(q[0] - s) * hat(q[1] - s) * hat(q[2] - s); });
}

// integral hat(s) T(p' + s(1,1,1)) ds, T the trilinear interpolant of the data over Z^3.
double quintic_reconstruction_reference(const CosetView* cs, const Vec3& p) {
    const Vec3 q = to_bcc(p);
    std::vector<double> breaks;
    for (double qi : q)
        for (int k = -3; k <= 3; ++k) breaks.push_back(std::floor(qi) + k - qi);
    return integrate_diagonal(breaks, [&](double s) {
        double t = 0;
        int m[3];
        double f[3];
        for (int i = 0; i < 3; ++i) {
            m[i] = int(std::floor(q[i] + s));
            f[i] = q[i] + s - m[i];
        }
        for (int v = 0; v < 8; ++v) {
            const Point3 k{m[0] + (v & 1), m[1] + (v >> 1 & 1), m[2] + (v >> 2 & 1)};
            const Point3 g{k[0] + k[1] - k[2], k[0] - k[1] + k[2], -k[0] + k[1] + k[2]};
            t += (v & 1 ? f[0] : 1 - f[0]) * (v >> 1 & 1 ? f[1] : 1 - f[1]) * (v >> 2 & 1 ? f[2] : 1 - f[2]) *
                 bcc_fetch(cs, g[0], g[1], g[2]);
        }
        return t;
    });
}

// The 48 signed axis permutations.
std::vector<Vec3> signed_permutations(const Vec3& x) {
    std::vector<Vec3> out;
    int perm[3] = {0, 1, 2};
    do
        for (int s = 0; s < 8; ++s)
            out.push_back({(s & 1 ? -1 : 1) * x[perm[0]], (s & 2 ? -1 : 1) * x[perm[1]], (s & 4 ? -1 : 1) * x[perm[2]]});
    while (std::next_permutation(perm, perm + 3));
    return out;
}

// --- One-sided limits: a degree-5 polynomial through samples at t = h, 2h, .., 6h is the
// piece itself, so its value and derivatives at 0 are the one-sided limits.
struct Limits {
    double value, d1, d2;
};

Limits one_sided(KernelFn k, const Vec3& x0, const Vec3& dir, double h) {
    // Lagrange basis on nodes 1..6: value, first and second derivative at 0.
    static const auto weights = [] {
        std::array<std::array<double, 6>, 3> w{};
        for (int i = 0; i < 6; ++i) {
            double poly[7] = {1, 0, 0, 0, 0, 0, 0};  // coefficients of prod (t - m) / (i - m)
            for (int m = 0; m < 6; ++m) {
                if (m == i) continue;
                for (int d = 6; d >= 0; --d) poly[d] = (d ? poly[d - 1] : 0.0) - (m + 1) * poly[d];
                for (double& c : poly) c /= double(i - m);
            }
            w[0][i] = poly[0];
            w[1][i] = poly[1];
            w[2][i] = 2 * poly[2];
        }
        return w;
    }();
    Limits l{0, 0, 0};
    for (int i = 0; i < 6; ++i) {
        const double t = (i + 1) * h;
        const double g = k({x0[0] + t * dir[0], x0[1] + t * dir[1], x0[2] + t * dir[2]});
        l.value += weights[0][i] * g;
        l.d1 += weights[1][i] * g / h;
        l.d2 += weights[2][i] * g / (h * h);
    }
    return l;
}

// A region boundary of Algorithm 1 on the fundamental domain x >= y >= z >= 0: n.x = d.
struct Plane {
    const char* name;
    Vec3 n;
    double d;
    double distance(const Vec3& x) const {
        return std::fabs(n[0] * x[0] + n[1] * x[1] + n[2] * x[2] - d) / std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
};

const std::vector<Plane>& region_boundaries() {
    static const std::vector<Plane> planes = {
        {"x+y=2", {1, 1, 0}, 2}, {"x+z=2", {1, 0, 1}, 2}, {"y+z=2", {0, 1, 1}, 2}, {"x-z=2", {1, 0, -1}, 2},
        {"x+y=4", {1, 1, 0}, 4}, {"x=y", {1, -1, 0}, 0},  {"y=z", {0, 1, -1}, 0},  {"z=0", {0, 0, 1}, 0},
    };
    return planes;
}

// Largest differences between the two one-sided limits at random points of the plane
// (inside the quintic's support, at least 6h+ from every other boundary).
Limits worst_jumps(KernelFn k, const Plane& pl, unsigned seed) {
    const double h = 0.04, margin = 6.5 * h;
    const double nn = std::sqrt(pl.n[0] * pl.n[0] + pl.n[1] * pl.n[1] + pl.n[2] * pl.n[2]);
    const Vec3 dir{pl.n[0] / nn, pl.n[1] / nn, pl.n[2] / nn};
    std::mt19937 rng(seed);
    Limits worst{0, 0, 0};
    int found = 0;
    for (int tries = 0; found < 300 && tries < 200000; ++tries) {
        Vec3 x = random_point(rng, 0.0, 4.0);
        const double off = (pl.n[0] * x[0] + pl.n[1] * x[1] + pl.n[2] * x[2] - pl.d) / (nn * nn);
        for (int a = 0; a < 3; ++a) x[a] -= off * pl.n[a];
        if (!(x[0] >= x[1] && x[1] >= x[2] && x[2] >= 0 && x[0] + x[1] <= 4 + 1e-12)) continue;
        bool clear = true;
        for (const Plane& other : region_boundaries())
            if (&other != &pl && other.distance(x) < margin) clear = false;
        if (!clear) continue;
        ++found;
        const Limits up = one_sided(k, x, dir, h);
        const Limits down = one_sided(k, x, {-dir[0], -dir[1], -dir[2]}, h);
        worst.value = std::max(worst.value, std::fabs(up.value - down.value));
        worst.d1 = std::max(worst.d1, std::fabs(up.d1 + down.d1));  // down's t runs against dir
        worst.d2 = std::max(worst.d2, std::fabs(up.d2 - down.d2));
    }
    REQUIRE(found == 300);
    return worst;
}

}  // namespace

TEST_CASE("bsp_linear interpolates: 1 at the origin and 0 at every other lattice point", "[kernels][box-spline]") {
    CHECK(bsp_linear({0, 0, 0}) == 1.0);
    int others = 0;
    for_bcc_points_near({0, 0, 0}, 4, [&](const Point3& q) {
        if (q == Point3{0, 0, 0}) return;
        ++others;
        CHECK(bsp_linear({double(q[0]), double(q[1]), double(q[2])}) == 0.0);
    });
    CHECK(others > 100);
    // Reconstruction at a lattice point returns its sample.
    const BccData data = random_bcc({6, 6, 6}, 0, 3);
    for_bcc_points_near({5, 5, 5}, 3, [&](const Point3& q) {
        const Vec3 p{double(q[0]), double(q[1]), double(q[2])};
        const double d = bcc_fetch(data.cs, q[0], q[1], q[2]);
        CHECK(bcc_linear_pp(data.cs, p) == Approx(d).margin(1e-15));
        CHECK(bcc_linear_b(data.cs, p) == Approx(d).margin(1e-15));
    });
}

TEST_CASE("bsp_quintic lattice weights sum to 1 and are symmetric and it does not interpolate", "[kernels][box-spline]") {
    double sum = 0;
    for_bcc_points_near({0, 0, 0}, 4, [&](const Point3& q) {
        const Vec3 x{double(q[0]), double(q[1]), double(q[2])};
        const double w = bsp_quintic(x);
        sum += w;
        for (const Vec3& y : signed_permutations(x)) CHECK(bsp_quintic(y) == w);
    });
    CHECK(sum == Approx(1.0).margin(1e-14));
    // 2/5 at the centre, 1/20 at the 8 nearest and 1/30 at the 6 second-nearest points.
    CHECK(bsp_quintic({0, 0, 0}) == Approx(0.4).margin(1e-15));
    CHECK(bsp_quintic({1, 1, 1}) == Approx(1.0 / 20).margin(1e-15));
    CHECK(bsp_quintic({2, 0, 0}) == Approx(1.0 / 30).margin(1e-15));
    CHECK(bsp_quintic({2, 2, 0}) == 0.0);
}

TEST_CASE("box splines: partition of unity and exactly 4 resp. 32 support points", "[kernels][box-spline]") {
    std::mt19937 rng(11);
    for (int t = 0; t < kPoints; ++t) {
        const Vec3 p = random_point(rng, -20, 20);
        const Focus fo = focus(p);
        std::set<Point3> lin, quin;
        double sum_lin = 0, sum_quin = 0;
        for_bcc_points_near(p, 4, [&](const Point3& q) {
            const Vec3 x{q[0] - p[0], q[1] - p[1], q[2] - p[2]};
            const double wl = bsp_linear(x), wq = bsp_quintic(x);
            sum_lin += wl;
            sum_quin += wq;
            if (wl != 0) lin.insert(q);
            if (wq != 0) quin.insert(q);
        });
        REQUIRE(sum_lin == Approx(1.0).margin(1e-12));
        REQUIRE(sum_quin == Approx(1.0).margin(1e-12));
        const auto ls = linear_support(fo);
        const auto qs = quintic_support(fo);
        REQUIRE(lin == std::set<Point3>(ls.begin(), ls.end()));
        REQUIRE(quin == std::set<Point3>(qs.begin(), qs.end()));
        REQUIRE(quin.size() == 32);
    }
    // Constant data, both kernels, both forms (pad 4: no clamping near the points).
    const BccData one({8, 8, 8}, 4, [](int, int, int) { return 1.0; });
    for (int t = 0; t < kPoints; ++t) {
        const Vec3 p = random_point(rng, 0, 15);
        REQUIRE(bcc_linear_pp(one.cs, p) == Approx(1.0).margin(1e-12));
        REQUIRE(bcc_linear_b(one.cs, p) == Approx(1.0).margin(1e-12));
        REQUIRE(bcc_quintic_pp(one.cs, p) == Approx(1.0).margin(1e-12));
        REQUIRE(bcc_quintic_b(one.cs, p) == Approx(1.0).margin(1e-12));
    }
}

TEST_CASE("box splines: symmetric under the 48 signed axis permutations and zero outside the support", "[kernels][box-spline]") {
    std::mt19937 rng(13);
    for (int t = 0; t < 20000; ++t) {
        const Vec3 x = random_point(rng, -5, 5);
        const double l = bsp_linear(x), q = bsp_quintic(x);
        for (const Vec3& y : signed_permutations(x)) {
            REQUIRE(bsp_linear(y) == l);
            REQUIRE(bsp_quintic(y) == q);
        }
        std::array<double, 3> s{std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2])};
        std::sort(s.rbegin(), s.rend());
        if (s[0] + s[1] > 2) REQUIRE(l == 0.0);
        if (s[0] + s[1] < 2) REQUIRE(l > 0.0);
        if (s[0] + s[1] > 4) REQUIRE(q == 0.0);
        if (s[0] + s[1] < 4) REQUIRE(q > 0.0);
    }
}

TEST_CASE("bsp_quintic equals the diagonal-quadrature reference", "[kernels][box-spline]") {
    std::mt19937 rng(17);
    double worst = 0;
    for (int t = 0; t < kPoints; ++t) {
        const Vec3 x = random_point(rng, -4.5, 4.5);
        worst = std::max(worst, std::fabs(bsp_quintic(x) - quintic_reference(x)));
    }
    CHECK(worst < 1e-12);
    // Region R3A (x - z > 2 with y + z < 2) is thin; sample it on purpose.
    worst = 0;
    for (int t = 0; t < 20000; ++t) {
        const Vec3 x = random_point(rng, 0, 1);
        const Vec3 y{2 + x[0] * 2 + x[2], x[1] * (2 - x[0] * 2), x[2]};
        worst = std::max(worst, std::fabs(bsp_quintic(y) - quintic_reference(y)));
    }
    CHECK(worst < 1e-12);
    // And the reconstruction, both forms, against the smoothed trilinear interpolant.
    const BccData data = random_bcc({8, 8, 8}, 0, 19);
    worst = 0;
    for (int t = 0; t < 10000; ++t) {
        const Vec3 p = random_point(rng, -3, 18);
        const double ref = quintic_reconstruction_reference(data.cs, p);
        worst = std::max({worst, std::fabs(bcc_quintic_b(data.cs, p) - ref), std::fabs(bcc_quintic_pp(data.cs, p) - ref)});
    }
    CHECK(worst < 1e-12);
}

TEST_CASE("box splines: C0 (and C2 for the quintic) across every region boundary", "[kernels][box-spline]") {
    unsigned seed = 29;
    for (const Plane& pl : region_boundaries()) {
        INFO(pl.name);
        const Limits lin = worst_jumps(bsp_linear, pl, seed++);
        CHECK(lin.value < 1e-12);
        const Limits q = worst_jumps(bsp_quintic, pl, seed++);
        CAPTURE(q.value, q.d1, q.d2);
        CHECK(q.value < 1e-12);
        CHECK(q.d1 < 1e-8);
        CHECK(q.d2 < 1e-5);
    }
}

TEST_CASE("the paper's printed R2 makes the quintic jump across x+y=2", "[kernels][box-spline]") {
    const Limits printed = worst_jumps(bsp_quintic_printed_r2, region_boundaries()[0], 31);
    CAPTURE(printed.value);
    CHECK(printed.value > 1e-4);
}

TEST_CASE("box splines: pp-form equals B-form", "[kernels][box-spline]") {
    const BccData data = random_bcc({10, 10, 10}, 2, 37);
    const CosetView* cs = data.cs;
    const auto check = [&](const Vec3& p) {
        REQUIRE(bcc_linear_pp(cs, p) == Approx(bcc_linear_b(cs, p)).margin(1e-12));
        REQUIRE(bcc_quintic_pp(cs, p) == Approx(bcc_quintic_b(cs, p)).margin(1e-12));
    };
    std::mt19937 rng(41);
    // Random points, inside and beyond the data (data magnitude 1).
    for (int t = 0; t < kPoints; ++t) check(random_point(rng, -8, 26));
    // Each of the six orders of the fractions (alpha, beta, gamma), and ties.
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<int> cell(0, 8);
    int perm[3] = {0, 1, 2};
    do {
        int seen = 0;
        for (int t = 0; t < 5000; ++t) {
            double s[3] = {u(rng), u(rng), u(rng)};
            std::sort(s, s + 3, std::greater<double>());
            Vec3 m;
            for (int i = 0; i < 3; ++i) m[perm[i]] = cell(rng) + s[i];
            const Vec3 p = to_grid(m);
            const Focus fo = focus(p);
            seen += fo.order == Point3{perm[0], perm[1], perm[2]};
            check(p);
        }
        CHECK(seen > 4900);
    } while (std::next_permutation(perm, perm + 3));
    const double ties[][3] = {{0.7, 0.7, 0.2}, {0.7, 0.2, 0.2}, {0.5, 0.5, 0.5}, {0.6, 0.3, 0.0},
                              {0.6, 0.0, 0.0}, {0.0, 0.0, 0.0}, {1 - 1e-15, 0.5, 1e-15}, {0.25, 0.25, 0.0}};
    for (const auto& s : ties) {
        int pm[3] = {0, 1, 2};
        do
            for (int t = 0; t < 200; ++t) {
                Vec3 m;
                for (int i = 0; i < 3; ++i) m[pm[i]] = cell(rng) + s[i];
                check(to_grid(m));
            }
        while (std::next_permutation(pm, pm + 3));
    }
    // Lattice points and the knot planes x+y, x+z, y+z even.
    for_bcc_points_near({8, 8, 8}, 8, [&](const Point3& q) { check({double(q[0]), double(q[1]), double(q[2])}); });
    for (int t = 0; t < 5000; ++t) {
        Vec3 p = random_point(rng, 0, 16);
        p[1] = 2 * std::round(0.5 * (p[0] + p[1])) - p[0];
        check(p);
    }
}

TEST_CASE("box splines reproduce linear functions", "[kernels][box-spline]") {
    std::mt19937 rng(43);
    std::uniform_int_distribution<int> k(-40, 40);
    for (int trial = 0; trial < 5; ++trial) {
        // Dyadic slopes and offset: the float samples hold the linear function exactly.
        const Vec3 g{k(rng) / 8.0, k(rng) / 8.0, k(rng) / 8.0};
        const double b = k(rng);
        const BccData data({14, 14, 14}, 0, [&](int u, int v, int w) { return g[0] * u + g[1] * v + g[2] * w + b; });
        const double tol = 1e-12 * (28 * (std::fabs(g[0]) + std::fabs(g[1]) + std::fabs(g[2])) + std::fabs(b));
        for (int t = 0; t < 20000; ++t) {
            const Vec3 p = random_point(rng, 6, 20);  // support inside the data
            const double expect = g[0] * p[0] + g[1] * p[1] + g[2] * p[2] + b;
            REQUIRE(bcc_linear_pp(data.cs, p) == Approx(expect).margin(tol));
            REQUIRE(bcc_linear_b(data.cs, p) == Approx(expect).margin(tol));
            REQUIRE(bcc_quintic_pp(data.cs, p) == Approx(expect).margin(tol));
            REQUIRE(bcc_quintic_b(data.cs, p) == Approx(expect).margin(tol));
            REQUIRE(bcc_quartic_pp(data.cs, p) == Approx(expect).margin(tol));
            if (t % 4 == 0) REQUIRE(bcc_quartic_b(data.cs, p) == Approx(expect).margin(tol));
        }
    }
}

TEST_CASE("box splines clamp to each coset's edge and never read outside it", "[kernels][box-spline]") {
    std::mt19937 rng(47);
    for (int pad : {0, 1}) {
        INFO("pad " << pad);
        const BccData data = random_bcc({6, 6, 6}, pad, 53 + pad);
        const CosetView* cs = data.cs;
        for (int t = 0; t < 20000; ++t) {
            const Vec3 p = random_point(rng, -10, 22);  // the cosets span [-2 pad, 11 + 2 pad]
            const Focus fo = focus(p);
            const auto lpts = linear_support(fo);
            float lv[4];
            linear_gather(cs, fo, lv);
            for (int j = 0; j < 4; ++j) REQUIRE(lv[j] == bcc_fetch(cs, lpts[j][0], lpts[j][1], lpts[j][2]));
            const auto qpts = quintic_support(fo);
            float qv[32];
            quintic_gather(cs, fo, qv);
            for (int j = 0; j < 32; ++j) REQUIRE(qv[j] == bcc_fetch(cs, qpts[j][0], qpts[j][1], qpts[j][2]));
            const CubeFocus cf = cube_focus(p);
            const auto rpts = quartic_support(cf);
            float rv[30];
            quartic_gather(cs, cf, rv);
            for (int j = 0; j < 30; ++j) REQUIRE(rv[j] == bcc_fetch(cs, rpts[j][0], rpts[j][1], rpts[j][2]));
            const double lin = direct_sum(bsp_linear, 2, cs, p), quin = direct_sum(bsp_quintic, 4, cs, p);
            REQUIRE(std::isfinite(quin));
            REQUIRE(bcc_linear_pp(cs, p) == Approx(lin).margin(1e-12));
            REQUIRE(bcc_linear_b(cs, p) == Approx(lin).margin(1e-12));
            REQUIRE(bcc_quintic_pp(cs, p) == Approx(quin).margin(1e-12));
            REQUIRE(bcc_quintic_b(cs, p) == Approx(quin).margin(1e-12));
            if (t % 4) continue;  // the quartic's direct sum and B-form are the slow part
            const double quar = direct_sum(bsp_quartic, 3, cs, p);
            REQUIRE(std::isfinite(quar));
            REQUIRE(bcc_quartic_pp(cs, p) == Approx(quar).margin(1e-12));
            REQUIRE(bcc_quartic_b(cs, p) == Approx(quar).margin(1e-12));
        }
    }
}

TEST_CASE("box spline evaluation speed: pp-form against B-form", "[.bench]") {
    // 31x31x31 per coset, 1e6 random points inside, one thread; best of 5 runs.
    const BccData data = random_bcc({31, 31, 31}, 0, 59);
    std::mt19937 rng(61);
    std::vector<Vec3> pts(1000000);
    for (Vec3& p : pts) p = random_point(rng, 0, 61);
    const auto rate = [&](EvalFn f) {
        double best = 1e30, sink = 0;
        for (int run = 0; run < 5; ++run) {
            const auto t0 = std::chrono::steady_clock::now();
            for (const Vec3& p : pts) sink += f(data.cs, p);
            best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        CHECK(std::isfinite(sink));
        return double(pts.size()) / best;
    };
    const double lb = rate(bcc_linear_b), lp = rate(bcc_linear_pp), qb = rate(bcc_quintic_b), qp = rate(bcc_quintic_pp);
    const double rb = rate(bcc_quartic_b), rp = rate(bcc_quartic_pp);
    std::printf("bcc-linear   B %.3g eval/s  pp %.3g eval/s  pp/B %.2f\n", lb, lp, lp / lb);
    std::printf("bcc-quintic  B %.3g eval/s  pp %.3g eval/s  pp/B %.2f\n", qb, qp, qp / qb);
    std::printf("bcc-quartic  B %.3g eval/s  pp %.3g eval/s  pp/B %.2f\n", rb, rp, rp / rb);
}

// --- The quartic (Kim 2013): bsp_linear averaged over the cube [-1,1]^3.

TEST_CASE("bsp_quartic is 3/8 at 0, 1/16 at the 8 nearest, 1/48 at the 6 second-nearest points, 0 elsewhere",
          "[kernels][box-spline][prefilter]") {
    // The sampled kernel the prefilter inverts: its spectrum 3/8 - 8/16 + 6/48 vanishes at the
    // coset-alternating frequency, so exact generalized interpolation is impossible.
    int n0 = 0, n1 = 0, n2 = 0, others = 0;
    double sum = 0;
    for_bcc_points_near({0, 0, 0}, 6, [&](const Point3& q) {
        const double w = bsp_quartic({double(q[0]), double(q[1]), double(q[2])});
        sum += w;
        const int r2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
        if (r2 == 0) {
            ++n0;
            CHECK(w == Approx(3.0 / 8).margin(1e-15));
        } else if (r2 == 3) {
            ++n1;
            CHECK(w == Approx(1.0 / 16).margin(1e-15));
        } else if (r2 == 4) {
            ++n2;
            CHECK(w == Approx(1.0 / 48).margin(1e-15));
        } else {
            ++others;
            CHECK(w == 0.0);
        }
    });
    CHECK((n0 == 1 && n1 == 8 && n2 == 6));
    CHECK(others > 200);
    CHECK(sum == Approx(1.0).margin(1e-15));
}

TEST_CASE("quartic: exactly the 30 stencil points weighted, a partition of unity on each coset", "[kernels][box-spline]") {
    std::mt19937 rng(67);
    for (int t = 0; t < 20000; ++t) {
        const Vec3 p = random_point(rng, -20, 20);
        const CubeFocus fo = cube_focus(p);
        CAPTURE(p[0], p[1], p[2]);
        // The frame: p = origin + x ex + y ey + z ez, x >= y >= z in [0,1], origin a lattice point.
        REQUIRE((fo.x >= fo.y && fo.y >= fo.z && fo.z >= 0 && fo.x <= 1));
        const double local[3] = {fo.x, fo.y, fo.z};
        for (int i = 0; i < 3; ++i) {
            const int a = fo.order[i];
            REQUIRE(std::abs(fo.sign[a]) == 1);
            REQUIRE(fo.origin[a] + fo.sign[a] * local[i] == Approx(p[a]).margin(1e-13));
        }
        REQUIRE(((fo.origin[0] ^ fo.origin[1]) & 1) == 0);
        REQUIRE(((fo.origin[0] ^ fo.origin[2]) & 1) == 0);
        std::set<Point3> nonzero;
        double sum[2] = {0, 0};
        for_bcc_points_near(p, 3, [&](const Point3& q) {
            const double w = bsp_quartic({q[0] - p[0], q[1] - p[1], q[2] - p[2]});
            sum[q[0] & 1] += w;
            if (w != 0) nonzero.insert(q);
        });
        const auto pts = quartic_support(fo);
        REQUIRE(nonzero == std::set<Point3>(pts.begin(), pts.end()));
        REQUIRE(nonzero.size() == 30);
        for (int j = 0; j < 30; ++j) REQUIRE((pts[j][0] & 1) == ((fo.origin[0] + j) & 1));  // slot parity = coset
        // Each coset's weights sum to 1/2: the coset-alternating pattern reconstructs as a
        // constant (the translates are linearly dependent, as the spectrum's zero says).
        REQUIRE(sum[0] == Approx(0.5).margin(1e-12));
        REQUIRE(sum[1] == Approx(0.5).margin(1e-12));
    }
}

TEST_CASE("quartic: pp-form equals B-form in every cube frame, on ties and on knot planes", "[kernels][box-spline]") {
    const BccData data = random_bcc({10, 10, 10}, 2, 71);
    const CosetView* cs = data.cs;
    const auto check = [&](const Vec3& p) {
        INFO(p[0] << " " << p[1] << " " << p[2]);
        REQUIRE(bcc_quartic_pp(cs, p) == Approx(bcc_quartic_b(cs, p)).margin(1e-12));
    };
    std::mt19937 rng(73);
    for (int t = 0; t < kPoints; ++t) check(random_point(rng, -8, 26));
    // Every frame: each cube parity (which corners are lattice points) and each order of the
    // reflected fractions, ties included.
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<int> cell(0, 8);
    std::set<int> keys;
    const double ties[][3] = {{0.7, 0.7, 0.2}, {0.7, 0.2, 0.2}, {0.5, 0.5, 0.5}, {0.6, 0.3, 0.0},
                              {0.6, 0.0, 0.0}, {0.0, 0.0, 0.0}, {1 - 1e-15, 0.5, 1e-15}, {1.0 / 3, 0.25, 0.0}};
    for (int t = 0; t < 40000; ++t) {
        Vec3 p;
        const bool tie = t % 4 == 0;
        for (int a = 0; a < 3; ++a) p[a] = cell(rng) + (tie ? ties[t / 4 % 8][(a + t / 32) % 3] : u(rng));
        keys.insert(cube_focus(p).key);
        check(p);
    }
    CHECK(keys.size() == 24);  // 6 orders x 4 reflections
    // Lattice points, and the knot planes x_a in Z, x_a +- x_b in 2Z.
    for_bcc_points_near({8, 8, 8}, 8, [&](const Point3& q) { check({double(q[0]), double(q[1]), double(q[2])}); });
    for (int t = 0; t < 6000; ++t) {
        Vec3 p = random_point(rng, 0, 16);
        const int a = t % 3, b = (a + 1) % 3;
        if (t % 3 == 0)
            p[a] = std::round(p[a]);
        else if (t % 3 == 1)
            p[b] = 2 * std::round(0.5 * (p[a] + p[b])) - p[a];
        else
            p[b] = p[a] - 2 * std::round(0.5 * (p[a] - p[b]));
        check(p);
    }
}

TEST_CASE("prefilter bcc-quartic: refused at epsilon 0, the registry's default epsilon otherwise", "[prefilter][cli]") {
    const Kernel& k = find_kernel("bcc-quartic");
    CHECK(default_epsilon(k) == 0.01);
    PrefilterOptions none;
    none.boundary = Boundary::Periodic;
    const SpectrumStats s = spectrum_stats(k, {4, 4, 4}, none);
    CHECK_FALSE(s.admissible);
    CHECK(s.min_g < 1e-15);
    test::TempDir t;
    REQUIRE(test::bccvol(t, "resample --function ml --lattice bcc --size 6x6x12 -q -o " + t / "b.vdb").code == 0);
    const test::Run refused = test::bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quartic --epsilon 0 -o " + t / "q.vdb");
    CHECK(refused.code == 1);
    CHECK_THAT(refused.err, Catch::Contains("bcc-quartic: G has a zero at frequency (26,0,0) of the 52x52x52-periodic") &&
                                Catch::Contains("expected a kernel with nonzero spectrum, or --epsilon > 0"));
    CHECK(test::lines(refused.err) == 1);
    CHECK(!t.has("q.vdb"));
    const test::Run r = test::bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quartic -q -o " + t / "q.vdb");
    REQUIRE(r.code == 0);
    const Volume q = read_vdb(t / "q.vdb");
    CHECK(holds_keys(q.holds).at("bccvol:coefficients") == "bcc-quartic");
    CHECK(holds_keys(q.holds).at("bccvol:epsilon") == "0.01");
}

TEST_CASE("box splines: every knot family the registry names is one, and no other is", "[kernels][box-spline]") {
    // Along a plane's normal each side is one polynomial (test_helpers.h, derivatives_along):
    // a family is a knot family where some derivative of order continuity+1 .. degree jumps
    // across it (the quartic's pieces meet on the axis planes in C3: only the 4th jumps).
    // The registry-wide C^k test walks the named planes only; this one also walks the family
    // not named, which must be smooth, so a row that drops or adds a family fails.
    const std::vector<test::KnotPlane> all = test::knot_planes(kAxisKnots | kDiagonalKnots);
    int box_splines = 0;
    for (const Kernel& k : kernels()) {
        if (k.family != Family::BoxSpline) continue;
        ++box_splines;  // outside the sections, so that every run counts the whole registry
        DYNAMIC_SECTION(k.name) {
            for (unsigned family : {unsigned(kAxisKnots), unsigned(kDiagonalKnots)}) {
                INFO(knots_string(family) << " planes");
                const std::vector<test::KnotPlane> planes = test::knot_planes(family);
                const double h = 0.02;  // rounding in the 5th derivative stays far below 1e-4
                std::mt19937 rng(79);
                std::uniform_real_distribution<double> u(-k.support_radius, k.support_radius);
                double worst_low = 0, largest_jump = 0;
                int probed = 0;
                for (int t = 0; t < 20000 && probed < 400; ++t) {
                    const test::KnotPlane& kp = planes[t % planes.size()];
                    const Vec3 x0 = test::onto_nearest_plane(kp, {u(rng), u(rng), u(rng)});
                    // Clear of every other plane of both families, so each side is one piece.
                    const test::KnotPlane* own = nullptr;
                    for (const test::KnotPlane& a : all)
                        if (a.normal == kp.normal) own = &a;
                    if (test::distance_to_other_planes(all, x0, *own) < (k.degree + 1.5) * h) continue;
                    const auto right = test::derivatives_along(k.value, x0, kp.normal, h, k.degree);
                    const auto left = test::derivatives_along(k.value, x0, kp.normal, -h, k.degree);
                    if (k.value(x0) == 0 && right[1] == 0 && left[1] == 0) continue;  // outside the support
                    ++probed;
                    for (int j = 0; j <= k.degree; ++j)
                        (j <= k.continuity ? worst_low : largest_jump) =
                            std::max(j <= k.continuity ? worst_low : largest_jump, std::fabs(right[j] - left[j]));
                }
                CAPTURE(largest_jump);
                CHECK(probed >= 100);
                CHECK(worst_low < 1e-6);
                if (k.knots & family)
                    CHECK(largest_jump > 1e-2);
                else
                    CHECK(largest_jump < 1e-4);
            }
        }
    }
    CHECK(box_splines >= 3);
}
