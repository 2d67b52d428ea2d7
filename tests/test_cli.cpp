// The bccvol binary as a user meets it: exit codes, one-line errors naming the expected
// and the given, and no partial output file left behind.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/io/holds_keys.h>
#include <bccvol/io/format.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/resample/resample.h>

#include <catch2/catch.hpp>

#include <cctype>
#include <cmath>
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

using namespace bcc;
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
        {"eval x.vdb --function ml --kernel bcc-cubic", "expected one of: cc-nearest"},
        {"resample --function carp --lattice cc --size 8 -o " + t / "a.vdb", "expected one of: ml"},
        {"resample --function ml --lattice bcc --size 31x31x61 -o " + t / "a.vdb", "even nz"},
        {"resample --function ml --lattice cc --size 0 -o " + t / "a.vdb", "expected 2.."},
        {"resample --function ml --lattice cc --size 100000x100000x100000 -o " + t / "a.vdb", "--max-memory is"},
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
        {"eval " + t / "cc.vdb --function ml --kernel bcc-quintic", "expects a bcc lattice"},
        {"resample " + t / "short.nrrd --lattice bcc --size 4x4x8 -o " + t / "out.vdb", "expected"},
        {"resample " + t / "nan.nrrd --lattice bcc --size 4x4x8 -o " + t / "out.vdb", "non-finite"},
        {"eval " + t / "cut.vdb --function ml --kernel cc-trilinear", "cut.vdb"},
        {"info " + t / "junk.vdb", "junk.vdb"},
        {"eval " + t / "missing.vdb --function ml --kernel cc-trilinear", "cannot read"},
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
    // The same NaN input is accepted when asked for (by a kernel that needs no prefilter,
    // onto a finer lattice: nothing spreads the NaN).
    CHECK(bccvol(t, "resample " + t / "nan.nrrd --kernel cc-trilinear --lattice bcc --size 4x4x8 --allow-nonfinite -q -o " +
                        t / "out.vdb").code == 0);
}

TEST_CASE("cli: eval refuses coefficients that do not belong to the kernel, and says what to run", "[cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 6x6x12 -q -o " + t / "s.vdb").code == 0);
    REQUIRE(bccvol(t, "prefilter " + t / "s.vdb --kernel bcc-quintic -q -o " + t / "q.vdb").code == 0);
    Run r = bccvol(t, "eval " + t / "s.vdb --function ml --kernel bcc-quintic --samples 100");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("does not interpolate") && Catch::Contains("bccvol prefilter") &&
                          Catch::Contains("--kernel bcc-quintic"));
    CHECK(lines(r.err) == 1);
    r = bccvol(t, "eval " + t / "q.vdb --function ml --kernel bcc-tricubic --samples 100");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("holds coefficients for bcc-quintic"));
    r = bccvol(t, "eval " + t / "q.vdb --function ml --kernel bcc-linear --samples 100");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("expected samples"));
    // What is allowed: the kernel's own coefficients, samples for an interpolating
    // kernel, and anything with --force.
    CHECK(bccvol(t, "eval " + t / "q.vdb --function ml --kernel bcc-quintic --samples 100").code == 0);
    CHECK(bccvol(t, "eval " + t / "s.vdb --function ml --kernel bcc-linear --samples 100").code == 0);
    CHECK(bccvol(t, "eval " + t / "s.vdb --function ml --kernel bcc-quintic --samples 100 --force").code == 0);
}

