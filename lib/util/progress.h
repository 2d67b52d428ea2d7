#pragma once
// The caller's side of long work (docs/DESIGN.md §11): the library never prints, it reports
// to the ProgressSink its caller passes (the CLI's terminal, cli/progress_line.h): progress
// and warnings (what it went on without). A null sink is silence. Progress is the library's
// side of a step: thread-safe (workers call add() from TBB tasks), it reports each whole
// percent once.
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
};

class Progress {
public:
    Progress(ProgressSink* sink, std::string label, std::uint64_t total);
    ~Progress();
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
};

}  // namespace bcc
