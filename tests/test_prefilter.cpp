// Prefilter (docs/DESIGN.md §prefilter): the two-coset BCC DFT against a brute-force DFT, exact
// interpolation in double precision, what the stabilizers cost, the paper's
// coset-alternating example, mirror boundaries, and the CLI's refusals.
#include "test_helpers.h"

#include <bccvol/io/holds_keys.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/kernels/reconstructor.h>
#include <bccvol/prefilter/bcc_dft.h>
#include <bccvol/prefilter/bcc_shear.h>
#include <bccvol/prefilter/kernel_spectrum.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/recursive_bspline.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>
#include <bccvol/util/progress.h>

#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <sys/wait.h>

using namespace bcc;
using namespace bcc::test;

namespace {

const double kTwoPi = 2.0 * std::acos(-1.0);

int cosets_of(LatticeKind kind) { return kind == LatticeKind::BCC ? 2 : 1; }

std::vector<RealGrid> random_grids(LatticeKind kind, const std::array<int, 3>& d, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<RealGrid> g;
    for (int c = 0; c < cosets_of(kind); ++c) {
        g.emplace_back(d);
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) g[c](i, j, k) = u(rng);
    }
    return g;
}

std::vector<RealGrid> copy_of(const std::vector<RealGrid>& g) {
    std::vector<RealGrid> out;
    for (const RealGrid& s : g) {
        out.emplace_back(s.dims());
        const auto d = s.dims();
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) out.back()(i, j, k) = s(i, j, k);
    }
    return out;
}

// Calls fn(c, i, j, k, p) for every sample, p its lattice coordinate (BCC: doubled grid).
template <class Fn>
void for_each_sample(LatticeKind kind, const std::array<int, 3>& d, Fn&& fn) {
    for (int c = 0; c < cosets_of(kind); ++c)
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) {
                    const int m = kind == LatticeKind::BCC ? 2 : 1;
                    fn(c, i, j, k, std::array<int, 3>{m * i + c, m * j + c, m * k + c});
                }
}

int wrap(int i, int n) { return ((i % n) + n) % n; }

// The coefficient at lattice point p of the periodically extended grids.
double periodic_at(const std::vector<RealGrid>& g, LatticeKind kind, const std::array<int, 3>& p) {
    const auto d = g[0].dims();
    if (kind == LatticeKind::CC) return g[0](wrap(p[0], d[0]), wrap(p[1], d[1]), wrap(p[2], d[2]));
    const int c = p[0] & 1;
    return g[c](wrap((p[0] - c) / 2, d[0]), wrap((p[1] - c) / 2, d[1]), wrap((p[2] - c) / 2, d[2]));
}

// sum_q K(q) c(p - q) over the support: the reconstruction at lattice point p, with the
// coefficients extended by `at`.
template <class At>
double reconstruct_at(const Kernel& k, const std::array<int, 3>& p, At&& at) {
    double s = 0;
    test::for_lattice_points_near(k.lattice, {0, 0, 0}, k.support_radius, [&](int u, int v, int w) {
        const double kv = k.value({double(u), double(v), double(w)});
        if (kv != 0.0) s += kv * at(std::array<int, 3>{p[0] - u, p[1] - v, p[2] - w});
    });
    return s;
}

// max |sum_k c_k K(x_j - k) - f_j| over every sample, periodic extension.
double periodic_residual(const Kernel& k, const std::vector<RealGrid>& c, const std::vector<RealGrid>& f) {
    double worst = 0;
    for_each_sample(k.lattice, c[0].dims(), [&](int s, int i, int j, int kk, const std::array<int, 3>& p) {
        const double r = reconstruct_at(k, p, [&](const std::array<int, 3>& q) { return periodic_at(c, k.lattice, q); });
        worst = std::max(worst, std::fabs(r - f[s](i, j, kk)));
    });
    return worst;
}

// F(xi) = sum_p f(p) exp(-2 pi i sum_a xi_a p_a / N_a) over the BCC points, N = 2M.
Complex brute_bcc_dft(const std::vector<RealGrid>& g, const std::array<int, 3>& xi) {
    const auto d = g[0].dims();
    Complex s(0.0);
    for_each_sample(LatticeKind::BCC, d, [&](int c, int i, int j, int k, const std::array<int, 3>& p) {
        double ph = 0;
        for (int a = 0; a < 3; ++a) ph += double(xi[a]) * p[a] / (2.0 * d[a]);
        s += g[c](i, j, k) * std::polar(1.0, -kTwoPi * ph);
    });
    return s;
}

std::array<int, 3> coset_dims(const std::string& paper_size) {
    return parse_lattice_size(LatticeKind::BCC, paper_size, Box{}, 0).coset_dims();
}

}  // namespace

