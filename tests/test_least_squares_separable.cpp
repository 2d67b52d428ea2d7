// The exact separable least-squares solve (resample/least_squares_separable.h) against what
// it claims, measured with the kernel's own 3-D pp-form evaluator (Reconstructor) and never
// with the 1-D matrices the solve builds: each basis function is the reconstruction of a unit
// coefficient, clamp-to-edge included, at the scan's points. Every kernel with a 1-D profile.
#include <bccvol/kernels/kernel.h>
#include <bccvol/kernels/reconstructor.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/least_squares_separable.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/eval/reference_error.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace bcc;

namespace {

std::vector<const Kernel*> tensor_kernels() {
    std::vector<const Kernel*> ks;
    for (const Kernel& k : kernels())
        if (k.tensor) ks.push_back(&k);
    return ks;
}

LatticeSpec cc(std::array<int, 3> size, int pad, const Box& box = Box{}) {
    LatticeSpec s;
    s.size = size;
    s.box = box;
    s.pad = pad;
    validate_spec(s);
    return s;
}

Volume random_volume(const LatticeSpec& s, unsigned seed) {
    Volume v(s);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (float& x : v.coset[0]) x = u(rng);
    return v;
}

// The scan's grid points with index in [lo, hi] per axis, as world positions (storage order).
std::vector<Vec3> box_points(const LatticeSpec& scan, std::array<int, 3> lo, std::array<int, 3> hi) {
    std::vector<Vec3> pts;
    for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
            for (int i = lo[0]; i <= hi[0]; ++i) pts.push_back(scan.sample_world(0, i, j, k));
    return pts;
}

std::vector<double> samples_at(const Volume& scan, std::array<int, 3> lo, std::array<int, 3> hi) {
    std::vector<double> b;
    for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
            for (int i = lo[0]; i <= hi[0]; ++i) b.push_back(scan.at(0, i, j, k));
    return b;
}

std::vector<double> reconstruct(const Volume& coef, const Kernel& k, const std::vector<Vec3>& pts) {
    const Reconstructor rec(coef, k, Form::PP);
    std::vector<double> out(pts.size());
    rec(pts.data(), pts.size(), out.data());
    return out;
}

// Column n: the reconstruction of coefficient n alone (storage order, padding included).
std::vector<std::vector<double>> basis(const LatticeSpec& target, const Kernel& k, const std::vector<Vec3>& pts) {
    Volume unit(target);
    std::vector<std::vector<double>> cols;
    for (std::size_t n = 0; n < unit.coset[0].size(); ++n) {
        unit.coset[0][n] = 1.0f;
        cols.push_back(reconstruct(unit, k, pts));
        unit.coset[0][n] = 0.0f;
    }
    return cols;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
}

double max_abs(const std::vector<double>& a) {
    double m = 0;
    for (double x : a) m = std::max(m, std::fabs(x));
    return m;
}

// (Phi^T Phi + lambda I) c = Phi^T b + lambda prior, dense, by Cholesky.
std::vector<double> dense_solve(const std::vector<std::vector<double>>& phi, const std::vector<double>& b,
                                double lambda, const std::vector<double>& prior) {
    const std::size_t n = phi.size();
    std::vector<double> g(n * n), r(n);
    for (std::size_t p = 0; p < n; ++p) {
        r[p] = dot(phi[p], b) + lambda * prior[p];
        for (std::size_t q = 0; q <= p; ++q) g[p * n + q] = g[q * n + p] = dot(phi[p], phi[q]) + (p == q ? lambda : 0);
    }
    for (std::size_t j = 0; j < n; ++j) {  // g = L L^T, L in the lower triangle
        double d = g[j * n + j];
        for (std::size_t k = 0; k < j; ++k) d -= g[j * n + k] * g[j * n + k];
        REQUIRE(d > 0);
        g[j * n + j] = std::sqrt(d);
        for (std::size_t i = j + 1; i < n; ++i) {
            double s = g[i * n + j];
            for (std::size_t k = 0; k < j; ++k) s -= g[i * n + k] * g[j * n + k];
            g[i * n + j] = s / g[j * n + j];
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < i; ++k) r[i] -= g[i * n + k] * r[k];
        r[i] /= g[i * n + i];
    }
    for (std::size_t i = n; i-- > 0;) {
        for (std::size_t k = i + 1; k < n; ++k) r[i] -= g[k * n + i] * r[k];
        r[i] /= g[i * n + i];
    }
    return r;
}

const Box kBox{{-1.0, -0.8, -0.6}, {1.0, 0.9, 0.7}};

}  // namespace

