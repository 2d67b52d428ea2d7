#include <bccvol/io/atomic_file.h>
#include <bccvol/util/error.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <mutex>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <sys/xattr.h>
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

// bccvol's mark on its temporaries (issue 17): the `.bccvol.tmp.` in the name, the 0600 they
// keep until the rename, and, where the file system has extended attributes, this attribute.
// A user's own `.thesis.tmp.Ab12Cd` carries none of them and is never touched.
constexpr char kMid[] = ".bccvol.tmp.";
constexpr char kMarkName[] = "user.bccvol";
constexpr char kMarkValue[] = "temporary";

// `.<name>.bccvol.tmp.XXXXXX`, as the constructor makes them (mkstemp's six letters and digits).
bool is_temporary_name(const std::string& n) {
    const std::string mid = kMid;
    if (n.size() < 1 + 1 + mid.size() + 6 || n[0] != '.') return false;
    const std::size_t at = n.size() - 6 - mid.size();
    if (n.compare(at, mid.size(), mid) != 0) return false;
    for (std::size_t i = n.size() - 6; i < n.size(); ++i)
        if (!std::isalnum((unsigned char)n[i])) return false;
    return true;
}

// The names a signal must unlink, in storage the handler can read without locks or
// allocation: a slot is filled first and marked used after, and unmarked before it is reused.
constexpr int kSlots = 16;
struct Slot {
    std::atomic<int> used{0};
    char path[PATH_MAX];
};
Slot g_slots[kSlots];
std::mutex g_slots_mutex;  // between writers; the handler takes no lock
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

extern "C" void unlink_temporaries_and_die(int sig) {
    unlink_temporaries_in_signal_handler();
    // SA_RESETHAND restored the default action; the signal is blocked until we return,
    // and then kills the process as it would have without us.
    ::raise(sig);
}

// Only over the default action: a signal the user's shell ignores (nohup) stays ignored.
void install_handlers() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (int sig : kSignals) {
            struct sigaction old {};
            if (::sigaction(sig, nullptr, &old) != 0 || (old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
            struct sigaction sa {};
            sa.sa_handler = unlink_temporaries_and_die;
            sigemptyset(&sa.sa_mask);
            for (int other : kSignals) sigaddset(&sa.sa_mask, other);
            sa.sa_flags = SA_RESETHAND;
            ::sigaction(sig, &sa, nullptr);
        }
    });
}

// mkstemp's six letters and digits, from the kernel's random source.
std::string random_suffix() {
    static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
    unsigned char bytes[6] = {0, 0, 0, 0, 0, 0};
    if (::getrandom(bytes, sizeof bytes, 0) != ssize_t(sizeof bytes)) {
        // No entropy source: time and pid make collisions unlikely, and O_EXCL makes them harmless.
        const unsigned long long x = (unsigned long long)::getpid() * 0x9E3779B97F4A7C15ull ^ (unsigned long long)std::time(nullptr) ^ (unsigned long long)(std::clock());
        for (int i = 0; i < 6; ++i) bytes[i] = (unsigned char)(x >> (8 * i));
    }
    std::string s(6, 'X');
    for (int i = 0; i < 6; ++i) s[i] = kAlphabet[bytes[i] % 62];
    return s;
}

// Whether the open file carries the attribute the constructor set. A file system without
// extended attributes cannot carry it, and there the name and mode are the whole mark.
bool carries_mark(int fd) {
    char v[sizeof kMarkValue] = {};
    const ssize_t n = ::fgetxattr(fd, kMarkName, v, sizeof v);
    if (n >= 0) return std::size_t(n) == sizeof kMarkValue - 1 && std::memcmp(v, kMarkValue, sizeof kMarkValue - 1) == 0;
    return errno == ENOTSUP;
}

int register_temporary(const std::string& path) {
    install_handlers();
    if (path.size() >= PATH_MAX) return -1;
    std::lock_guard<std::mutex> lock(g_slots_mutex);
    for (int i = 0; i < kSlots; ++i)
        if (!g_slots[i].used.load(std::memory_order_relaxed)) {
            std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
            g_slots[i].used.store(1, std::memory_order_release);
            return i;
        }
    return -1;  // more writers at once than slots: a signal leaves this one for the next run
}

void unregister_temporary(int slot) {
    if (slot < 0) return;
    std::lock_guard<std::mutex> lock(g_slots_mutex);
    g_slots[slot].used.store(0, std::memory_order_release);
}

}  // namespace

int unlink_temporaries_in_signal_handler() {
    int n = 0;
    for (Slot& s : g_slots)
        if (s.used.load(std::memory_order_acquire)) {
            ::unlink(s.path);
            ++n;
        }
    return n;
}

