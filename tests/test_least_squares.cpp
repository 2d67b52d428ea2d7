// Least-squares conversion (lib/resample/least_squares.h, docs/DESIGN.md §resample): no other
// conversion reaches a smaller error in the region eval --reference measures; the residual
// is orthogonal to the kernel's space there; exact data is recovered; an interpolating
// kernel on the scan's own grid returns the samples; the CLI's refusal and coefficient rule.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/eval/reference_error.h>
#include <bccvol/functions/function.h>
#include <bccvol/kernels/reconstructor.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/resample/least_squares.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>

using namespace bcc;
using namespace bcc::test;

namespace {

// A small synthetic scan: Marschner-Lobb samples on CC 17^3 plus a little noise, the
// hard case of smooth structure and a noise floor.
Volume synthetic_scan() {
    Volume v(parse_lattice_size(LatticeKind::CC, "20x19x18", find_function("ml").box, 0));
    fill(v, find_function("ml").value);
    std::mt19937 rng(7);
    std::normal_distribution<float> n(0.0f, 0.02f);
    for (float& x : v.coset[0]) x += n(rng);
    return v;
}

double rmse(const Volume& in, const Kernel& k, const Volume& scan, std::optional<double> margin = {}) {
    ReferenceOptions o;
    o.margin = margin;
    return eval_reference(in, k, make_reference(scan, "scan"), o).rmse;
}

// resample's conversion with the given filter, then K's prefilter of the given method.
Volume converted(const Volume& scan, const Kernel& k, const LatticeSpec& target, Filter f, Method m) {
    ResampleOptions o;
    o.filter = f;
    Volume v = resample_volume(scan, find_kernel("cc-tricubic"), target, o);
    if (k.interpolating) return v;
    if (m == Method::Quasi) {
        quasi_prefilter(v, k, "");
        return v;
    }
    PrefilterOptions po;
    po.epsilon = default_epsilon(k);
    prefilter(v, k, po);
    return v;
}

}  // namespace

TEST_CASE("least squares: no error larger than point, lowpass, the prefilter or quasi, for every kernel",
          "[least_squares]") {
    // Small scans, and the whole box as the region (margin 0, in both the fit and eval), so
    // that the faces' coefficients are in play too.
    Volume smooth(parse_lattice_size(LatticeKind::CC, "13x12x11", find_function("ml").box, 0));
    fill(smooth, find_function("ml").value);
    const Volume scans[2] = {random_volume(LatticeKind::CC, "12x11x10", 0, 5), smooth};
    LeastSquaresOptions lo;
    lo.margin = 0.0;
    lo.max_iterations = 150;  // the solve descends from the default conversion: any stop is no worse than it
    for (const Kernel& k : kernels()) {
        DYNAMIC_SECTION(k.name) {
            for (int s = 0; s < 2; ++s) {
                const Volume& scan = scans[s];
                INFO((s == 0 ? "random data" : "synthetic scan"));
                const LatticeSpec target = size_for_ratio(k.lattice, scan.spec.box, 0.5 * scan.spec.sample_count(), 0);
                LeastSquaresSummary sum;
                const Volume ls = least_squares_volume(scan, find_kernel("cc-tricubic"), k, target, lo, "scan", &sum);
                INFO(sum.solve.iterations << " iterations, from normal residual " << sum.solve.initial_residual);
                const double e = rmse(ls, k, scan, 0.0);
                // The solver's own figure is eval's, from the double coefficients.
                CHECK(e == Approx(sum.solve.rmse).epsilon(1e-5));
                std::vector<std::pair<const char*, Volume>> others;
                others.emplace_back("point", converted(scan, k, target, Filter::Point, Method::Fft));
                others.emplace_back("lowpass", converted(scan, k, target, Filter::Lowpass, Method::Fft));
                others.emplace_back("unprefiltered samples", resample_volume(scan, find_kernel("cc-tricubic"), target, {}));
                if (*k.quasi_filters) others.emplace_back("quasi", converted(scan, k, target, Filter::Point, Method::Quasi));
                for (auto& [what, v] : others) {
                    INFO(what);
                    v.holds = Holds::coefficients(k.name, UnknownMethod{});
                    // The float rounding of the coefficients moves the error by 1e-7 relative.
                    CHECK(e <= rmse(v, k, scan, 0.0) * (1 + 1e-5));
                }
            }
        }
    }
}

