// Quasi-interpolation (docs/DESIGN.md §prefilter): the filters' taps and moments, approximation
// order 4 for every kernel whose registry row names a filter (cubics reproduced, quartics
// not), the clamped edge and the pad that contains it, the white-noise gain, the refusals and
// the metadata. Kernels are taken from the registry, so a new row with a quasi filter is
// covered as it is added.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/io/holds_keys.h>
#include <bccvol/functions/function.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/kernels/coefficients.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

using namespace bcc;
using namespace bcc::test;

namespace {

std::vector<const Kernel*> kernels_with_quasi() {
    std::vector<const Kernel*> out;
    for (const Kernel& k : kernels())
        if (!quasi_filters_of(k).empty()) out.push_back(&k);
    return out;
}

// sum_t w_t prod_a o_t[a]^e[a]: the filter's moment of exponent e.
double moment(const QuasiFilter& f, const std::array<int, 3>& e) {
    double s = 0;
    for (const QuasiTap& t : f.taps) {
        double m = t.weight;
        for (int a = 0; a < 3; ++a) m *= std::pow(double(t.offset[a]), e[a]);
        s += m;
    }
    return s;
}

// Every exponent (a, b, c) with a + b + c = degree.
std::vector<std::array<int, 3>> exponents(int degree) {
    std::vector<std::array<int, 3>> out;
    for (int a = degree; a >= 0; --a)
        for (int b = degree - a; b >= 0; --b) out.push_back({a, b, degree - a - b});
    return out;
}

double monomial(const std::array<int, 3>& e, const Vec3& x) {
    return std::pow(x[0], e[0]) * std::pow(x[1], e[1]) * std::pow(x[2], e[2]);
}

// A BCC lattice's cosets as double arrays (stored dims, x fastest), with the lattice
// coordinate of each stored sample: coset c's stored index s is at 2 (s - pad) + c.
struct DoubleCosets {
    LatticeSpec spec;
    std::array<int, 3> n;
    std::vector<double> c[2];
    explicit DoubleCosets(const LatticeSpec& s) : spec(s), n(s.stored_dims()) {
        for (auto& v : c) v.assign(std::size_t(n[0]) * n[1] * n[2], 0.0);
    }
    template <class Fn>
    void fill(Fn&& f) {  // f(lattice coordinate)
        for (int cs = 0; cs < 2; ++cs)
            for (int k = 0; k < n[2]; ++k)
                for (int j = 0; j < n[1]; ++j)
                    for (int i = 0; i < n[0]; ++i)
                        c[cs][(std::size_t(k) * n[1] + j) * n[0] + i] =
                            f(Vec3{double(2 * (i - spec.pad) + cs), double(2 * (j - spec.pad) + cs),
                                   double(2 * (k - spec.pad) + cs)});
    }
    void filter(const QuasiFilter& f) {
        double* const p[2] = {c[0].data(), c[1].data()};
        quasi_filter(f, LatticeKind::BCC, n, p);
    }
    // Clamped per coset (docs/DESIGN.md §lattices), lattice coordinates.
    double at(int u, int v, int w) const {
        const int cs = u & 1;
        const int idx[3] = {((u - cs) >> 1) + spec.pad, ((v - cs) >> 1) + spec.pad, ((w - cs) >> 1) + spec.pad};
        int q[3];
        for (int a = 0; a < 3; ++a) q[a] = std::clamp(idx[a], 0, n[a] - 1);
        return c[cs][(std::size_t(q[2]) * n[1] + q[1]) * n[0] + q[0]];
    }
    // sum_k c_k K(p - k) in double, from the kernel function.
    double direct(const Kernel& k, const Vec3& p) const {
        double s = 0;
        for_lattice_points_near(LatticeKind::BCC, p, k.support_radius, [&](int u, int v, int w) {
            s += k.value({p[0] - u, p[1] - v, p[2] - w}) * at(u, v, w);
        });
        return s;
    }
};

// The registry's pp-form (float CosetViews, double arithmetic) on double coefficients: split
// each coefficient into three floats, hi + mid + lo (exact to 2^-72 relative), and add the
// three reconstructions. The evaluator is linear in the data, so the sum is the double
// reconstruction to rounding.
struct SplitVolumes {
    Volume part[3];
    explicit SplitVolumes(const DoubleCosets& d) {
        for (Volume& v : part) v = Volume(d.spec);
        for (int cs = 0; cs < 2; ++cs)
            for (std::size_t i = 0; i < d.c[cs].size(); ++i) {
                double r = d.c[cs][i];
                for (Volume& v : part) {
                    v.coset[cs][i] = float(r);
                    r -= double(v.coset[cs][i]);
                }
            }
    }
    double pp(const Kernel& k, const Vec3& p) const {
        double s = 0;
        for (const Volume& v : part) {
            const CosetView cs[2] = {v.view(0), v.view(1)};
            s += k.pp(cs, p);
        }
        return s;
    }
};

// Random lattice coordinates at least `margin` from every stored edge.
std::vector<Vec3> interior_points(const LatticeSpec& s, double margin, int count, unsigned seed) {
    const auto n = s.stored_dims();
    std::mt19937 rng(seed);
    std::vector<Vec3> out;
    for (int i = 0; i < count; ++i) {
        Vec3 p;
        for (int a = 0; a < 3; ++a) {
            const double lo = -2.0 * s.pad + margin, hi = 2.0 * (n[a] - 1 - s.pad) + 1 - margin;
            p[a] = std::uniform_real_distribution<double>(lo, hi)(rng);
        }
        out.push_back(p);
    }
    return out;
}

int linf_reach(const QuasiFilter& f) {
    int r = 0;
    for (const QuasiTap& t : f.taps)
        for (int a = 0; a < 3; ++a) r = std::max(r, std::abs(t.offset[a]));
    return r;
}

}  // namespace