TEST_CASE("least squares separable: the residual is orthogonal to every basis function", "[least-squares]") {
    const Kernel* k = GENERATE(from_range(tensor_kernels()));
    // A coarser target (banded Cholesky per axis), and one denser than the scan along x, whose
    // 1-D Gram is singular there (the pseudo-inverse by eigendecomposition).
    const int nx = GENERATE(7, 17);
    DYNAMIC_SECTION(k->name << ", target x " << nx) {
        const Volume scan = random_volume(cc({13, 11, 9}, 0, kBox), 11);
        const LatticeSpec target = cc({nx, 6, 5}, 1, kBox);
        const std::array<int, 3> lo{1, 0, 2}, hi{12, 9, 8};
        SeparableLeastSquaresReport report;
        const Volume c = least_squares_separable(scan, *k, target, lo, hi, nullptr, 0.0, &report);
        const std::vector<Vec3> pts = box_points(scan.spec, lo, hi);
        const std::vector<double> b = samples_at(scan, lo, hi);
        std::vector<double> e = reconstruct(c, *k, pts);
        double e2 = 0;
        for (std::size_t i = 0; i < e.size(); ++i) {
            e[i] -= b[i];
            e2 += e[i] * e[i];
        }
        CHECK(report.residual_rms == Approx(std::sqrt(e2 / double(e.size()))).epsilon(1e-5));
        CHECK(report.relative_normal_residual < 1e-9);
        const double bn = std::sqrt(dot(b, b));
        int constrained = 0;
        for (const auto& phi : basis(target, *k, pts)) {
            const double pn = std::sqrt(dot(phi, phi));
            if (pn == 0) continue;
            ++constrained;
            CHECK(std::fabs(dot(phi, e)) <= 1e-6 * pn * bn);
        }
        CHECK(constrained > 0);
        CHECK(e2 > 0);  // the data is not in the space: the test is not vacuous
    }
}

TEST_CASE("least squares separable: data made from known coefficients is recovered", "[least-squares]") {
    const Kernel* k = GENERATE(from_range(tensor_kernels()));
    DYNAMIC_SECTION(k->name) {
        const LatticeSpec target = cc({6, 7, 5}, 0, kBox);
        const Volume c0 = random_volume(target, 5);
        Volume scan(cc({15, 16, 13}, 0, kBox));
        const std::array<int, 3> lo{0, 0, 0}, hi{14, 15, 12};
        const std::vector<double> b = reconstruct(c0, *k, box_points(scan.spec, lo, hi));
        for (std::size_t i = 0; i < b.size(); ++i) scan.coset[0][i] = float(b[i]);
        SeparableLeastSquaresReport report;
        const std::vector<double> c = least_squares_separable_values(scan, *k, target, lo, hi, nullptr, 0.0, &report);
        double err = 0;
        for (std::size_t i = 0; i < c.size(); ++i) err = std::max(err, std::fabs(c[i] - c0.coset[0][i]));
        CHECK(err < 1e-5);  // the scan's float rounding, amplified by the Gram's condition
        CHECK(report.residual_rms < 1e-6);
    }
}