TEST_CASE("least squares: the residual is orthogonal to every basis function of the region", "[least_squares]") {
    const Volume scan = synthetic_scan();
    // The kernels whose solve reaches the tolerance within the cap here; the BCC kernels that
    // do not interpolate stall near 1e-5 (docs/results/2026-12-25-least-squares.md).
    for (const char* name : {"cc-tricubic", "bcc-linear"}) {
        DYNAMIC_SECTION(name) {
            const Kernel& k = find_kernel(name);
            const LatticeSpec target = size_for_ratio(k.lattice, scan.spec.box, 0.4 * scan.spec.sample_count(), 0);
            LeastSquaresOptions o;
            o.mask_above = 0.3;  // a masked region: the taps of the mask's edge too
            o.max_iterations = 2000;
            const LeastSquaresProblem P(scan, k, target, o, "scan");
            Volume init(P.target());
            const LeastSquaresResult r = solve_least_squares(P, init, o);
            REQUIRE(r.residual <= o.tolerance);
            // The basis functions of the region: those it sees at least weak_below as well as the
            // best seen one (the others are pulled toward the start, DESIGN §resample).
            const std::vector<double> diag = P.gram_diagonal();
            const double dmax = *std::max_element(diag.begin(), diag.end());
            // Independently of the solver's products: the points the eval way, the residual by
            // the block evaluator's reconstruction and the inner products by the kernel's value.
            ReferenceOptions ro;
            ro.mask_above = o.mask_above;
            const EvalPoints pts = reference_points(scan, P.region(), ro);
            REQUIRE(pts.x.size() == P.points());
            const Volume cv = r.coefficients;
            std::vector<double> recon(pts.x.size());
            Reconstructor(cv, k, Form::PP)(pts.x.data(), pts.x.size(), recon.data());
            // The solver's forward product is the evaluator's reconstruction.
            std::vector<double> fwd;
            P.forward(P.flatten(cv), fwd);
            std::vector<double> resid(pts.x.size());
            {
                std::size_t j = 0;
                for (std::size_t s = 0; s < fwd.size(); ++s)
                    if (P.grids()[0].used[s]) {
                        CHECK(std::fabs(fwd[s] - recon[j]) <= 1e-9 * (1 + std::fabs(recon[j])));
                        ++j;
                    }
            }
            // In double: the residual of the exact coefficients, by the evaluator's pp-form
            // taps would need doubles; the kernel's value over all coefficients instead.
            const LatticeSpec& t = P.target();
            const Vec3 h = t.step();
            const auto d = t.stored_dims();
            std::vector<Vec3> lat(pts.x.size());
            for (std::size_t j = 0; j < pts.x.size(); ++j)
                for (int a = 0; a < 3; ++a) lat[j][a] = (pts.x[j][a] - t.box.lo[a]) / h[a];
            auto coef_lat = [&](int c, int i, int jj, int kk) {
                return t.kind == LatticeKind::BCC ? Vec3{2.0 * i + c, 2.0 * jj + c, 2.0 * kk + c} : Vec3{double(i), double(jj), double(kk)};
            };
            for (std::size_t j = 0; j < pts.x.size(); ++j) resid[j] = pts.truth[j];
            std::size_t idx = 0;
            std::vector<std::pair<std::size_t, Vec3>> coefs;
            for (int c = 0; c < t.coset_count(); ++c)
                for (int kk = -t.pad; kk < d[2] - t.pad; ++kk)
                    for (int jj = -t.pad; jj < d[1] - t.pad; ++jj)
                        for (int i = -t.pad; i < d[0] - t.pad; ++i, ++idx) {
                            const Vec3 x = coef_lat(c, i, jj, kk);
                            coefs.emplace_back(idx, x);
                            for (std::size_t j = 0; j < pts.x.size(); ++j)
                                resid[j] -= r.exact[idx] * k.value({lat[j][0] - x[0], lat[j][1] - x[1], lat[j][2] - x[2]});
                        }
            double worst = 0, scale = 0;
            for (const auto& [i, x] : coefs) {
                if (diag[i] < o.weak_below * dmax) continue;
                double rb = 0, bb = 0;
                for (std::size_t j = 0; j < pts.x.size(); ++j) {
                    const double w = k.value({lat[j][0] - x[0], lat[j][1] - x[1], lat[j][2] - x[2]});
                    rb += resid[j] * w;
                    bb += pts.truth[j] * w;
                }
                worst += rb * rb;
                scale += bb * bb;
            }
            // Relative in the 2-norm over the region's basis functions, as the solver stops.
            worst = std::sqrt(worst);
            scale = std::sqrt(scale);
            INFO("|<r, phi_i>| " << worst << ", |<b, phi_i>| " << scale << ", " << r.iterations << " iterations");
            CHECK(scale > 0);
            CHECK(worst <= 1e-6 * scale);
        }
    }
}

