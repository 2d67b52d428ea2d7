#include <bccvol/util/memory_budget.h>
#include <bccvol/util/error.h>
#include <bccvol/util/options.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace bcc {

namespace {

struct SystemLimit {
    std::uint64_t bytes = 0;  // 0: none found
    std::string what;         // "physical memory", "cgroup limit", "RLIMIT_AS"
};

// A cgroup file holding a byte count, or "max" (no limit).
std::uint64_t read_limit_file(const std::string& path) {
    std::ifstream in(path);
    std::string s;
    if (!(in >> s) || s == "max") return 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    return end && *end == '\0' ? v : 0;
}

}  // namespace

std::uint64_t cgroup_memory_limit(const std::string& proc_cgroup, const std::string& sys_root) {
    std::ifstream in(proc_cgroup);
    std::uint64_t best = 0;
    auto take = [&](std::uint64_t v) {
        if (v && (!best || v < best)) best = v;
    };
    auto walk = [&](const std::string& root, std::string path, const char* file) {
        for (;;) {
            take(read_limit_file(root + path + "/" + file));
            if (path.empty() || path == "/") break;
            path = path.substr(0, path.find_last_of('/'));
        }
        take(read_limit_file(root + "/" + file));
    };
    for (std::string line; std::getline(in, line);) {
        const auto a = line.find(':'), b = line.find(':', a + 1);
        if (a == std::string::npos || b == std::string::npos) continue;
        const std::string controllers = line.substr(a + 1, b - a - 1), path = line.substr(b + 1);
        if (line.compare(0, a, "0") == 0 && controllers.empty()) walk(sys_root, path, "memory.max");
        std::istringstream names(controllers);
        for (std::string n; std::getline(names, n, ',');)
            if (n == "memory") walk(sys_root + "/memory", path, "memory.limit_in_bytes");
    }
    return best;
}

namespace {

SystemLimit smallest_system_limit() {
    SystemLimit best;
    auto take = [&](std::uint64_t v, const char* what) {
        if (v && (!best.bytes || v < best.bytes)) best = {v, what};
    };
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) take(std::uint64_t(pages) * std::uint64_t(page), "physical memory");
    // cgroup v1 reports "no limit" as a huge number: only a limit below physical memory counts.
    take(cgroup_memory_limit("/proc/self/cgroup", "/sys/fs/cgroup"), "cgroup limit");
    rlimit r{};
    if (::getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY) take(std::uint64_t(r.rlim_cur), "RLIMIT_AS");
    return best;
}

const SystemLimit& system_limit() {
    static const SystemLimit s = smallest_system_limit();
    return s;
}

}  // namespace

std::uint64_t default_memory_budget() {
    const SystemLimit& s = system_limit();
    return s.bytes ? std::uint64_t(double(s.bytes) * 0.8) : std::uint64_t(8) << 30;
}

std::uint64_t memory_budget() {
    const std::uint64_t b = options().max_memory;
    return b ? b : default_memory_budget();
}

bool memory_budget_is_default() { return options().max_memory == 0; }

std::string format_bytes(double b) {
    const char* unit[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = 0;
    while (u < 6 && std::abs(b) >= 1024) {
        b /= 1024;
        ++u;
    }
    char s[48];
    if (u == 0) std::snprintf(s, sizeof s, "%.0f B", b);
    else std::snprintf(s, sizeof s, b < 10 ? "%.1f %s" : "%.0f %s", b, unit[u]);
    return s;
}

std::string memory_budget_text() {
    std::string s = "--max-memory is " + format_bytes(double(memory_budget()));
    if (!memory_budget_is_default()) return s;
    const SystemLimit& l = system_limit();
    if (!l.bytes) return s + " (the default; the system reports no memory size)";
    const std::string size = format_bytes(double(l.bytes));
    if (l.what == "physical memory") return s + " (the default: 80% of the " + size + " of physical memory)";
    if (l.what == "RLIMIT_AS") return s + " (the default: 80% of RLIMIT_AS, " + size + ")";
    return s + " (the default: 80% of the " + size + " " + l.what + ")";
}

std::uint64_t parse_memory_size(const std::string& text) {
    const std::string expected = "--max-memory: expected a size such as 512M, 3.2G or 2GiB (at least 1M), given '" + text + "'";
    const char* p = text.c_str();
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) throw UsageError(expected);
    std::string unit(end);
    for (char& c : unit) c = char(std::tolower((unsigned char)c));
    double scale = 0;
    for (const auto& [names, s] : {std::pair<const char*, double>{",b", 1.0}, {"k,kb,kib", 1024.0},
                                   {"m,mb,mib", 1048576.0}, {"g,gb,gib", 1073741824.0},
                                   {"t,tb,tib", 1099511627776.0}}) {
        std::istringstream in(names);
        for (std::string n; std::getline(in, n, ',');)
            if (n == unit) scale = s;
    }
    if (unit.empty()) scale = 1;
    const double bytes = v * scale;
    // Below 2^63: anything larger is no cap at all, and would not convert back.
    if (!scale || !std::isfinite(bytes) || bytes < 1048576.0 || bytes >= 9.2e18) throw UsageError(expected);
    return std::uint64_t(bytes);
}

void require_memory(double bytes, const std::string& what, const std::string& how) {
    if (std::isfinite(bytes) && bytes <= double(memory_budget())) return;
    throw Error(what + ": needs " + (std::isfinite(bytes) ? format_bytes(bytes) : std::string("more than 2^64 bytes")) +
                " (" + how + "), " + memory_budget_text());
}

}  // namespace bcc
