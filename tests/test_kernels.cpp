// Properties every registered kernel must have, checked through the registry so that a
// new kernel is tested by adding its entry. Box-spline specifics (C2 across every region
// of Algorithm 1, the quadrature reference) are in test_box_splines.cpp.
#include "test_helpers.h"

#include <bccvol/kernels/kernel.h>
#include <bccvol/kernels/reconstructor.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <vector>

using namespace bcc;
using namespace bcc::test;

namespace {

Volume test_volume(const Kernel& k, unsigned seed) {
    return k.lattice == LatticeKind::CC ? random_volume(LatticeKind::CC, "14", 0, seed)
                                        : random_volume(LatticeKind::BCC, "7x7x14", 0, seed);
}

const int kPoints = 100000;

}  // namespace

TEST_CASE("every kernel's weighted support has the registry's point count", "[kernels]") {
    // One section per kernel: a REQUIRE stops that kernel's check, not the others'.
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        std::mt19937 rng(7);
        const Volume v = test_volume(k, 1);
        for (int t = 0; t < 2000; ++t) {
            const Vec3 p = random_position(rng, v.spec);
            REQUIRE(points_in_support(k, p) == k.points);
        }
    }
}

TEST_CASE("partition of unity to 1e-12 at 1e5 random points, both forms", "[kernels]") {
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        Volume ones = test_volume(k, 2);
        for (int c = 0; c < ones.spec.coset_count(); ++c) std::fill(ones.coset[c].begin(), ones.coset[c].end(), 1.0f);
        const CosetView cs[2] = {ones.view(0), ones.view(ones.spec.coset_count() - 1)};
        std::mt19937 rng(11);
        double worst_pp = 0, worst_b = 0, worst_sum = 0;
        for (int t = 0; t < kPoints; ++t) {
            const Vec3 p = random_position(rng, ones.spec);
            worst_pp = std::max(worst_pp, std::fabs(k.pp(cs, p) - 1.0));
            worst_b = std::max(worst_b, std::fabs(k.bform(cs, p) - 1.0));
            if (t % 10 == 0) {  // the kernel itself, summed over the lattice
                double s = 0;
                for_lattice_points_near(k.lattice, p, k.support_radius,
                                        [&](int u, int v, int w) { s += k.value({p[0] - u, p[1] - v, p[2] - w}); });
                worst_sum = std::max(worst_sum, std::fabs(s - 1.0));
            }
        }
        CHECK(worst_pp < 1e-12);
        CHECK(worst_b < 1e-12);
        CHECK(worst_sum < 1e-12);
    }
}

TEST_CASE("pp-form == B-form == direct convolution sum to 1e-12 (random data, clamped edges)", "[kernels]") {
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        const Volume v = test_volume(k, 3);
        const CosetView cs[2] = {v.view(0), v.view(v.spec.coset_count() - 1)};
        std::mt19937 rng(13);
        double worst_b = 0, worst_direct = 0;
        for (int t = 0; t < kPoints; ++t) {
            // Include points beyond the data so clamp-to-edge is exercised in all three.
            Vec3 p = random_position(rng, v.spec);
            if (t % 4 == 0)
                for (double& x : p) x = x * 1.3 - 2.0;
            const double pp = k.pp(cs, p);
            worst_b = std::max(worst_b, std::fabs(pp - k.bform(cs, p)));
            if (t % 10 == 0) worst_direct = std::max(worst_direct, std::fabs(pp - direct_sum(k, cs, p)));
        }
        CHECK(worst_b < 1e-12);
        CHECK(worst_direct < 1e-12);
    }
}

