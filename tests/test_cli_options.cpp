// Absurd options (issue 11): every numeric option refused when it is not finite or out of
// its range, with the range in one line, exit 2, within 2 s, before any work and with no
// file left; two outputs naming one file; render's steps per ray; a broken Mesa.
#include "cli_helpers.h"
#include "gl_helpers.h"

#include <bccvol/render/scene.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

using namespace bcc;
using namespace bcc::test;

namespace {

struct Refusal {
    std::string args;
    std::string expect;  // in the one line
    int code = 2;
};

// Runs each case and checks the contract; `keep` are the files the folder held before.
void check_refusals(const TempDir& t, const std::vector<Refusal>& cases, const std::vector<std::string>& keep,
                    const std::string& env = "") {
    for (const Refusal& c : cases) {
        INFO(c.args);
        const auto t0 = std::chrono::steady_clock::now();
        const Run r = bccvol(t, c.args, env);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        CHECK(r.code == c.code);
        CHECK_THAT(r.err, Catch::Contains(c.expect));
        CHECK(lines(r.err) == 1);
        CHECK(seconds < 2.0);
        CHECK(t.files() == keep);
    }
}

}  // namespace

TEST_CASE("cli options: non-finite and out-of-range numbers are refused with the range, before any work",
          "[cli][options]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 6 -q -o " + t / "cc.vdb").code == 0);
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 4x4x8 -q -o " + t / "b.vdb").code == 0);
    const std::string cc = t / "cc.vdb", out = " -o " + t / "out.png";
    const std::string render = "render " + cc + " --kernel cc-trilinear" + out;
    const std::string resample = "resample --function ml --lattice cc --size 8 -q -o " + t / "out.vdb";
    const std::string prefilter = "prefilter " + t / "b.vdb --kernel bcc-quintic -q -o " + t / "out.vdb";
    const std::string eval = "eval " + cc + " --function ml --kernel cc-trilinear";
    const std::string plan = "plan --target-error 1e-3 --no-frame -q";
    const std::string lookat = " --lookat 0,-3,2,0,0,0";
    check_refusals(t,
                   {
                       {render + " --azimuth nan", "--azimuth: expected a finite number >= -360 and <= 360 (degrees), given 'nan'"},
                       {render + " --azimuth inf", "--azimuth: expected a finite number >= -360 and <= 360 (degrees), given 'inf'"},
                       {render + " --elevation 90", "--elevation: expected a finite number > -90 and < 90"},
                       {render + " --distance inf", "--distance: expected a finite number > 0 (world units), given 'inf'"},
                       {render + " --distance 1e300", "--distance: expected at most"},
                       {render + lookat + " --fov nan", "--fov: expected a finite number > 0 and < 180 (degrees), given 'nan'"},
                       {render + lookat + " --fov -30", "--fov: expected a finite number > 0 and < 180 (degrees), given '-30'"},
                       {render + lookat + " --fov 1e308", "--fov: expected a finite number > 0 and < 180 (degrees), given '1e308'"},
                       {render + " --lookat 0,-3,2,0,0,1e999", "--lookat: expected"},
                       {render + " --iso nan", "--iso: expected a finite number, given 'nan'"},
                       {render + " --iso 1e999", "--iso: expected a finite number, given '1e999'"},
                       {render + " --step nan", "--step: expected a finite number > 0 and <= 100 (voxels), given 'nan'"},
                       {render + " --step 0.5x", "--step: expected a finite number > 0 and <= 100 (voxels), given '0.5x'"},
                       {render + " --gradient-step 0", "--gradient-step: expected a finite number >= 0.005 and <= 2"},
                       {render + " --gl-device -5", "--gl-device: expected an integer -1..1023, given '-5'"},
                       {render + " --bench 0", "--bench: expected an integer 1..100000 (frames), given '0'"},
                       {render + " --size 99999999999x2", "--size: expected WxH (or N) with 1 <= W, H <= 65536, given '99999999999x2'"},
                       {render + " --size 4294967297", "given '4294967297'"},
                       {render + " --size -3x2", "given '-3x2'"},
                       {resample + " --noise 1e39", "--noise: expected a finite number >= 0 and <= 1e+36, given '1e39'"},
                       {resample + " --noise nan", "--noise: expected a finite number >= 0 and <= 1e+36, given 'nan'"},
                       {resample + " --seed -1", "--seed: expected an integer 0..2^64-1, given '-1'"},
                       {resample + " --seed 18446744073709551616", "given '18446744073709551616'"},
                       {resample + " --pad 65", "--pad: expected an integer 0..64 (samples), given '65'"},
                       {"resample --function ml --lattice cc --total-samples inf -q -o " + t / "out.vdb",
                        "--total-samples: expected a finite number >= 8 (samples), given 'inf'"},
                       {"resample " + cc + " --lattice bcc --samples-ratio nan -q -o " + t / "out.vdb",
                        "--samples-ratio: expected a finite number > 0 and <= 64, given 'nan'"},
                       {prefilter + " --epsilon 1e308", "--epsilon: expected a finite number >= 0 and <= 1 (a fraction of G(0)), given '1e308'"},
                       {prefilter + " --lambda 1e308", "--lambda: expected a finite number >= 0 and <= 1 (G(0)^2 = 1), given '1e308'"},
                       {prefilter + " --lambda nan", "--lambda: expected a finite number >= 0 and <= 1"},
                       {eval + " --seed -1", "--seed: expected an integer 0..2^64-1, given '-1'"},
                       {eval + " --samples 0", "--samples: expected an integer 2..100000000 (points), given '0'"},
                       {eval + " --samples 100000001", "--samples: expected an integer 2..100000000 (points), given '100000001'"},
                       {eval + " --profile -2", "--profile: expected an integer 0..10000 (bins), given '-2'"},
                       {eval + " --reference " + cc + " --margin nan", "--margin: expected a finite number >= 0 (world units), given 'nan'"},
                       {eval + " --reference " + cc + " --mask-above inf", "--mask-above: expected a finite number, given 'inf'"},
                       {"plan --target-error nan", "--target-error: expected a finite number > 0, given 'nan'"},
                       {plan + " --seed -1", "--seed: expected an integer 0..2^64-1, given '-1'"},
                       {plan + " --max-samples inf", "--max-samples: expected a finite number >= 4096 (samples), given 'inf'"},
                       {plan + " --pad -1", "--pad: expected an integer 0..64 (samples), given '-1'"},
                       {"info --gl --gl-device -5", "--gl-device: expected an integer -1..1023, given '-5'"},
                   },
                   {"b.vdb", "cc.vdb"});
}