TEST_CASE("least squares separable: an interpolating kernel onto the scan's own grid returns the samples",
          "[least-squares]") {
    int tried = 0;
    for (const Kernel* k : tensor_kernels()) {
        if (!k->interpolating) continue;
        ++tried;  // outside the sections, so that every run counts the whole registry
        DYNAMIC_SECTION(k->name)
        for (int pad : {0, 2}) {
            const Volume scan = random_volume(cc({9, 8, 7}, pad, kBox), 3);
            LatticeSpec target = scan.spec;
            target.pad = 0;
            const Volume c = least_squares_separable(scan, *k, target, {0, 0, 0}, {8, 7, 6}, nullptr, 0.0, nullptr);
            double err = 0;
            for (int z = 0; z < 7; ++z)
                for (int y = 0; y < 8; ++y)
                    for (int x = 0; x < 9; ++x) err = std::max(err, double(std::fabs(c.at(0, x, y, z) - scan.at(0, x, y, z))));
            CHECK(err < 1e-6);
        }
    }
    CHECK(tried > 0);
}

TEST_CASE("least squares separable: equals the dense normal equations", "[least-squares]") {
    const Kernel* k = GENERATE(from_range(tensor_kernels()));
    DYNAMIC_SECTION(k->name) {
        const Volume scan = random_volume(cc({11, 9, 8}, 1, kBox), 7);
        const std::array<int, 3> lo{-1, 0, 1}, hi{10, 8, 7};
        const std::vector<Vec3> pts = box_points(scan.spec, lo, hi);
        const std::vector<double> b = samples_at(scan, lo, hi);
        SECTION("lambda 0, every coefficient determined") {
            const LatticeSpec target = cc({5, 4, 4}, 0, kBox);
            const std::vector<double> c = least_squares_separable_values(scan, *k, target, lo, hi, nullptr, 0.0, nullptr);
            const std::vector<double> d = dense_solve(basis(target, *k, pts), b, 0.0, std::vector<double>(c.size(), 0.0));
            double err = 0;
            for (std::size_t i = 0; i < c.size(); ++i) err = std::max(err, std::fabs(c[i] - d[i]));
            CHECK(err <= 1e-9 * max_abs(d));
        }
        SECTION("lambda > 0 toward a prior, padded target") {
            const LatticeSpec target = cc({5, 4, 4}, 2, kBox);
            const Volume prior = random_volume(target, 9);
            const std::vector<double> p(prior.coset[0].begin(), prior.coset[0].end());
            const std::vector<double> c = least_squares_separable_values(scan, *k, target, lo, hi, &prior, 1e-3, nullptr);
            const std::vector<double> d = dense_solve(basis(target, *k, pts), b, 1e-3, p);
            double err = 0;
            for (std::size_t i = 0; i < c.size(); ++i) err = std::max(err, std::fabs(c[i] - d[i]));
            CHECK(err <= 1e-9 * max_abs(d));
        }
    }
}

TEST_CASE("least squares separable: lambda > 0 holds unconstrained coefficients at the prior", "[least-squares]") {
    const Kernel* k = GENERATE(from_range(tensor_kernels()));
    DYNAMIC_SECTION(k->name) {
        const Volume scan = random_volume(cc({17, 15, 13}, 0, kBox), 13);
        const LatticeSpec target = cc({8, 7, 6}, 2, kBox);
        const std::array<int, 3> lo{4, 3, 4}, hi{12, 11, 9};  // an inner box: many coefficients see no point
        const Volume prior = random_volume(target, 17);
        SeparableLeastSquaresReport r0, r1;
        const std::vector<double> free0 = least_squares_separable_values(scan, *k, target, lo, hi, nullptr, 0.0, &r0);
        const std::vector<double> held = least_squares_separable_values(scan, *k, target, lo, hi, &prior, 1e-8, &r1);
        const auto phi = basis(target, *k, box_points(scan.spec, lo, hi));
        int unconstrained = 0;
        double drift = 0;
        for (std::size_t n = 0; n < phi.size(); ++n) {
            if (max_abs(phi[n]) > 0) continue;
            ++unconstrained;
            drift = std::max(drift, std::fabs(held[n] - prior.coset[0][n]));
            CHECK(free0[n] == 0.0);  // lambda 0: the minimum-norm solution leaves them at zero
        }
        CHECK(unconstrained > 0);
        CHECK(drift < 1e-12);
        CHECK(r1.residual_rms >= r0.residual_rms * (1 - 1e-12));  // lambda 0 is the minimum of the fit alone
    }
}