TEST_CASE("cli: plan names the cheapest candidates and says how it decided", "[cli][plan]") {
    TempDir t;
    Run r = bccvol(t, "plan --target-error 3e-3 --samples 2000 --max-samples 100000 --no-frame --no-least-squares -q");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("fewest samples:") && Catch::Contains("fastest reconstruction:") &&
                          Catch::Contains("how:"));
    CHECK_THAT(r.out, !Catch::Contains("fastest frame:"));
    r = bccvol(t, "plan --target-error 3e-3 --samples 2000 --max-samples 100000 --no-frame --no-least-squares --json -q");
    CHECK(r.code == 0);
    CHECK(lines(r.out) == bcc::test::plan_candidate_count(false));  // one JSON line per candidate
    CHECK_THAT(r.out, Catch::Contains("\"fewest_samples\": true") && Catch::Contains("\"ns_per_eval\""));
    // Each candidate says how its coefficients were made; a kernel with a quasi filter has a
    // quasi-interpolated one, named by the method string its file would carry. A loop, not
    // a section per kernel: each CHECK names its kernel and goes on, and sections would run
    // plan once per kernel.
    for (const Kernel& k : kernels())
        if (*k.quasi_filters)
            CHECK_THAT(r.out, Catch::Contains("{\"kernel\": \"" + std::string(k.name) + "\", \"prefiltered\": false, "
                                              "\"method\": \"quasi:" + quasi_filters_of(k).front()->name + "\""));
    r = bccvol(t, "plan --target-error -1");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("--target-error: expected a finite number > 0, given '-1'"));
    r = bccvol(t, "plan --target-error 1e-3 --metric l3");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected l1, l2, rmse, max or psnr"));
}

namespace {

// A 4^3 CC NRRD of zeros with one NaN at index (1,1,0).
void write_nan_nrrd(const std::string& path) {
    std::string data(4 * 4 * 4 * 4, '\0');
    const float nanv = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&data[4 * (1 + 4 * 1)], &nanv, 4);
    write_bytes(path, "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nspacings: 1 1 1\nencoding: raw\nendian: little\n\n" + data);
}

// The options "--x-y" a message names.
std::vector<std::string> options_named(const std::string& s) {
    std::vector<std::string> v;
    for (std::size_t i = s.find("--"); i != std::string::npos; i = s.find("--", i + 2)) {
        std::size_t j = i + 2;
        while (j < s.size() && (std::isalnum((unsigned char)s[j]) || s[j] == '-')) ++j;
        v.push_back(s.substr(i, j - i));
    }
    return v;
}

std::string json_string(const std::string& json, const std::string& key) {
    const std::string k = "\"" + key + "\": \"";
    const std::size_t i = json.find(k);
    if (i == std::string::npos) return "";
    return json.substr(i + k.size(), json.find('"', i + k.size()) - i - k.size());
}

}  // namespace

TEST_CASE("cli: a non-finite input's hint names an option of that command, and following it works", "[cli]") {
    TempDir t;
    write_nan_nrrd(t / "nan.nrrd");
    write_bytes(t / "pts.txt", "3 3 3\n1 1 0\n");
    struct Case {
        std::string command, args;
    } cases[] = {
        {"eval", " --kernel cc-trilinear --at " + t / "pts.txt"},
        {"render", " --kernel cc-trilinear --size 8 -q -o " + t / "n.png"},
        {"prefilter", " --kernel cc-tricubic -q -o " + t / "n.vdb"},
        // An interpolating kernel onto the source's own grid: no prefilter, no low-pass.
        {"resample", " --kernel cc-trilinear --lattice cc --size 4 -q -o " + t / "r.vdb"},
    };
    for (const Case& c : cases) {
        INFO(c.command);
        const Run r = bccvol(t, c.command + " " + t / "nan.nrrd" + c.args);
        CHECK(r.code == 1);
        CHECK_THAT(r.err, Catch::Contains("non-finite sample") && Catch::Contains("first NaN at coset 0 index (1,1,0)"));
        const std::string help = bccvol(t, c.command + " --help").out;
        for (const std::string& o : options_named(r.err)) CHECK_THAT(help, Catch::Contains(o));
        if (options_named(r.err).empty()) continue;
        // Follow the hint: no usage error, and no refusal of the data.
        const Run again = bccvol(t, c.command + " " + t / "nan.nrrd" + c.args + " " + options_named(r.err)[0]);
        CHECK(again.code != 2);
        CHECK_THAT(again.err, !Catch::Contains("non-finite"));
        if (c.command != "render") CHECK(again.code == 0);  // render needs a GL context as well
        // Accepted, eval reconstructs what is finite: away from the NaN a number, at it NaN.
        if (c.command == "eval") CHECK_THAT(again.out, Catch::Equals("3 3 3 0\n1 1 0 nan\n"));
    }
    // The prefilter cannot take such data at all: its message says why rather than naming an option.
    CHECK(options_named(bccvol(t, "prefilter " + t / "nan.nrrd --kernel cc-tricubic -q -o " + t / "n.vdb").err).empty());
    // resample accepts them, but its own prefilter and low-pass would spread them: a second
    // refusal names the options that avoid those steps, and following it works.
    struct Step {
        std::string args, names, follow;
    } steps[] = {
        {" --lattice cc --size 4", "--force", " --force"},
        {" --kernel cc-trilinear --lattice cc --size 3", "--filter point", " --filter point"},
    };
    for (const Step& st : steps) {
        INFO(st.args);
        const std::string base = "resample " + t / "nan.nrrd" + st.args + " --allow-nonfinite -q -o " + t / "r2.vdb";
        const Run r = bccvol(t, base);
        CHECK(r.code == 1);
        CHECK(lines(r.err) == 1);
        CHECK_THAT(r.err, Catch::Contains("non-finite sample") && Catch::Contains(st.names));
        CHECK(!t.has("r2.vdb"));
        CHECK(bccvol(t, base + st.follow).code == 0);
        std::remove((t / "r2.vdb").c_str());
    }
}

