#include <bccvol/util/fftw_threads.h>

#include <fftw3.h>

namespace bcc {

namespace {

struct FftwThreads {
    int ok;
    FftwThreads() : ok(fftw_init_threads()) {
        if (ok) fftw_make_planner_thread_safe();
    }
    ~FftwThreads() {
        if (ok) fftw_cleanup_threads();  // also fftw_cleanup(): the planner's wisdom and buffers
        else fftw_cleanup();
    }
};

// The single-precision library keeps a planner state of its own.
struct FftwfThreads {
    int ok;
    FftwfThreads() : ok(fftwf_init_threads()) {
        if (ok) fftwf_make_planner_thread_safe();
    }
    ~FftwfThreads() {
        if (ok) fftwf_cleanup_threads();
        else fftwf_cleanup();
    }
};

}  // namespace

int fftw_threads() {
    static const FftwThreads t;
    return t.ok;
}

int fftwf_threads() {
    static const FftwfThreads t;
    return t.ok;
}

}  // namespace bcc
