// The bccvol binary as a user meets it: exit codes, one-line errors naming the expected
// and the given, and no partial output file left behind.
#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <algorithm>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace bcc::test;

namespace {

void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

}  // namespace

TEST_CASE("cli: resample, info and eval work together", "[cli]") {
    TempDir t;
    Run r = bccvol(t, "resample --function ml --lattice bcc --size 8x8x16 --pad 1 -o " + t / "b.vdb -q");
    REQUIRE(r.code == 0);
    r = bccvol(t, "info " + t / "b.vdb");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("bcc 8x8x16") && Catch::Contains("coefficients  samples") &&
                          Catch::Contains("function:ml") && Catch::Contains("resample --function ml"));
    r = bccvol(t, "eval " + t / "b.vdb --kernel bcc-quintic --function ml --samples 2000 --json --force");
    CHECK(r.code == 0);
    for (const char* key : {"\"kernel\"", "\"lattice\"", "\"form\"", "\"backend\"", "\"samples\"", "\"seed\"",
                            "\"l1_mean\"", "\"l1_std\"", "\"l2_mean\"", "\"l2_std\"", "\"max_error\"", "\"seconds\"",
                            "\"evals_per_second\""})
        CHECK_THAT(r.out, Catch::Contains(key));
    r = bccvol(t, "kernels");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("bcc-quintic") && Catch::Contains("cc-tricubic"));
    r = bccvol(t, "--version");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("OpenVDB") && Catch::Contains("FFTW") && Catch::Contains("CLI11"));
}

TEST_CASE("cli: usage errors exit 2 with the valid choices named", "[cli]") {
    TempDir t;
    struct Case {
        std::string args, expect;
    } cases[] = {
        {"eval x.vdb --kernel bcc-cubic", "expected one of: cc-nearest"},
        {"resample --function carp --lattice cc --size 8 -o " + t / "a.vdb", "expected one of: ml"},
        {"resample --function ml --lattice bcc --size 31x31x61 -o " + t / "a.vdb", "even nz"},
        {"resample --function ml --lattice cc --size 0 -o " + t / "a.vdb", "expected 2.."},
        {"resample --function ml --lattice cc --size 100000x100000x100000 -o " + t / "a.vdb", "available memory"},
        {"resample --function ml --lattice fcc --size 8 -o " + t / "a.vdb", "expected cc or bcc"},
        {"resample --function ml --lattice cc --size 8", "--output is required"},
        {"resample --function ml --lattice cc --size 8 -o " + t / "a.png", "expected a .vdb"},
        {"render " + t / "a.vdb", "--kernel is required"},
        {"prefilter " + t / "a.vdb", "--kernel is required"},
        {"frobnicate", "frobnicate"},
    };
    for (const Case& c : cases) {
        INFO(c.args);
        const Run r = bccvol(t, c.args);
        CHECK(r.code == 2);
        CHECK_THAT(r.err, Catch::Contains(c.expect));
        CHECK(lines(r.err) == 1);
    }
    CHECK(t.files().empty());
}

