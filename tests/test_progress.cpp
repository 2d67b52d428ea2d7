// The caller's sink (lib/util/progress.h, docs/DESIGN.md §11): a step reports each percent
// once and "done" once; the FFTW wisdom warnings reach the sink of the step that read the
// wisdom, and a null sink drops them.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/functions/function.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>
#include <bccvol/util/progress.h>

#include <catch2/catch.hpp>

#include <atomic>
#include <fstream>
#include <mutex>
#include <string>
#include <sys/stat.h>
#include <vector>

using namespace bcc;
using bcc::test::TempDir;

namespace {

// Records what a step reports.
struct Recorder final : ProgressSink {
    std::atomic<int> updates{0}, finishes{0};
    std::mutex m;
    std::vector<std::string> warnings;
    void update(std::uint64_t, std::uint64_t, const std::string&) override { ++updates; }
    void finish(const std::string&) override { ++finishes; }
    void warning(const std::string& line) override {
        std::lock_guard<std::mutex> lock(m);
        warnings.push_back(line);
    }
};

}  // namespace

TEST_CASE("progress: each percent once, and done once", "[progress]") {
    Recorder r;
    {
        Progress p(&r, "step", 1000);
        for (int i = 0; i < 1000; ++i) p.add(1);
    }
    CHECK(r.updates == 101);  // 0% to 100%
    CHECK(r.finishes == 1);
}

TEST_CASE("progress: child: the damaged wisdom is one warning to the first prefilter's sink", "[.wisdom-child]") {
    Volume v = resample_function(find_function("ml"), parse_lattice_size(LatticeKind::CC, "8", Box{}, 0));
    Recorder r;
    PrefilterOptions o;
    o.boundary = Boundary::Periodic;
    o.progress = &r;
    prefilter(v, find_kernel("cc-tricubic"), o);
    REQUIRE(r.warnings.size() == 1);
    CHECK_THAT(r.warnings[0], Catch::StartsWith("ignored '") &&
                                  Catch::Contains("fftw-wisdom-double': expected FFTW double-precision wisdom"));
    // Read once: a second step has nothing to say about it.
    Recorder again;
    o.progress = &again;
    prefilter(v, find_kernel("cc-tricubic"), o);
    CHECK(again.warnings.empty());
}

TEST_CASE("progress: child: with a null sink the damaged wisdom is dropped, and nothing is printed", "[.wisdom-child-null]") {
    Volume v = resample_function(find_function("ml"), parse_lattice_size(LatticeKind::CC, "8", Box{}, 0));
    PrefilterOptions o;
    o.boundary = Boundary::Periodic;
    CHECK_NOTHROW(prefilter(v, find_kernel("cc-tricubic"), o));
}

TEST_CASE("progress: FFTW wisdom warnings go to the caller's sink, a null sink drops them", "[progress][prefilter][hostile]") {
    TempDir t;
    REQUIRE(::mkdir((t / "cache").c_str(), 0755) == 0);
    REQUIRE(::mkdir((t / "cache/bccvol").c_str(), 0755) == 0);
    std::ofstream(t / "cache/bccvol/fftw-wisdom-double") << "(not wisdom\n";
    for (const char* tag : {"[.wisdom-child]", "[.wisdom-child-null]"}) {
        INFO(tag);
        const std::string err = t / "child.err";
        const std::string cmd = "XDG_CACHE_HOME='" + (t / "cache") + "' /proc/" + std::to_string(::getpid()) +
                                "/exe '" + tag + "' >'" + (t / "child.out") + "' 2>'" + err + "'";
        const int st = std::system(cmd.c_str());
        INFO(bcc::test::slurp(t / "child.out"));
        CHECK(WIFEXITED(st));
        CHECK(WEXITSTATUS(st) == 0);
        // The library never prints, whatever its sink.
        CHECK(bcc::test::slurp(err).empty());
    }
}
