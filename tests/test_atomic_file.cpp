// Atomic outputs (lib/io/atomic_file.h, docs/DESIGN.md §files and §errors-and-outputs): a run killed by a signal
// leaves no temporary file, one killed beyond catching leaves one that the next write to
// the folder removes (unless a writer still holds it), an existing file keeps its mode, a
// symbolic link is written through, and a full disk is one line with the reason.
#include "cli_helpers.h"

#include <bccvol/io/atomic_file.h>
#include <bccvol/io/image_file.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <string>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <sys/xattr.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

using namespace bcc;
using namespace bcc::test;

namespace {

bool is_temporary(const std::string& n) { return n.find(".bccvol.tmp.") != std::string::npos && n[0] == '.'; }

std::vector<std::string> temporaries(const TempDir& t) {
    std::vector<std::string> v;
    for (const std::string& f : t.files())
        if (is_temporary(f)) v.push_back(f);
    return v;
}

// bccvol with `args`, its signals at their defaults (a test run from a background job
// inherits SIGINT ignored), output to /dev/null.
pid_t spawn_bccvol(const std::vector<std::string>& args) {
    std::vector<std::string> argv_s{BCCVOL_BINARY};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t defaults;
    sigemptyset(&defaults);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&defaults, s);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    REQUIRE(rc == 0);
    return pid;
}

// Starts a resample big enough that its write takes a while (about 0.5 s for 32 MB of VDB
// here), sends `sig` the moment its temporary file appears, and returns the wait status.
int kill_while_writing(const TempDir& t, int sig) {
    const pid_t pid = spawn_bccvol({"resample", "--function", "ml", "--lattice", "cc", "--size", "160", "-q", "-o", t / "big.vdb"});
    const auto t0 = std::chrono::steady_clock::now();
    bool seen = false;
    while (!seen && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) == pid) FAIL("bccvol finished before its temporary file was seen");
        // Seen once it carries bccvol's mark (set just after mkstemp; a file system without
        // user xattrs has none to wait for): a kill inside that window leaves a temporary the
        // cleanup rightly does not claim, since nothing says it is bccvol's.
        const auto tmp = temporaries(t);
        char mark[16];
        seen = !tmp.empty() && (::getxattr((t / tmp[0]).c_str(), "user.bccvol", mark, sizeof mark) > 0 || errno == ENOTSUP);
        if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    REQUIRE(seen);
    ::kill(pid, sig);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    return status;
}

mode_t mode_of(const std::string& path) {
    struct stat st {};
    REQUIRE(::stat(path.c_str(), &st) == 0);
    return st.st_mode & 07777;
}

}  // namespace

TEST_CASE("atomic file: SIGINT and SIGTERM during a write leave no temporary file", "[io][atomic][cli]") {
    for (const int sig : {SIGINT, SIGTERM}) {
        INFO("signal " << sigabbrev_np(sig));
        TempDir t;
        const int status = kill_while_writing(t, sig);
        // The handler unlinks, then the process dies of the signal as it would have.
        CHECK(WIFSIGNALED(status));
        if (WIFSIGNALED(status)) CHECK(WTERMSIG(status) == sig);
        CHECK(t.files().empty());
    }
}

TEST_CASE("atomic file: a killed run's temporary file is removed by the next write to the folder", "[io][atomic][cli]") {
    TempDir t;
    const int status = kill_while_writing(t, SIGKILL);  // nothing can run: the file stays
    CHECK((WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL));
    const std::vector<std::string> left = temporaries(t);
    REQUIRE(left.size() == 1);
    // A temporary that a writer holds (its flock) is not stale and stays.
    const std::string held = t / ".other.vdb.bccvol.tmp.Ab12Cd";
    const int fd = ::open(held.c_str(), O_CREAT | O_WRONLY, 0600);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX) == 0);
    // bccvol's mark where the file system can carry it (ext4, tmpfs, xfs can).
    const bool marks = ::fsetxattr(fd, "user.bccvol", "temporary", 9, 0) == 0;
    // Names that only look similar are not ours.
    for (const char* name : {"notes.bccvol.tmp.Ab12Cd", ".x.bccvol.tmp.Ab12", ".x.bccvol.tmp.Ab12Cd.keep"})
        std::ofstream(t / name) << "keep";
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 4 -q -o " + t / "small.vdb").code == 0);
    CHECK(t.files() == std::vector<std::string>{".other.vdb.bccvol.tmp.Ab12Cd", ".x.bccvol.tmp.Ab12", ".x.bccvol.tmp.Ab12Cd.keep",
                                                "notes.bccvol.tmp.Ab12Cd", "small.vdb"});
    ::close(fd);  // the lock goes with it: now it is stale
    CHECK(remove_stale_temporaries(t.path) == 1);
    CHECK(!t.has(".other.vdb.bccvol.tmp.Ab12Cd"));
    INFO("extended attributes here: " << marks);
}