TEST_CASE("least squares: data made from known coefficients is recovered", "[least_squares]") {
    // The kernels whose solve reaches the tolerance here within a few hundred iterations
    // (every kernel does within about 2000: docs/results/2026-12-25-least-squares.md).
    for (const char* name : {"cc-trilinear", "cc-tricubic", "bcc-linear", "bcc-quartic", "bcc-trilinear", "bcc-dc"}) {
        DYNAMIC_SECTION(name) {
            const Kernel& k = find_kernel(name);
            Volume scan(parse_lattice_size(LatticeKind::CC, "16x15x14", Box{}, 0));
            const LatticeSpec target = size_for_ratio(k.lattice, scan.spec.box, 0.4 * scan.spec.sample_count(), 0);
            LeastSquaresOptions o;
            o.margin = 0.0;
            o.max_iterations = 1000;
            // The coefficients' error is up to the condition number times the normal
            // residual: a tighter stop than the default, so that 1e-3 below is the data's.
            o.tolerance = 1e-8;
            // The problem first, for the pad it needs and which coefficients the points see;
            // random coefficients where they do, the start (0) where they barely do (those are
            // pulled toward it), and their reconstruction as the data.
            const LeastSquaresProblem shape(scan, k, target, o, "scan");
            Volume truth = random_volume(k.lattice, shape.target().size_string(), shape.target().pad, 11);
            truth.spec.box = target.box;
            const std::vector<double> diag = shape.gram_diagonal();
            const double dmax = *std::max_element(diag.begin(), diag.end());
            {
                std::size_t i = 0;
                for (int c = 0; c < truth.spec.coset_count(); ++c)
                    for (float& x : truth.coset[c])
                        if (diag[i++] < o.weak_below * dmax) x = 0;
            }
            const Reconstructor rec(truth, k, Form::PP);
            const auto sd = scan.spec.stored_dims();
            for (int kk = 0; kk < sd[2]; ++kk)
                for (int j = 0; j < sd[1]; ++j)
                    for (int i = 0; i < sd[0]; ++i) scan.at(0, i, j, kk) = float(rec(scan.spec.sample_world(0, i, j, kk)));
            const LeastSquaresProblem P(scan, k, target, o, "scan");
            REQUIRE(P.target() == truth.spec);
            const LeastSquaresResult r = solve_least_squares(P, Volume(P.target()), o);
            INFO(r.iterations << " iterations, residual " << r.residual);
            double rms = 0;
            for (float x : scan.coset[0]) rms += double(x) * x / scan.coset[0].size();
            rms = std::sqrt(rms);
            CHECK(r.residual <= o.tolerance);
            // Float data: the fit is exact to the data's rounding and the solver's tolerance.
            CHECK(r.rmse <= 1e-4 * rms);
            // Every coefficient the data sees well is the one it was made from, where the
            // kernel's lattice spectrum has no zero (a zero default epsilon): else some patterns
            // of coefficients barely reach the data and only the fit is determined.
            if (k.default_epsilon != 0) return;
            const std::vector<double> c = P.flatten(truth);
            double worst = 0;
            std::size_t checked = 0;
            for (std::size_t i = 0; i < c.size(); ++i)
                if (diag[i] >= 0.5 * dmax) worst = std::max(worst, std::fabs(r.exact[i] - c[i])), ++checked;
            CHECK(checked > c.size() / 8);
            CHECK(worst <= 1e-3);
        }
    }
}

