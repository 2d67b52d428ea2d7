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

// Owns the cached plans: destroyed at exit, before FFTW's threads are cleaned up (its
// constructor calls fftw_threads(), so it is the younger static and goes first).
struct PlanCache {
    std::map<std::tuple<int, int, int, bool>, fftw_plan> plans;
    int threads = fftw_threads();
    ~PlanCache() {
        for (auto& entry : plans) fftw_destroy_plan(entry.second);
    }
};

// FFTW's planner is not thread-safe and planning costs more than small transforms, so
// plans are made once per (size, direction) under one lock and executed on any grid of
// that size: fftw_malloc gives every grid the alignment the plan was made for.
fftw_plan plan_for(const std::array<int, 3>& d, bool forward, double* data) {
    static std::mutex mutex;
    static PlanCache cache;
    auto& plans = cache.plans;
    const int threads = cache.threads;
    std::lock_guard<std::mutex> lock(mutex);
    auto key = std::make_tuple(d[0], d[1], d[2], forward);
    auto it = plans.find(key);
    if (it != plans.end()) return it->second;
    // Threads only pay off on large grids (tests and tiny volumes stay on one).
    const long n = long(d[0]) * d[1] * d[2];
    const long hw = std::max(1u, std::thread::hardware_concurrency());
    if (threads) fftw_plan_with_nthreads(int(std::clamp(n / 32768, 1L, hw)));
    // FFTW's dims are slowest first; ESTIMATE planning leaves the data untouched.
    auto* spec = reinterpret_cast<fftw_complex*>(data);
    fftw_plan p = forward ? fftw_plan_dft_r2c_3d(d[2], d[1], d[0], data, spec, FFTW_ESTIMATE)
                          : fftw_plan_dft_c2r_3d(d[2], d[1], d[0], spec, data, FFTW_ESTIMATE);
    if (!p) throw std::bad_alloc();
    plans.emplace(key, p);
    return p;
}

}  // namespace

RealGrid::RealGrid(const std::array<int, 3>& dims) : dims_(dims), data_(nullptr, fftw_free) {
    const std::size_t n = std::size_t(2 * half_x()) * dims_[1] * dims_[2];
    data_.reset(static_cast<double*>(fftw_malloc(n * sizeof(double))));
    if (!data_) throw std::bad_alloc();
    std::memset(data_.get(), 0, n * sizeof(double));
}

void RealGrid::forward() {
    auto* spec = reinterpret_cast<fftw_complex*>(data_.get());
    fftw_execute_dft_r2c(plan_for(dims_, true, data_.get()), data_.get(), spec);
}

void RealGrid::inverse() {
    auto* spec = reinterpret_cast<fftw_complex*>(data_.get());
    fftw_execute_dft_c2r(plan_for(dims_, false, data_.get()), spec, data_.get());
}

void for_each_spectrum_row(const std::array<int, 3>& dims, const std::function<void(int, int)>& fn) {
    const int ny = dims[1];
    tbb::parallel_for(tbb::blocked_range<int>(0, ny * dims[2]), [&](const tbb::blocked_range<int>& r) {
        for (int s = r.begin(); s != r.end(); ++s) fn(s % ny, s / ny);
    });
}

void cc_filter(RealGrid& g, const CcRowFilter& fn, Progress& progress) {
    g.forward();
    progress.add(1);
    const double scale = 1.0 / double(g.size());
    const int n = g.half_x();
    for_each_spectrum_row(g.dims(), [&](int ky, int kz) {
        Complex* a = g.spectrum_row(ky, kz);
        fn(ky, kz, a, n);
        for (int kx = 0; kx < n; ++kx) a[kx] *= scale;
    });
    progress.add(1);
    g.inverse();
    progress.add(1);
}

}  // namespace bcc