TEST_CASE("cli: output names follow the format table, case-insensitively, and a bcc volume to NIfTI fails first", "[cli]") {
    TempDir t;
    // Refused before the input is even read (it does not exist), so before any work.
    Run r = bccvol(t, "resample " + t / "missing.vdb --lattice bcc --size 4x4x8 -o " + t / "x.nii.gz");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("NIfTI cannot hold bcc") && Catch::Contains("expected a .vdb or .nrrd file name"));
    CHECK(lines(r.err) == 1);
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 4x4x8 -q -o " + t / "b.vdb").code == 0);
    r = bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic -q -o " + t / "q.nii.gz");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("NIfTI cannot hold bcc"));
    CHECK(!t.has("q.nii.gz"));
    // Upper-case names write the format they name.
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 5 -q -o " + t / "C.NRRD").code == 0);
    CHECK(slurp(t / "C.NRRD").rfind("NRRD000", 0) == 0);
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 5 -q -o " + t / "C.VDB").code == 0);
    CHECK_THAT(bccvol(t, "info " + t / "C.VDB").out, Catch::Contains("cc 5x5x5"));
    // The help lists what the table holds.
    const std::string help = bccvol(t, "resample --help").out;
    CHECK_THAT(help, Catch::Contains(readable_formats(true)) && Catch::Contains(writable_formats()));
    for (const char* c : {"eval", "render", "prefilter", "info"})
        CHECK_THAT(bccvol(t, std::string(c) + " --help").out, Catch::Contains("(" + readable_formats(false) + ")"));
    CHECK_THAT(help, !Catch::Contains("CC kernel") && !Catch::Contains("source CC volume"));
}