TEST_CASE("least squares: an interpolating kernel onto the scan's own grid returns the samples", "[least_squares]") {
    for (const Kernel& k : kernels()) {
        if (!k.interpolating) continue;
        DYNAMIC_SECTION(k.name) {
            const Volume scan = random_volume(k.lattice, k.lattice == LatticeKind::CC ? "9x8x7" : "6x6x8", 0, 3);
            LeastSquaresOptions o;
            o.margin = 0.0;
            const LeastSquaresProblem P(scan, k, scan.spec, o, "scan");
            const LeastSquaresResult r = solve_least_squares(P, Volume(P.target()), o);
            const int p = P.target().pad;
            const auto d = scan.spec.coset_dims();
            double worst = 0;
            for (int c = 0; c < scan.spec.coset_count(); ++c)
                for (int kk = 0; kk < d[2]; ++kk)
                    for (int j = 0; j < d[1]; ++j)
                        for (int i = 0; i < d[0]; ++i)
                            worst = std::max(worst, double(std::fabs(r.coefficients.at(c, i, j, kk) - scan.at(c, i, j, kk))));
            INFO("pad " << p << ", " << r.iterations << " iterations");
            CHECK(worst <= 1e-5);
        }
    }
}

TEST_CASE("cli: resample --filter least-squares: the coefficient rule, info and the refusal", "[least_squares][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 17 -q -o " + t / "scan.nrrd").code == 0);
    const Run ls = bccvol(t, "resample " + t / "scan.nrrd --lattice bcc --samples-ratio 0.5 --filter least-squares --for bcc-quintic -o " +
                                 t / "ls.vdb");
    REQUIRE(ls.code == 0);
    CHECK_THAT(ls.err, Catch::Contains("least-squares for bcc-quintic"));
    const Run info = bccvol(t, "info " + t / "ls.vdb");
    CHECK_THAT(info.out, Catch::Contains("coefficients  bcc-quintic (least-squares") &&
                             Catch::Contains("least-squares for bcc-quintic: region") && Catch::Contains("iterations"));
    const Run ev = bccvol(t, "eval " + t / "ls.vdb --kernel bcc-quintic --reference " + t / "scan.nrrd");
    CHECK(ev.code == 0);
    const Run other = bccvol(t, "eval " + t / "ls.vdb --kernel bcc-linear --reference " + t / "scan.nrrd");
    CHECK(other.code == 1);
    CHECK_THAT(other.err, Catch::Contains("holds coefficients for bcc-quintic"));
    CHECK(lines(other.err) == 1);
    // Denser than the source: more unknowns than points.
    const Run dense = bccvol(t, "resample " + t / "scan.nrrd --lattice cc --samples-ratio 2 --filter least-squares --for cc-tricubic -o " +
                                    t / "d.vdb");
    CHECK(dense.code == 1);
    CHECK_THAT(dense.err, Catch::Contains("--filter point"));
    CHECK(lines(dense.err) == 1);
    CHECK_FALSE(t.has("d.vdb"));
    const Run nofor = bccvol(t, "resample " + t / "scan.nrrd --lattice cc --size 8 --filter least-squares -o " + t / "e.vdb");
    CHECK(nofor.code == 2);
    CHECK_THAT(nofor.err, Catch::Contains("expected --for K"));
    // A function source: the dense sampling.
    const Run fn = bccvol(t, "resample --function ml --lattice bcc --size 6x6x12 --filter least-squares --for bcc-linear --dense 2 -q -o " +
                                 t / "f.vdb");
    CHECK(fn.code == 0);
    CHECK(bccvol(t, "eval " + t / "f.vdb --kernel bcc-linear --function ml").code == 0);
}