TEST_CASE("least squares separable: the weak pull solves its own normal equations and fits between the free solve and the prior",
          "[least-squares]") {
    const Kernel* k = GENERATE(from_range(tensor_kernels()));
    DYNAMIC_SECTION(k->name) {
        const Volume scan = random_volume(cc({17, 15, 13}, 0, kBox), 13);
        const LatticeSpec target = cc({8, 7, 6}, 1, kBox);
        const std::array<int, 3> lo{2, 2, 2}, hi{14, 12, 10};  // an inner box: a ring of weakly seen coefficients
        const Volume prior = random_volume(target, 17);
        SeparableLeastSquaresReport free_fit, pulled;
        least_squares_separable_values(scan, *k, target, lo, hi, &prior, 1e-10, &free_fit);
        const std::vector<double> c =
            least_squares_separable_values(scan, *k, target, lo, hi, &prior, 1e-10, &pulled, 1e-3, 0.01);
        // The pulled system is solved exactly (its residual counts the pull's terms).
        CHECK(pulled.relative_normal_residual < 1e-9);
        // The pull adds a penalty that is 0 at the prior: the fit lies between the free
        // minimum's and the prior's own.
        const std::vector<double> pc(prior.coset[0].begin(), prior.coset[0].end());
        const std::vector<double> bp = reconstruct(prior, *k, box_points(scan.spec, lo, hi));
        double sse = 0;
        std::size_t n = 0;
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x, ++n) sse += std::pow(bp[n] - scan.at(0, x, y, z), 2);
        const double prior_rms = std::sqrt(sse / double(n));
        CHECK(pulled.residual_rms >= free_fit.residual_rms * (1 - 1e-12));
        CHECK(pulled.residual_rms <= prior_rms * (1 + 1e-12));
        CHECK(c.size() == pc.size());
    }
}

TEST_CASE("least squares separable: applies to cc samples, a cc target and a tensor kernel only", "[least-squares]") {
    const Volume scan = random_volume(cc({6, 6, 6}, 0), 1);
    const LatticeSpec target = cc({4, 4, 4}, 0);
    LatticeSpec bcc_target = parse_lattice_size(LatticeKind::BCC, "3x3x4", Box{}, 0);
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        const bool tensor = k.tensor != nullptr;
        CHECK(separable_least_squares_applies(scan, k, target, false) == tensor);
        CHECK_FALSE(separable_least_squares_applies(scan, k, target, true));
        CHECK_FALSE(separable_least_squares_applies(scan, k, bcc_target, false));
        if (!tensor) CHECK_THROWS_AS(least_squares_separable(scan, k, target, {0, 0, 0}, {5, 5, 5}, nullptr, 0, nullptr), Error);
    }
    const Kernel& k = *tensor_kernels().front();
    Volume coefficients = scan;
    coefficients.holds = Holds::coefficients(k.name, UnknownMethod{});
    CHECK_FALSE(separable_least_squares_applies(coefficients, k, target, false));
    CHECK_THROWS_AS(least_squares_separable(scan, k, target, {3, 0, 0}, {2, 5, 5}, nullptr, 0, nullptr), Error);
    CHECK_THROWS_AS(least_squares_separable(scan, k, target, {0, 0, 0}, {5, 5, 5}, nullptr, -1.0, nullptr), Error);
}