TEST_CASE("cli: resample --total-samples sizes any source the way --samples-ratio sizes a volume", "[cli]") {
    TempDir t;
    auto size_of = [&](const std::string& file) { return json_string(bccvol(t, "info " + file + " --json").out, "size"); };
    // Function sources: the lattice nearest N samples, the same spacing on every axis.
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --total-samples 64000 -q -o " + t / "c.vdb").code == 0);
    CHECK(size_of(t / "c.vdb") == "40x40x40");
    for (const std::string box : {"-1 -1 -1 1 1 1", "0 0 0 2 2 1"}) {
        INFO(box);
        REQUIRE(bccvol(t, "resample --function ml --lattice bcc --total-samples 20000 --box '" + box + "' -q -o " +
                              t / "b.vdb").code == 0);
        const LatticeSpec want = size_for_ratio(LatticeKind::BCC, Box::parse(box), 20000, 0);
        CHECK(size_of(t / "b.vdb") == want.size_string());
        CHECK(std::abs(double(want.sample_count()) - 20000) < 0.15 * 20000);
    }
    // Volume sources: --total-samples N is --samples-ratio N / (source samples).
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 10 -q -o " + t / "s.vdb").code == 0);
    REQUIRE(bccvol(t, "resample " + t / "s.vdb --kernel cc-trilinear --lattice bcc --total-samples 700 -q -o " + t / "n.vdb").code == 0);
    REQUIRE(bccvol(t, "resample " + t / "s.vdb --kernel cc-trilinear --lattice bcc --samples-ratio 0.7 -q -o " + t / "r.vdb").code == 0);
    CHECK(size_of(t / "n.vdb") == size_of(t / "r.vdb"));
    CHECK(slurp(t / "n.vdb").size() == slurp(t / "r.vdb").size());
    REQUIRE(bccvol(t, "resample --pattern coset-alternating --lattice bcc --total-samples 1024 -q -o " + t / "p.vdb").code == 0);
    CHECK(size_of(t / "p.vdb") == "8x8x16");
    // One sizing option, and a sensible N.
    struct Case {
        std::string args, expect;
    } cases[] = {
        {"--function ml --lattice cc --size 8 --total-samples 512", "expected exactly one of --size, --samples-ratio or --total-samples"},
        {t / "s.vdb --lattice cc --samples-ratio 0.5 --total-samples 512", "expected exactly one of"},
        {"--function ml --lattice cc --total-samples 4", "--total-samples: expected a finite number >= 8 (samples), given '4'"},
        {"--function ml --lattice cc --total-samples 1e30", "--max-memory is"},
        {"--function ml --lattice cc --samples-ratio 0.5", "for --function or --pattern give --size or --total-samples"},
    };
    for (const Case& c : cases) {
        INFO(c.args);
        const Run r = bccvol(t, "resample " + c.args + " -q -o " + t / "x.vdb");
        CHECK(r.code == 2);
        CHECK_THAT(r.err, Catch::Contains(c.expect));
        CHECK(lines(r.err) == 1);
    }
    CHECK(!t.has("x.vdb"));
}

