// The caller's sink (lib/util/progress.h, docs/DESIGN.md §errors-and-outputs): a step reports each percent
// once and "done" only when it is done; the FFTW wisdom warnings reach the sink of the step
// that read the wisdom; a sink that says cancelled() stops a resample and a prefilter with
// bcc::Cancelled at the next report, long before the work's end.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/functions/function.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/least_squares.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>
#include <bccvol/util/progress.h>

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <vector>

using namespace bcc;
using bcc::test::TempDir;

namespace {

// Records what a step reports; cancelled() once `cancel_after` updates have come (0: never).
struct Recorder final : ProgressSink {
    int cancel_after = 0;
    std::atomic<int> updates{0}, finishes{0};
    std::mutex m;
    std::vector<std::string> warnings;
    void update(std::uint64_t, std::uint64_t, const std::string&) override { ++updates; }
    void finish(const std::string&) override { ++finishes; }
    void warning(const std::string& line) override {
        std::lock_guard<std::mutex> lock(m);
        warnings.push_back(line);
    }
    bool cancelled() const override { return cancel_after > 0 && updates.load() >= cancel_after; }
};

Volume small_ml(const std::string& size) {
    return resample_function(find_function("ml"), parse_lattice_size(LatticeKind::BCC, size, Box{}, 0));
}

}  // namespace

TEST_CASE("progress: each percent once, done once, and no done when the step is abandoned", "[progress]") {
    Recorder r;
    {
        Progress p(&r, "step", 1000);
        for (int i = 0; i < 1000; ++i) p.add(1);
    }
    CHECK(r.updates == 101);  // 0% to 100%
    CHECK(r.finishes == 1);
    Recorder q;
    try {
        Progress p(&q, "step", 10);
        p.add(1);
        throw Error("the step failed");
    } catch (const Error&) {
    }
    CHECK(q.updates == 1);
    CHECK(q.finishes == 0);
}

TEST_CASE("progress: DiagnosticsOf passes on warnings and cancellation, not progress", "[progress]") {
    Recorder r;
    DiagnosticsOf d(&r);
    d.update(1, 2, "inner");
    d.warning("w");
    CHECK(r.updates == 0);
    CHECK(r.warnings == std::vector<std::string>{"w"});
    CHECK_FALSE(d.cancelled());
    r.cancel_after = 1;
    r.update(1, 2, "outer");
    CHECK(d.cancelled());
    DiagnosticsOf none(nullptr);
    CHECK_FALSE(none.cancelled());
    CHECK_NOTHROW(none.warning("dropped"));
}

TEST_CASE("progress: a sink that cancels stops a resample with Cancelled at once", "[progress]") {
    // 128 slices: 101 percent reports (0 to 100) if it ran to the end.
    Recorder r;
    r.cancel_after = 3;
    const LatticeSpec spec = parse_lattice_size(LatticeKind::CC, "128", Box{}, 0);
    CHECK_THROWS_AS(resample_function(find_function("ml"), spec, &r), Cancelled);
    // Each worker stops at its next slice: at most one more report per worker.
    CHECK(r.updates >= 3);
    CHECK(r.updates <= 3 + int(std::thread::hardware_concurrency()));
    CHECK(r.finishes == 0);
    // A Cancelled is a bcc::Error whose line is the CLI's ("bccvol: interrupted").
    CHECK_THROWS_AS(check_cancelled(&r), Error);
    CHECK_THROWS_WITH(check_cancelled(&r), "interrupted");
    CHECK_NOTHROW(check_cancelled(nullptr));
}

TEST_CASE("progress: a sink that cancels stops a prefilter with Cancelled after the first transform", "[progress][prefilter]") {
    for (const char* name : {"bcc-quintic", "cc-tricubic"}) {
        INFO(name);
        const Kernel& k = find_kernel(name);
        Volume v = k.lattice == LatticeKind::BCC
                       ? small_ml("16x16x32")
                       : resample_function(find_function("ml"), parse_lattice_size(LatticeKind::CC, "16", Box{}, 0));
        Recorder r;
        r.cancel_after = 1;
        PrefilterOptions o;
        o.boundary = Boundary::Periodic;
        o.progress = &r;
        CHECK_THROWS_AS(prefilter(v, k, o), Cancelled);
        // Of 3 (CC) or 5 (BCC) steps: the one report before the sink said stop, and no more.
        CHECK(r.updates == 1);
        CHECK(r.finishes == 0);
        // The same run with a sink that never cancels goes to the end.
        Recorder all;
        o.progress = &all;
        CHECK_NOTHROW(prefilter(v, k, o));
        CHECK(all.updates == (k.lattice == LatticeKind::BCC ? 5 : 3));
        CHECK(all.finishes == 1);
    }
}

TEST_CASE("progress: least squares reports its iterations, and a sink that cancels stops it between two", "[progress][least_squares]") {
    // Conjugate gradients (a BCC kernel): one report an iteration, of the iteration cap.
    const Kernel& k = find_kernel("bcc-quintic");
    const LatticeSpec target = parse_lattice_size(LatticeKind::BCC, "8x8x16", Box{}, 0);
    LeastSquaresOptions o;
    o.max_iterations = 8;
    o.tolerance = 0;  // every iteration runs
    const Volume silent = least_squares_function(find_function("ml"), k, target, 2, o, nullptr);
    Recorder all;
    o.progress = &all;
    const Volume shown = least_squares_function(find_function("ml"), k, target, 2, o, nullptr);
    CHECK(all.updates == 9);  // 0 of 8, then each iteration's eighth
    CHECK(all.finishes == 1);
    // Reporting changes nothing of the result.
    for (int c = 0; c < 2; ++c) CHECK(shown.coset[c] == silent.coset[c]);
    Recorder r;
    r.cancel_after = 3;
    o.progress = &r;
    CHECK_THROWS_AS(least_squares_function(find_function("ml"), k, target, 2, o, nullptr), Cancelled);
    CHECK(r.updates == 3);
    CHECK(r.finishes == 0);
}

// The wisdom is read once a process, before its first plan: these run in a process of their
// own, started by the test below with XDG_CACHE_HOME on a damaged wisdom file; run by name
// in another process they have nothing to check.
static bool wisdom_child() { return std::getenv("BCCVOL_TEST_WISDOM_CHILD") != nullptr; }

TEST_CASE("progress: child: the damaged wisdom is one warning to the first prefilter's sink", "[.wisdom-child]") {
    if (!wisdom_child()) return;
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
    if (!wisdom_child()) return;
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
        const std::string cmd = "BCCVOL_TEST_WISDOM_CHILD=1 XDG_CACHE_HOME='" + (t / "cache") + "' /proc/" + std::to_string(::getpid()) +
                                "/exe '" + tag + "' >'" + (t / "child.out") + "' 2>'" + err + "'";
        const int st = std::system(cmd.c_str());
        INFO(bcc::test::slurp(t / "child.out"));
        CHECK(WIFEXITED(st));
        CHECK(WEXITSTATUS(st) == 0);
        // The library never prints, whatever its sink.
        CHECK(bcc::test::slurp(err).empty());
    }
}