TEST_CASE("quasi filters: taps as specified, sum 1, symmetric, second moment -(2/3) I", "[quasi]") {
    REQUIRE(!quasi_filters().empty());
    std::set<std::string> names;
    for (const QuasiFilter& f : quasi_filters()) {
        INFO(f.name);
        CHECK(names.insert(f.name).second);
        REQUIRE(!f.taps.empty());
        CHECK(f.taps[0].offset == std::array<int, 3>{0, 0, 0});
        std::set<std::array<int, 3>> offsets;
        for (const QuasiTap& t : f.taps) {
            CHECK(offsets.insert(t.offset).second);  // no offset twice
            if (f.lattice == LatticeKind::BCC)        // a BCC lattice vector: all even or all odd
                CHECK(((t.offset[0] - t.offset[1]) % 2 == 0 && (t.offset[1] - t.offset[2]) % 2 == 0));
        }
        // The 48 signed axis permutations map the filter onto itself (the kernels are symmetric).
        const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
        for (const auto& p : perms)
            for (int s = 0; s < 8; ++s)
                for (const QuasiTap& t : f.taps) {
                    std::array<int, 3> q;
                    for (int a = 0; a < 3; ++a) q[a] = (s >> a & 1 ? -1 : 1) * t.offset[p[a]];
                    const auto it = std::find_if(f.taps.begin(), f.taps.end(), [&](const QuasiTap& u) { return u.offset == q; });
                    REQUIRE(it != f.taps.end());
                    CHECK(it->weight == t.weight);
                }
        // Moments: 1, then 0 up to order 3 except the second, which cancels the kernels' (2/3) I.
        CHECK(moment(f, {0, 0, 0}) == Approx(1.0).epsilon(1e-15));
        for (int d = 1; d <= 3; ++d)
            for (const auto& e : exponents(d)) {
                INFO(e[0] << e[1] << e[2]);
                const bool square = d == 2 && (e[0] == 2 || e[1] == 2 || e[2] == 2);
                CHECK(moment(f, e) == Approx(square ? -2.0 / 3.0 : 0.0).margin(1e-15));
            }
        double sq = 0;
        for (const QuasiTap& t : f.taps) sq += t.weight * t.weight;
        CHECK(noise_gain(f) == Approx(std::sqrt(sq)).epsilon(1e-15));
    }
    // The two the issue names, by their taps.
    auto named = [](const std::string& name) -> const QuasiFilter* {
        for (const QuasiFilter& f : quasi_filters())
            if (name == f.name) return &f;
        return nullptr;
    };
    const QuasiFilter* n8 = named("n8");
    const QuasiFilter* n6 = named("n6");
    REQUIRE(n8);
    REQUIRE(n6);
    CHECK(n8->taps.size() == 9);
    CHECK(n8->taps[0].weight == Approx(5.0 / 3.0).epsilon(1e-15));
    for (std::size_t i = 1; i < n8->taps.size(); ++i) {
        for (int a = 0; a < 3; ++a) CHECK(std::abs(n8->taps[i].offset[a]) == 1);
        CHECK(n8->taps[i].weight == Approx(-1.0 / 12.0).epsilon(1e-15));
    }
    CHECK(n6->taps.size() == 7);
    CHECK(n6->taps[0].weight == Approx(1.5).epsilon(1e-15));
    for (std::size_t i = 1; i < n6->taps.size(); ++i) {
        const auto& o = n6->taps[i].offset;
        CHECK(std::abs(o[0]) + std::abs(o[1]) + std::abs(o[2]) == 2);
        CHECK(std::max({std::abs(o[0]), std::abs(o[1]), std::abs(o[2])}) == 2);
        CHECK(n6->taps[i].weight == Approx(-1.0 / 12.0).epsilon(1e-15));
    }
    CHECK(noise_gain(*n8) == Approx(std::sqrt(25.0 / 9.0 + 8.0 / 144.0)).epsilon(1e-15));
}

