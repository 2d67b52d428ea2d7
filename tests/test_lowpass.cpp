// The Nyquist zones of the CC and BCC lattices and the low-pass that keeps them
// (lib/resample/nyquist_zone.h, lowpass.h; docs/DESIGN.md §resample).
#include <bccvol/resample/lowpass.h>
#include <bccvol/resample/nyquist_zone.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <functional>
#include <random>
#include <vector>

using namespace bcc;

namespace {

const double kPi = 3.14159265358979323846;

// The reciprocal lattice (angular frequencies) of a lattice of steps h: CC 2 pi e_a / h_a;
// BCC pi t / h with t in D3 (integer vectors with an even sum). Every vector with
// coordinates in -2..2 (lattice units), zero excluded.
std::vector<Vec3> reciprocal_vectors(LatticeKind kind, const Vec3& h) {
    std::vector<Vec3> r;
    for (int a = -2; a <= 2; ++a)
        for (int b = -2; b <= 2; ++b)
            for (int c = -2; c <= 2; ++c) {
                if (a == 0 && b == 0 && c == 0) continue;
                if (kind == LatticeKind::CC)
                    r.push_back({2 * kPi * a / h[0], 2 * kPi * b / h[1], 2 * kPi * c / h[2]});
                else if ((a + b + c) % 2 == 0)
                    r.push_back({kPi * a / h[0], kPi * b / h[1], kPi * c / h[2]});
            }
    return r;
}

// exp(i xi . (x - lo)) at every sample of s (the lattice through its first sample).
std::vector<std::complex<double>> plane_wave_samples(const LatticeSpec& s, const Vec3& xi) {
    std::vector<std::complex<double>> v;
    const auto d = s.coset_dims();
    for (int c = 0; c < s.coset_count(); ++c)
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) {
                    const Vec3 x = s.sample_world(c, i, j, k);
                    double phase = 0;
                    for (int a = 0; a < 3; ++a) phase += xi[a] * (x[a] - s.box.lo[a]);
                    v.push_back(std::polar(1.0, phase));
                }
    return v;
}

double max_difference(const std::vector<std::complex<double>>& a, const std::vector<std::complex<double>>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

// A CC source over [0,1]^3 whose samples are `f` of the world position.
Volume cc_source(const std::string& size, const std::function<double(const Vec3&)>& f) {
    Volume v(parse_lattice_size(LatticeKind::CC, size, Box{{0, 0, 0}, {1, 1, 1}}, 0));
    const auto d = v.spec.stored_dims();
    for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
            for (int i = 0; i < d[0]; ++i) v.at(0, i, j, k) = float(f(v.spec.sample_world(0, i, j, k)));
    return v;
}

// cos(pi k_x x) cos(pi k_y y) cos(pi k_z z) on [0,1]^3: a DCT-I basis function of the CC
// source (and mirror-symmetric about both faces of every axis), the sum of the plane waves
// (+-k_x, +-k_y, +-k_z) pi, all in or all out of any mirror-symmetric zone.
double wave(const std::array<int, 3>& k, const Vec3& x) {
    return std::cos(kPi * k[0] * x[0]) * std::cos(kPi * k[1] * x[1]) * std::cos(kPi * k[2] * x[2]);
}

// Low-passes 0.3 + wave(in) + wave(out) from a CC 33^3 source to `target`'s zone and returns
// the largest difference from 0.3 + wave(in) over the source's samples, and the means.
struct PassResult {
    double worst = 0, mean = 0, expected_mean = 0;
};
PassResult pass(const LatticeSpec& target, const std::array<int, 3>& in, const std::array<int, 3>& out) {
    INFO("in (" << in[0] << "," << in[1] << "," << in[2] << "), out (" << out[0] << "," << out[1] << "," << out[2] << ")");
    const NyquistZone z = nyquist_zone(target);
    // The waves' own frequencies are on the right side of the zone's boundary.
    REQUIRE(z.contains({kPi * in[0], kPi * in[1], kPi * in[2]}));
    REQUIRE_FALSE(z.contains({kPi * out[0], kPi * out[1], kPi * out[2]}));
    Volume v = cc_source("33", [&](const Vec3& x) { return 0.3 + wave(in, x) + wave(out, x); });
    const LowpassStats st = lowpass(v, z);
    CHECK(st.removed > 0);
    PassResult r;
    const auto d = v.spec.stored_dims();
    for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
            for (int i = 0; i < d[0]; ++i) {
                const double expected = 0.3 + wave(in, v.spec.sample_world(0, i, j, k));
                r.worst = std::max(r.worst, std::fabs(v.at(0, i, j, k) - expected));
                r.mean += v.at(0, i, j, k);
                r.expected_mean += expected;
            }
    r.mean /= double(v.coset[0].size());
    r.expected_mean /= double(v.coset[0].size());
    return r;
}

}  // namespace