TEST_CASE("cli: bad files and outputs exit 1, one line, no partial output", "[cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 6 -o " + t / "cc.vdb -q").code == 0);
    // A NRRD whose data stops short.
    write_bytes(t / "short.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nendian: little\n\n" +
                                      std::string(100, '\0'));
    // A NRRD with a NaN sample.
    std::string nan_data(4 * 4 * 4 * 4, '\0');
    const float nanv = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&nan_data[20], &nanv, 4);
    write_bytes(t / "nan.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nendian: little\n\n" + nan_data);
    // A VDB cut in half.
    const std::string whole = slurp(t / "cc.vdb");
    write_bytes(t / "cut.vdb", whole.substr(0, whole.size() / 2));
    write_bytes(t / "junk.vdb", "this is not a vdb file at all");

    struct Case {
        std::string args, expect;
    } cases[] = {
        {"eval " + t / "cc.vdb --kernel bcc-quintic", "expects a bcc lattice"},
        {"resample " + t / "short.nrrd --lattice bcc --size 4x4x8 -o " + t / "out.vdb", "expected"},
        {"resample " + t / "nan.nrrd --lattice bcc --size 4x4x8 -o " + t / "out.vdb", "non-finite"},
        {"eval " + t / "cut.vdb --kernel cc-trilinear", "cut.vdb"},
        {"info " + t / "junk.vdb", "junk.vdb"},
        {"eval " + t / "missing.vdb --kernel cc-trilinear", "cannot read"},
        {"resample --function ml --lattice cc --size 6 -o " + t / "no/such/dir/x.vdb", "cannot write"},
    };
    for (const Case& c : cases) {
        INFO(c.args);
        const Run r = bccvol(t, c.args);
        CHECK(r.code == 1);
        CHECK_THAT(r.err, Catch::Contains(c.expect));
        CHECK(lines(r.err) == 1);
    }
    // Nothing but the inputs: no out.vdb, no temporary files.
    auto files = t.files();
    std::sort(files.begin(), files.end());
    CHECK(files == std::vector<std::string>{"cc.vdb", "cut.vdb", "junk.vdb", "nan.nrrd", "short.nrrd"});
    // The same NaN input is accepted when asked for.
    CHECK(bccvol(t, "resample " + t / "nan.nrrd --lattice bcc --size 4x4x8 --allow-nonfinite -q -o " + t / "out.vdb").code == 0);
}

TEST_CASE("cli: eval refuses coefficients that do not belong to the kernel, and says what to run", "[cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 6x6x12 -q -o " + t / "s.vdb").code == 0);
    REQUIRE(bccvol(t, "prefilter " + t / "s.vdb --kernel bcc-quintic -q -o " + t / "q.vdb").code == 0);
    Run r = bccvol(t, "eval " + t / "s.vdb --kernel bcc-quintic --samples 100");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("does not interpolate") && Catch::Contains("bccvol prefilter") &&
                          Catch::Contains("--kernel bcc-quintic"));
    CHECK(lines(r.err) == 1);
    r = bccvol(t, "eval " + t / "q.vdb --kernel bcc-tricubic --samples 100");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("holds coefficients for bcc-quintic"));
    r = bccvol(t, "eval " + t / "q.vdb --kernel bcc-linear --samples 100");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("expected samples"));
    // What is allowed: the kernel's own coefficients, samples for an interpolating
    // kernel, and anything with --force.
    CHECK(bccvol(t, "eval " + t / "q.vdb --kernel bcc-quintic --samples 100").code == 0);
    CHECK(bccvol(t, "eval " + t / "s.vdb --kernel bcc-linear --samples 100").code == 0);
    CHECK(bccvol(t, "eval " + t / "s.vdb --kernel bcc-quintic --samples 100 --force").code == 0);
}

TEST_CASE("cli: plan names the cheapest candidates and says how it decided", "[cli][plan]") {
    TempDir t;
    Run r = bccvol(t, "plan --target-error 3e-3 --samples 2000 --max-samples 100000 --no-frame -q");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("fewest samples:") && Catch::Contains("fastest reconstruction:") &&
                          Catch::Contains("how:"));
    CHECK_THAT(r.out, !Catch::Contains("fastest frame:"));
    r = bccvol(t, "plan --target-error 3e-3 --samples 2000 --max-samples 100000 --no-frame --json -q");
    CHECK(r.code == 0);
    // One row per kernel on samples + one per non-interpolating kernel prefiltered.
    int rows = 0;
    std::istringstream registry(bccvol(t, "kernels --json").out);
    for (std::string k; std::getline(registry, k);) rows += k.find("\"interpolating\": true") != std::string::npos ? 1 : 2;
    CHECK(rows >= 12);
    CHECK(lines(r.out) == rows);
    CHECK_THAT(r.out, Catch::Contains("\"fewest_samples\": true") && Catch::Contains("\"ns_per_eval\""));
    r = bccvol(t, "plan --target-error -1");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected a positive number"));
    r = bccvol(t, "plan --target-error 1e-3 --metric l3");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected l1, l2 or max"));
}