TEST_CASE("the two-coset BCC DFT equals a brute-force DFT over the BCC points", "[prefilter]") {
    for (const char* size : {"4x4x8", "6x4x10", "5x3x6"}) {
        INFO("BCC " << size);
        const auto d = coset_dims(size);
        const std::vector<RealGrid> f = random_grids(LatticeKind::BCC, d, 11);
        std::vector<RealGrid> g = copy_of(f);
        bcc_forward(g[0], g[1]);
        double fwd = 0;
        for (int kz = 0; kz < d[2]; ++kz)
            for (int ky = 0; ky < d[1]; ++ky)
                for (int kx = 0; kx < g[0].half_x(); ++kx) {
                    fwd = std::max(fwd, std::abs(g[0].spectrum_row(ky, kz)[kx] - brute_bcc_dft(f, {kx, ky, kz})));
                    fwd = std::max(fwd, std::abs(g[1].spectrum_row(ky, kz)[kx] - brute_bcc_dft(f, {kx + d[0], ky, kz})));
                }
        CHECK(fwd < 1e-12);

        // Inverse from the brute-force spectrum alone.
        std::vector<RealGrid> h = random_grids(LatticeKind::BCC, d, 99);
        for (int kz = 0; kz < d[2]; ++kz)
            for (int ky = 0; ky < d[1]; ++ky)
                for (int kx = 0; kx < h[0].half_x(); ++kx) {
                    h[0].spectrum_row(ky, kz)[kx] = brute_bcc_dft(f, {kx, ky, kz});
                    h[1].spectrum_row(ky, kz)[kx] = brute_bcc_dft(f, {kx + d[0], ky, kz});
                }
        bcc_inverse(h[0], h[1]);
        double inv = 0;
        for_each_sample(LatticeKind::BCC, d, [&](int c, int i, int j, int k, const std::array<int, 3>&) {
            inv = std::max(inv, std::fabs(h[c](i, j, k) - f[c](i, j, k)));
        });
        CHECK(inv < 1e-12);
    }
}

TEST_CASE("the sheared BCC grid: its CC DFT is the BCC DFT, and the Volume path equals the two-coset one", "[prefilter]") {
    CHECK(!bcc_shear({5, 3, 3}));
    CHECK(!bcc_shear({10, 9, 8}));
    struct Case {
        const char* paper_size;
        int axis;  // the shear axis bcc_shear must pick: z first, then y, then x
    } cases[] = {{"4x4x8", 2}, {"3x6x12", 2}, {"4x8x4", 1}, {"6x3x4", 0}};
    // One section per lattice and, in it, per kernel: sections of the same name under one
    // parent would be one section, run for the first lattice only.
    for (const Case& c : cases) DYNAMIC_SECTION("BCC " << c.paper_size) {
        const LatticeSpec spec = parse_lattice_size(LatticeKind::BCC, c.paper_size, Box{}, 0);
        const auto d = spec.stored_dims();
        const std::optional<BccShear> sh = bcc_shear(d);
        REQUIRE(sh);
        CHECK(sh->axis == c.axis);
        Volume v(spec);
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        for (int s = 0; s < 2; ++s)
            for (float& x : v.coset[s]) x = u(rng);
        std::vector<RealGrid> f = load_cosets<double>(v);

        // Every stored frequency against the brute-force BCC DFT; an identity filter then
        // gives the samples back.
        Volume w = v;
        Progress quiet(nullptr, "test", 5);
        double fwd = 0;
        int rows = 0;
        bcc_shear_filter<double>(*sh, w.coset[0].data(), w.coset[1].data(), [&](int xi1, int xi2, int shift, Complex* a, int n) {
            ++rows;
            std::array<int, 3> xi{};
            xi[sh->a1] = xi1;
            xi[sh->a2] = xi2;
            for (int r = 0; r < n; ++r) {
                xi[sh->axis] = (r + shift) % (2 * d[sh->axis]);
                fwd = std::max(fwd, std::abs(a[r] - brute_bcc_dft(f, xi)));
            }
        }, quiet);
        CHECK(rows == d[sh->a1] * d[sh->a2]);
        CHECK(fwd < 1e-11);
        double back = 0;
        for (int s = 0; s < 2; ++s)
            for (std::size_t i = 0; i < v.coset[s].size(); ++i) back = std::max(back, double(std::fabs(w.coset[s][i] - v.coset[s][i])));
        CHECK(back < 1e-6);

        // Every BCC kernel a prefilter serves: the sheared Volume path (both precisions)
        // against the two-coset grid path in double.
        for (const Kernel& k : kernels()) {
            if (k.interpolating || k.lattice != LatticeKind::BCC) continue;
            DYNAMIC_SECTION(k.name) {
                PrefilterOptions o;
                o.boundary = Boundary::Periodic;
                o.epsilon = default_epsilon(k);
                std::vector<RealGrid> g = copy_of(f);
                prefilter(k, g, o);
                for (Precision p : {Precision::Double, Precision::Single}) {
                    INFO(to_string(p));
                    o.precision = p;
                    Volume x = v;
                    prefilter(x, k, o);
                    double worst = 0, max_c = 0;
                    for_each_sample(LatticeKind::BCC, d, [&](int s, int i, int j, int kk, const std::array<int, 3>&) {
                        worst = std::max(worst, std::fabs(double(x.at(s, i, j, kk)) - g[s](i, j, kk)));
                        max_c = std::max(max_c, std::fabs(g[s](i, j, kk)));
                    });
                    CHECK(worst <= (p == Precision::Double ? 1e-6 : 1e-5) * max_c);
                }
            }
        }
    }
}