TEST_CASE("registry: the quasi filters a row names exist, on its lattice, and the quintic defaults to n8", "[quasi][traits]") {
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        const auto fs = quasi_filters_of(k);  // throws for a name the table lacks
        for (const QuasiFilter* f : fs) CHECK(f->lattice == k.lattice);
        if (!fs.empty()) CHECK(!k.interpolating);  // an interpolating kernel needs no prefilter at all
        if (!fs.empty()) CHECK(&quasi_filter_for(k, "") == fs[0]);
    }
    const auto quintic = quasi_filters_of(find_kernel("bcc-quintic"));
    REQUIRE(!quintic.empty());
    CHECK(std::string(quintic[0]->name) == "n8");
    std::string names;
    for (const Kernel* k : kernels_with_quasi()) names += (names.empty() ? "" : ", ") + std::string(k->name);
    CHECK(quasi_kernel_names() == names);
}

TEST_CASE("order 4: every kernel with a quasi filter reproduces all cubics after it, no quartic, and x^2 + 2/3 without it",
          "[quasi]") {
    REQUIRE(!kernels_with_quasi().empty());
    // BCC 16x16x32 (cosets 16^3), lattice coordinates 0..31; monomials of (p - 15.5) / 8.
    const LatticeSpec spec = parse_lattice_size(LatticeKind::BCC, "16x16x32", Box{}, 0);
    const double centre = 15.5, scale = 8.0;
    auto x_of = [&](const Vec3& p) { return Vec3{(p[0] - centre) / scale, (p[1] - centre) / scale, (p[2] - centre) / scale}; };
    for (const Kernel* k : kernels_with_quasi()) DYNAMIC_SECTION(k->name) {
        for (const QuasiFilter* f : quasi_filters_of(*k)) {
            INFO("with " << f->name);
            // Away from the edges: no clamped sample reaches a point through kernel and filter.
            const auto pts = interior_points(spec, k->support_radius + linf_reach(*f) + 1, 60, 5);
            double worst_cubic = 0, worst_quartic = 0, x4 = 0;
            for (int degree = 0; degree <= 4; ++degree)
                for (const auto& e : exponents(degree)) {
                    DoubleCosets d(spec);
                    d.fill([&](const Vec3& p) { return monomial(e, x_of(p)); });
                    d.filter(*f);
                    const SplitVolumes split(d);
                    double err_pp = 0, err_direct = 0, size = 0;
                    for (const Vec3& p : pts) {
                        const double m = monomial(e, x_of(p));
                        size = std::max(size, std::fabs(m));
                        err_pp = std::max(err_pp, std::fabs(split.pp(*k, p) - m));
                        err_direct = std::max(err_direct, std::fabs(d.direct(*k, p) - m));
                    }
                    const double rel = std::max(err_pp, err_direct) / size;
                    INFO("x^" << e[0] << " y^" << e[1] << " z^" << e[2] << ": relative error " << rel << " (pp "
                              << err_pp / size << ", direct " << err_direct / size << ")");
                    if (degree <= 3) {
                        CHECK(rel < 1e-10);
                        worst_cubic = std::max(worst_cubic, rel);
                    } else {
                        worst_quartic = std::max(worst_quartic, rel);
                        if (e[0] == 4) x4 = std::min(err_pp, err_direct) / size;
                    }
                }
            INFO("worst cubic " << worst_cubic << ", worst quartic " << worst_quartic << ", x^4 " << x4);
            CHECK(x4 > 1e-6);  // degree 4 is clearly not reproduced (quintic: 3e-4 n8, 8e-4 n6): order 4, not 5
            CHECK(worst_quartic > 1e-6);

            // Without the filter: x^2 comes back as x^2 + 2/3 (lattice units squared: doubled
            // grid), the second moment the filter cancels; xy comes back exact.
            for (const auto& e : {std::array<int, 3>{2, 0, 0}, std::array<int, 3>{0, 0, 2}, std::array<int, 3>{1, 1, 0}}) {
                DoubleCosets d(spec);
                d.fill([&](const Vec3& p) { return monomial(e, Vec3{p[0] - centre, p[1] - centre, p[2] - centre}); });
                const SplitVolumes split(d);
                const bool square = e[0] == 2 || e[1] == 2 || e[2] == 2;
                const double expect = square ? -moment(*f, e) : 0.0;
                if (square) CHECK(expect == Approx(2.0 / 3.0).epsilon(1e-15));  // the research note's claim
                for (const Vec3& p : pts) {
                    const double m = monomial(e, Vec3{p[0] - centre, p[1] - centre, p[2] - centre});
                    CHECK(split.pp(*k, p) - m == Approx(expect).margin(1e-9));
                    CHECK(d.direct(*k, p) - m == Approx(expect).margin(1e-9));
                }
            }
        }
    }
}