TEST_CASE("cli: resample prefilters for a kernel that needs it, low-passes onto coarser lattices, and says so", "[cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 20 -q -o " + t / "scan.vdb").code == 0);
    auto info = [&](const std::string& f) { return bccvol(t, "info " + f).out; };
    auto json = [&](const std::string& f, const std::string& key) {
        return json_string(bccvol(t, "info " + f + " --json").out, "bccvol:" + key);
    };
    // Onto its own grid with the default cc-tricubic: prefiltered, so the samples come back.
    REQUIRE(bccvol(t, "resample " + t / "scan.vdb --lattice cc --size 20 -q -o " + t / "id.vdb").code == 0);
    CHECK_THAT(info(t / "id.vdb"), Catch::Contains("filter        point") &&
                                       Catch::Contains("reconstruction prefiltered for cc-tricubic (epsilon 0)") &&
                                       Catch::Contains("prefiltered for cc-tricubic (epsilon 0) and reconstructed with cc-tricubic"));
    CHECK(json(t / "id.vdb", "filter") == "point");
    auto number = [&](const std::string& f, const std::string& key) {
        const std::string j = bccvol(t, "info " + f + " --json").out, k = "\"" + key + "\": ";
        const std::size_t i = j.find(k);
        return i == std::string::npos ? std::nan("") : std::strtod(j.c_str() + i + k.size(), nullptr);
    };
    for (const char* key : {"min", "max"}) CHECK(number(t / "id.vdb", key) == Approx(number(t / "scan.vdb", key)).margin(1e-6));
    // --force: the samples as they are (the approximating cubic B-spline).
    REQUIRE(bccvol(t, "resample " + t / "scan.vdb --lattice cc --size 20 --force -q -o " + t / "f.vdb").code == 0);
    CHECK(json(t / "f.vdb", "reconstruction") == "--force: samples reconstructed as they are");
    CHECK(number(t / "f.vdb", "max") < number(t / "scan.vdb", "max") - 1e-3);  // the blur lowers the peak
    // Onto fewer samples: lowpass by default, point when asked; the summary line says which.
    Run r = bccvol(t, "resample " + t / "scan.vdb --lattice bcc --samples-ratio 0.5 -o " + t / "b.vdb");
    REQUIRE(r.code == 0);
    CHECK_THAT(r.err, Catch::Contains("filter lowpass rhombic-dodecahedron; prefiltered for cc-tricubic"));
    CHECK(json(t / "b.vdb", "filter") == "lowpass rhombic-dodecahedron");
    CHECK_THAT(info(t / "b.vdb"), Catch::Contains("filter        lowpass rhombic-dodecahedron"));
    REQUIRE(bccvol(t, "resample " + t / "scan.vdb --lattice cc --samples-ratio 0.5 --filter point -q -o " + t / "c.vdb").code == 0);
    CHECK(json(t / "c.vdb", "filter") == "point");
    REQUIRE(bccvol(t, "resample " + t / "scan.vdb --lattice cc --samples-ratio 0.5 -q -o " + t / "c.vdb").code == 0);
    CHECK(json(t / "c.vdb", "filter") == "lowpass cube");
    // A function is sampled as it is: no filter recorded, and lowpass is a usage error.
    CHECK_THAT(info(t / "scan.vdb"), !Catch::Contains("filter "));
    struct Case {
        std::string args, expect;
        int code;
    } cases[] = {
        {"--function ml --lattice cc --size 8 --filter lowpass", "--filter lowpass is for a volume source", 2},
        {"--pattern coset-alternating --lattice bcc --size 4x4x8 --filter lowpass", "--filter lowpass is for a volume source", 2},
        {t / "scan.vdb --lattice cc --size 8 --filter gauss", "--filter: expected point, lowpass or least-squares, given 'gauss'", 2},
        // Another kernel's coefficients: the rule eval and render follow.
        {t / "b.vdb --kernel bcc-linear --lattice cc --size 8", "", 0},
    };
    for (const Case& c : cases) {
        INFO(c.args);
        const Run run = bccvol(t, "resample " + c.args + " -q -o " + t / "x.vdb");
        CHECK(run.code == c.code);
        if (c.code == 0) continue;
        CHECK_THAT(run.err, Catch::Contains(c.expect));
        CHECK(lines(run.err) == 1);
        CHECK(!t.has("x.vdb"));
    }
    REQUIRE(bccvol(t, "prefilter " + t / "b.vdb --kernel bcc-quintic -q -o " + t / "q.vdb").code == 0);
    r = bccvol(t, "resample " + t / "q.vdb --kernel bcc-linear --lattice cc --size 8 -q -o " + t / "y.vdb");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("holds coefficients for bcc-quintic") && Catch::Contains("--force"));
    CHECK(!t.has("y.vdb"));
    REQUIRE(bccvol(t, "resample " + t / "q.vdb --kernel bcc-linear --lattice cc --size 8 --force -q -o " + t / "y.vdb").code == 0);
    REQUIRE(bccvol(t, "resample " + t / "q.vdb --kernel bcc-quintic --lattice bcc --size 10x10x20 -q -o " + t / "z.vdb").code == 0);
    CHECK(json(t / "z.vdb", "reconstruction") == "bcc-quintic coefficients as stored");
}