TEST_CASE("G equals the brute-force DFT of the periodically wrapped kernel samples", "[prefilter]") {
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        // Small periods on purpose: the support wraps around more than once.
        const std::array<int, 3> period = k.lattice == LatticeKind::BCC ? std::array<int, 3>{8, 6, 10}
                                                                       : std::array<int, 3>{5, 4, 6};
        const KernelSpectrum s(k, period);
        std::map<std::array<int, 3>, double> wrapped;
        const double R = k.support_radius;
        test::for_lattice_points_near(k.lattice, {0, 0, 0}, R, [&](int u, int v, int w) {
            wrapped[{wrap(u, period[0]), wrap(v, period[1]), wrap(w, period[2])}] += k.value({double(u), double(v), double(w)});
        });
        double worst = 0;
        for (int fz = 0; fz < period[2]; ++fz)
            for (int fy = 0; fy < period[1]; ++fy)
                for (int fx = 0; fx < period[0]; ++fx) {
                    Complex g(0.0);
                    for (const auto& [p, x] : wrapped)
                        g += x * std::polar(1.0, -kTwoPi * (double(fx) * p[0] / period[0] + double(fy) * p[1] / period[1] +
                                                             double(fz) * p[2] / period[2]));
                    worst = std::max(worst, std::abs(g - s.at(fx, fy, fz)));
                }
        CHECK(worst < 1e-13);
        CHECK(s.dc() == Approx(1.0).margin(1e-12));  // partition of unity
    }
}

TEST_CASE("prefilter then reconstruct returns the samples at every lattice point (double)", "[prefilter]") {
    struct Case {
        const char* kernel;
        std::array<int, 3> dims;
        double lambda;
        bool remove_alternation;
    } cases[] = {
        {"cc-tricubic", {12, 10, 9}, 0, false},
        {"bcc-quintic", {8, 6, 5}, 0, false},
        // The BCC B-splines cannot represent the coset alternation (G = 0 there): on data
        // without it a tiny Tikhonov term changes nothing else.
        {"bcc-trilinear", {8, 6, 5}, 1e-24, true},
        {"bcc-tricubic", {8, 6, 5}, 1e-24, true},
    };
    for (const Case& c : cases) {
        INFO(c.kernel);
        const Kernel& k = find_kernel(c.kernel);
        std::vector<RealGrid> f = random_grids(k.lattice, c.dims, 5);
        if (c.remove_alternation) {
            double mean[2] = {0, 0};
            for_each_sample(k.lattice, c.dims, [&](int s, int i, int j, int kk, const std::array<int, 3>&) {
                mean[s] += f[s](i, j, kk) / double(f[s].size());
            });
            const double a = 0.5 * (mean[0] - mean[1]);
            for_each_sample(k.lattice, c.dims, [&](int s, int i, int j, int kk, const std::array<int, 3>&) {
                f[s](i, j, kk) += s == 0 ? -a : a;
            });
        }
        std::vector<RealGrid> coef = copy_of(f);
        PrefilterOptions o;
        o.boundary = Boundary::Periodic;
        o.lambda = c.lambda;
        prefilter(k, coef, o);
        CHECK(periodic_residual(k, coef, f) < 1e-10);
    }
}

