// The guarded VDB reader (docs/DESIGN.md §files). The child is a fresh program, not a fork of
// this one: a fork of a process with TBB workers keeps one thread and whatever locks the
// others held, and its address space (so RLIMIT_AS) would start at this process's size.
//
// The protocol, child to parent on file descriptor 3, native byte order (one build):
//   "BCCVDB1\0", u32 status: 0 ok, 1 error
//   error: u32 length, the message (one bcc::Error, the file's name first)
//   ok:    u32 lattice (0 cc, 1 bcc), i32 size[3], f64 box lo[3] hi[3], i32 pad,
//          u32 metadata count, each as u32 length + key, u32 length + value,
//          then each coset's stored samples (float, x fastest), then "BCCEND1\0".
#include <bccvol/io/holds_keys.h>
#include <bccvol/io/input_file.h>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/io/vdb_guard.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/options.h>

#include <tbb/global_control.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <new>
#include <vector>

extern char** environ;

namespace bcc {

namespace {

const char kHello[8] = {'B', 'C', 'C', 'V', 'D', 'B', '1', '\0'};
const char kEnd[8] = {'B', 'C', 'C', 'E', 'N', 'D', '1', '\0'};
enum Status : std::uint32_t { kOk = 0, kError = 1 };
constexpr int kOutFd = 3;
// Asked for on the command line, so that a reader started by hand (whose fd 3 may be any
// inherited pipe, make's jobserver say) writes nothing there.
const char* const kProtocol = "bccvol-vdb-1";

// What OpenVDB may allocate for a file of a given size, in the child. Every node of a tree
// costs at least its masks in the file, uncompressed (a leaf: 64 B of value mask for about
// 2.2 KiB in memory; an internal node: 1 or 8 KiB of masks for 32 or 256 KiB), so a tree
// takes at most about 35 times its file; 64 leaves room, plus the slab buffer (32 MiB) and
// the rest of the reader's work (kReaderSlack, also added to the budget: the reader's own
// buffers are not the volume's).
constexpr std::uint64_t kTreeBytesPerFileByte = 64;
constexpr std::uint64_t kReaderSlack = 96ull << 20;

// What the child may allocate for a file of `file_bytes` under the budget, and whether the
// file's size (not the budget) is what limits it. The parent works it out too, to say which.
struct ReaderLimit {
    std::uint64_t bytes;
    bool by_file;
};
ReaderLimit reader_limit(std::uint64_t file_bytes) {
    const std::uint64_t tree = kTreeBytesPerFileByte * file_bytes + kReaderSlack;
    const std::uint64_t budget = memory_budget() + kReaderSlack;
    return tree < budget ? ReaderLimit{tree, true} : ReaderLimit{budget, false};
}

// Bounds on what the parent accepts, whatever the child says.
constexpr std::uint32_t kMaxMessage = 64 * 1024;

// ---- the child ----

void write_all(int fd, const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    while (n) {
        const ssize_t w = ::write(fd, c, std::min<std::size_t>(n, std::size_t(1) << 30));
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) ::_exit(3);  // the parent is gone or gave up: nothing to tell anyone
        c += w;
        n -= std::size_t(w);
    }
}

struct Packet {
    std::string bytes;
    template <class T>
    void put(const T& v) {
        bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    void put_string(const std::string& s) {
        put(std::uint32_t(s.size()));
        bytes += s;
    }
};

[[noreturn]] void send_error(Status st, const std::string& msg) {
    Packet p;
    p.bytes.append(kHello, 8);
    p.put(std::uint32_t(st));
    p.put_string(msg.substr(0, kMaxMessage));
    write_all(kOutFd, p.bytes.data(), p.bytes.size());
    ::_exit(0);  // no destructors: a damaged file may have left the heap inconsistent
}

std::uint64_t current_address_space() {
    std::ifstream in("/proc/self/statm");
    std::uint64_t pages = 0;
    in >> pages;
    return pages * std::uint64_t(::sysconf(_SC_PAGESIZE));
}

void limit(int resource, std::uint64_t soft, std::uint64_t hard) {
    const rlimit r{rlim_t(soft), rlim_t(hard)};
    ::setrlimit(resource, &r);
}

// Coset c, a few slices at a time (aligned to OpenVDB's 8-voxel leaves, at most 32 MiB).
void send_samples(const VdbFile& f) {
    const LatticeSpec& s = f.spec();
    const auto d = s.stored_dims();
    const std::size_t slice = std::size_t(d[0]) * std::size_t(d[1]);
    const int most = int(std::clamp<std::size_t>((32u << 20) / (slice * sizeof(float)), 1, 8));
    std::vector<float> buf(slice * std::size_t(most));
    for (int c = 0; c < s.coset_count(); ++c)
        for (int z = 0; z < d[2];) {
            const int index = f.first_z(c) + z;  // OpenVDB's, for the leaf alignment
            const int to_leaf = 8 - (((index % 8) + 8) % 8);
            const int n = std::min({most, to_leaf, d[2] - z});
            f.copy_slab(c, z, z + n, buf.data());
            write_all(kOutFd, buf.data(), slice * std::size_t(n) * sizeof(float));
            z += n;
        }
}

// ---- the parent ----

std::string signal_name(int sig) {
    const char* abbrev = ::sigabbrev_np(sig);
    return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

// One line of the child's stderr, safe to put into ours: printable ASCII, at most 160 chars.
std::string last_line(const std::string& text) {
    std::string t = text;
    while (!t.empty() && (t.back() == '\n' || t.back() == '\r' || t.back() == ' ')) t.pop_back();
    t = t.substr(t.find_last_of('\n') == std::string::npos ? 0 : t.find_last_of('\n') + 1);
    std::string out;
    for (unsigned char c : t) out += c >= 0x20 && c < 0x7f ? char(c) : '?';
    return out.size() > 160 ? out.substr(0, 157) + "..." : out;
}

// The child's message as one line of ours, whatever bytes the file put into it.
std::string one_line(const std::string& msg) {
    std::string out;
    for (unsigned char c : msg) out += c < 0x20 || c == 0x7f ? ' ' : char(c);
    return out;
}

struct Ended {};  // the child's output stopped before what it announced
struct TimedOut {};
struct Malformed {  // the child broke the protocol
    std::string what;
};

class Child {
public:
    Child(const std::string& program, const std::vector<std::string>& args, double seconds) {
        deadline_ = Clock::now() + std::chrono::milliseconds(std::int64_t(seconds * 1000));
        int out[2], err[2];
        if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0)
            throw Error(std::string("cannot start the OpenVDB reader: ") + std::strerror(errno));
        // Above 3, so that no dup2 below maps a descriptor onto itself (which would keep
        // its close-on-exec flag).
        int failed = 0;
        for (int* fd : {&out[0], &out[1], &err[0], &err[1]}) {
            const int moved = ::fcntl(*fd, F_DUPFD_CLOEXEC, 10);
            if (moved < 0 && !failed) failed = errno;
            ::close(*fd);
            *fd = moved;
        }
        // No descriptor above 10 (a low RLIMIT_NOFILE): a -1 handed to the child as its
        // pipe would leave its output on our terminal and the file called damaged (issue 17).
        if (failed) {
            for (int fd : {out[0], out[1], err[0], err[1]})
                if (fd >= 0) ::close(fd);
            throw Error(std::string("cannot start the OpenVDB reader: no file descriptor for its pipes (") +
                        std::strerror(failed) + "; raise the open-files limit, ulimit -n)");
        }
        out_ = out[0];
        err_ = err[0];
        posix_spawn_file_actions_t fa;
        posix_spawnattr_t at;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_adddup2(&fa, err[1], 1);
        posix_spawn_file_actions_adddup2(&fa, err[1], 2);
        posix_spawn_file_actions_adddup2(&fa, out[1], kOutFd);
        posix_spawnattr_init(&at);
        sigset_t none, def;
        sigemptyset(&none);
        sigemptyset(&def);
        sigaddset(&def, SIGPIPE);
        posix_spawnattr_setsigmask(&at, &none);
        posix_spawnattr_setsigdefault(&at, &def);
        posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
        std::vector<char*> argv{const_cast<char*>(program.c_str())};
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        const int rc = ::posix_spawn(&pid_, program.c_str(), &fa, &at, argv.data(), environ);
        posix_spawn_file_actions_destroy(&fa);
        posix_spawnattr_destroy(&at);
        ::close(out[1]);
        ::close(err[1]);
        if (rc != 0) {
            pid_ = -1;
            throw Error("cannot start the OpenVDB reader '" + program + "': " + std::strerror(rc));
        }
    }

    ~Child() {
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
            }
        }
        if (out_ >= 0) ::close(out_);
        if (err_ >= 0) ::close(err_);
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    // Exactly n bytes of the child's output, while its stderr is drained (so that it never
    // blocks on a full pipe) and kept for the message.
    void read(void* dst, std::size_t n) {
        char* p = static_cast<char*>(dst);
        while (n) {
            wait_readable();
            const ssize_t r = ::read(out_, p, std::min<std::size_t>(n, std::size_t(1) << 30));
            if (r < 0 && (errno == EINTR || errno == EAGAIN)) continue;
            if (r <= 0) throw Ended{};
            p += r;
            n -= std::size_t(r);
        }
    }
    template <class T>
    T get() {
        T v;
        read(&v, sizeof v);
        return v;
    }
    std::string get_string(std::uint64_t most, const char* what) {
        const std::uint32_t n = get<std::uint32_t>();
        if (n > most) throw Malformed{std::string("a ") + what + " of " + std::to_string(n) + " bytes"};
        std::string s(n, '\0');
        read(&s[0], n);
        return s;
    }