TEST_CASE("cli options: usage checks come before the work", "[cli][options]") {
    TempDir t;
    // Before the search, which takes seconds even for a loose target (check_refusals: < 2 s).
    // Before the volume is computed: a bcc volume to NIfTI, at a size that takes a while.
    check_refusals(t,
                   {
                       {"plan --target-error 1e-2 --samples 2000 --image 0x0 -q", "--image: expected WxH (or N) with 1 <= W, H <= 4096, given '0x0'"},
                       {"plan --target-error 1e-2 --samples 2000 --gl bogus -q", "unknown GL backend 'bogus' (expected auto, egl or osmesa)"},
                       {"plan --target-error 1e-2 --reference x.nrrd --resample-kernel bogus -q", "unknown kernel 'bogus'"},
                       {"resample --function ml --lattice bcc --size 400x400x800 -q -o " + t / "x.nii.gz", "NIfTI cannot hold bcc"},
                   },
                   {});
}

TEST_CASE("cli options: two outputs naming one file are refused, however they are spelled", "[cli][options]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 6 -q -o " + t / "cc.vdb").code == 0);
    REQUIRE(::mkdir((t / "sub").c_str(), 0755) == 0);
    REQUIRE(::symlink("r.png", (t / "link.png").c_str()) == 0);
    const std::string render = "render " + t / "cc.vdb --kernel cc-trilinear --function ml ";
    check_refusals(t,
                   {
                       {render + "-o " + t / "r.png --angle-error " + t / "r.png", "name the same file: expected two different outputs"},
                       {render + "-o " + t / "r.png --angle-error " + t / "sub/../r.png", "name the same file"},
                       {render + "-o " + t / "r.png --angle-error " + t / "link.png", "name the same file"},
                   },
                   {"cc.vdb", "link.png", "sub"});
}