TEST_CASE("the float volume path interpolates through the registry's pp-form", "[prefilter]") {
    for (const char* name : {"cc-tricubic", "bcc-quintic"}) {
        INFO(name);
        const Kernel& k = find_kernel(name);
        const LatticeSpec spec = parse_lattice_size(k.lattice, k.lattice == LatticeKind::BCC ? "8x7x12" : "11", Box{}, 1);
        const Volume f = resample_function(find_function("ml"), spec);
        Volume c = f;
        const SpectrumStats st = prefilter(c, k, PrefilterOptions{0, 0, Boundary::Periodic});
        CHECK(holds_keys(c.holds).at("bccvol:coefficients") == name);
        CHECK(c.meta.at("bccvol:source") == "function:ml");
        // The coefficients' periodic extension, so that every stored sample is checked.
        LatticeSpec ext_spec = spec;
        ext_spec.pad += 3;
        Volume ext(ext_spec);
        const auto d = spec.stored_dims();
        const int p = spec.pad, e = ext_spec.pad;
        const auto ed = ext_spec.stored_dims();
        for (int s = 0; s < spec.coset_count(); ++s)
            for (int kk = -e; kk < ed[2] - e; ++kk)
                for (int j = -e; j < ed[1] - e; ++j)
                    for (int i = -e; i < ed[0] - e; ++i)
                        ext.at(s, i, j, kk) = c.at(s, wrap(i + p, d[0]) - p, wrap(j + p, d[1]) - p, wrap(kk + p, d[2]) - p);
        CosetView cs[2];
        for (int s = 0; s < spec.coset_count(); ++s) cs[s] = ext.view(s);
        // Every stored sample at once, through the block path the callers use.
        std::vector<double> qx, qy, qz, want;
        for (int s = 0; s < spec.coset_count(); ++s)
            for (int kk = -p; kk < d[2] - p; ++kk)
                for (int j = -p; j < d[1] - p; ++j)
                    for (int i = -p; i < d[0] - p; ++i) {
                        const int m = k.lattice == LatticeKind::BCC ? 2 : 1;
                        qx.push_back(m * i + s);
                        qy.push_back(m * j + s);
                        qz.push_back(m * kk + s);
                        want.push_back(f.at(s, i, j, kk));
                    }
        std::vector<double> got(want.size());
        block_evaluator(k, Form::PP)(cs, qx.data(), qy.data(), qz.data(), want.size(), got.data());
        double worst = 0;
        for (std::size_t j = 0; j < want.size(); ++j) worst = std::max(worst, std::fabs(got[j] - want[j]));
        // Float coefficients: their rounding, amplified at most by the condition number.
        CHECK(worst < 2e-7 * st.condition);
    }
}

TEST_CASE("epsilon > 0 breaks interpolation by exactly eps G(0) / (G + eps G(0)) per frequency", "[prefilter]") {
    // Residual R = G C - F = -F eps G(0) / G_e, so for one symmetric frequency xi the
    // residual is that multiple of f, and for any f ||r|| <= max_xi |eps G(0) / G_e| ||f||.
    const Kernel& k = find_kernel("bcc-tricubic");
    const std::array<int, 3> d{8, 6, 5};
    const KernelSpectrum spec(k, {16, 12, 10});
    for (double eps : {0.01, 0.05}) {
        INFO("epsilon " << eps);
        PrefilterOptions o;
        o.boundary = Boundary::Periodic;
        o.epsilon = eps;
        const std::array<int, 3> xi{2, 1, 1};
        std::vector<RealGrid> f = random_grids(k.lattice, d, 1);
        for_each_sample(k.lattice, d, [&](int s, int i, int j, int kk, const std::array<int, 3>& p) {
            f[s](i, j, kk) = std::cos(kTwoPi * (xi[0] * p[0] / 16.0 + xi[1] * p[1] / 12.0 + xi[2] * p[2] / 10.0));
        });
        const double g = spec.at(xi[0], xi[1], xi[2]);
        const double rho = eps * spec.dc() / (g + eps * spec.dc());
        std::vector<RealGrid> c = copy_of(f);
        prefilter(k, c, o);
        double worst = 0;
        for_each_sample(k.lattice, d, [&](int s, int i, int j, int kk, const std::array<int, 3>& p) {
            const double r = reconstruct_at(k, p, [&](const std::array<int, 3>& q) { return periodic_at(c, k.lattice, q); });
            worst = std::max(worst, std::fabs(r - (1.0 - rho) * f[s](i, j, kk)));
        });
        CHECK(rho > 0.5 * eps);
        CHECK(worst < 1e-12);

        // Random data: the Parseval bound, and the residual is really there.
        const std::vector<RealGrid> n = random_grids(k.lattice, d, 2);
        std::vector<RealGrid> cn = copy_of(n);
        prefilter(k, cn, o);
        double bound = 0, r2 = 0, f2 = 0;
        for (int fz = 0; fz < 10; ++fz)
            for (int fy = 0; fy < 12; ++fy)
                for (int fx = 0; fx < 16; ++fx)
                    bound = std::max(bound, eps * spec.dc() / std::fabs(spec.at(fx, fy, fz) + eps * spec.dc()));
        for_each_sample(k.lattice, d, [&](int s, int i, int j, int kk, const std::array<int, 3>& p) {
            const double r = reconstruct_at(k, p, [&](const std::array<int, 3>& q) { return periodic_at(cn, k.lattice, q); });
            r2 += (r - n[s](i, j, kk)) * (r - n[s](i, j, kk));
            f2 += n[s](i, j, kk) * n[s](i, j, kk);
        });
        CHECK(std::sqrt(r2 / f2) <= bound * (1 + 1e-12));
        CHECK(std::sqrt(r2 / f2) > 0.1 * eps);
    }
}