    // After the last byte: the output must end there and the child exit 0.
    void finish() {
        try {
            char extra;
            read(&extra, 1);
        } catch (const Ended&) {
            if (!reap() || !WIFEXITED(status_) || WEXITSTATUS(status_) != 0) throw;
            return;
        }
        throw Malformed{"more output than announced"};
    }

    // The one line for a child whose output ended early: how it ended, and its last
    // stderr line. A signal is the file's doing (OpenVDB crashed on it); an exit status or a
    // broken protocol is the reader's own failure.
    std::string failure(const std::string& path, const std::string& malformed = "") {
        // Output refused before its end (a cap): the child would block on the full pipe
        // until the time limit (issue 17), so it is stopped now and the cap named.
        const bool stopped = !malformed.empty() && pid_ > 0;
        if (stopped) ::kill(pid_, SIGKILL);
        reap();
        std::string s;
        if (stopped)
            s = path + ": the OpenVDB reader failed (malformed output: " + malformed;
        else if (killed_for_time_ || (WIFSIGNALED(status_) && WTERMSIG(status_) == SIGXCPU))
            s = path + ": damaged or oversized OpenVDB file (the reader ran past its time limit of " + seconds_text() +
                " and was stopped";
        else if (WIFSIGNALED(status_) && !limit_.by_file)
            // Under a budget smaller than the file could need, a crash may be OpenVDB or
            // blosc failing to allocate ("Error allocating memory!") as much as damage.
            s = path + ": damaged OpenVDB file, or one that needs more memory than the reader may use (" +
                memory_budget_text() + "; the reader died: " + signal_name(WTERMSIG(status_));
        else if (WIFSIGNALED(status_))
            s = path + ": damaged OpenVDB file (the reader died: " + signal_name(WTERMSIG(status_));
        else if (!malformed.empty())
            s = path + ": the OpenVDB reader failed (malformed output: " + malformed;
        else if (WIFEXITED(status_) && WEXITSTATUS(status_) != 0)
            s = path + ": the OpenVDB reader failed (it exited with status " + std::to_string(WEXITSTATUS(status_));
        else
            s = path + ": the OpenVDB reader failed (its output ended early";
        const std::string line = last_line(stderr_);
        return (line.empty() ? s : s + ", '" + line + "'") + ")";
    }