TEST_CASE("every kernel's block path == its scalar path to 1e-12, both forms (edges, padding, every block length)",
          "[kernels][block]") {
    // Points inside, on the lattice's own planes (integer coordinates: the floor ties), just
    // beyond the data and far outside (clamped), cut into blocks of every length from 0 to
    // past two internal blocks, so that block tails and block boundaries are exercised.
    const std::size_t lengths[] = {0, 1, 2, 3, 5, 7, 31, 63, 64, 65, 127, 128, 129, 200, 1000};
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name)
        for (int pad : {0, 2}) {
            const Volume v = k.lattice == LatticeKind::CC ? random_volume(LatticeKind::CC, "14", pad, 31)
                                                          : random_volume(LatticeKind::BCC, "7x7x14", pad, 31);
            const CosetView cs[2] = {v.view(0), v.view(v.spec.coset_count() - 1)};
            std::mt19937 rng(37);
            std::vector<double> x, y, z;
            for (int t = 0; t < 20000; ++t) {
                Vec3 p = random_position(rng, v.spec);
                if (t % 5 == 1)
                    for (double& c : p) c = c * 1.3 - 2.0 - pad;
                if (t % 5 == 2)
                    for (double& c : p) c = std::round(c);
                if (t % 5 == 3) p[t % 3] = std::round(p[t % 3]);
                if (t % 50 == 4)
                    for (double& c : p) c = c * 4.0 - 40.0;
                x.push_back(p[0]);
                y.push_back(p[1]);
                z.push_back(p[2]);
            }
            for (Form f : {Form::PP, Form::B}) {
                INFO("pad " << pad << " form " << to_string(f));
                const BlockEvaluator block = block_evaluator(k, f);
                const EvalFn scalar = evaluator(k, f);
                std::vector<double> out(x.size() + 1);
                double worst = 0;
                bool overran = false;
                std::size_t j0 = 0;
                for (int b = 0; j0 < x.size(); ++b) {
                    const std::size_t n = std::min(lengths[b % std::size(lengths)], x.size() - j0);
                    out[j0 + n] = 12345.0;  // sentinel: a block writes exactly n values
                    block(cs, &x[j0], &y[j0], &z[j0], n, &out[j0]);
                    overran |= out[j0 + n] != 12345.0;
                    j0 += n;
                }
                for (std::size_t j = 0; j < x.size(); ++j)
                    worst = std::max(worst, std::fabs(out[j] - scalar(cs, {x[j], y[j], z[j]})));
                CHECK(!overran);
                CHECK(worst < 1e-12);
            }
            // The world-position adapter the callers use: blocks == one point at a time.
            const Reconstructor rec(v, k, Form::PP);
            std::vector<Vec3> w(x.size());
            for (std::size_t j = 0; j < w.size(); ++j)
                w[j] = v.spec.world({x[j], y[j], z[j]});
            std::vector<double> out(w.size());
            rec(w.data(), w.size(), out.data());
            double worst = 0;
            for (std::size_t j = 0; j < w.size(); ++j) worst = std::max(worst, std::fabs(out[j] - rec(w[j])));
            INFO("pad " << pad << " Reconstructor");
            CHECK(worst < 1e-12);
        }
}

TEST_CASE("every kernel's taps (its transposed form) weigh the block evaluator's samples, to 1e-12",
          "[kernels][block][taps]") {
    // sum_t weight c[tap] against the block path, at points inside, on lattice planes, just
    // beyond the data and far outside (the taps clamp as the fetches do), every block length
    // up to kTapBlock; the taps stay inside the stored array.
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name)
        for (int pad : {0, 2}) {
            INFO("pad " << pad);
            const Volume v = k.lattice == LatticeKind::CC ? random_volume(LatticeKind::CC, "14", pad, 31)
                                                          : random_volume(LatticeKind::BCC, "7x7x14", pad, 31);
            const CosetView cs[2] = {v.view(0), v.view(v.spec.coset_count() - 1)};
            std::vector<double> flat(v.coset[0].begin(), v.coset[0].end());
            if (v.spec.coset_count() == 2) flat.insert(flat.end(), v.coset[1].begin(), v.coset[1].end());
            std::mt19937 rng(41);
            const BlockTaps taps = block_taps(k);
            REQUIRE(taps.taps == k.points);
            std::vector<std::ptrdiff_t> tap(std::size_t(taps.taps) * kTapBlock);
            std::vector<double> weight(tap.size());
            double worst = 0;
            bool inside = true;
            for (int b = 0; b < 60; ++b) {
                const std::size_t n = std::size_t(b) % (kTapBlock + 1);
                double x[kTapBlock], y[kTapBlock], z[kTapBlock], want[kTapBlock];
                for (std::size_t j = 0; j < n; ++j) {
                    Vec3 p = random_position(rng, v.spec);
                    if (j % 5 == 1)
                        for (double& c : p) c = c * 1.3 - 2.0 - pad;
                    if (j % 5 == 2)
                        for (double& c : p) c = std::round(c);
                    if (j % 17 == 4)
                        for (double& c : p) c = c * 4.0 - 40.0;
                    x[j] = p[0], y[j] = p[1], z[j] = p[2];
                }
                block_evaluator(k, Form::PP)(cs, x, y, z, n, want);
                taps(cs, x, y, z, n, tap.data(), weight.data());
                for (std::size_t j = 0; j < n; ++j) {
                    double sum = 0;
                    for (int t = 0; t < taps.taps; ++t) {
                        const std::ptrdiff_t i = tap[std::size_t(t) * kTapBlock + j];
                        inside &= i >= 0 && std::size_t(i) < flat.size();
                        if (i >= 0 && std::size_t(i) < flat.size()) sum += weight[std::size_t(t) * kTapBlock + j] * flat[i];
                    }
                    worst = std::max(worst, std::fabs(sum - want[j]));
                }
            }
            CHECK(inside);
            CHECK(worst < 1e-12);
        }
}

