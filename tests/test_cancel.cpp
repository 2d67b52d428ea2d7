// SIGINT and SIGTERM during a step (cli/main.cpp, docs/commands.md exit codes): the step
// stops at its next progress report, one line "bccvol: interrupted", exit 128 + the signal,
// no output and no temporary left in the folder. The run gets a terminal (a pty), so that
// it shows progress and the test signals it only once the work is under way.
#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <poll.h>
#include <pty.h>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using bcc::test::TempDir;

namespace {

struct Interrupted {
    bool exited = false;
    int code = -1;
    bool saw_progress = false;
    std::string out;         // all the terminal got, progress lines included
    double seconds = 1e9;    // from the signal to the exit
};

// Runs bccvol `args` in `t` on a pty, sends `sig` once a progress percent has shown.
Interrupted run_and_signal(const TempDir& t, const std::vector<std::string>& args, int sig) {
    std::vector<std::string> all{BCCVOL_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    int master = -1;
    const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
    REQUIRE(pid >= 0);
    if (pid == 0) {
        std::vector<char*> argv;
        for (std::string& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        if (::chdir(t.path.c_str()) == 0) ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    Interrupted r;
    auto read_some = [&](int ms) {
        pollfd p{master, POLLIN, 0};
        if (::poll(&p, 1, ms) <= 0) return false;
        char buf[4096];
        const ssize_t n = ::read(master, buf, sizeof buf);
        if (n <= 0) return false;  // EIO: the child closed the terminal
        r.out.append(buf, std::size_t(n));
        return true;
    };
    const auto start = std::chrono::steady_clock::now();
    while (r.out.find('%') == std::string::npos &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(60))
        if (!read_some(100) && ::waitpid(pid, nullptr, WNOHANG) != 0) break;
    r.saw_progress = r.out.find('%') != std::string::npos;
    ::kill(pid, sig);
    const auto signalled = std::chrono::steady_clock::now();
    int status = 0;
    while (::waitpid(pid, &status, WNOHANG) == 0) {
        read_some(50);
        if (std::chrono::steady_clock::now() - signalled > std::chrono::seconds(30)) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            break;
        }
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    while (read_some(50)) {
    }
    ::close(master);
    r.exited = WIFEXITED(status);
    r.code = r.exited ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace

TEST_CASE("cancel: SIGINT or SIGTERM during resample stops it with one line, no output and no temporary", "[cli]") {
    for (const int sig : {SIGINT, SIGTERM}) {
        INFO("signal " << sig);
        TempDir t;
        const Interrupted r =
            run_and_signal(t, {"resample", "--function", "ml", "--lattice", "cc", "--size", "256x256x256", "-o", "X.vdb"}, sig);
        INFO(r.out);
        REQUIRE(r.saw_progress);
        CHECK(r.exited);
        CHECK(r.code == 128 + sig);
        CHECK_THAT(r.out, Catch::Contains("bccvol: interrupted"));
        CHECK(r.out.find("bccvol:") == r.out.rfind("bccvol:"));  // one line
        // Stopped at the next slice, not after the whole volume.
        CHECK(r.seconds < 2.0);
        CHECK(t.files().empty());
    }
}