    void kill_for_time() {
        killed_for_time_ = true;
        if (pid_ > 0) ::kill(pid_, SIGKILL);
    }
    void set_seconds(double s) { seconds_ = s; }
    void set_limit(const ReaderLimit& l) { limit_ = l; }

private:
    using Clock = std::chrono::steady_clock;

    int remaining_ms() const {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - Clock::now()).count();
        return int(std::clamp<long long>(left, 0, INT_MAX));
    }

    void wait_readable() {
        for (;;) {
            pollfd fds[2] = {{out_, POLLIN, 0}, {err_ >= 0 ? err_ : -1, POLLIN, 0}};
            const int ms = remaining_ms();
            if (ms == 0) {
                kill_for_time();
                throw TimedOut{};
            }
            const int n = ::poll(fds, 2, ms);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) throw Ended{};
            if (n == 0) continue;  // the deadline, checked above
            if (fds[1].revents) drain_stderr();
            if (fds[0].revents) return;
        }
    }

    void drain_stderr() {
        char buf[4096];
        const ssize_t r = ::read(err_, buf, sizeof buf);
        if (r < 0 && errno == EINTR) return;
        if (r <= 0) {
            ::close(err_);
            err_ = -1;
            return;
        }
        stderr_.append(buf, std::size_t(r));
        if (stderr_.size() > 8192) stderr_.erase(0, stderr_.size() - 4096);
    }

    // Waits for the child's exit, up to the deadline (then kills it).
    bool reap() {
        if (pid_ <= 0) return true;
        for (;;) {
            const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
            if (r == pid_) break;
            if (r < 0 && errno != EINTR) {
                status_ = 0;
                break;
            }
            if (remaining_ms() == 0) kill_for_time();
            ::usleep(1000);
        }
        pid_ = -1;
        while (err_ >= 0) drain_stderr();  // the child is gone: the pipe is at its end
        return !killed_for_time_;
    }

    std::string seconds_text() const {
        char b[32];
        std::snprintf(b, sizeof b, "%.3g s", seconds_);
        return b;
    }

    pid_t pid_ = -1;
    int out_ = -1, err_ = -1;
    int status_ = 0;
    bool killed_for_time_ = false;
    double seconds_ = 0;
    ReaderLimit limit_{0, true};
    Clock::time_point deadline_;
    std::string stderr_;
};

