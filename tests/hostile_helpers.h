#pragma once
// Hostile inputs (issue 11): a bccvol run measured the way the issue states its bounds, and the
// one check every refusal of a hostile input must pass. Shared by test_vdb_guard.cpp and
// test_hostile_files.cpp.
#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <fcntl.h>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace bcc::test {

// A bccvol run measured the way issue 11 states its bounds: wall time, and the peak RSS of
// bccvol and of the reader it started (wait4 reports the largest of a child and the
// children it waited for).
struct Measured {
    int code;
    std::string err;
    double seconds, cpu_seconds;  // wall; user + system of bccvol and its reader
    long max_rss_mb;
};

inline Measured measured(const TempDir& t, const std::vector<std::string>& args) {
    const std::string err = t / ".stderr";
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        std::vector<char*> argv{const_cast<char*>(BCCVOL_BINARY)};
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        // Only async-signal-safe calls between fork and exec (the test process has threads).
        const int in = ::open("/dev/null", O_RDONLY), out = ::open("/dev/null", O_WRONLY),
                  e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(in, 0);
        ::dup2(out, 1);
        ::dup2(e, 2);
        ::alarm(30);  // survives exec: a run that hangs is killed (and fails the test), never waits forever
        ::execv(BCCVOL_BINARY, argv.data());
        ::_exit(127);
    }
    int status = 0;
    rusage ru{};
    REQUIRE(::wait4(pid, &status, 0, &ru) == pid);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    Measured m{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(err), s, cpu, ru.ru_maxrss / 1024};
    std::remove(err.c_str());
    return m;
}

// The bound for every hostile input: exit 1 or 2 with one line, within 2 s, under
// 200 MB, and no file left behind. The 2 s are CPU time (the test machines are shared and
// often loaded several times over, which stretches wall time but not CPU time); the wall
// clock gets 6 s, for anything that would block instead of compute.
inline void check_refused(const TempDir& t, const std::vector<std::string>& args, const std::string& expect) {
    const auto before = t.files();
    const Measured m = measured(t, args);
    INFO(m.err);
    INFO("wall " << m.seconds << " s, CPU " << m.cpu_seconds << " s, peak RSS " << m.max_rss_mb << " MB");
    CHECK((m.code == 1 || m.code == 2));
    CHECK(lines(m.err) == 1);
    CHECK_THAT(m.err, Catch::Contains(expect));
    CHECK(m.cpu_seconds < 2.0);
    CHECK(m.seconds < 6.0);
    CHECK(m.max_rss_mb < 200);
    CHECK(t.files() == before);
}

}  // namespace bcc::test
