// eval --reference and plan --reference as a user runs them: a scan on disk, one-line
// refusals with the right exit code, and the numbers the library gives.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/eval/reference_error.h>
#include <bccvol/io/volume_file.h>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

using namespace bcc;
using namespace bcc::test;

namespace {

double json_number(const std::string& json, const std::string& key) {
    const std::string k = "\"" + key + "\": ";
    const std::size_t i = json.find(k);
    if (i == std::string::npos) return std::nan("");
    return std::strtod(json.c_str() + i + k.size(), nullptr);
}

// A CC scan of ML (33^3 over [-1,1]^3, NRRD) and a BCC volume made from it.
void make_scan(const TempDir& t) {
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 33 -q -o " + t / "scan.nrrd").code == 0);
    REQUIRE(bccvol(t, "resample " + t / "scan.nrrd --kernel cc-trilinear --lattice bcc --size 10x10x20 -q -o " +
                          t / "in.vdb")
                .code == 0);
}

}  // namespace

TEST_CASE("cli: eval --reference measures against the scan's own points, margin, mask and JSON keys", "[cli][reference]") {
    TempDir t;
    make_scan(t);
    const std::string eval = "eval " + t / "in.vdb --kernel bcc-linear --reference " + t / "scan.nrrd";
    Run r = bccvol(t, eval);
    REQUIRE(r.code == 0);
    // The default margin: bcc-linear's support, 2 doubled-grid units of 2/19, plus the
    // scan's spacing 2/32: 0.273026.
    CHECK_THAT(r.out, Catch::Contains("margin 0.273026 (default") && Catch::Contains("reference " + t / "scan.nrrd") &&
                          Catch::Contains("RMSE = ") && Catch::Contains("PSNR = ") && Catch::Contains("mu_1 = "));
    r = bccvol(t, eval + " --json");
    REQUIRE(r.code == 0);
    CHECK(lines(r.out) == 1);
    for (const char* key : {"\"reference\"", "\"points\"", "\"eligible_points\"", "\"margin\"", "\"l1_mean\"",
                            "\"l1_std\"", "\"l2_mean\"", "\"l2_std\"", "\"max_error\"", "\"rmse\"", "\"psnr\"",
                            "\"peak\"", "\"coefficients\"", "\"seconds\""})
        CHECK_THAT(r.out, Catch::Contains(key));
    for (const char* key : {"\"function\": ", "\"samples\": ", "\"seed\": "}) CHECK_THAT(r.out, !Catch::Contains(key));
    // The numbers are the library's on the same files.
    const Volume in = read_volume(t / "in.vdb"), scan = read_volume(t / "scan.nrrd");
    const ReferenceResult lib = eval_reference(in, find_kernel("bcc-linear"), make_reference(scan, "scan"), {});
    CHECK(json_number(r.out, "points") == double(lib.stats.samples));
    CHECK(json_number(r.out, "l1_mean") == Approx(lib.stats.l1_mean).epsilon(1e-14));
    CHECK(json_number(r.out, "l2_mean") == Approx(lib.stats.l2_mean).epsilon(1e-14));
    CHECK(json_number(r.out, "psnr") == Approx(lib.psnr).epsilon(1e-14));
    CHECK(json_number(r.out, "margin") == Approx(2 * 2.0 / 19 + 2.0 / 32));
    const double all = json_number(r.out, "points");

    // The mask keeps fewer points, and says so; --margin replaces the default.
    r = bccvol(t, eval + " --mask-above 0.5 --json");
    REQUIRE(r.code == 0);
    CHECK(json_number(r.out, "mask_above") == 0.5);
    CHECK(json_number(r.out, "points") < 0.8 * all);
    CHECK(json_number(r.out, "points") > 0);
    r = bccvol(t, eval + " --margin 0.1 --json");
    REQUIRE(r.code == 0);
    CHECK(json_number(r.out, "margin") == 0.1);
    CHECK_THAT(r.out, Catch::Contains("\"margin_default\": false"));
    CHECK(json_number(r.out, "points") > all);
    // A seeded subset: exactly N points, and the seed is then reported.
    r = bccvol(t, eval + " --points 500 --seed 3 --json");
    REQUIRE(r.code == 0);
    CHECK(json_number(r.out, "points") == 500);
    CHECK(json_number(r.out, "eligible_points") == all);
    CHECK(json_number(r.out, "seed") == 3);
}