TEST_CASE("quasi filter at the edge: neighbours past it are clamped per coset", "[quasi]") {
    for (const QuasiFilter& f : quasi_filters()) {
        for (int pad : {0, 2}) {
            INFO(f.name << ", pad " << pad);
            // Unequal dims (cosets 6x5x4 stored before the pad), so that axes cannot be mixed up.
            const Volume src = random_volume(LatticeKind::BCC, "6x5x8", pad, 3);
            Volume q = src;
            float* const cs[2] = {q.coset[0].data(), q.coset[1].data()};
            quasi_filter(f, LatticeKind::BCC, q.spec.stored_dims(), cs);
            const auto d = q.spec.coset_dims();
            double worst = 0;
            int edge = 0;
            for (int c = 0; c < 2; ++c)
                for (int k = -pad; k < d[2] + pad; ++k)
                    for (int j = -pad; j < d[1] + pad; ++j)
                        for (int i = -pad; i < d[0] + pad; ++i) {
                            const int u = 2 * i + c, v = 2 * j + c, w = 2 * k + c;
                            double ref = 0;
                            for (const QuasiTap& t : f.taps)
                                ref += t.weight * src.bcc(u + t.offset[0], v + t.offset[1], w + t.offset[2]);
                            worst = std::max(worst, std::fabs(ref - q.at(c, i, j, k)));
                            edge += i == -pad || k == d[2] + pad - 1;
                        }
            CHECK(edge > 0);
            CHECK(worst < 1e-6);
        }
    }
}