TEST_CASE("the paper's coset-alternating example: box splines oscillate, BCC B-splines give a constant", "[prefilter]") {
    const LatticeSpec spec = parse_lattice_size(LatticeKind::BCC, "8x8x16", Box{}, 0);
    Volume alt(spec);
    std::fill(alt.coset[0].begin(), alt.coset[0].end(), 1.0f);  // primary 1, secondary 0
    // The quintic's G at the alternating frequency: 1 on the primary, -1 on the secondary.
    const double g_alt = KernelSpectrum(find_kernel("bcc-quintic"), {2, 2, 2}).at(1, 0, 0);
    struct Case {
        const char* kernel;
        bool prefiltered;
        double primary, secondary;  // the reconstruction at lattice points
    } cases[] = {
        {"bcc-linear", false, 1, 0},
        {"bcc-quintic", true, 1, 0},
        // Unprefiltered, the quintic still oscillates, by G at the alternating frequency.
        {"bcc-quintic", false, 0.5 * (1 + g_alt), 0.5 * (1 - g_alt)},
        {"bcc-trilinear", false, 0.5, 0.5},
        {"bcc-tricubic", false, 0.5, 0.5},
        // Lifting also scales the mean by 1 / (1 + eps).
        {"bcc-trilinear", true, 0.5 / 1.01, 0.5 / 1.01},
        {"bcc-tricubic", true, 0.5 / 1.01, 0.5 / 1.01},
    };
    for (const Case& c : cases) {
        INFO(c.kernel << (c.prefiltered ? " prefiltered" : " samples"));
        const Kernel& k = find_kernel(c.kernel);
        Volume v = alt;
        if (c.prefiltered) {
            PrefilterOptions o;
            o.boundary = Boundary::Periodic;
            o.epsilon = default_epsilon(k);
            prefilter(v, k, o);
        }
        const Reconstructor rec(v, k, Form::PP);
        for (int s = 0; s < 2; ++s)
            for (const Vec3& p : {Vec3{4, 6, 8}, Vec3{6, 2, 10}})
                CHECK(rec.fn(rec.cs, {p[0] + s, p[1] + s, p[2] + s}) == Approx(s ? c.secondary : c.primary).margin(1e-5));
        if (c.primary == c.secondary) {
            std::mt19937 rng(3);
            for (int n = 0; n < 50; ++n)
                CHECK(rec.fn(rec.cs, test::random_position(rng, spec)) == Approx(c.primary).margin(1e-5));
        }
    }
    CHECK(g_alt > 0.1);
}

TEST_CASE("no stabilizer on a kernel with a spectral zero: one-line error with min |G| and where", "[prefilter]") {
    for (const char* name : {"bcc-trilinear", "bcc-tricubic"}) {
        INFO(name);
        const Kernel& k = find_kernel(name);
        CHECK(default_epsilon(k) == 0.01);
        std::vector<RealGrid> g = random_grids(k.lattice, {4, 4, 4}, 1);
        PrefilterOptions o;  // epsilon 0, lambda 0
        o.boundary = Boundary::Periodic;
        CHECK_THROWS_WITH(prefilter(k, g, o), Catch::Contains(std::string(name) + ": G has a zero at frequency (4,0,0)") &&
                                                  Catch::Contains("min |G| = ") && Catch::Contains("--epsilon > 0"));
        const SpectrumStats s = spectrum_stats(k, {4, 4, 4}, o);
        CHECK_FALSE(s.admissible);
        CHECK(s.min_g < 1e-15);
        o.lambda = 1e-3;
        CHECK(spectrum_stats(k, {4, 4, 4}, o).admissible);
    }
    for (const char* name : {"cc-tricubic", "bcc-quintic"}) CHECK(default_epsilon(find_kernel(name)) == 0.0);
    CHECK_THROWS_AS(validate(find_kernel("bcc-quintic"), PrefilterOptions{-0.1, 0, Boundary::Periodic, nullptr}), UsageError);
    CHECK_THROWS_AS(validate(find_kernel("bcc-quintic"), PrefilterOptions{0, -1, Boundary::Periodic, nullptr}), UsageError);
    CHECK_THROWS_AS(validate(find_kernel("bcc-quintic"), PrefilterOptions{0, 0, Boundary::Mirror, nullptr}), UsageError);
}