TEST_CASE("least squares separable: no larger an error than resample's point and lowpass coefficients",
          "[least-squares]") {
    const Kernel* k = GENERATE(from_range(tensor_kernels()));
    DYNAMIC_SECTION(k->name) {
        // Smooth content plus noise: what the target can hold and what it cannot.
        Volume scan(cc({24, 22, 20}, 0, kBox));
        std::mt19937 rng(23);
        std::normal_distribution<float> noise(0.0f, 0.3f);
        for (int z = 0; z < 20; ++z)
            for (int y = 0; y < 22; ++y)
                for (int x = 0; x < 24; ++x)
                    scan.at(0, x, y, z) = float(std::sin(0.4 * x) * std::cos(0.3 * y + 0.2 * z)) + noise(rng);
        const LatticeSpec target = cc({13, 12, 11}, 0, kBox);
        const std::array<int, 3> lo{2, 2, 2}, hi{21, 19, 17};
        const std::vector<Vec3> pts = box_points(scan.spec, lo, hi);
        const std::vector<double> b = samples_at(scan, lo, hi);
        auto error2 = [&](const Volume& coef) {
            const std::vector<double> r = reconstruct(coef, *k, pts);
            double e = 0;
            for (std::size_t i = 0; i < r.size(); ++i) e += (r[i] - b[i]) * (r[i] - b[i]);
            return e;
        };
        const double ls = error2(least_squares_separable(scan, *k, target, lo, hi, nullptr, 0.0, nullptr));
        for (Filter f : {Filter::Point, Filter::Lowpass}) {
            ResampleOptions o;
            o.filter = f;
            Volume c = resample_volume(scan, *k, target, o);
            if (!k->interpolating) {
                PrefilterOptions po;
                po.epsilon = default_epsilon(*k);
                prefilter(c, *k, po);
            }
            INFO("filter " << to_string(f));
            CHECK(ls <= error2(c) * (1 + 1e-9));
            CHECK(ls < error2(c));  // strictly: neither is the projection
        }
    }
}

// A smooth function nearly in the space, fitted over eval --reference's default region: the
// float coefficients must keep the fit (a per-axis pseudo-inverse once multiplied three
// tiny eigenvalues here and came out 400 times worse than point sampling).
TEST_CASE("least squares separable: a smooth function over eval's region stays below point sampling",
          "[least-squares]") {
    const Kernel* k = GENERATE(from_range(tensor_kernels()));
    DYNAMIC_SECTION(k->name) {
        Volume scan(cc({24, 24, 24}, 0));
        for (int z = 0; z < 24; ++z)
            for (int y = 0; y < 24; ++y)
                for (int x = 0; x < 24; ++x) {
                    const Vec3 w = scan.spec.sample_world(0, x, y, z);
                    scan.at(0, x, y, z) = float(std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]));
                }
        const LatticeSpec target = cc({21, 21, 21}, 0);
        const Box region = inner_box(target.box, default_margin(*k, target, scan.spec));
        std::array<int, 3> lo, hi;
        for (int a = 0; a < 3; ++a) {
            const double h = scan.spec.step()[a];
            lo[a] = int(std::ceil((region.lo[a] - scan.spec.box.lo[a]) / h - 1e-9));
            hi[a] = int(std::floor((region.hi[a] - scan.spec.box.lo[a]) / h + 1e-9));
        }
        const std::vector<Vec3> pts = box_points(scan.spec, lo, hi);
        const std::vector<double> b = samples_at(scan, lo, hi);
        auto error2 = [&](const Volume& coef) {
            const std::vector<double> r = reconstruct(coef, *k, pts);
            double e = 0;
            for (std::size_t i = 0; i < r.size(); ++i) e += (r[i] - b[i]) * (r[i] - b[i]);
            return e;
        };
        ResampleOptions o;
        o.filter = Filter::Point;
        Volume point = resample_volume(scan, *k, target, o);
        if (!k->interpolating) {
            PrefilterOptions po;
            po.epsilon = default_epsilon(*k);
            prefilter(point, *k, po);
        }
        CHECK(error2(least_squares_separable(scan, *k, target, lo, hi, nullptr, 0.0, nullptr)) < error2(point));
    }
}