TEST_CASE("quasi filter with --pad: the clamped edge stays in the pad", "[quasi]") {
    const Function& ml = find_function("ml");
    for (const Kernel* k : kernels_with_quasi()) DYNAMIC_SECTION(k->name)
        for (const QuasiFilter* f : quasi_filters_of(*k)) {
            INFO("with " << f->name);
            // A filtered coefficient reads `reach` coset indices around it, and reconstruction
            // inside the box reads coefficients up to support/2 + 1 indices outside it.
            const int reach = (linf_reach(*f) + 1) / 2, outside = int(k->support_radius) / 2 + 1;
            const int pad = reach + outside, ref_pad = pad + 6;
            Volume a = resample_function(ml, parse_lattice_size(LatticeKind::BCC, "10x9x16", ml.box, pad));
            Volume b = resample_function(ml, parse_lattice_size(LatticeKind::BCC, "10x9x16", ml.box, ref_pad));
            Volume z = resample_function(ml, parse_lattice_size(LatticeKind::BCC, "10x9x16", ml.box, 0));
            quasi_prefilter(a, *k, f->name);
            quasi_prefilter(b, *k, f->name);
            quasi_prefilter(z, *k, f->name);
            const auto d = a.spec.coset_dims();
            double inner = 0, at_pad_edge = 0, at_box_edge = 0;
            for (int c = 0; c < 2; ++c)
                for (int kk = -pad; kk < d[2] + pad; ++kk)
                    for (int j = -pad; j < d[1] + pad; ++j)
                        for (int i = -pad; i < d[0] + pad; ++i) {
                            const double diff = std::fabs(double(a.at(c, i, j, kk)) - b.at(c, i, j, kk));
                            const bool in = i >= -outside && j >= -outside && kk >= -outside && i < d[0] + outside &&
                                            j < d[1] + outside && kk < d[2] + outside;
                            (in ? inner : at_pad_edge) = std::max(in ? inner : at_pad_edge, diff);
                            const bool box = i >= 0 && j >= 0 && kk >= 0 && i < d[0] && j < d[1] && kk < d[2];
                            if (box) at_box_edge = std::max(at_box_edge, double(std::fabs(z.at(c, i, j, kk) - b.at(c, i, j, kk))));
                        }
            CHECK(inner == 0);           // bit for bit: the pad absorbed the clamp
            CHECK(at_pad_edge > 1e-4);   // where it went
            CHECK(at_box_edge > 1e-4);   // without a pad the clamp reaches into the box
            // So the reconstruction in the box is the padded reference's.
            std::mt19937 rng(9);
            const CosetView av[2] = {a.view(0), a.view(1)}, bv[2] = {b.view(0), b.view(1)};
            double rec = 0;
            for (int i = 0; i < 500; ++i) {
                const Vec3 p = random_position(rng, a.spec);
                rec = std::max(rec, std::fabs(k->pp(av, p) - k->pp(bv, p)));
            }
            CHECK(rec == 0);
        }
}

TEST_CASE("quasi filter: white noise comes out amplified by sqrt(sum of squared taps)", "[quasi]") {
    for (const QuasiFilter& f : quasi_filters()) {
        INFO(f.name);
        DoubleCosets d(parse_lattice_size(LatticeKind::BCC, "32x32x64", Box{}, 0));
        std::mt19937 rng(17);
        std::normal_distribution<double> g(0.0, 1.0);
        d.fill([&](const Vec3&) { return g(rng); });
        const DoubleCosets before = d;
        d.filter(f);
        // Away from the clamped edge (a filtered sample there reads some samples twice).
        const int r = (linf_reach(f) + 1) / 2;
        double in = 0, out = 0;
        for (int c = 0; c < 2; ++c)
            for (int k = r; k < d.n[2] - r; ++k)
                for (int j = r; j < d.n[1] - r; ++j)
                    for (int i = r; i < d.n[0] - r; ++i) {
                        const std::size_t s = (std::size_t(k) * d.n[1] + j) * d.n[0] + i;
                        in += before.c[c][s] * before.c[c][s];
                        out += d.c[c][s] * d.c[c][s];
                    }
        const double measured = std::sqrt(out / in);
        INFO("measured " << measured << ", sqrt(sum w^2) " << noise_gain(f));
        CHECK(measured == Approx(noise_gain(f)).epsilon(0.01));
    }
}