TEST_CASE("atomic file: the cleanup leaves the user's own temporaries alone", "[io][atomic][cli][hostile]") {
    // Issue 17: every write removed any `.*.tmp.XXXXXX` in the folder, a user's own
    // `.thesis.tmp.Ab12Cd` or an editor's open file included. Only bccvol's mark counts.
    TempDir t;
    std::ofstream(t / ".thesis.tmp.Ab12Cd") << "chapter 1";
    std::ofstream(t / ".out.vdb.tmp.Ab12Cd") << "another tool's";
    // Named like ours but made by someone else: a different mode, or no attribute.
    std::ofstream(t / ".a.vdb.bccvol.tmp.Ab12Cd") << "0644";
    const std::string no_mark = t / ".b.vdb.bccvol.tmp.Ab12Cd";
    const int fd = ::open(no_mark.c_str(), O_CREAT | O_WRONLY, 0600);
    REQUIRE(fd >= 0);
    const bool has_xattrs = ::fsetxattr(fd, "user.other", "1", 1, 0) == 0;
    ::close(fd);
    const auto before = t.files();
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 4 -q -o " + t / "out.vdb").code == 0);
    CHECK(remove_stale_temporaries(t.path) == (has_xattrs ? 0 : 1));
    std::vector<std::string> expect = before;
    if (!has_xattrs) expect.erase(std::find(expect.begin(), expect.end(), ".b.vdb.bccvol.tmp.Ab12Cd"));
    expect.push_back("out.vdb");
    std::sort(expect.begin(), expect.end());
    CHECK(t.files() == expect);
    CHECK(slurp(t / ".thesis.tmp.Ab12Cd") == "chapter 1");
}

TEST_CASE("atomic file: an output name near NAME_MAX is written (its temporary name is cut)", "[io][atomic][cli][hostile]") {
    // Issue 17 item 7: names of 244..255 bytes were refused because the temporary added 12.
    TempDir t;
    const std::string name = std::string(255 - 4, 'n') + ".vdb";
    REQUIRE(name.size() == 255);
    const auto r = bccvol(t, "resample --function ml --lattice cc --size 4 -q -o " + t / name);
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(t.files() == std::vector<std::string>{name});
}

TEST_CASE("atomic file: an existing output keeps its mode", "[io][atomic][cli]") {
    TempDir t;
    const std::string resample = "resample --function ml --lattice cc --size 4 -q -o ";
    REQUIRE(bccvol(t, resample + t / "a.vdb").code == 0);
    const mode_t fresh = mode_of(t / "a.vdb");
    const mode_t umask_now = ::umask(022);
    ::umask(umask_now);
    CHECK(fresh == (0666 & ~umask_now));  // a new file: what the umask gives any file
    for (const mode_t m : {mode_t(0600), mode_t(0640), mode_t(0444)}) {
        INFO("mode " << std::oct << m);
        REQUIRE(::chmod((t / "a.vdb").c_str(), m) == 0);
        REQUIRE(bccvol(t, resample + t / "a.vdb").code == 0);
        CHECK(mode_of(t / "a.vdb") == m);
    }
}

TEST_CASE("atomic file: a symbolic link output is written through and the link stays", "[io][atomic][cli]") {
    TempDir t;
    REQUIRE(::mkdir((t / "real").c_str(), 0755) == 0);
    REQUIRE(::symlink("real/target.vdb", (t / "link.vdb").c_str()) == 0);  // dangling: written through too
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 4 -q -o " + t / "link.vdb").code == 0);
    struct stat st {};
    REQUIRE(::lstat((t / "link.vdb").c_str(), &st) == 0);
    CHECK(S_ISLNK(st.st_mode));
    CHECK_THAT(bccvol(t, "info " + t / "real/target.vdb").out, Catch::Contains("cc 4x4x4"));
    // Again through the link, now to an existing file: replaced, with the link kept.
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 5 -q -o " + t / "link.vdb").code == 0);
    REQUIRE(::lstat((t / "link.vdb").c_str(), &st) == 0);
    CHECK(S_ISLNK(st.st_mode));
    CHECK_THAT(bccvol(t, "info " + t / "real/target.vdb").out, Catch::Contains("cc 5x5x5"));
    CHECK(t.files() == std::vector<std::string>{"link.vdb", "real"});
    // The temporary went next to the target, and nothing is left there either.
    CHECK(output_target(t / "link.vdb") == t / "real/target.vdb");
    // A loop of links is one error.
    REQUIRE(::symlink("loop2", (t / "loop1").c_str()) == 0);
    REQUIRE(::symlink("loop1", (t / "loop2").c_str()) == 0);
    const Run r = bccvol(t, "resample --function ml --lattice cc --size 4 -q -o " + t / "loop1");
    CHECK(r.code != 0);
    CHECK(lines(r.err) == 1);
}

TEST_CASE("atomic file: a PNG on a full disk is one line with the reason, and no file", "[io][atomic]") {
    TempDir t;
    Image img(256, 256);
    for (const char* c : {"R", "G", "B"}) {
        auto& ch = img.channel(c);
        for (std::size_t i = 0; i < ch.size(); ++i) ch[i] = float((i * 2654435761u) % 1000) / 1000;  // incompressible
    }
    // A child with a 4 KiB file-size limit (SIGXFSZ ignored, so the write fails with EFBIG
    // as on a full disk), reporting the error's text through a pipe.
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        ::close(fds[0]);
        std::signal(SIGXFSZ, SIG_IGN);
        const rlimit lim{4096, 4096};
        ::setrlimit(RLIMIT_FSIZE, &lim);
        std::string msg = "no error";
        try {
            write_png_rgb(img, t / "full.png");
        } catch (const Error& e) {
            msg = e.what();
        }
        (void)!::write(fds[1], msg.data(), msg.size());
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string msg;
    char buf[512];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) msg.append(buf, std::size_t(n));
    ::close(fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK(msg == "cannot write '" + t / "full.png" + "': " + std::strerror(EFBIG));
    CHECK(t.files().empty());
}