std::string output_target(const std::string& path) {
    std::string p = path;
    for (int hops = 0; hops < 40; ++hops) {
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
        std::vector<char> buf(std::size_t(st.st_size > 0 ? st.st_size : PATH_MAX) + 1);
        const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size() - 1);
        if (n < 0) return p;
        const std::string link(buf.data(), std::size_t(n));
        p = link[0] == '/' ? link : folder_of(p) + "/" + link;
    }
    fail_write(path, ELOOP);
}

bool same_output(const std::string& a, const std::string& b) {
    if (a.empty() || b.empty()) return false;
    const std::string ra = output_target(a), rb = output_target(b);
    struct stat sa {}, sb {};
    if (::stat(ra.c_str(), &sa) == 0 && ::stat(rb.c_str(), &sb) == 0)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    auto canonical = [](const std::string& p) {
        char* folder = ::realpath(folder_of(p).c_str(), nullptr);
        if (!folder) return p;
        const std::string c = std::string(folder) + "/" + base_of(p);
        std::free(folder);
        return c;
    };
    return canonical(ra) == canonical(rb);
}

int remove_stale_temporaries(const std::string& folder) {
    DIR* d = ::opendir(folder.c_str());
    if (!d) return 0;
    int removed = 0;
    const int dfd = ::dirfd(d);
    while (dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (!is_temporary_name(name)) continue;
        const int fd = ::openat(dfd, name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
        if (fd < 0) continue;
        struct stat st {};
        // A writer holds its flock from creation to rename (the constructor checks that it
        // still has its name once it holds it), so a free lock means nobody will finish it.
        if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == ::geteuid() &&
            (st.st_mode & 07777) == 0600 && carries_mark(fd) && ::flock(fd, LOCK_EX | LOCK_NB) == 0 && ::unlinkat(dfd, name.c_str(), 0) == 0)
            ++removed;
        ::close(fd);
    }
    ::closedir(d);
    return removed;
}

void check_writable(const std::string& target) {
    if (target.empty()) throw Error("cannot write '': expected a file name, given an empty one");
    const std::string resolved = output_target(target);
    struct stat st {};
    if (::stat(resolved.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) fail_write(target, EISDIR);
    const std::string folder = folder_of(resolved);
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
    resolved_ = output_target(target);
    const std::string folder = folder_of(resolved_);
    remove_stale_temporaries(folder);
    struct stat old {};
    mode_ = ::stat(resolved_.c_str(), &old) == 0 ? (old.st_mode & 07777) : default_file_mode();
    // A name near NAME_MAX would not take the 19 bytes the temporary adds: its temporary gets
    // the name cut short (the rename gives the target its whole name).
    std::string base = base_of(resolved_);
    const std::size_t added = 1 + sizeof kMid - 1 + 6;
    if (base.size() + added > NAME_MAX) base.resize(NAME_MAX - added);
    const std::string prefix = (folder == "/" ? "" : folder) + "/." + base + kMid;
    // The name is registered with the signal handler before the file exists (mkstemp would
    // make it first, and a signal in between would leave it behind): a signal before the
    // open unlinks a name that is not there yet. Another run's stale-file sweep may see the
    // new file before we hold its flock and remove it: then the name no longer leads to our
    // descriptor, and we make another.
    for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
        const std::string name = prefix + random_suffix();
        const int slot = register_temporary(name);
        const int fd = ::open(name.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC, 0600);
        if (fd < 0) {
            const int err = errno;
            unregister_temporary(slot);
            if (err == EEXIST) continue;
            fail_write(target, err, folder);
        }
        struct stat by_fd {}, by_name {};
        if (::flock(fd, LOCK_EX) != 0 || ::fstat(fd, &by_fd) != 0 || ::stat(name.c_str(), &by_name) != 0 ||
            by_fd.st_ino != by_name.st_ino || by_fd.st_dev != by_name.st_dev) {
            unregister_temporary(slot);
            ::close(fd);
            continue;
        }
        // ENOTSUP (no extended attributes here) leaves name and mode as the mark.
        (void)::fsetxattr(fd, kMarkName, kMarkValue, sizeof kMarkValue - 1, 0);
        fd_ = fd;
        slot_ = slot;
        tmp_ = name;
    }
    if (fd_ < 0) fail_write(target, EEXIST, folder);
    // Writers (OpenVDB among them) open the file by name; fd_ only holds the lock.
}

AtomicFile::~AtomicFile() {
    if (!committed_) ::unlink(tmp_.c_str());
    unregister_temporary(slot_);
    if (fd_ >= 0) ::close(fd_);
}

void AtomicFile::commit() {
    if (committed_) return;
    if (::fchmod(fd_, mode_t(mode_)) != 0) fail_write(target_, errno);
    if (::rename(tmp_.c_str(), resolved_.c_str()) != 0) fail_write(target_, errno);
    committed_ = true;
    unregister_temporary(slot_);
    slot_ = -1;
    ::close(fd_);
    fd_ = -1;
}

}  // namespace bcc
