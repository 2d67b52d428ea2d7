#include <prefilter/real_grid.h>
#include <util/fftw_threads.h>
#include <util/progress.h>

#include <fftw3.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <thread>
#include <tuple>

namespace bcc {

namespace {

// The only place the two FFTW libraries differ: fftw_* for double, fftwf_* for float.
// Each has its own planner state, so each gets its own lock and plan cache below.
template <class T>
struct Fftw;

template <>
struct Fftw<double> {
    using Plan = fftw_plan;
    using Cplx = fftw_complex;
    static void* malloc(std::size_t n) { return fftw_malloc(n); }
    static constexpr void (*free)(void*) = fftw_free;
    static int init_threads() { return fftw_threads(); }
    static void destroy(Plan p) { fftw_destroy_plan(p); }
    static void plan_with_nthreads(int n) { fftw_plan_with_nthreads(n); }
    static int alignment_of(double* p) { return fftw_alignment_of(p); }
    static Plan r2c(const std::array<int, 3>& d, double* in, Cplx* out, unsigned flags) {
        return fftw_plan_dft_r2c_3d(d[2], d[1], d[0], in, out, flags);
    }
    static Plan c2r(const std::array<int, 3>& d, Cplx* in, double* out, unsigned flags) {
        return fftw_plan_dft_c2r_3d(d[2], d[1], d[0], in, out, flags);
    }
    static void exec_r2c(Plan p, double* in, Cplx* out) { fftw_execute_dft_r2c(p, in, out); }
    static void exec_c2r(Plan p, Cplx* in, double* out) { fftw_execute_dft_c2r(p, in, out); }
};

template <>
struct Fftw<float> {
    using Plan = fftwf_plan;
    using Cplx = fftwf_complex;
    static void* malloc(std::size_t n) { return fftwf_malloc(n); }
    static constexpr void (*free)(void*) = fftwf_free;
    static int init_threads() { return fftwf_threads(); }
    static void destroy(Plan p) { fftwf_destroy_plan(p); }
    static void plan_with_nthreads(int n) { fftwf_plan_with_nthreads(n); }
    static int alignment_of(float* p) { return fftwf_alignment_of(p); }
    static Plan r2c(const std::array<int, 3>& d, float* in, Cplx* out, unsigned flags) {
        return fftwf_plan_dft_r2c_3d(d[2], d[1], d[0], in, out, flags);
    }
    static Plan c2r(const std::array<int, 3>& d, Cplx* in, float* out, unsigned flags) {
        return fftwf_plan_dft_c2r_3d(d[2], d[1], d[0], in, out, flags);
    }
    static void exec_r2c(Plan p, float* in, Cplx* out) { fftwf_execute_dft_r2c(p, in, out); }
    static void exec_c2r(Plan p, Cplx* in, float* out) { fftwf_execute_dft_c2r(p, in, out); }
};

// Owns one precision's cached plans: destroyed at exit, before FFTW's threads are cleaned up
// (its constructor calls fftw_threads() or fftwf_threads(), so it is the younger static and
// goes first).
template <class T>
struct PlanCache {
    using F = Fftw<T>;
    std::map<std::tuple<int, int, int, bool, bool, int>, typename F::Plan> plans;
    int threads = F::init_threads();
    ~PlanCache() {
        for (auto& entry : plans) F::destroy(entry.second);
    }
};

// FFTW's planner is not thread-safe and planning costs more than small transforms, so
// plans are made once per (size, direction, layout) under one lock and executed on any grid
// of that size: fftw_malloc gives every spectrum the alignment the plan was made for, and
// external samples (in place = false) are keyed by their own alignment, which FFTW's
// new-array execute requires to match the plan's.
template <class T>
typename Fftw<T>::Plan plan_for(const std::array<int, 3>& d, bool forward, T* samples, T* spectrum) {
    using F = Fftw<T>;
    static std::mutex mutex;
    static PlanCache<T> cache;
    auto& plans = cache.plans;
    const int threads = cache.threads;
    std::lock_guard<std::mutex> lock(mutex);
    const bool in_place = samples == spectrum;
    auto key = std::make_tuple(d[0], d[1], d[2], forward, in_place, F::alignment_of(samples));
    auto it = plans.find(key);
    if (it != plans.end()) return it->second;
    // Threads only pay off on large grids (tests and tiny volumes stay on one).
    const long n = long(d[0]) * d[1] * d[2];
    const long hw = std::max(1u, std::thread::hardware_concurrency());
    if (threads) F::plan_with_nthreads(int(std::clamp(n / 32768, 1L, hw)));
    // FFTW's dims are slowest first; ESTIMATE planning leaves the data untouched. The
    // samples are not needed after the forward transform, so FFTW may overwrite them.
    auto* spec = reinterpret_cast<typename F::Cplx*>(spectrum);
    typename F::Plan p = forward ? F::r2c(d, samples, spec, FFTW_ESTIMATE | FFTW_DESTROY_INPUT)
                                 : F::c2r(d, spec, samples, FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    if (!p) throw std::bad_alloc();
    plans.emplace(key, p);
    return p;
}

}  // namespace

template <class T>
RealGridT<T>::RealGridT(const std::array<int, 3>& dims) : dims_(dims), data_(nullptr, Fftw<T>::free) {
    const std::size_t n = std::size_t(2 * half_x()) * dims_[1] * dims_[2];
    data_.reset(static_cast<T*>(Fftw<T>::malloc(n * sizeof(T))));
    if (!data_) throw std::bad_alloc();
    std::memset(data_.get(), 0, n * sizeof(T));
}

template <class T>
RealGridT<T>::RealGridT(const std::array<int, 3>& dims, T* samples)
    : dims_(dims), data_(nullptr, Fftw<T>::free), samples_(samples) {
    const std::size_t n = std::size_t(2 * half_x()) * dims_[1] * dims_[2];
    data_.reset(static_cast<T*>(Fftw<T>::malloc(n * sizeof(T))));
    if (!data_) throw std::bad_alloc();
}

template <class T>
void RealGridT<T>::forward() {
    T* x = samples_ ? samples_ : data_.get();
    auto* spec = reinterpret_cast<typename Fftw<T>::Cplx*>(data_.get());
    Fftw<T>::exec_r2c(plan_for<T>(dims_, true, x, data_.get()), x, spec);
}

template <class T>
void RealGridT<T>::inverse() {
    T* x = samples_ ? samples_ : data_.get();
    auto* spec = reinterpret_cast<typename Fftw<T>::Cplx*>(data_.get());
    Fftw<T>::exec_c2r(plan_for<T>(dims_, false, x, data_.get()), spec, x);
}

void for_each_spectrum_row(const std::array<int, 3>& dims, const std::function<void(int, int)>& fn) {
    const int ny = dims[1];
    tbb::parallel_for(tbb::blocked_range<int>(0, ny * dims[2]), [&](const tbb::blocked_range<int>& r) {
        for (int s = r.begin(); s != r.end(); ++s) fn(s % ny, s / ny);
    });
}

template <class T>
void cc_filter(RealGridT<T>& g, const typename NonDeduced<CcRowFilterT<T>>::type& fn, Progress& progress) {
    g.forward();
    progress.add(1);
    const T scale = T(1.0 / double(g.size()));
    const int n = g.half_x();
    for_each_spectrum_row(g.dims(), [&](int ky, int kz) {
        std::complex<T>* a = g.spectrum_row(ky, kz);
        fn(ky, kz, a, n);
        for (int kx = 0; kx < n; ++kx) a[kx] *= scale;
    });
    progress.add(1);
    g.inverse();
    progress.add(1);
}

template class RealGridT<double>;
template class RealGridT<float>;
template void cc_filter<double>(RealGrid&, const CcRowFilterT<double>&, Progress&);
template void cc_filter<float>(RealGridF&, const CcRowFilterT<float>&, Progress&);

}  // namespace bcc
