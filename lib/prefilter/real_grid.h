#pragma once
// A real 3D array in FFTW's in-place r2c layout, with its forward and inverse transforms:
// the one buffer the prefilter works in, so the spectrum overwrites the samples and no
// second copy is ever held (docs/DESIGN.md §prefilter). One template over the real type: double
// (fftw_*) and float (fftwf_*, half the memory and bandwidth) share every line but the
// FFTW calls.
#include <bccvol/kernels/kernel.h>

#include <array>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <type_traits>

namespace bcc {

using Complex = std::complex<double>;

template <class T>
class RealGridT {
    static_assert(std::is_same_v<T, double> || std::is_same_v<T, float>, "FFTW grids are double or float");

public:
    using Real = T;
    using Cplx = std::complex<T>;

    // Zeroed; throws std::bad_alloc when it does not fit.
    explicit RealGridT(const std::array<int, 3>& dims);
    // Not zeroed, for a caller that writes every sample before forward(): the pages are
    // first touched by its (parallel) writes instead of by one thread's memset.
    struct Uninitialized {};
    RealGridT(const std::array<int, 3>& dims, Uninitialized);
    // A grid whose samples live outside it, in `samples` (dims, x fastest, no padding, held
    // by the caller): forward() reads them (and may overwrite them), inverse() writes them;
    // the grid's own buffer holds the spectrum only, so the samples are never copied.
    // row() and operator() are not the samples then. Not zeroed.
    RealGridT(const std::array<int, 3>& dims, T* samples);

    const std::array<int, 3>& dims() const { return dims_; }
    std::size_t size() const { return std::size_t(dims_[0]) * dims_[1] * dims_[2]; }
    // Complex values per spectrum row (FFTW's half spectrum keeps kx = 0..nx/2).
    int half_x() const { return dims_[0] / 2 + 1; }

    bool external() const { return samples_ != nullptr; }

    T& operator()(int i, int j, int k) { return data_.get()[offset(j, k) + i]; }
    T operator()(int i, int j, int k) const { return data_.get()[offset(j, k) + i]; }
    T* row(int j, int k) { return data_.get() + offset(j, k); }
    const T* row(int j, int k) const { return data_.get() + offset(j, k); }
    // Spectrum row (ky, kz), half_x() values; meaningful between forward() and inverse().
    Cplx* spectrum_row(int ky, int kz) { return reinterpret_cast<Cplx*>(row(ky, kz)); }

    void forward();  // r2c: F(k) = sum_n f(n) exp(-2 pi i k.n / dims)
    void inverse();  // c2r, unnormalized: leaves size() times the samples

private:
    std::size_t offset(int j, int k) const { return (std::size_t(k) * dims_[1] + j) * std::size_t(2 * half_x()); }

    std::array<int, 3> dims_;
    std::unique_ptr<T, void (*)(void*)> data_;
    T* samples_ = nullptr;  // external samples, or nullptr: in place in data_
};

using RealGrid = RealGridT<double>;
using RealGridF = RealGridT<float>;

// Keeps a template parameter out of deduction, so that a lambda binds to the std::function
// parameters below once T is known from the grid.
template <class U>
struct NonDeduced {
    using type = U;
};

class Progress;
class ProgressSink;

// FFTW wisdom (docs/DESIGN.md §prefilter). Plans are made with FFTW_ESTIMATE, which uses wisdom where
// it has some for the size: the system's and the user's file below, read before the first
// plan of each precision. measure_fft() plans a grid's transforms (dims; samples: the external
// samples a grid will be given, whose alignment the plan is keyed by, or nullptr for in
// place) with FFTW_MEASURE on scratch arrays, which takes seconds to minutes once per size
// on a machine, and writes all wisdom of that precision to the user's file (atomically).
// Returns that file, or "" when it could not be saved (a warning to `sink`).
// The user's file: $XDG_CACHE_HOME/bccvol/fftw-wisdom-double|single ($HOME/.cache without
// XDG_CACHE_HOME); "" when neither is an absolute path.
std::string fft_wisdom_path(Precision p);
// Wisdom files are read by bccvol (read_small_file, at most this much) and handed to FFTW as
// text: whether FFTW took `text` as wisdom of precision p. Also the wisdom fuzzer's entry.
constexpr std::uint64_t kMaxWisdomBytes = 4 << 20;
bool import_fft_wisdom_text(Precision p, const std::string& text);
// Reads precision T's wisdom files, once a process, before its first plan; a file it ignores
// (damaged, unreadable, not a regular file) is one warning to `sink` (null: none), and the
// run goes on without it. cc_filter, bcc_filter and measure_fft call it with their sink, so
// it matters only to a caller that transforms a grid itself and has a sink to tell.
template <class T>
void load_fft_wisdom(ProgressSink* sink);
template <class T>
std::string measure_fft(const std::array<int, 3>& dims, const T* samples, ProgressSink* sink);
// The scratch bytes measure_fft holds while it plans.
template <class T>
std::size_t measure_fft_bytes(const std::array<int, 3>& dims, bool external);

// fn(ky, kz) for every spectrum row of a dims-sized grid, rows in parallel.
void for_each_spectrum_row(const std::array<int, 3>& dims, const std::function<void(int ky, int kz)>& fn);

// Filters a CC signal in the frequency domain: transform, fn(ky, kz, a, n) on each row with
// a[kx] = F(k), kx < n, transform back (normalized). Progress advances once per
// transform and once for the spectrum pass (3 in all).
template <class T>
using CcRowFilterT = std::function<void(int ky, int kz, std::complex<T>* a, int n)>;
using CcRowFilter = CcRowFilterT<double>;
template <class T>
void cc_filter(RealGridT<T>& g, const typename NonDeduced<CcRowFilterT<T>>::type& fn, Progress& progress);

}  // namespace bcc