TEST_CASE("interpolating kernels return the samples at lattice points", "[kernels]") {
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        const Volume v = test_volume(k, 4);
        const CosetView cs[2] = {v.view(0), v.view(v.spec.coset_count() - 1)};
        const auto d = v.spec.coset_dims();
        double worst = 0, worst_kernel = 0;
        for (int c = 0; c < v.spec.coset_count(); ++c)
            for (int kk = 0; kk < d[2]; ++kk)
                for (int j = 0; j < d[1]; ++j)
                    for (int i = 0; i < d[0]; ++i) {
                        const int s = v.spec.kind == LatticeKind::CC ? 1 : 2;
                        const Vec3 p{double(s * i + c), double(s * j + c), double(s * kk + c)};
                        worst = std::max(worst, std::fabs(k.pp(cs, p) - v.at(c, i, j, kk)));
                    }
        // The kernel: 1 at the origin, 0 at every other lattice point.
        for_lattice_points_near(k.lattice, {0, 0, 0}, 6, [&](int u, int vv, int w) {
            const double expect = (u == 0 && vv == 0 && w == 0) ? 1.0 : 0.0;
            worst_kernel = std::max(worst_kernel, std::fabs(k.value({double(u), double(vv), double(w)}) - expect));
        });
        if (k.interpolating) {
            CHECK(worst < 1e-12);
            CHECK(worst_kernel < 1e-15);
        } else {
            // Non-interpolating kernels must really not interpolate (else the flag is wrong).
            CHECK(worst > 1e-3);
            CHECK(worst_kernel > 1e-3);
        }
    }
}

TEST_CASE("kernels are symmetric under the 48 signed axis permutations", "[kernels]") {
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    std::mt19937 rng(17);
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        std::uniform_real_distribution<double> u(-k.support_radius, k.support_radius);
        double worst = 0;
        for (int t = 0; t < 2000; ++t) {
            const Vec3 x{u(rng), u(rng), u(rng)};
            const double ref = k.value(x);
            for (const auto& pm : perms)
                for (int sgn = 0; sgn < 8; ++sgn) {
                    Vec3 y;
                    for (int a = 0; a < 3; ++a) y[a] = ((sgn >> a) & 1 ? -1.0 : 1.0) * x[pm[a]];
                    worst = std::max(worst, std::fabs(k.value(y) - ref));
                }
        }
        CHECK(worst < 1e-14);
    }
}

TEST_CASE("linear kernels reproduce a linear function exactly", "[kernels]") {
    const Vec3 g{0.37, -0.61, 0.23};
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        if (k.degree < 1) continue;  // nearest neighbour reproduces constants only
        // Data = g . (lattice position); pad so that clamping never touches the support.
        Volume v(parse_lattice_size(k.lattice, k.lattice == LatticeKind::CC ? "10" : "5x5x10", Box{}, 4));
        fill(v, [&](const Vec3& p) { return g[0] * p[0] + g[1] * p[1] + g[2] * p[2]; });
        const CosetView cs[2] = {v.view(0), v.view(v.spec.coset_count() - 1)};
        std::mt19937 rng(19);
        double worst = 0;
        for (int t = 0; t < 20000; ++t) {
            const Vec3 p = random_position(rng, v.spec);
            const double expect = g[0] * p[0] + g[1] * p[1] + g[2] * p[2];
            worst = std::max({worst, std::fabs(k.pp(cs, p) - expect), std::fabs(k.bform(cs, p) - expect)});
        }
        // Float samples: the data itself is exact only to float precision.
        CHECK(worst < 1e-5);
    }
}

TEST_CASE("reconstructions are C0 across the registry's knot planes (random data)", "[kernels]") {
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        if (k.continuity < 0) continue;
        std::mt19937 rng(23);
        const std::vector<KnotPlane> planes = knot_planes(k.knots);
        REQUIRE(!planes.empty());
        const Volume v = test_volume(k, 5);
        const CosetView cs[2] = {v.view(0), v.view(v.spec.coset_count() - 1)};
        double worst = 0;
        const double eps = 1e-9;
        for (int t = 0; t < 5000; ++t) {
            const KnotPlane& kp = planes[t % planes.size()];
            const Vec3 p = onto_nearest_plane(kp, random_position(rng, v.spec));
            worst = std::max(worst, std::fabs(k.pp(cs, along(p, kp.normal, eps)) - k.pp(cs, along(p, kp.normal, -eps))));
        }
        CHECK(worst < 1e-7);
    }
}