TEST_CASE("Nyquist zones: the reciprocal lattice aliases, the zone tiles, its volume is (2 pi)^3 x density", "[lowpass]") {
    // Anisotropic steps: the derivation holds axis by axis.
    const Box box{{0, 0, 0}, {1.0, 1.3, 0.8}};
    for (const char* size : {"cc:7x9x5", "bcc:5x6x8"}) {
        INFO(size);
        const LatticeKind kind = std::string(size).substr(0, 3) == "bcc" ? LatticeKind::BCC : LatticeKind::CC;
        const LatticeSpec s = parse_lattice_size(kind, std::string(size).substr(kind == LatticeKind::BCC ? 4 : 3), box, 0);
        const NyquistZone z = nyquist_zone(s);
        const Vec3 h = s.step();
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> u(-1, 1);
        const Vec3 xi{2.3 / h[0], -1.1 / h[1], 0.7 / h[2]};
        const auto base = plane_wave_samples(s, xi);
        // Shifting a frequency by a reciprocal vector leaves every sample as it is ...
        const std::vector<Vec3> recip = reciprocal_vectors(kind, h);
        for (const Vec3& r : recip)
            CHECK(max_difference(base, plane_wave_samples(s, {xi[0] + r[0], xi[1] + r[1], xi[2] + r[2]})) < 1e-9);
        // ... and by anything else it does not: pi e_a / h_a is half a CC one, and odd on BCC.
        for (int a = 0; a < 3; ++a) {
            Vec3 shifted = xi;
            shifted[a] += kPi / h[a];
            CHECK(max_difference(base, plane_wave_samples(s, shifted)) > 0.5);
        }
        // The zone is a fundamental domain: each frequency has exactly one alias in it.
        int inside = 0;
        const int trials = 200000;
        for (int t = 0; t < trials; ++t) {
            const Vec3 f{3 * kPi * u(rng) / h[0], 3 * kPi * u(rng) / h[1], 3 * kPi * u(rng) / h[2]};
            Vec3 rep = f;
            if (kind == LatticeKind::CC) {
                for (int a = 0; a < 3; ++a) rep[a] -= 2 * kPi / h[a] * std::round(f[a] * h[a] / (2 * kPi));
            } else {
                const Vec3 t{f[0] * h[0] / kPi, f[1] * h[1] / kPi, f[2] * h[2] / kPi};
                const Vec3 r = reduce_to_bcc_zone(t);
                rep = {kPi * r[0] / h[0], kPi * r[1] / h[1], kPi * r[2] / h[2]};
                // The representative is an alias: t - r is a point of D3.
                int sum = 0;
                for (int a = 0; a < 3; ++a) {
                    const double m = t[a] - r[a];
                    REQUIRE(std::fabs(m - std::round(m)) < 1e-9);
                    sum += int(std::lround(m));
                }
                REQUIRE(sum % 2 == 0);
            }
            REQUIRE(z.contains(rep));
            if (!z.contains(f)) continue;
            ++inside;
            for (const Vec3& r : recip) REQUIRE_FALSE(z.contains({f[0] + r[0], f[1] + r[1], f[2] + r[2]}));
        }
        CHECK(inside > 0);
        // Its volume, by Monte Carlo over the box |xi_a| h_a <= 1.2 pi (holds the zone).
        int in_box = 0;
        for (int t = 0; t < trials; ++t)
            in_box += z.contains({1.2 * kPi * u(rng) / h[0], 1.2 * kPi * u(rng) / h[1], 1.2 * kPi * u(rng) / h[2]});
        const double box_volume = std::pow(2.4 * kPi, 3) / (h[0] * h[1] * h[2]);
        CHECK(in_box / double(trials) * box_volume == Approx(z.volume()).epsilon(0.02));
        CHECK(z.volume() == Approx(8 * kPi * kPi * kPi * sample_density(s)).epsilon(1e-12));
    }
}