Volume receive(Child& child, const std::string& path) {
    char hello[8];
    child.read(hello, 8);
    if (std::memcmp(hello, kHello, 8) != 0) throw Malformed{"no greeting"};
    const std::uint32_t status = child.get<std::uint32_t>();
    if (status == kError) throw Error(one_line(child.get_string(kMaxMessage, "message")));
    if (status != kOk) throw Malformed{"status " + std::to_string(status)};
    LatticeSpec s;
    const std::uint32_t kind = child.get<std::uint32_t>();
    if (kind > 1) throw Malformed{"lattice " + std::to_string(kind)};
    s.kind = kind ? LatticeKind::BCC : LatticeKind::CC;
    for (int& n : s.size) n = child.get<std::int32_t>();
    for (double& x : s.box.lo) x = child.get<double>();
    for (double& x : s.box.hi) x = child.get<double>();
    s.pad = child.get<std::int32_t>();
    // The shape and the budget, before the samples are allocated: the child only says how
    // many there are.
    try {
        validate_spec(s);
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
    std::map<std::string, std::string> meta;
    const std::uint32_t count = child.get<std::uint32_t>();
    if (count > kMaxMetaCount) throw Malformed{std::to_string(count) + " metadata entries"};
    std::uint64_t total = 0;
    for (std::uint32_t i = 0; i < count; ++i) {
        std::string k = child.get_string(kMaxMetaBytes - total, "metadata key");
        total += k.size();
        std::string v = child.get_string(kMaxMetaBytes - total, "metadata value");
        total += v.size();
        meta[std::move(k)] = std::move(v);
    }
    Volume vol(s);
    vol.meta = std::move(meta);
    for (int c = 0; c < s.coset_count(); ++c) child.read(vol.coset[c].data(), vol.coset[c].size() * sizeof(float));
    char end[8];
    child.read(end, 8);
    if (std::memcmp(end, kEnd, 8) != 0) throw Malformed{"no end mark after the samples"};
    return vol;
}

std::string this_program_dir() {
    char buf[PATH_MAX];
    const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return "";
    std::string p(buf, std::size_t(n));
    return p.substr(0, p.find_last_of('/'));
}

}  // namespace

