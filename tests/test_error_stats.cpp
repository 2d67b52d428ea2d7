#include <bccvol/eval/error_stats.h>
#include <bccvol/resample/resample.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace bcc;

TEST_CASE("eval points are seeded, uniform in the box and independent of threads", "[eval]") {
    const Box box{};
    double mean[3] = {0, 0, 0};
    const int n = 200000;
    for (int j = 0; j < n; ++j) {
        const Vec3 p = eval_point(42, j, box);
        for (int a = 0; a < 3; ++a) {
            REQUIRE(p[a] >= -1.0);
            REQUIRE(p[a] < 1.0);
            mean[a] += p[a] / n;
        }
    }
    for (double m : mean) CHECK(std::fabs(m) < 0.01);
    CHECK(eval_point(42, 17, box) == eval_point(42, 17, box));
    CHECK(eval_point(42, 17, box) != eval_point(43, 17, box));
}

TEST_CASE("eval statistics: exact for a reproduced function, deterministic otherwise", "[eval]") {
    const Function& ramp = find_function("ramp");
    // pad 1: at pad 0 each coset stops one doubled step short of a face, and clamping
    // there (correctly) breaks linear reproduction.
    const Volume v = resample_function(ramp, parse_lattice_size(LatticeKind::BCC, "8x8x16", Box{}, 1));
    EvalOptions o;
    o.samples = 20000;
    const EvalResult r = eval_cpu(v, find_kernel("bcc-linear"), ramp, o);
    CHECK(r.samples == 20000);
    CHECK(r.max_error < 1e-6);  // float samples of a linear function
    CHECK(r.l1_mean < 1e-6);

    const Function& ml = find_function("ml");
    const Volume m = resample_function(ml, parse_lattice_size(LatticeKind::CC, "20", Box{}, 0));
    const EvalResult a = eval_cpu(m, find_kernel("cc-trilinear"), ml, o);
    const EvalResult b = eval_cpu(m, find_kernel("cc-trilinear"), ml, o);
    CHECK(a.l1_mean == b.l1_mean);
    CHECK(a.l2_std == b.l2_std);
    o.form = Form::B;
    const EvalResult c = eval_cpu(m, find_kernel("cc-trilinear"), ml, o);
    CHECK(c.l1_mean == Approx(a.l1_mean).epsilon(1e-12));
    // Sanity of the definitions: mu_2 >= mu_1^2 (Jensen), max >= mu_1, std >= 0.
    CHECK(a.l2_mean >= a.l1_mean * a.l1_mean);
    CHECK(a.max_error >= a.l1_mean);
    CHECK(a.l1_std > 0);
    CHECK(a.l1_mean > 1e-3);  // 20^3 cannot resolve ML
}

TEST_CASE("eval refuses absurd sample counts", "[eval]") {
    const Function& ml = find_function("ml");
    const Volume m = resample_function(ml, parse_lattice_size(LatticeKind::CC, "4", Box{}, 0));
    EvalOptions o;
    o.samples = 0;
    CHECK_THROWS_WITH(eval_cpu(m, find_kernel("cc-trilinear"), ml, o), Catch::Contains("expected 2.."));
}
