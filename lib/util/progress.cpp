#include <bccvol/util/progress.h>

#include <exception>

namespace bcc {

Progress::Progress(ProgressSink* sink, std::string label, std::uint64_t total)
    : sink_(sink), label_(std::move(label)), total_(total ? total : 1), unwinding_(std::uncaught_exceptions()) {}

Progress::~Progress() {
    if (std::uncaught_exceptions() <= unwinding_) finish();
}

void Progress::add(std::uint64_t n) {
    if (!sink_) return;
    check_cancelled(sink_);
    const std::uint64_t d = done_.fetch_add(n) + n;
    const int pct = int(100.0 * double(d) / double(total_));
    int prev = shown_.load();
    // Each percent once, whichever thread gets there first.
    while (pct > prev) {
        if (shown_.compare_exchange_weak(prev, pct)) {
            std::lock_guard<std::mutex> lock(report_);
            sink_->update(d < total_ ? d : total_, total_, label_);
            break;
        }
    }
}

void Progress::finish() {
    if (!sink_ || finished_) return;
    finished_ = true;
    std::lock_guard<std::mutex> lock(report_);
    sink_->finish(label_);
}

}  // namespace bcc
