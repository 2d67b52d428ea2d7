#pragma once
// The caller's side of long work (docs/DESIGN.md §errors-and-outputs), after OpenVDB's interrupter: the
// library never prints, it reports to the ProgressSink its caller passes (the CLI's terminal,
// cli/progress_line.h): progress, warnings (what it went on without) and whether to stop.
// A null sink is silence and never stops. Progress is the library's side of a step:
// thread-safe (workers call add() from TBB tasks), it reports each whole percent once and
// polls cancelled() at every add.
#include <bccvol/util/error.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

namespace bcc {

class ProgressSink {
public:
    virtual ~ProgressSink() = default;
    // `done` of `total` units finished; `what` names the step or the item under way ("" when
    // none). Calls are serialized by the reporter.
    virtual void update(std::uint64_t done, std::uint64_t total, const std::string& what) = 0;
    // The step `what` is complete.
    virtual void finish(const std::string& what) { (void)what; }
    // One line the library went on without doing what it meant to (an ignored FFTW wisdom
    // file), without a "warning:" prefix; the caller shows it or not. May come from any
    // thread, and between update() calls.
    virtual void warning(const std::string& line) { (void)line; }
    // Whether the caller wants the work stopped: polled from any thread, often, so it must
    // be cheap (an atomic flag). The step then throws Cancelled.
    virtual bool cancelled() const { return false; }
};

// What a step throws when its sink says cancelled(): the work is abandoned and nothing is
// written (outputs go through io/atomic_file.h, whose temporary goes on the unwind).
struct Cancelled : Error {
    Cancelled() : Error("interrupted") {}
};

// Passes on a sink's warnings and cancellation but not its progress: for a step inside a
// larger one whose own progress the caller shows (plan's candidates, each prefiltered).
class DiagnosticsOf final : public ProgressSink {
public:
    explicit DiagnosticsOf(ProgressSink* to) : to_(to) {}
    void update(std::uint64_t, std::uint64_t, const std::string&) override {}
    void warning(const std::string& line) override {
        if (to_) to_->warning(line);
    }
    bool cancelled() const override { return to_ && to_->cancelled(); }

private:
    ProgressSink* to_;
};

class Progress {
public:
    Progress(ProgressSink* sink, std::string label, std::uint64_t total);
    ~Progress();
    // Throws Cancelled when the sink asks for it (before counting n).
    void add(std::uint64_t n);
    void finish();
    ProgressSink* sink() const { return sink_; }

private:
    ProgressSink* sink_;
    std::string label_;
    std::uint64_t total_;
    std::atomic<std::uint64_t> done_{0};
    std::atomic<int> shown_{-1};
    std::mutex report_;
    bool finished_ = false;
    int unwinding_;  // std::uncaught_exceptions() at construction: no "done" on the unwind
};

// Throws Cancelled when `sink` asks for it: for long work that reports no progress of its own.
inline void check_cancelled(const ProgressSink* sink) {
    if (sink && sink->cancelled()) throw Cancelled();
}

}  // namespace bcc
