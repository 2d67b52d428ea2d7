#include <io/atomic_file.h>
#include <util/error.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace bcc {

namespace {

std::string folder_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

std::string base_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

[[noreturn]] void fail_write(const std::string& target, int err, const std::string& folder = "") {
    std::string msg = "cannot write '" + target + "': " + std::strerror(err);
    if (!folder.empty()) msg += " (folder '" + folder + "')";
    throw Error(msg);
}

// mkstemp creates files 0600; outputs should get the permissions any other new file
// gets. umask() itself cannot be read without setting it (racy with other threads), so
// read it from /proc, falling back to the usual 022.
mode_t default_file_mode() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("Umask:", 0) == 0) return mode_t(0666) & ~mode_t(std::strtol(line.c_str() + 6, nullptr, 8));
    return 0644;
}

}  // namespace

void check_writable(const std::string& target) {
    if (target.empty()) throw Error("cannot write '': expected a file name, given an empty one");
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) fail_write(target, EISDIR);
    const std::string folder = folder_of(target);
    if (::stat(folder.c_str(), &st) != 0) fail_write(target, errno, folder);
    if (!S_ISDIR(st.st_mode)) fail_write(target, ENOTDIR, folder);
    // Creating and renaming an entry needs write and search permission on the folder.
    if (::access(folder.c_str(), W_OK | X_OK) != 0) fail_write(target, errno, folder);
}

void check_readable(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        throw Error("cannot read '" + path + "': " + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) throw Error("cannot read '" + path + "': " + std::strerror(EISDIR));
    if (::access(path.c_str(), R_OK) != 0)
        throw Error("cannot read '" + path + "': " + std::strerror(errno));
}

AtomicFile::AtomicFile(const std::string& target) : target_(target) {
    check_writable(target);
    const std::string folder = folder_of(target);
    std::string pattern = (folder == "/" ? "" : folder) + "/." + base_of(target) + ".tmp.XXXXXX";
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    const int fd = ::mkstemp(buf.data());
    if (fd < 0) fail_write(target, errno, folder);
    ::fchmod(fd, default_file_mode());
    // Writers (OpenVDB among them) open the file by name, so the descriptor is not kept.
    ::close(fd);
    tmp_.assign(buf.data());
}

AtomicFile::~AtomicFile() {
    if (!committed_) ::unlink(tmp_.c_str());
}

void AtomicFile::commit() {
    if (committed_) return;
    if (::rename(tmp_.c_str(), target_.c_str()) != 0) fail_write(target_, errno);
    committed_ = true;
}

}  // namespace bcc