void check_metadata_size(const std::map<std::string, std::string>& meta, const std::string& where, std::size_t more) {
    std::uint64_t bytes = 0;
    for (const auto& [k, v] : meta) bytes += k.size() + v.size();
    if (meta.size() + more > kMaxMetaCount || bytes > kMaxMetaBytes)
        throw Error(where + ": expected at most " + std::to_string(kMaxMetaCount) + " metadata entries of " +
                    std::to_string(kMaxMetaBytes >> 20) + " MiB in all, given " + std::to_string(meta.size() + more) +
                    " (" + std::to_string(bytes) + " bytes)");
}

std::string vdb_reader_path() {
    static const std::string here = this_program_dir() + "/bccvol-vdb-reader";
#ifdef BCCVOL_VDB_READER_BUILD_PATH
    static const std::string built = BCCVOL_VDB_READER_BUILD_PATH;
#else
    static const std::string built;
#endif
    if (::access(here.c_str(), X_OK) == 0) return here;
    if (!built.empty() && ::access(built.c_str(), X_OK) == 0) return built;
    throw Error("cannot read OpenVDB files: expected the reader program at '" + here + "'" +
                (built.empty() ? std::string() : " or '" + built + "'") + ", found none (build bccvol-vdb-reader)");
}

Volume read_vdb_guarded(const std::string& path, const VdbGuard& g) {
    check_input_file(path);
    struct stat st {};
    const double bytes = ::stat(path.c_str(), &st) == 0 ? double(st.st_size) : 0.0;
    const double seconds = g.seconds > 0 ? g.seconds : 60.0 + bytes / double(16 << 20);
    // The child works out the default itself (the same machine and limits), so that its
    // messages say where the budget came from.
    std::vector<std::string> args{"--protocol", kProtocol, "--cpu-seconds", std::to_string(int(std::ceil(seconds)))};
    if (!memory_budget_is_default()) args.insert(args.end(), {"--max-memory", std::to_string(memory_budget())});
    if (g.densify) args.push_back("--densify");
    args.push_back("--");
    args.push_back(path);
    Child child(g.reader.empty() ? vdb_reader_path() : g.reader, args, seconds);
    child.set_seconds(seconds);
    child.set_limit(reader_limit(std::uint64_t(bytes)));
    try {
        Volume v = receive(child, path);
        child.finish();
        try {
            v.holds = take_holds_keys(v.meta);
        } catch (const Error& e) {
            throw Error(path + ": " + e.what());
        }
        return v;
    } catch (const Ended&) {
        throw Error(child.failure(path));
    } catch (const TimedOut&) {
        throw Error(child.failure(path));
    } catch (const Malformed& m) {
        throw Error(child.failure(path, m.what));
    }
}

