// The CLI's small frictions (issue 22): a typo gets the name it was meant to be, --help
// puts the options that matter first, a lattice mismatch says whose kernel it is, and a
// large output says what it is writing.
#include "cli_helpers.h"

#include <bccvol/util/suggest.h>

#include <catch2/catch.hpp>

#include <sys/stat.h>

using namespace bcc;
using namespace bcc::test;

TEST_CASE("suggest: edit distance and the closest names", "[cli][suggest]") {
    CHECK(edit_distance("", "abc") == 3);
    CHECK(edit_distance("kitten", "sitting") == 3);
    CHECK(edit_distance("sampels", "samples") == 1);  // an adjacent swap is one edit
    CHECK(edit_distance("abc", "abc") == 0);
    // Symmetric, and the triangle inequality over a few words.
    const std::vector<std::string> w = {"bcc", "cc", "bcc-quintic", "cc-tricubic", "ml", "ramp", "--samples-ratio"};
    for (const auto& a : w)
        for (const auto& b : w) {
            CHECK(edit_distance(a, b) == edit_distance(b, a));
            for (const auto& c : w) CHECK(edit_distance(a, c) <= edit_distance(a, b) + edit_distance(b, c));
        }
    CHECK(closest_names("tricubic", {"cc-tricubic", "cc-trilinear", "bcc-quintic"}) ==
          std::vector<std::string>{"cc-tricubic"});
    CHECK(closest_names("bcc-quntic", {"bcc-quintic", "bcc-quartic"}) == std::vector<std::string>{"bcc-quintic"});
    CHECK(closest_names("zzzzzz", {"bcc-quintic", "cc-tricubic"}).empty());  // no guess far from the typing
    CHECK(did_you_mean("bc", {"bcc", "cc"}) == ": did you mean 'bcc' or 'cc'?");  // ties: both, in the order given
    CHECK(did_you_mean("xyz", {"bcc", "cc"}).empty());
}

TEST_CASE("cli: did you mean, for options, commands, kernels, lattices, functions and formats", "[cli][suggest]") {
    TempDir t;
    const std::string o = " -o " + t / "x.vdb -q";
    check_usage_errors(t, "", {
        {"resample --function ml --lattice bcc --size 8x8x16 --sampels-ratio 0.7" + o,
         "unknown option '--sampels-ratio' of resample: did you mean '--samples-ratio'?"},
        {"resample --function ml --lattice bcc --size 8x8x16 --quite" + o, "did you mean '--quiet'?"},
        {"resample --function ml --lattice bcc --size 8x8x16 --max-memroy 1G" + o, "did you mean '--max-memory'?"},
        {"resampel --function ml", "unknown command 'resampel': did you mean 'resample'?"},
        {"resample --function ml --lattice bc --size 8" + o, "unknown lattice 'bc': did you mean 'cc' or 'bcc'?"},
        {"resample --function ml2 --lattice cc --size 8" + o, "unknown function 'ml2': did you mean 'ml'?"},
        {"resample --function ml --lattice cc --size 8 -q -o " + t / "x.nrd", "did you mean '.nrrd'?"},
        {"eval x.vdb --kernel tricubic", "unknown kernel 'tricubic': did you mean 'cc-tricubic' or 'bcc-tricubic'?"},
        {"eval x.vdb --kernel bcc-quntic", "did you mean 'bcc-quintic'?"},
    }, "");
    // Nothing close: the list alone, no guess.
    const Run r = bccvol(t, "eval x.vdb --kernel qqqqqqqq");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("expected one of") && !Catch::Contains("did you mean"));
}

TEST_CASE("cli: --help lists the options that matter first", "[cli][suggest]") {
    TempDir t;
    const Run r = bccvol(t, "resample --help");
    REQUIRE(r.code == 0);
    const auto main = r.out.find("Main options"), other = r.out.find("Other options");
    REQUIRE(main != std::string::npos);
    REQUIRE(other != std::string::npos);
    CHECK(main < other);
    for (const char* o : {"--kernel", "--size", "--lattice", "--output", "--samples-ratio"}) {
        INFO(o);
        const auto at = r.out.find(o, main);
        CHECK(at < other);
    }
    CHECK(r.out.find("--noise", main) > other);
    CHECK(r.out.find("--dims", main) > other);  // (the input's own line names it earlier)
    for (const char* cmd : {"eval", "render", "prefilter", "plan", "slice"}) {
        INFO(cmd);
        const Run h = bccvol(t, std::string(cmd) + " --help");
        CHECK(h.code == 0);
        CHECK(h.out.find("Main options") < h.out.find("Other options"));
    }
}

TEST_CASE("cli: a lattice mismatch says whose reconstruction --kernel names", "[cli][suggest]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 8 -q -o " + t / "cc.nrrd").code == 0);
    Run r = bccvol(t, "resample " + t / "cc.nrrd --kernel bcc-quintic --lattice bcc --size 8x8x16 -q -o " + t / "b.vdb");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("expects a bcc lattice") &&
                          Catch::Contains("--kernel names the kernel that reconstructs the source"));
    CHECK(lines(r.err) == 1);
    r = bccvol(t, "eval " + t / "cc.nrrd --kernel bcc-quintic --function ml");
    CHECK_THAT(r.err, Catch::Contains("reconstructs the input volume"));
    r = bccvol(t, "prefilter " + t / "cc.nrrd --kernel bcc-quintic -q -o " + t / "p.vdb");
    CHECK_THAT(r.err, Catch::Contains("the coefficients are for"));
}

TEST_CASE("cli: a line before and after writing an output over 64 MiB, with its size", "[cli][suggest]") {
    TempDir t;
    // 260^3 floats: 67 MiB, just over.
    Run r = bccvol(t, "resample --function ramp --lattice cc --size 260 -o " + t / "big.nrrd");
    REQUIRE(r.code == 0);
    CHECK_THAT(r.err, Catch::Contains("writing " + t / "big.nrrd" + ": 67") &&
                          Catch::Contains("wrote " + t / "big.nrrd" + ": 67"));
    const auto before = r.err.find("writing "), after = r.err.find("on disk in");
    CHECK(before < after);
    std::remove((t / "big.nrrd").c_str());
    // Under the line: no size lines; with -q: none either.
    r = bccvol(t, "resample --function ramp --lattice cc --size 200 -o " + t / "small.nrrd");
    CHECK(r.code == 0);
    CHECK_THAT(r.err, !Catch::Contains("writing "));
    r = bccvol(t, "resample --function ramp --lattice cc --size 260 -q -o " + t / "big.nrrd");
    CHECK(r.code == 0);
    CHECK(r.err.empty());
}
