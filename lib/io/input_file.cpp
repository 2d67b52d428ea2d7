#include <bccvol/io/input_file.h>
#include <bccvol/io/gzip_stream.h>
#include <bccvol/util/error.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace bcc {

namespace {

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

std::string read_small_file(const std::string& path, std::uint64_t most, const std::string& what) {
    InputFile in = open_input_file(path);
    auto too_big = [&](std::uint64_t given) {
        fail(path, "expected at most " + std::to_string(most >> 10) + " KiB (" + what + "), given " +
                       std::to_string(given) + " bytes");
    };
    if (in.size > most) too_big(in.size);
    std::string text(std::size_t(in.size) + 1, '\0');
    std::size_t got = 0;
    for (;;) {
        got += std::fread(&text[got], 1, text.size() - got, in.file.get());
        if (got < text.size() || text.size() > most) break;
        text.resize(std::min<std::size_t>(text.size() * 2, std::size_t(most) + 1));
    }
    if (std::ferror(in.file.get())) fail(path, std::strerror(errno));
    if (got > most) too_big(got);
    text.resize(got);
    return text;
}

bool read_bounded_line(std::FILE* f, std::string& line, std::size_t most, const std::string& where) {
    line.clear();
    for (int c; (c = std::getc(f)) != EOF;) {
        if (c == '\n') return true;
        if (line.size() >= most)
            throw Error(where + ": expected lines of at most " + std::to_string(most) + " bytes, given a longer one");
        line += char(c);
    }
    if (std::ferror(f)) throw Error(where + ": " + std::strerror(errno));
    return !line.empty();
}

std::uint64_t gzip_length_upto(std::FILE* f, std::uint64_t most) {
    const long at = std::ftell(f);
    if (at < 0) return 0;
    std::uint64_t total = 0;
    // Damaged data end the count: the reader then reports the damage where it meets it.
    inflate_gzip(f, [&](const unsigned char*, std::size_t n) { return (total += n) < most; });
    std::clearerr(f);
    std::fseek(f, at, SEEK_SET);
    return std::min(total, most);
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

}  // namespace bcc