TEST_CASE("report numbers: min/max |G|, condition and white-noise gain", "[prefilter]") {
    const Kernel& k = find_kernel("cc-tricubic");
    // Separable: G = prod_a (2/3 + cos(theta_a) / 3), smallest (1/3)^3 at Nyquist.
    const SpectrumStats s = spectrum_stats(k, {8, 8, 8}, PrefilterOptions{0, 0, Boundary::Periodic});
    CHECK(s.min_g == Approx(1.0 / 27));
    CHECK(s.min_g_at == std::array<int, 3>{4, 4, 4});
    CHECK(s.max_g == Approx(1.0));
    CHECK(s.condition == Approx(27.0));
    // RMS of 1/G over the 8 frequencies per axis, cubed (separable).
    double m = 0;
    for (int f = 0; f < 8; ++f) m += 1.0 / std::pow(2.0 / 3 + std::cos(kTwoPi * f / 8) / 3, 2);
    CHECK(s.noise_gain == Approx(std::pow(m / 8, 1.5)));
    // Tikhonov bounds the gain by 1 / (2 sqrt(lambda)).
    const SpectrumStats t = spectrum_stats(find_kernel("bcc-tricubic"), {4, 4, 4}, PrefilterOptions{0, 0.01, Boundary::Periodic, nullptr});
    CHECK(t.condition <= t.max_g / (2 * std::sqrt(0.01)) * (1 + 1e-12));
}

TEST_CASE("CC mirror boundaries: the recursive prefilter interpolates and differs from periodic only near faces", "[prefilter]") {
    const Kernel& k = find_kernel("cc-tricubic");
    // 40 > the causal horizon (truncated start), 12 and 7 below it (exact start).
    const std::array<int, 3> d{40, 12, 7};
    const std::vector<RealGrid> f = random_grids(LatticeKind::CC, d, 7);
    std::vector<RealGrid> c = copy_of(f);
    PrefilterOptions o;
    o.boundary = Boundary::Periodic;
    o.boundary = Boundary::Mirror;
    prefilter(k, c, o);
    auto mirror = [](int i, int n) {
        const int period = 2 * (n - 1);
        i = wrap(i, period);
        return i < n ? i : period - i;
    };
    double worst = 0;
    for_each_sample(LatticeKind::CC, d, [&](int, int i, int j, int kk, const std::array<int, 3>& p) {
        const double r = reconstruct_at(k, p, [&](const std::array<int, 3>& q) {
            return c[0](mirror(q[0], d[0]), mirror(q[1], d[1]), mirror(q[2], d[2]));
        });
        worst = std::max(worst, std::fabs(r - f[0](i, j, kk)));
    });
    CHECK(worst < 1e-10);

    // Against periodic: the boundary's influence decays like |z|^distance, z = sqrt(3)-2.
    const std::array<int, 3> n{32, 32, 32};
    const std::vector<RealGrid> g = random_grids(LatticeKind::CC, n, 8);
    std::vector<RealGrid> cm = copy_of(g), cp = copy_of(g);
    prefilter(k, cm, o);
    prefilter(k, cp, PrefilterOptions{0, 0, Boundary::Periodic});
    std::vector<double> by_distance(16, 0.0);
    for_each_sample(LatticeKind::CC, n, [&](int, int i, int j, int kk, const std::array<int, 3>&) {
        const int dist = std::min({i, j, kk, n[0] - 1 - i, n[1] - 1 - j, n[2] - 1 - kk});
        by_distance[dist] = std::max(by_distance[dist], std::fabs(cm[0](i, j, kk) - cp[0](i, j, kk)));
    });
    const double z = 2.0 - std::sqrt(3.0);
    CHECK(by_distance[0] > 0.1);
    for (int dist = 1; dist < 16; ++dist) {
        INFO("distance " << dist << ": " << by_distance[dist]);
        CHECK(by_distance[dist] <= 3.0 * by_distance[0] * std::pow(z, dist));
    }
    CHECK(by_distance[12] < 1e-6);
}

// ---- The CLI ------------------------------------------------------------------------

namespace {

}  // namespace

