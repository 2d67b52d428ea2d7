#pragma once
// The terminal side of ProgressSink (docs/DESIGN.md §errors-and-outputs). Progress is shown only when stderr
// is a terminal and not --quiet; warnings always, as `bccvol: warning: ...` lines (they are
// not progress: -q keeps them); cancelled() is the SIGINT/SIGTERM flag (cli/main.cpp).
// PercentLine: the library's steps, "label:  42%" rewritten in place, then "label: done".
// ProgressLine: plan's one line with done/total, the item under way and the time left (the
// mean time of a finished unit so far times the units left).
#include <bccvol/util/progress.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace bcc::cli {

inline bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

// Set by the first SIGINT or SIGTERM (cli/main.cpp's handler): the library's steps stop.
inline std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

// Whether a progress line is on the terminal without its newline: a warning or the error
// line clears it first, so that neither lands after "label:  42%".
inline std::atomic<bool> g_line_open{false};

inline void clear_progress_line() {
    if (!g_line_open) return;
    std::fputs("\r\033[K", stderr);
    g_line_open = false;
}

class TerminalSink : public ProgressSink {
public:
    void warning(const std::string& line) override {
        clear_progress_line();
        std::fprintf(stderr, "bccvol: warning: %s\n", line.c_str());
    }
    bool cancelled() const override { return g_interrupted.load(std::memory_order_relaxed); }
};

class PercentLine final : public TerminalSink {
public:
    explicit PercentLine(bool shown) : shown_(shown) {}
    void update(std::uint64_t done, std::uint64_t total, const std::string& what) override {
        if (!shown_) return;
        const int pct = int(100.0 * double(done) / double(total ? total : 1));
        std::fprintf(stderr, "\r%s: %3d%%", what.c_str(), pct > 100 ? 100 : pct);
        std::fflush(stderr);
        g_line_open = true;
    }
    void finish(const std::string& what) override {
        if (!shown_) return;
        std::fprintf(stderr, "\r%s: done\033[K\n", what.c_str());
        g_line_open = false;
    }

private:
    bool shown_;
};

// What the CLI passes the library for its steps: never null, since warnings and
// cancellation reach it under --quiet too; progress only on a terminal and not --quiet.
inline ProgressSink* step_progress(bool quiet) {
    static PercentLine shown(true), hidden(false);
    return quiet || !stderr_is_terminal() ? &hidden : &shown;
}

class ProgressLine final : public TerminalSink {
public:
    ProgressLine(std::string label, std::string unit, bool quiet)
        : label_(std::move(label)), unit_(std::move(unit)), shown_(!quiet && stderr_is_terminal()),
          start_(std::chrono::steady_clock::now()) {}
    ~ProgressLine() override { end(); }

    void update(std::uint64_t done, std::uint64_t total, const std::string& what) override {
        if (!shown_) return;
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        const std::string left =
            done == 0 ? "time left: estimating" : "about " + duration(secs / double(done) * double(total - done)) + " left";
        std::fprintf(stderr, "\r%s: %llu/%llu %s, %s%s%s\033[K", label_.c_str(), (unsigned long long)done,
                     (unsigned long long)total, unit_.c_str(), left.c_str(), what.empty() ? "" : " - ", what.c_str());
        std::fflush(stderr);
        used_ = true;
        g_line_open = true;
    }
    // Ends the line with the time taken; nothing when nothing was shown.
    void end() {
        if (!shown_ || !used_) return;
        if (g_interrupted) {  // not done: the error line follows
            clear_progress_line();
            used_ = false;
            return;
        }
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        std::fprintf(stderr, "\r%s: done in %s\033[K\n", label_.c_str(), duration(secs).c_str());
        used_ = false;
        g_line_open = false;
    }

    static std::string duration(double s) {
        char b[32];
        if (s < 60) std::snprintf(b, sizeof b, "%.0f s", s);
        else std::snprintf(b, sizeof b, "%d min %02d s", int(s / 60), int(s) % 60);
        return b;
    }

private:
    std::string label_, unit_;
    bool shown_, used_ = false;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace bcc::cli
