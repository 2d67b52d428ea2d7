#pragma once
// FFTW's threads, set up once for the whole program (the prefilter's cached plans and the
// low-pass filter's per-call plans share them), and torn down at exit: fftw_cleanup_threads
// after every cached plan is destroyed, so a leak checker sees nothing of FFTW's.

namespace bcc {

// fftw_init_threads() and fftw_make_planner_thread_safe(), the first time; its result then.
// The first call also arranges fftw_cleanup_threads() at exit, after the destruction of any
// static object constructed after that first call (a plan cache that calls this in its
// constructor is destroyed first).
int fftw_threads();

// The same for the single-precision library (fftwf_*).
int fftwf_threads();

}  // namespace bcc