TEST_CASE("cli prefilter: coefficients with their metadata, then eval", "[prefilter][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 8x8x16 --pad 1 -q -o " + t / "b.vdb").code == 0);
    Run r = bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic -q -o " + t / "q.vdb");
    REQUIRE(r.code == 0);
    CHECK(r.err.empty());
    const Volume q = read_vdb(t / "q.vdb");
    CHECK(holds_keys(q.holds).at("bccvol:coefficients") == "bcc-quintic");
    CHECK(holds_keys(q.holds).at("bccvol:epsilon") == "0");
    CHECK(holds_keys(q.holds).at("bccvol:lambda") == "0");
    CHECK(holds_keys(q.holds).at("bccvol:boundary") == "reflect");  // the default
    CHECK(q.meta.at("bccvol:source") == "function:ml");
    CHECK_THAT(q.meta.at("bccvol:command"), Catch::Contains("prefilter"));
    for (const char* key : {"bccvol:min_G", "bccvol:max_G", "bccvol:condition"}) CHECK(std::atof(holds_keys(q.holds).at(key).c_str()) > 0);
    CHECK(bccvol(t, "eval " + t / "q.vdb --function ml --kernel bcc-quintic --samples 1000").code == 0);

    r = bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-tricubic -q -o " + t / "t.vdb");
    REQUIRE(r.code == 0);
    CHECK(holds_keys(read_vdb(t / "t.vdb").holds).at("bccvol:epsilon") == "0.01");

    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 10 -q -o " + t / "c.vdb").code == 0);
    r = bccvol(t, "prefilter " + t / "c.vdb --kernel cc-tricubic --boundary mirror -q -o " + t / "m.vdb");
    REQUIRE(r.code == 0);
    CHECK(holds_keys(read_vdb(t / "m.vdb").holds).at("bccvol:boundary") == "mirror");

    r = bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-tricubic --report");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("min |G|") && Catch::Contains("condition") && Catch::Contains("white-noise gain"));
    r = bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-tricubic --epsilon 0 --report --json");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("\"min_G\"") && Catch::Contains("\"condition\"") &&
                          Catch::Contains("\"noise_gain\"") && Catch::Contains("\"admissible\": false"));

    // An interpolating kernel needs nothing; with -o it gets an unchanged copy.
    r = bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-linear");
    CHECK(r.code == 0);
    CHECK_THAT(r.err, Catch::Contains("bcc-linear interpolates already; no prefilter needed"));
    r = bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-linear -q -o " + t / "l.vdb");
    REQUIRE(r.code == 0);
    const Volume l = read_vdb(t / "l.vdb"), b = read_vdb(t / "b.vdb");
    CHECK(holds_keys(l.holds).at("bccvol:coefficients") == "samples");
    CHECK(l.coset[0] == b.coset[0]);
    CHECK(l.coset[1] == b.coset[1]);
    CHECK(t.files() == std::vector<std::string>{"b.vdb", "c.vdb", "l.vdb", "m.vdb", "q.vdb", "t.vdb"});
}

TEST_CASE("cli prefilter --fft-plan measure: wisdom kept for later runs, the same coefficients, a damaged file ignored",
          "[prefilter][cli]") {
    TempDir t;
    const std::string cache = "XDG_CACHE_HOME=" + t / "cache" + " ";
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 12x12x24 -q -o " + t / "b.vdb").code == 0);
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 12 -q -o " + t / "c.vdb").code == 0);
    struct Case {
        const char* input;
        const char* kernel;
        const char* precision;
        const char* wisdom;
    } cases[] = {{"b.vdb", "bcc-quintic", "single", "fftw-wisdom-single"},
                 {"b.vdb", "bcc-tricubic", "double", "fftw-wisdom-double"},
                 {"c.vdb", "cc-tricubic", "single", "fftw-wisdom-single"}};
    for (const Case& c : cases) {
        INFO(c.kernel << " " << c.precision);
        const std::string args = std::string("prefilter ") + t / c.input + " --kernel " + c.kernel + " --precision " +
                                 c.precision + " -q --force -o ";
        REQUIRE(bccvol(t, args + t / "est.vdb", cache).code == 0);
        Run r = bccvol(t, args + t / "meas.vdb --fft-plan measure", cache);
        REQUIRE(r.code == 0);
        CHECK(r.err.empty());
        const std::string wisdom = slurp(t / ("cache/bccvol/" + std::string(c.wisdom)));
        CHECK_THAT(wisdom, Catch::StartsWith("(fftw-3") &&
                               Catch::Contains(std::string(c.precision) == "single" ? "fftwf_wisdom" : "fftw_wisdom"));
        r = bccvol(t, args + t / "wise.vdb", cache);  // estimate, reading the wisdom
        REQUIRE(r.code == 0);
        CHECK(r.err.empty());
        const Volume e = read_vdb(t / "est.vdb");
        for (const char* other : {"meas.vdb", "wise.vdb"}) {
            const Volume m = read_vdb(t / other);
            double worst = 0, max_c = 0;
            for (int s = 0; s < e.spec.coset_count(); ++s)
                for (std::size_t i = 0; i < e.coset[s].size(); ++i) {
                    worst = std::max(worst, double(std::fabs(m.coset[s][i] - e.coset[s][i])));
                    max_c = std::max(max_c, double(std::fabs(e.coset[s][i])));
                }
            CHECK(worst <= 1e-5 * max_c);  // another plan: the same result to rounding
        }
    }
    // A damaged wisdom file: one warning line naming it, and the prefilter runs.
    {
        std::ofstream(t / "cache/bccvol/fftw-wisdom-single") << "(fftw-3.3.10 fftwf_wisdom #x0 garbage";
        const Run r = bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic -q --force -o " + t / "d.vdb", cache);
        CHECK(r.code == 0);
        CHECK_THAT(r.err, Catch::Contains("fftw-wisdom-single") && Catch::Contains("expected FFTW single-precision wisdom"));
        CHECK(lines(r.err) == 1);
    }
    // Nowhere to keep it: a warning, and the coefficients all the same.
    {
        std::ofstream(t / "file") << "x";
        const Run r = bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic -q --force --fft-plan measure -o " + t / "n.vdb",
                             "XDG_CACHE_HOME=" + t / "file" + " ");
        CHECK(r.code == 0);
        CHECK_THAT(r.err, Catch::Contains("warning: FFTW wisdom not saved"));
        CHECK(t.has("n.vdb"));
    }
    check_usage_errors(t, "prefilter " + t / "c.vdb --kernel cc-tricubic ",
                       {{"--fft-plan patient", "--fft-plan: expected estimate or measure, given 'patient'"},
                        {"--fft-plan measure --boundary mirror", "--fft-plan goes with --boundary periodic"},
                        {"--method quasi --fft-plan measure", "--fft-plan goes with --method fft"}},
                       " -o " + t / "x.vdb");
    CHECK(!t.has("x.vdb"));
}

