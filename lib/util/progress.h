#pragma once
// Progress on stderr for long work, only when stderr is a terminal and not --quiet.
// Thread-safe: workers call add() from TBB tasks.
#include <atomic>
#include <cstdint>
#include <string>

namespace bcc {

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
