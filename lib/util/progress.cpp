#include <util/progress.h>

#include <cstdio>
#include <unistd.h>

namespace bcc {

bool Progress::stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::uint64_t total, bool quiet)
    : label_(std::move(label)), total_(total ? total : 1), enabled_(!quiet && stderr_is_terminal()) {}

Progress::~Progress() { finish(); }

void Progress::add(std::uint64_t n) {
    if (!enabled_) return;
    const std::uint64_t d = done_.fetch_add(n) + n;
    const int pct = int(100.0 * double(d) / double(total_));
    int prev = shown_.load();
    // Print each percent once, whichever thread gets there first.
    while (pct > prev) {
        if (shown_.compare_exchange_weak(prev, pct)) {
            std::fprintf(stderr, "\r%s: %3d%%", label_.c_str(), pct > 100 ? 100 : pct);
            std::fflush(stderr);
            break;
        }
    }
}

void Progress::finish() {
    if (!enabled_ || finished_) return;
    finished_ = true;
    std::fprintf(stderr, "\r%s: done\033[K\n", label_.c_str());
}

}  // namespace bcc