TEST_CASE("cli prefilter refusals: one line, the right exit code, nothing written", "[prefilter][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 6x6x12 -q -o " + t / "b.vdb").code == 0);
    REQUIRE(bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic -q -o " + t / "q.vdb").code == 0);
    std::string nan_data(4 * 4 * 4 * 4, '\0');
    const float nanv = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&nan_data[20], &nanv, 4);
    std::ofstream(t / "nan.nrrd", std::ios::binary)
        << "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nendian: little\n\n" + nan_data;
    const std::string b = t / "b.vdb", out = " -o " + t / "out.vdb";
    struct Case {
        std::string args;
        int code;
        std::string expect;
    } cases[] = {
        {"prefilter " + b + " --kernel bcc-tricubic --epsilon 0" + out, 1, "G has a zero at frequency (26,0,0) of the 52x52x52"},
        {"prefilter " + b + " --kernel bcc-trilinear --epsilon 0" + out, 1, "min |G| = "},
        {"prefilter " + t / "q.vdb --kernel bcc-quintic" + out, 1, "holds coefficients for 'bcc-quintic'"},
        {"prefilter " + b + " --kernel cc-tricubic" + out, 1, "expects a cc lattice"},
        {"prefilter " + t / "nan.nrrd --kernel cc-tricubic" + out, 1, "non-finite"},
        {"prefilter " + b + " --kernel bcc-quintic -o " + t / "no/such/dir/x.vdb", 1, "cannot write"},
        {"prefilter " + t / "missing.vdb --kernel bcc-quintic" + out, 1, "cannot read"},
        {"prefilter " + b + " --kernel bcc-quintic --epsilon -0.1" + out, 2, "--epsilon: expected a finite number >= 0"},
        {"prefilter " + b + " --kernel bcc-quintic --lambda -1" + out, 2, "--lambda: expected a finite number >= 0"},
        {"prefilter " + b + " --kernel bcc-quintic --boundary mirror" + out, 2, "expected --kernel cc-tricubic"},
        {"prefilter " + b + " --kernel bcc-quintic --boundary wrap" + out, 2, "expected reflect, clamp, periodic or mirror"},
        {"prefilter " + b + " --kernel bcc-quintic", 2, "--output is required"},
        {"prefilter " + b + " --kernel bcc-quintic --report" + out, 2, "--report writes nothing"},
        {"prefilter " + b + " --kernel bcc-quintic --json" + out, 2, "--json goes with --report"},
        {"prefilter " + b + " --kernel bcc-cubic" + out, 2, "expected one of: cc-nearest"},
    };
    for (const Case& c : cases) {
        INFO(c.args);
        const Run r = bccvol(t, c.args);
        CHECK(r.code == c.code);
        CHECK_THAT(r.err, Catch::Contains(c.expect));
        CHECK(lines(r.err) == 1);
    }
    CHECK(t.files() == std::vector<std::string>{"b.vdb", "nan.nrrd", "q.vdb"});
    // --force takes coefficients as samples.
    CHECK(bccvol(t, "prefilter " + t / "q.vdb --kernel bcc-quintic --force -q" + out).code == 0);
}