TEST_CASE("low-pass to a CC target: the cube keeps what is inside, removes what is outside, keeps the mean", "[lowpass]") {
    // Source CC 33^3 over [0,1]^3: DCT frequencies pi k, k = 0..32. Target CC 17^3: the cube
    // |k_a| <= 16. (16,16,0) and (16,16,16) lie outside the cube's inscribed sphere (and the
    // sphere of equal volume), (17,0,0) inside both: a round zone fails one of them.
    const LatticeSpec target = parse_lattice_size(LatticeKind::CC, "17", Box{{0, 0, 0}, {1, 1, 1}}, 0);
    for (const auto& [in, out] : {std::pair<std::array<int, 3>, std::array<int, 3>>{{16, 16, 0}, {17, 0, 0}},
                                  {{16, 16, 16}, {0, 18, 2}},
                                  {{3, 0, 1}, {30, 31, 32}}}) {
        const PassResult r = pass(target, in, out);
        CHECK(r.worst < 2e-6);
        CHECK(r.mean == Approx(r.expected_mean).margin(1e-6));
    }
}

TEST_CASE("low-pass to a BCC target: the rhombic dodecahedron, anisotropic steps included", "[lowpass]") {
    // Target BCC 9x9x18 over [0,1]^3: doubled step 1/17, so in lattice units t = k / 17 and
    // the zone is |k_a| + |k_b| <= 17. (15,1,0) is inside it but outside the sphere of equal
    // volume (radius 13.3) and outside the cosets' own cube (|k_a| <= 8.5); (9,9,0) is
    // outside it but inside that sphere and inside the doubled grid's cube (|k_a| <= 17).
    const Box unit{{0, 0, 0}, {1, 1, 1}};
    const LatticeSpec iso = parse_lattice_size(LatticeKind::BCC, "9x9x18", unit, 0);
    for (const auto& [in, out] : {std::pair<std::array<int, 3>, std::array<int, 3>>{{15, 1, 0}, {9, 9, 0}},
                                  {{8, 8, 1}, {0, 10, 8}},
                                  {{6, 5, 6}, {7, 4, 11}}}) {
        const PassResult r = pass(iso, in, out);
        CHECK(r.worst < 2e-6);
        CHECK(r.mean == Approx(r.expected_mean).margin(1e-6));
    }
    // BCC 9x9x26: h_x = 1/17 but h_z = 1/25, so the x-z face is k_x / 17 + k_z / 25 <= 1:
    // (8,0,13) is inside (0.99), (9,0,13) outside (1.05); with h_x on every axis (8,0,13)
    // would be outside.
    const LatticeSpec aniso = parse_lattice_size(LatticeKind::BCC, "9x9x26", unit, 0);
    const PassResult r = pass(aniso, {8, 0, 13}, {9, 0, 13});
    CHECK(r.worst < 2e-6);
}

