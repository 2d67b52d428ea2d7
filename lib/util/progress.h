#pragma once
// Progress of long work, reported to the caller, who owns the terminal (docs/DESIGN.md §11):
// the library never prints. ProgressSink is what a caller implements (the CLI's terminal
// lines, cli/progress_line.h); a null sink is silence. Progress is the library's side of a
// step: thread-safe (workers call add() from TBB tasks), it reports each whole percent once.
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
};

class Progress {
public:
    Progress(ProgressSink* sink, std::string label, std::uint64_t total);
    ~Progress();
    void add(std::uint64_t n);
    void finish();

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