Volume read_vdb(const std::string& path) {
    VdbGuard g;
    g.densify = options().vdb_densify;
    return read_vdb_guarded(path, g);
}

std::string vdb_reader_usage() {
    return std::string("bccvol-vdb-reader: the child of bccvol's VDB reader (docs/DESIGN.md §files), not for use by "
                       "hand; expected --protocol ") + kProtocol +
           " [--max-memory B] [--cpu-seconds S] [--densify] FILE and a pipe on fd 3";
}

int vdb_reader_main(int argc, char** argv) {
    // Die with the parent, and write no core file of a crash into someone's folder.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    limit(RLIMIT_CORE, 0, 0);
    std::uint64_t memory = 0;
    long cpu = 0;
    bool densify = false, protocol = false;
    std::string path;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--protocol" && i + 1 < argc) protocol = std::string(argv[++i]) == kProtocol;
        else if (a == "--max-memory" && i + 1 < argc) memory = std::strtoull(argv[++i], nullptr, 10);
        else if (a == "--cpu-seconds" && i + 1 < argc) cpu = std::strtol(argv[++i], nullptr, 10);
        else if (a == "--densify") densify = true;
        else if (a == "--" && i + 1 < argc) path = argv[++i];
        else path = a;
    }
    if (!protocol || ::fcntl(kOutFd, F_GETFD) < 0 || path.empty()) {
        return kVdbReaderUsage;
    }
    // The address space this program has now (its libraries) plus what reading may need:
    // the budget, and never more than the tree a file of this size can describe (see
    // kTreeBytesPerFileByte), so that a damaged length field fails at once, not after
    // gigabytes.
    struct stat st {};
    const std::uint64_t file_bytes = ::stat(path.c_str(), &st) == 0 ? std::uint64_t(st.st_size) : 0;
    if (memory) {
        LibraryOptions o = options();
        o.max_memory = memory;
        set_options(o);
    }
    const ReaderLimit lim = reader_limit(file_bytes);  // before RLIMIT_AS changes the default budget
    const bool by_file = lim.by_file;
    const std::uint64_t may = lim.bytes;
    const std::uint64_t as = current_address_space() + may;
    limit(RLIMIT_AS, as, as);
    if (cpu > 0) limit(RLIMIT_CPU, std::uint64_t(cpu), std::uint64_t(cpu) + 1);
    // One thread: no TBB workers (their stacks and malloc arenas count against RLIMIT_AS).
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    try {
        const VdbFile f(path, densify);
        const LatticeSpec& s = f.spec();
        Packet p;
        p.bytes.append(kHello, 8);
        p.put(std::uint32_t(kOk));
        p.put(std::uint32_t(s.kind == LatticeKind::BCC ? 1 : 0));
        for (int n : s.size) p.put(std::int32_t(n));
        for (double x : s.box.lo) p.put(x);
        for (double x : s.box.hi) p.put(x);
        p.put(std::int32_t(s.pad));
        p.put(std::uint32_t(f.meta().size()));
        for (const auto& [k, v] : f.meta()) {
            p.put_string(k);
            p.put_string(v);
        }
        write_all(kOutFd, p.bytes.data(), p.bytes.size());
        send_samples(f);
        write_all(kOutFd, kEnd, 8);
        ::_exit(0);  // the tree is not worth freeing
    } catch (const Error& e) {  // a UsageError too: a file's content is never a usage error
        send_error(kError, e.what());
    } catch (const std::bad_alloc&) {
        if (by_file)
            send_error(kError, path + ": damaged OpenVDB file (it asks for more than the " + format_bytes(double(may)) +
                                   " a file of " + format_bytes(double(file_bytes)) + " can need)");
        send_error(kError, path + ": reading needs more memory than the reader may use (" + memory_budget_text() + ")");
    } catch (const std::exception& e) {
        send_error(kError, path + ": expected a readable OpenVDB file, found a damaged one (" + e.what() + ")");
    }
}

}  // namespace bcc