TEST_CASE("low-pass of a BCC source: its even extension, the zone applied to the source's own frequencies", "[lowpass]") {
    // cos(pi k x') in x' = (x - first sample) / (last - first) per axis is mirror-symmetric
    // about the first (primary) and the last (secondary) stored sample of every axis, as the
    // extension is. BCC 24x24x48 over [0,1]^3 (doubled step 1/47; even coset dims), and
    // 23x24x46 with pad 1 (stored coset dims 25x26x25: odd ones, and the mirror at the
    // padding's end). Target CC 12^3 over [0,1]^3 (step 1/11): the cube |xi_a| <= 11 pi.
    const Box unit{{0, 0, 0}, {1, 1, 1}};
    const LatticeSpec target = parse_lattice_size(LatticeKind::CC, "12", unit, 0);
    for (const auto& [size, pad] : {std::pair<const char*, int>{"24x24x48", 0}, {"23x24x46", 1}}) {
        INFO(size << " pad " << pad);
        Volume v(parse_lattice_size(LatticeKind::BCC, size, unit, pad));
        const auto d = v.spec.stored_dims();
        const Vec3 first = v.spec.sample_world(0, -pad, -pad, -pad);
        const Vec3 last = v.spec.sample_world(1, d[0] - 1 - pad, d[1] - 1 - pad, d[2] - 1 - pad);
        auto local = [&](const Vec3& x) {
            Vec3 y;
            for (int a = 0; a < 3; ++a) y[a] = (x[a] - first[a]) / (last[a] - first[a]);
            return y;
        };
        // 10 pi / L and 3 pi / L are inside the cube, 14 pi / L outside (L <= 1.09).
        const std::array<int, 3> in{10, 0, 3}, out{14, 2, 0};
        REQUIRE_FALSE(nyquist_zone(target).contains({kPi * 14 / (last[0] - first[0]), 0, 0}));
        auto expected = [&](const Vec3& x) { return 0.3 + wave(in, local(x)); };
        for (int c = 0; c < 2; ++c)
            for (int k = -pad; k < d[2] - pad; ++k)
                for (int j = -pad; j < d[1] - pad; ++j)
                    for (int i = -pad; i < d[0] - pad; ++i) {
                        const Vec3 x = v.spec.sample_world(c, i, j, k);
                        v.at(c, i, j, k) = float(expected(x) + wave(out, local(x)));
                    }
        const Volume before = v;
        const LowpassStats st = lowpass(v, nyquist_zone(target));
        CHECK(st.removed > 0);
        double worst = 0;
        for (int c = 0; c < 2; ++c)
            for (int k = -pad; k < d[2] - pad; ++k)
                for (int j = -pad; j < d[1] - pad; ++j)
                    for (int i = -pad; i < d[0] - pad; ++i)
                        worst = std::max(worst, std::fabs(v.at(c, i, j, k) - expected(v.spec.sample_world(c, i, j, k))));
        CHECK(worst < 2e-6);
        // Onto a target whose zone holds the whole source spectrum nothing changes.
        Volume same = before;
        CHECK(lowpass(same, nyquist_zone(before.spec)).removed == 0);
        double change = 0;
        for (int c = 0; c < 2; ++c)
            for (std::size_t s = 0; s < same.coset[c].size(); ++s)
                change = std::max(change, double(std::fabs(same.coset[c][s] - before.coset[c][s])));
        CHECK(change < 2e-6);
    }
}

TEST_CASE("low-pass of the coset-alternating pattern: the BCC zone's vertex frequency", "[lowpass]") {
    // Primary 1, secondary 0 is 0.5 plus half the character t = (1,0,0) (lattice units), a
    // vertex of the source's zone: xi_x = pi / h, which a CC target of step H keeps iff
    // H <= h. Taken for the DC (t mod Z^3) it would always pass.
    const Box unit{{0, 0, 0}, {1, 1, 1}};
    const LatticeSpec src = parse_lattice_size(LatticeKind::BCC, "8x8x16", unit, 0);  // h = 1/15
    for (const auto& [size, kept] : {std::pair<const char*, bool>{"16", true}, {"15", false}}) {
        INFO("CC " << size);
        Volume v(src);
        std::fill(v.coset[0].begin(), v.coset[0].end(), 1.0f);
        lowpass(v, nyquist_zone(parse_lattice_size(LatticeKind::CC, size, unit, 0)));
        for (int c = 0; c < 2; ++c)
            for (float x : v.coset[c]) REQUIRE(x == Approx(kept ? 1.0 - c : 0.5).margin(1e-6));
    }
}