TEST_CASE("least squares: the adjoint is the forward product's transpose, every kernel", "[least_squares]") {
    const Volume scan = synthetic_scan();
    for (const Kernel& kernel : kernels()) {
        DYNAMIC_SECTION(kernel.name) {
            const Kernel& k = kernel;
            const LatticeSpec target = size_for_ratio(k.lattice, scan.spec.box, 0.4 * scan.spec.sample_count(), 0);
            LeastSquaresOptions o;
            o.margin = 0.0;
            const LeastSquaresProblem P(scan, k, target, o, "scan");
            std::mt19937 rng(3);
            std::normal_distribution<double> n;
            std::vector<double> x(P.unknowns()), y(P.slots()), ax, aty;
            for (double& v : x) v = float(n(rng));  // float-exact: the volume below holds x itself
            for (double& v : y) v = n(rng);
            P.forward(x, ax);
            P.adjoint(y, aty);
            double l = 0, r = 0, s = 0;
            for (std::size_t i = 0; i < y.size(); ++i) l += ax[i] * y[i], s += std::fabs(ax[i] * y[i]);
            for (std::size_t i = 0; i < x.size(); ++i) r += x[i] * aty[i];
            CHECK(std::fabs(l - r) <= 1e-12 * s);
            // And the forward product is the block evaluator's reconstruction (eval's) at the points.
            const Volume xv = P.to_volume(x);
            const CosetView cs[2] = {xv.view(0), xv.view(xv.spec.coset_count() - 1)};
            const Vec3 h = P.target().step();
            double worst = 0;
            for (const PointGrid& g : P.grids())
                for (int kk = 0; kk < g.dims[2]; ++kk)
                    for (int jj = 0; jj < g.dims[1]; ++jj)
                        for (int ii = 0; ii < g.dims[0]; ++ii) {
                            const int id[3] = {ii, jj, kk};
                            Vec3 q;
                            for (int a = 0; a < 3; ++a)
                                q[a] = (g.origin[a] + double(g.first[a] + id[a]) * g.step[a] - P.target().box.lo[a]) / h[a];
                            double want = 0;
                            block_evaluator(k, Form::PP)(cs, &q[0], &q[1], &q[2], 1, &want);
                            const std::size_t si = g.offset + (std::size_t(kk) * g.dims[1] + jj) * g.dims[0] + ii;
                            worst = std::max(worst, std::fabs(ax[si] - want));
                        }
            CHECK(worst < 1e-12);
        }
    }
}

TEST_CASE("least squares: conjugate gradients and the exact separable solve agree on tensor kernels", "[least_squares]") {
    const Volume scan = synthetic_scan();
    for (const Kernel& k : kernels()) {
        if (k.lattice != LatticeKind::CC || !k.tensor) continue;
        DYNAMIC_SECTION(k.name) {
            const LatticeSpec target = size_for_ratio(LatticeKind::CC, scan.spec.box, 0.5 * scan.spec.sample_count(), 0);
            LeastSquaresOptions o;
            o.max_iterations = 300;
            LeastSquaresSummary exact, cg;
            const Volume a = least_squares_volume(scan, find_kernel("cc-tricubic"), k, target, o, "scan", &exact);
            o.separable = false;
            const Volume b = least_squares_volume(scan, find_kernel("cc-tricubic"), k, target, o, "scan", &cg);
            REQUIRE(exact.separable);
            REQUIRE_FALSE(cg.separable);
            INFO(cg.solve.iterations << " iterations, residual " << cg.solve.residual);
            // The exact solve is the minimum (its pull is 1e-10 of the diagonal); conjugate
            // gradients, with the weak pull on the coefficients the region barely sees and
            // their slow convergence, stop above it (measured: 14% on this small scan, where
            // the faces' coefficients are many; docs/results/2026-12-25-least-squares.md).
            const double ea = rmse(a, k, scan), eb = rmse(b, k, scan);
            INFO("exact " << ea << ", conjugate gradients " << eb);
            CHECK(ea <= eb * (1 + 1e-6));
            CHECK(eb <= ea * 1.25);
            CHECK(ea == Approx(exact.solve.rmse).epsilon(1e-5));
        }
    }
}