TEST_CASE("kernels are C^k across their knot planes, k the registry's continuity, and not C^(k+1)", "[kernels]") {
    // Along the normal of a knot plane the kernel is one polynomial of degree <= d on each
    // side; the derivatives at the plane come exactly from d+1 samples on that side, as long
    // as no other knot plane is within reach. Derivatives up to order k must agree; some
    // plane must show a jump of order k+1 (else the registry understates the continuity).
    //
    // Where the pieces are a degree-d polynomial P times an analytic weight W (see
    // polynomial_pieces), the fit has degree m = d + 4 instead. Its error in the j-th
    // derivative is of order h^(m+1-j) max |f^(m+1)| (for j = 1 exactly h^m / (m+1) times
    // it). Along an axis normal P has degree d and W's derivatives are at most pi^r / 6,
    // so max |f^(m+1)| < 1e4 for d <= 3, and at h = 0.01 the error is of order 1e-9 for
    // j <= 2 and 1e-6 for j = 3: under the 1e-6 agreement asked of the orders <= k (k <= 2)
    // and far under the 1e-3 jump asked of order k + 1. The test checks that bound on every
    // probe rather than trusting it: the fits of degree m and m + 1 must agree.
    std::mt19937 rng(29);
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        if (k.continuity < 0) continue;
        const std::vector<KnotPlane> planes = knot_planes(k.knots);
        const int d = k.degree;
        const bool polynomial = polynomial_pieces(k);
        const int m = polynomial ? d : d + 4;  // the fit's degree
        const int reach = polynomial ? d : m + 1;  // the furthest sample, in steps h
        const double h = 0.01;
        std::uniform_real_distribution<double> u(-k.support_radius, k.support_radius);
        double worst_low = 0, largest_next = 0, worst_fit_low = 0, worst_fit_next = 0;
        int probed = 0;
        for (int t = 0; t < 4000 && probed < 600; ++t) {
            const KnotPlane& kp = planes[t % planes.size()];
            const Vec3 x0 = onto_nearest_plane(kp, {u(rng), u(rng), u(rng)});
            if (distance_to_other_planes(planes, x0, kp) < (reach + 1.5) * h) continue;
            const std::vector<double> right = derivatives_along(k.value, x0, kp.normal, h, m);
            const std::vector<double> left = derivatives_along(k.value, x0, kp.normal, -h, m);
            if (std::fabs(k.value(x0)) == 0 && right[1] == 0 && left[1] == 0) continue;  // outside the support
            ++probed;
            for (int j = 0; j <= k.continuity; ++j) worst_low = std::max(worst_low, std::fabs(right[j] - left[j]));
            if (k.continuity + 1 <= d)
                largest_next = std::max(largest_next, std::fabs(right[k.continuity + 1] - left[k.continuity + 1]));
            if (!polynomial)
                for (double side : {h, -h}) {
                    const std::vector<double> a = derivatives_along(k.value, x0, kp.normal, side, m);
                    const std::vector<double> b = derivatives_along(k.value, x0, kp.normal, side, m + 1);
                    for (int j = 0; j <= k.continuity + 1; ++j) {
                        double& worst = j <= k.continuity ? worst_fit_low : worst_fit_next;
                        worst = std::max(worst, std::fabs(a[j] - b[j]));
                    }
                }
        }
        CHECK(probed >= 100);
        CHECK(worst_low < 1e-6);
        if (k.continuity + 1 <= d) CHECK(largest_next > 1e-3);
        // The fit's own error, two orders of magnitude under what it is compared with.
        CHECK(worst_fit_low < 1e-8);
        CHECK(worst_fit_next < 1e-5);
    }
}

TEST_CASE("kernel on the wrong lattice is refused with both lattices named", "[kernels]") {
    const LatticeSpec cc = parse_lattice_size(LatticeKind::CC, "8", Box{}, 0);
    CHECK_THROWS_WITH(check_lattice(find_kernel("bcc-quintic"), cc, "'x.vdb'"),
                      Catch::Contains("expects a bcc lattice") && Catch::Contains("'x.vdb' is cc"));
}