TEST_CASE("cli options: render takes at most kMaxStepsPerRay steps a ray, a step needing more is refused",
          "[cli][options][gl]") {
    TempDir t;
    // 6^3 over [-1,1]^3: the box's diagonal is 5 sqrt(3) = 8.66 voxels.
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 6 -q -o " + t / "cc.vdb").code == 0);
    const std::string render = "render " + t / "cc.vdb --kernel cc-trilinear --size 48 --json -q -o " + t / "r.png";
    const double min_step = 5 * std::sqrt(3.0) / kMaxStepsPerRay;
    // 1e-9 used to overflow the shader's int step count; 1e-4 would be capped silently.
    for (const char* step : {"1e-9", "1e-4"}) {
        INFO(step);
        const Run r = bccvol(t, render + " --step " + step);
        CHECK(r.code == 2);
        CHECK_THAT(r.err, Catch::Contains("--step: a ray across this volume's box (8.66025 voxels)") &&
                              Catch::Contains("more than the 32768 per ray") &&
                              Catch::Contains("expected --step >= 0.000264"));
        CHECK(lines(r.err) == 1);
        CHECK(!t.has("r.png"));
    }
    CHECK(min_step == Approx(2.643e-4).epsilon(1e-3));
    // 3e-4 (28868 steps across) is within the cap: it renders, with the hits of the default step.
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        auto hits = [&](const std::string& step) {
            const Run r = bccvol(t, render + " --step " + step);
            REQUIRE(r.code == 0);
            const auto at = r.out.find("\"hits\": ");
            REQUIRE(at != std::string::npos);
            return std::stol(r.out.substr(at + 8));
        };
        const long coarse = hits("0.5"), fine = hits("3e-4");
        CHECK(coarse > 100);
        CHECK(std::labs(fine - coarse) <= coarse / 100);  // a crossing a coarse step misses, at most
    });
}

TEST_CASE("cli options: a Mesa that crashes making a context is the one-line no-context error", "[cli][options][gl]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 6 -q -o " + t / "cc.vdb").code == 0);
    // GALLIUM_DRIVER=bogus made OSMesaCreateContextAttribs segfault inside bccvol.
    for (const std::string& args : {std::string("info --gl=osmesa"), std::string("info --gl"),
                                     "render " + t / "cc.vdb --kernel cc-trilinear --gl osmesa -o " + t / "r.png"}) {
        INFO(args);
        const auto t0 = std::chrono::steady_clock::now();
        const Run r = bccvol(t, args, "GALLIUM_DRIVER=bogus ");
        CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 2.0);
        if (r.code == 0 && args.find("osmesa") == std::string::npos) {
            WARN("--gl auto found a context that needs no Mesa driver (a hardware EGL device): " << args);
            continue;
        }
        CHECK(r.code == 1);
        CHECK_THAT(r.err, Catch::StartsWith("bccvol: error: no OpenGL context") && Catch::Contains("osmesa: "));
        CHECK(lines(r.err) == 1);
        CHECK(!t.has("r.png"));
    }
}

TEST_CASE("cli options: render on a full disk is one line with the reason, and no file", "[cli][options][gl]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 6 -q -o " + t / "cc.vdb").code == 0);
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        // A file-size limit of a few KiB fails the write with EFBIG, as a full disk fails it
        // with ENOSPC (bccvol ignores SIGXFSZ itself; the trap makes sure of it here).
        for (const char* image : {"r.png", "r.exr"}) {
            INFO(image);
            const Run r = bccvol(t, "render " + t / "cc.vdb --kernel cc-trilinear --size 256 -q -o " + t / image,
                                 "ulimit -f 8; trap '' XFSZ; ");
            CHECK(r.code == 1);
            CHECK_THAT(r.err, Catch::StartsWith(std::string("bccvol: error: cannot write '") + t / image + "'") &&
                                  Catch::Contains("File too large"));
            CHECK(lines(r.err) == 1);
            CHECK(t.files() == std::vector<std::string>{"cc.vdb"});
        }
    });
}