TEST_CASE("low-pass of a CC source: the half-sample extension (DCT-II) where FFTW is faster, mixed with DCT-I", "[lowpass]") {
    // The choice: the smaller largest prime factor of n (DCT-II) and n - 1 (DCT-I).
    CHECK(lowpass_half_sample(256));   // 255 = 3*5*17
    CHECK(lowpass_half_sample(108));   // 107 prime
    CHECK(lowpass_half_sample(24));    // 23 prime
    CHECK_FALSE(lowpass_half_sample(33));  // 32
    CHECK_FALSE(lowpass_half_sample(129)); // 128
    CHECK(lowpass_half_sample(1));
    // Source CC 24x33x24 over [0,1]^3 (x and z half-sample, y whole-sample): the DCT basis
    // function of frequency k_a on axis a is cos(pi k_a u_a), u_a = (i + 1/2) / n_a or
    // i / (n_a - 1), of angular frequency pi k_a / (n_a h_a) or pi k_a / ((n_a - 1) h_a).
    // Target CC 13^3 over [0,1.04]^3 (step 0.0867): the cube |xi_a| <= 11.54 pi. On x and z,
    // k = 12 is 11.5 pi (in) and 13 is 12.46 pi (out); read as DCT-I, k = 12 would be 12 pi
    // and removed. On y, k = 11 is in and 12 out.
    const Box unit{{0, 0, 0}, {1, 1, 1}};
    const LatticeSpec target = parse_lattice_size(LatticeKind::CC, "13", Box{{0, 0, 0}, {1.04, 1.04, 1.04}}, 0);
    REQUIRE_FALSE(nyquist_zone(target).contains({12 * kPi, 0, 0}));
    const NyquistZone z = nyquist_zone(target);
    Volume v(parse_lattice_size(LatticeKind::CC, "24x33x24", unit, 0));
    const auto d = v.spec.stored_dims();
    const Vec3 h = v.spec.step();
    std::array<bool, 3> half;
    for (int a = 0; a < 3; ++a) half[a] = lowpass_half_sample(d[a]);
    REQUIRE(half == std::array<bool, 3>{true, false, true});
    auto frequency = [&](const std::array<int, 3>& k) {
        Vec3 xi;
        for (int a = 0; a < 3; ++a) xi[a] = kPi * k[a] / ((half[a] ? d[a] : d[a] - 1) * h[a]);
        return xi;
    };
    auto basis = [&](const std::array<int, 3>& k, const std::array<int, 3>& i) {
        double w = 1;
        for (int a = 0; a < 3; ++a) w *= std::cos(kPi * k[a] * (half[a] ? (i[a] + 0.5) / d[a] : double(i[a]) / (d[a] - 1)));
        return w;
    };
    for (const auto& [in, out] : {std::pair<std::array<int, 3>, std::array<int, 3>>{{12, 11, 12}, {13, 1, 0}},
                                  {{3, 0, 1}, {20, 30, 23}},
                                  {{0, 11, 0}, {0, 12, 12}}}) {
        INFO("in (" << in[0] << "," << in[1] << "," << in[2] << "), out (" << out[0] << "," << out[1] << "," << out[2] << ")");
        REQUIRE(z.contains(frequency(in)));
        REQUIRE_FALSE(z.contains(frequency(out)));
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) v.at(0, i, j, k) = float(0.3 + basis(in, {i, j, k}) + basis(out, {i, j, k}));
        CHECK(lowpass(v, z).removed > 0);
        double worst = 0, mean = 0, expected_mean = 0;
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) {
                    const double expected = 0.3 + basis(in, {i, j, k});
                    worst = std::max(worst, std::fabs(v.at(0, i, j, k) - expected));
                    mean += v.at(0, i, j, k);
                    expected_mean += expected;
                }
        CHECK(worst < 2e-6);
        CHECK(mean / v.coset[0].size() == Approx(expected_mean / v.coset[0].size()).margin(1e-6));
    }
}
