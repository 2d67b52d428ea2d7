// Context creation tried first in a forked child (docs/DESIGN.md §render).
#include <bccvol/gl/context_platform.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace bcc {

namespace {

constexpr int kProbeNoContext = 3;

// The variables that are known to turn Mesa's context creation into a crash; named in the
// line so that the user sees what to unset.
std::string mesa_environment() {
    std::string s;
    for (const char* name : {"GALLIUM_DRIVER", "MESA_EXTENSION_OVERRIDE", "MESA_GL_VERSION_OVERRIDE", "LIBGL_DRIVERS_PATH"})
        if (const char* v = std::getenv(name)) s += std::string(", ") + name + "=" + v;
    return s;
}

}  // namespace

ProbeResult probe_in_child(const std::function<bool()>& attempt, const std::string& what, int seconds) {
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) return {false, std::string("cannot fork the probe: ") + std::strerror(errno)};
    if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0) {
            ::dup2(null, 1);
            ::dup2(null, 2);
        }
        ::_exit(attempt() ? 0 : kProbeNoContext);
    }
    int status = 0;
    const timespec tick{0, 5'000'000};
    for (int waited = 0;; ++waited) {
        const pid_t r = ::waitpid(pid, &status, WNOHANG);
        if (r == pid) break;
        if (r < 0 && errno != EINTR) return {false, std::string("cannot wait for the probe: ") + std::strerror(errno)};
        if (waited * 5 > seconds * 1000) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            return {false, what + " did not return in " + std::to_string(seconds) + " s (a probe process)"};
        }
        ::nanosleep(&tick, nullptr);
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {true, ""};
    // The attempt failed cleanly: the caller's own attempt says why.
    if (WIFEXITED(status) && WEXITSTATUS(status) == kProbeNoContext) return {true, ""};
    if (WIFSIGNALED(status))
        return {false, what + " crashed (SIG" + sigabbrev_np(WTERMSIG(status)) + " in a probe process" +
                           mesa_environment() + "): Mesa cannot make a context here"};
    return {false, what + ": the probe process exited with " + std::to_string(WEXITSTATUS(status)) + mesa_environment()};
}

}  // namespace bcc
