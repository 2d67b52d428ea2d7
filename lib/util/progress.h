#pragma once
// Progress of long work. ProgressSink: what the library reports to its caller, which owns
// the terminal (the library never prints). Progress: a percentage on stderr, only when
// stderr is a terminal and not --quiet; thread-safe: workers call add() from TBB tasks.
#include <atomic>
#include <cstdint>
#include <string>

namespace bcc {

class ProgressSink {
public:
    virtual ~ProgressSink() = default;
    // `done` of `total` units finished; `what` names the one under way ("" when none).
    virtual void update(std::uint64_t done, std::uint64_t total, const std::string& what) = 0;
};

class Progress {
public:
    Progress(std::string label, std::uint64_t total, bool quiet);
    ~Progress();
    void add(std::uint64_t n);
    void finish();
    static bool stderr_is_terminal();

private:
    std::string label_;
    std::uint64_t total_;
    bool enabled_;
    std::atomic<std::uint64_t> done_{0};
    std::atomic<int> shown_{-1};
    bool finished_ = false;
};

}  // namespace bcc
