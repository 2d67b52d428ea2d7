#include <io/input_file.h>
#include <util/error.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

namespace bcc {

namespace {

std::atomic<bool> g_allow_external{false};

[[noreturn]] void fail(const std::string& path, const std::string& why) {
    throw Error("cannot read '" + path + "': " + why);
}

const char* kind_of(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

void require_regular(const std::string& path, const struct stat& st) {
    if (!S_ISREG(st.st_mode)) fail(path, std::string("expected a regular file, given ") + kind_of(st.st_mode));
}

}  // namespace

InputFile open_input_file(const std::string& path) {
    // O_NONBLOCK: opening a FIFO without a writer would otherwise wait forever; O_NOCTTY: a
    // terminal named as input never becomes the controlling one.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) fail(path, std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const int e = errno;
        ::close(fd);
        fail(path, std::strerror(e));
    }
    if (!S_ISREG(st.st_mode)) {
        ::close(fd);
        require_regular(path, st);
    }
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    InputFile in;
    in.file.reset(::fdopen(fd, "rb"));
    if (!in.file) {
        const int e = errno;
        ::close(fd);
        fail(path, std::strerror(e));
    }
    in.size = std::uint64_t(st.st_size);
    return in;
}

void check_input_file(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) fail(path, std::strerror(errno));
    require_regular(path, st);
    if (::access(path.c_str(), R_OK) != 0) fail(path, std::strerror(errno));
}

std::string resolved_path(std::FILE* f, const std::string& path) {
    char buf[PATH_MAX + 1];
    if (f) {
        const std::string link = "/proc/self/fd/" + std::to_string(::fileno(f));
        const ssize_t n = ::readlink(link.c_str(), buf, PATH_MAX);
        if (n > 0 && buf[0] == '/') return std::string(buf, std::size_t(n));
    }
    if (::realpath(path.c_str(), buf)) return buf;
    return "";
}

void set_allow_external_data(bool on) { g_allow_external = on; }
bool allow_external_data() { return g_allow_external; }

}  // namespace bcc