TEST_CASE("cli: prefilter --method quasi end to end: the library's coefficients, the method recorded, eval without --force",
          "[cli][quasi]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 12x12x24 --pad 2 -q -o " + t / "s.vdb").code == 0);
    Run r = bccvol(t, "prefilter " + t / "s.vdb --kernel bcc-quintic --method quasi -o " + t / "q.vdb");
    REQUIRE(r.code == 0);
    CHECK_THAT(r.err, Catch::Contains("bcc-quintic coefficients by quasi-interpolation (n8)"));
    const Volume q = read_vdb(t / "q.vdb");
    CHECK(q.holds.name() == "bcc-quintic");
    CHECK(holds_keys(q.holds).at("bccvol:prefilter_method") == "quasi:n8");
    CHECK(holds_keys(q.holds).count("bccvol:epsilon") == 0);
    Volume lib = read_vdb(t / "s.vdb");
    quasi_prefilter(lib, find_kernel("bcc-quintic"), "");
    CHECK(q.coset[0] == lib.coset[0]);  // the CLI is the library
    CHECK(q.coset[1] == lib.coset[1]);
    CHECK(q.coset[0] != read_vdb(t / "s.vdb").coset[0]);

    r = bccvol(t, "info " + t / "q.vdb");
    CHECK_THAT(r.out, Catch::Contains("coefficients  bcc-quintic (quasi:n8)"));
    r = bccvol(t, "info " + t / "q.vdb --json");
    CHECK_THAT(r.out, Catch::Contains("\"bccvol:prefilter_method\": \"quasi:n8\""));
    // eval takes the kernel's own coefficients, however made: no --force.
    r = bccvol(t, "eval " + t / "q.vdb --function ml --kernel bcc-quintic --samples 2000 --json");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("\"coefficients\": \"bcc-quintic\""));
    r = bccvol(t, "eval " + t / "q.vdb --function ml --kernel bcc-tricubic --samples 100");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("holds coefficients for bcc-quintic"));
    // Coefficients are not filtered again unless --force; another filter by name.
    r = bccvol(t, "prefilter " + t / "q.vdb --kernel bcc-quintic --method quasi -q -o " + t / "qq.vdb");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("holds coefficients for 'bcc-quintic'"));
    REQUIRE(bccvol(t, "prefilter " + t / "s.vdb --kernel bcc-quintic --method quasi --filter n6 -q -o " + t / "q6.vdb").code == 0);
    CHECK(holds_keys(read_vdb(t / "q6.vdb").holds).at("bccvol:prefilter_method") == "quasi:n6");
    // The FFT path records its method too.
    REQUIRE(bccvol(t, "prefilter " + t / "s.vdb --kernel bcc-quintic -q -o " + t / "f.vdb").code == 0);
    CHECK(holds_keys(read_vdb(t / "f.vdb").holds).at("bccvol:prefilter_method") == "fft");
    // info names the FFT's precision too (the kernel's default here).
    CHECK_THAT(bccvol(t, "info " + t / "f.vdb").out,
               Catch::Contains(std::string("coefficients  bcc-quintic (fft, ") +
                               to_string(find_kernel("bcc-quintic").prefilter_precision) + " precision)"));
    // --report: the filter and its noise gain, nothing written.
    r = bccvol(t, "prefilter " + t / "s.vdb --kernel bcc-quintic --method quasi --report --json");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("\"method\": \"quasi:n8\"") && Catch::Contains("\"noise_gain\": 1.68"));
    CHECK(t.files() == std::vector<std::string>{"f.vdb", "q.vdb", "q6.vdb", "s.vdb"});
}

TEST_CASE("cli: prefilter --method quasi usage errors: one line, exit 2, nothing written", "[cli][quasi]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 6x6x12 -q -o " + t / "s.vdb").code == 0);
    const std::string s = "prefilter " + t / "s.vdb ", out = " -o " + t / "out.vdb";
    const std::string have = "expected --kernel " + quasi_kernel_names();
    check_usage_errors(t, s, {
        {"--kernel bcc-tricubic --method quasi", "bcc-tricubic has no quasi-interpolation filter; " + have},
        {"--kernel bcc-linear --method quasi", "bcc-linear has no quasi-interpolation filter; " + have},
        {"--kernel bcc-quintic --method quasi --epsilon 0", "--epsilon goes with --method fft"},
        {"--kernel bcc-quintic --method quasi --lambda 1e-3", "--lambda goes with --method fft"},
        {"--kernel bcc-quintic --method quasi --boundary periodic", "--boundary goes with --method fft"},
        {"--kernel bcc-quintic --filter n6", "--filter goes with --method quasi"},
        {"--kernel bcc-quintic --method quasi --filter n99", "has no quasi filter 'n99' (expected one of: n8, n6)"},
        {"--kernel bcc-quintic --method wavelet", "unknown method 'wavelet' (expected fft or quasi)"},
    }, out);
    CHECK(t.files() == std::vector<std::string>{"s.vdb"});
}