TEST_CASE("cli: eval --reference refusals", "[cli][reference]") {
    TempDir t;
    make_scan(t);
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 9 --box -1,-1,-1,0,1,1 -q -o " + t / "half.nrrd").code == 0);
    const std::string eval = "eval " + t / "in.vdb --kernel bcc-linear ";
    struct Refusal {
        std::string args, message;
        int code;
    };
    for (const Refusal& c : {
             Refusal{"--reference " + t / "scan.nrrd --function ml", "expected one of them, given both", 2},
             Refusal{"--reference " + t / "scan.nrrd --samples 10", "give --points N", 2},
             Refusal{"--reference " + t / "scan.nrrd --backend gl", "expected --backend cpu", 2},
             Refusal{"--reference " + t / "scan.nrrd --at -", "expected one of them, given both", 2},
             Refusal{"--points 10", "expected --reference with it", 2},
             Refusal{"--mask-above 1", "expected --reference with it", 2},
             Refusal{"--reference " + t / "scan.nrrd --margin -1", "--margin: expected a finite number >= 0 (world units), given '-1'", 2},
             Refusal{"--reference " + t / "scan.nrrd --margin 5", "no grid point inside the volume's box", 1},
             Refusal{"--reference " + t / "half.nrrd",
                     "spans [-1, 0] x [-1, 1] x [-1, 1], expected it to cover the volume's box [-1, 1] x [-1, 1] x [-1, 1]", 1},
             Refusal{"--reference " + t / "in.vdb", "expected a cc volume", 1},
         }) {
        INFO(c.args);
        const Run r = bccvol(t, eval + c.args);
        CHECK(r.code == c.code);
        CHECK_THAT(r.err, Catch::Contains(c.message));
        CHECK(lines(r.err) == 1);
        CHECK(r.out.empty());
    }
    // Neither truth: no silent Marschner-Lobb.
    const Run r = bccvol(t, "eval " + t / "in.vdb --kernel bcc-linear --json");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected the truth to measure against, --function F (") &&
                          Catch::Contains(") or --reference SCAN; given neither"));
    CHECK(lines(r.err) == 1);
    CHECK(r.out.empty());
}

TEST_CASE("cli: plan --reference on a small synthetic scan", "[cli][plan][reference]") {
    TempDir t;
    make_scan(t);
    const std::string plan = "plan --reference " + t / "scan.nrrd" + " --target-error 0.05 --metric rmse --points 3000 --no-frame --no-least-squares -q";
    Run r = bccvol(t, plan);
    REQUIRE(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("on scan '" + t / "scan.nrrd" + "'") && Catch::Contains("fewest samples:") &&
                          Catch::Contains("BCC/CC sample ratio at equal error:") && Catch::Contains("how:"));
    r = bccvol(t, plan + " --json");
    REQUIRE(r.code == 0);
    CHECK(lines(r.out) == plan_candidate_count(false));
    CHECK_THAT(r.out, Catch::Contains("\"samples_at_target\"") && Catch::Contains("\"bcc_over_cc\"") &&
                          Catch::Contains("\"best_bcc\": true") && Catch::Contains("\"best_cc\": true"));
    // By default no candidate stores more samples than the scan (33^3).
    std::size_t at = 0;
    for (int row = 0; row < plan_candidate_count(false); ++row, ++at) {
        at = r.out.find("\"samples\": ", at);
        REQUIRE(at != std::string::npos);
        CHECK(std::strtod(r.out.c_str() + at + 11, nullptr) <= 33 * 33 * 33 * 1.05);
    }
    struct Refusal {
        std::string args, message;
    };
    for (const Refusal& c : {
             Refusal{"plan --reference " + t / "scan.nrrd --function ml --target-error 1", "expected one of them, given both"},
             Refusal{"plan --reference " + t / "scan.nrrd --samples 10 --target-error 1", "give --points N"},
             Refusal{"plan --points 10 --target-error 1", "expected --reference with it"},
             Refusal{"plan --metric psnr --target-error 30 --no-frame", "expected --reference SCAN"},
             Refusal{"plan --metric l3 --target-error 1", "expected l1, l2, rmse, max or psnr"},
         }) {
        INFO(c.args);
        r = bccvol(t, c.args);
        CHECK(r.code == 2);
        CHECK_THAT(r.err, Catch::Contains(c.message));
        CHECK(lines(r.err) == 1);
    }
}