TEST_CASE("quasi refusals: kernels without a filter, filters a kernel lacks, FFT options", "[quasi]") {
    const std::string have = quasi_kernel_names();
    REQUIRE(!have.empty());
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        PrefilterOptions o;
        o.method = Method::Quasi;
        Volume v = random_volume(k.lattice, k.lattice == LatticeKind::BCC ? "4x4x8" : "4", 0, 1);
        if (quasi_filters_of(k).empty()) {
            CHECK_THROWS_MATCHES(quasi_prefilter(v, k, ""), UsageError,
                                 Catch::Matchers::Message("--method quasi: " + std::string(k.name) +
                                                          " has no quasi-interpolation filter; expected --kernel " + have));
            CHECK_THROWS_AS(validate(k, o), UsageError);
            continue;
        }
        CHECK_NOTHROW(validate(k, o));
        CHECK_THROWS_WITH(quasi_prefilter(v, k, "n99"), Catch::Contains("has no quasi filter 'n99' (expected one of: "));
        o.epsilon = 0.01;
        CHECK_THROWS_WITH(validate(k, o), Catch::Contains("--epsilon, --lambda and --boundary go with --method fft"));
        o.epsilon = 0;
        o.lambda = 1e-3;
        CHECK_THROWS_AS(validate(k, o), UsageError);
        o.lambda = 0;
        o.boundary = Boundary::Mirror;
        CHECK_THROWS_AS(validate(k, o), UsageError);
        o.boundary = Boundary::Periodic;
        CHECK_THROWS_WITH(spectrum_stats(k, {4, 4, 4}, o), Catch::Contains("has no spectrum"));
        PrefilterOptions fft;
        fft.filter = quasi_filters_of(k)[0]->name;
        CHECK_THROWS_WITH(validate(k, fft), Catch::Contains("--filter goes with --method quasi"));
        // The kernel's filter on the other lattice's volume: the lattice error.
        Volume cc = random_volume(LatticeKind::CC, "4", 0, 1);
        if (k.lattice == LatticeKind::BCC) CHECK_THROWS_AS(quasi_prefilter(cc, k, ""), Error);
    }
    CHECK(parse_method("quasi") == Method::Quasi);
    CHECK_THROWS_WITH(parse_method("wavelet"), Catch::Contains("expected fft or quasi"));
}

TEST_CASE("quasi metadata: the kernel and the method, the FFT entries go, and eval's rule accepts them", "[quasi]") {
    for (const Kernel* k : kernels_with_quasi()) DYNAMIC_SECTION(k->name) {
        Volume v = random_volume(LatticeKind::BCC, "6x6x12", 1, 2);
        v.meta["bccvol:source"] = "function:ml";
        PrefilterOptions fft;  // FFT first (a --force'd input holds its entries)
        fft.epsilon = default_epsilon(*k);
        prefilter(v, *k, fft);
        CHECK(holds_keys(v.holds).at("bccvol:prefilter_method") == "fft");
        REQUIRE(holds_keys(v.holds).count("bccvol:epsilon"));
        const QuasiFilter& f = quasi_prefilter(v, *k, "");
        CHECK(holds_keys(v.holds).at("bccvol:coefficients") == k->name);
        CHECK(holds_keys(v.holds).at("bccvol:prefilter_method") == "quasi:" + std::string(f.name));
        CHECK(std::atof(holds_keys(v.holds).at("bccvol:noise_gain").c_str()) == Approx(noise_gain(f)).epsilon(1e-5));
        CHECK(v.meta.at("bccvol:source") == "function:ml");
        for (const char* key : {"epsilon", "lambda", "boundary", "min_G", "max_G", "condition"})
            CHECK(v.meta.count(std::string("bccvol:") + key) == 0);
        // The coefficient rule (eval, render): the kernel's own coefficients, whatever the method.
        CHECK_NOTHROW(check_coefficients(v, *k, "q.vdb", false));
        for (const Kernel& other : kernels())
            if (&other != k && other.lattice == k->lattice) {
                INFO("evaluated as " << other.name);
                CHECK_THROWS_AS(check_coefficients(v, other, "q.vdb", false), Error);
            }
        // And the file keeps it.
        TempDir t;
        write_vdb(v, t / "q.vdb");
        const Volume r = read_vdb(t / "q.vdb");
        CHECK(holds_keys(r.holds).at("bccvol:prefilter_method") == holds_keys(v.holds).at("bccvol:prefilter_method"));
        CHECK(r.holds.name() == k->name);
    }
}
