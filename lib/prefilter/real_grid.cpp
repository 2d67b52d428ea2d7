#include <bccvol/prefilter/real_grid.h>
#include <bccvol/util/fftw_threads.h>
#include <bccvol/util/progress.h>

#include <fftw3.h>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/input_file.h>
#include <bccvol/util/echo.h>
#include <bccvol/util/error.h>
#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <thread>
#include <sys/stat.h>
#include <tuple>
#include <unistd.h>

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
    static constexpr const char* name = "double";
    static constexpr const char* system_wisdom = "/etc/fftw/wisdom";
    static int import_wisdom_text(const char* text) { return fftw_import_wisdom_from_string(text); }
    static int export_wisdom(const char* path) { return fftw_export_wisdom_to_filename(path); }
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
    static constexpr const char* name = "single";
    static constexpr const char* system_wisdom = "/etc/fftw/wisdomf";
    static int import_wisdom_text(const char* text) { return fftwf_import_wisdom_from_string(text); }
    static int export_wisdom(const char* path) { return fftwf_export_wisdom_to_filename(path); }
};

// Owns one precision's cached plans: destroyed at exit, before FFTW's threads are cleaned up
// (its constructor calls fftw_threads() or fftwf_threads(), so it is the younger static and
// goes first).
// Also reads the wisdom (docs/DESIGN.md §prefilter) before the first plan: the system's
// (/etc/fftw/wisdom, /etc/fftw/wisdomf: Debian's fftw-wisdom tool writes them), then the
// user's file that measure_fft() adds to. ESTIMATE planning takes a measured plan from
// wisdom where one matches, at no planning cost. What it went on without is a warning to the
// sink of the step that made the first plan: once a process, as the reading is.
template <class T>
struct PlanCache {
    using F = Fftw<T>;
    std::map<std::tuple<int, int, int, bool, bool, int>, typename F::Plan> plans;
    int threads = F::init_threads();
    std::mutex mutex;  // FFTW's planner and the map
    explicit PlanCache(ProgressSink* sink) {
        import_wisdom_file(F::system_wisdom, sink);
        import_wisdom_file(fft_wisdom_path(std::is_same_v<T, float> ? Precision::Single : Precision::Double), sink);
    }
    // Read by bccvol, not by FFTW's fopen (issue 17): a FIFO or a link to /dev/zero in the
    // cache is one warning at once, and the rest of the run goes on without that wisdom.
    static void import_wisdom_file(const std::string& path, ProgressSink* sink) {
        if (path.empty() || access(path.c_str(), F_OK) != 0) return;
        std::string text;
        try {
            text = read_small_file(path, kMaxWisdomBytes, "FFTW wisdom");
        } catch (const Error& e) {
            if (sink) sink->warning("ignored FFTW wisdom: " + echo(e.what(), 400));
            return;
        }
        if (!import_fft_wisdom_text(std::is_same_v<T, float> ? Precision::Single : Precision::Double, text) && sink)
            sink->warning("ignored '" + echo(path, 400) + "': expected FFTW " + F::name +
                           "-precision wisdom (delete it, or remake it with prefilter --fft-plan measure)");
    }
    ~PlanCache() {
        for (auto& entry : plans) F::destroy(entry.second);
    }
};

// The first call's sink gets the wisdom warnings (the later calls' sinks are not used).
template <class T>
PlanCache<T>& plan_cache(ProgressSink* sink = nullptr) {
    static PlanCache<T> cache(sink);
    return cache;
}

// Threads only pay off on large grids (tests and tiny volumes stay on one). Wisdom is kept
// per thread count, so measuring and planning must agree on it.
int threads_for(const std::array<int, 3>& d) {
    const long n = long(d[0]) * d[1] * d[2];
    const long hw = std::max(1u, std::thread::hardware_concurrency());
    return int(std::clamp(n / 32768, 1L, hw));
}

constexpr unsigned kPlanFlags = FFTW_DESTROY_INPUT;  // the samples are not needed after forward()

// FFTW's planner is not thread-safe and planning costs more than small transforms, so
// plans are made once per (size, direction, layout) under one lock and executed on any grid
// of that size: fftw_malloc gives every spectrum the alignment the plan was made for, and
// external samples (in place = false) are keyed by their own alignment, which FFTW's
// new-array execute requires to match the plan's.
template <class T>
typename Fftw<T>::Plan plan_for(const std::array<int, 3>& d, bool forward, T* samples, T* spectrum) {
    using F = Fftw<T>;
    PlanCache<T>& cache = plan_cache<T>();
    auto& plans = cache.plans;
    std::lock_guard<std::mutex> lock(cache.mutex);
    const bool in_place = samples == spectrum;
    auto key = std::make_tuple(d[0], d[1], d[2], forward, in_place, F::alignment_of(samples));
    auto it = plans.find(key);
    if (it != plans.end()) return it->second;
    if (cache.threads) F::plan_with_nthreads(threads_for(d));
    // FFTW's dims are slowest first; ESTIMATE planning leaves the data untouched.
    auto* spec = reinterpret_cast<typename F::Cplx*>(spectrum);
    typename F::Plan p = forward ? F::r2c(d, samples, spec, FFTW_ESTIMATE | kPlanFlags)
                                 : F::c2r(d, spec, samples, FFTW_ESTIMATE | kPlanFlags);
    if (!p) throw std::bad_alloc();
    plans.emplace(key, p);
    return p;
}

// A grid's buffer: FFTW's alignment, and transparent huge pages asked for where the kernel
// gives them on request (Debian's default THP mode is madvise): a large grid is touched
// once per 2 MiB instead of once per 4 KiB page, which made page faults a tenth of a
// prefilter's time (docs/results/2026-12-19-prefilter.md).
template <class T>
T* allocate_grid(std::size_t n) {
    T* p = static_cast<T*>(Fftw<T>::malloc(n * sizeof(T)));
    if (!p) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T), huge = std::size_t(2) << 20;
    if (bytes >= 4 * huge) {
        const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
        const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
        if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // a hint only
    }
    return p;
}

}  // namespace

template <class T>
RealGridT<T>::RealGridT(const std::array<int, 3>& dims, Uninitialized) : dims_(dims), data_(nullptr, Fftw<T>::free) {
    data_.reset(allocate_grid<T>(std::size_t(2 * half_x()) * dims_[1] * dims_[2]));
}

template <class T>
RealGridT<T>::RealGridT(const std::array<int, 3>& dims) : RealGridT(dims, Uninitialized{}) {
    std::memset(data_.get(), 0, std::size_t(2 * half_x()) * dims_[1] * dims_[2] * sizeof(T));
}

template <class T>
RealGridT<T>::RealGridT(const std::array<int, 3>& dims, T* samples)
    : dims_(dims), data_(nullptr, Fftw<T>::free), samples_(samples) {
    data_.reset(allocate_grid<T>(std::size_t(2 * half_x()) * dims_[1] * dims_[2]));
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

namespace {

// Whether `text` has the shape fftw(f)_export_wisdom writes: "(fftw-3.3.10 fftw_wisdom #x.. x4"
// then entries "(solver reg_id #xL #xU #xT #x.. x4)" and ")". FFTW's own parser asserts
// (abort) on a flag wider than its bit-field (planner.c: CK(flags.u == u); the wisdom fuzzer
// found it), so bccvol checks the widths first: l and u 20 bits, the time limit 9.
bool wisdom_shape(const std::string& text) {
    std::size_t i = 0;
    auto ws = [&] {
        while (i < text.size() && std::isspace((unsigned char)text[i])) ++i;
    };
    auto word = [&] {
        ws();
        const std::size_t b = i;
        while (i < text.size() && !std::isspace((unsigned char)text[i]) && text[i] != '(' && text[i] != ')') ++i;
        return text.substr(b, i - b);
    };
    auto hex = [&](std::uint64_t most) {
        const std::string w = word();
        if (w.size() < 3 || w.size() > 10 || w[0] != '#' || w[1] != 'x') return false;
        std::uint64_t v = 0;
        for (std::size_t k = 2; k < w.size(); ++k) {
            if (!std::isxdigit((unsigned char)w[k])) return false;
            v = v * 16 + std::uint64_t(std::isdigit((unsigned char)w[k]) ? w[k] - '0' : std::tolower(w[k]) - 'a' + 10);
        }
        return v <= most;
    };
    auto open = [&] {
        ws();
        return i < text.size() && text[i++] == '(';
    };
    constexpr std::uint64_t kWord = 0xffffffffu;
    if (!open() || word().rfind("fftw", 0) != 0 || word().find("wisdom") == std::string::npos) return false;
    for (int k = 0; k < 4; ++k)
        if (!hex(kWord)) return false;
    for (;;) {
        ws();
        if (i < text.size() && text[i] == ')') {
            ++i;
            ws();
            return i == text.size();
        }
        if (!open() || word().empty()) return false;
        const std::string id = word();
        if (id.empty() || id.size() > 9 || id.find_first_not_of("-0123456789") != std::string::npos) return false;
        if (!hex(0xfffff) || !hex(0xfffff) || !hex(0x1ff)) return false;
        for (int k = 0; k < 4; ++k)
            if (!hex(kWord)) return false;
        ws();
        if (i >= text.size() || text[i++] != ')') return false;
    }
}

}  // namespace

bool import_fft_wisdom_text(Precision p, const std::string& text) {
    // FFTW reads up to the first NUL: text with one inside is not what the file says.
    if (text.empty() || text.find('\0') != std::string::npos || !wisdom_shape(text)) return false;
    // FFTW's wisdom names the planner's solvers by a hash that its threads change: initialised
    // here as the plan cache does before it imports, so that whether a text is taken never
    // depends on what ran before in the process (the prefilter's planning or not).
    return p == Precision::Single ? (Fftw<float>::init_threads(), Fftw<float>::import_wisdom_text(text.c_str()) != 0)
                                  : (Fftw<double>::init_threads(), Fftw<double>::import_wisdom_text(text.c_str()) != 0);
}

std::string fft_wisdom_path(Precision p) {
    std::string base;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg == '/')
        base = xdg;
    else if (const char* home = std::getenv("HOME"); home && *home == '/')
        base = std::string(home) + "/.cache";
    else
        return "";
    return base + "/bccvol/fftw-wisdom-" + to_string(p);
}

template <class T>
std::size_t measure_fft_bytes(const std::array<int, 3>& dims, bool external) {
    const std::size_t spectrum = std::size_t(2 * (dims[0] / 2 + 1)) * dims[1] * dims[2] * sizeof(T);
    return spectrum + (external ? std::size_t(dims[0]) * dims[1] * dims[2] * sizeof(T) + 64 : 0);
}

template <class T>
std::string measure_fft(const std::array<int, 3>& d, const T* samples, ProgressSink* sink) {
    using F = Fftw<T>;
    PlanCache<T>& cache = plan_cache<T>(sink);
    {
        std::lock_guard<std::mutex> lock(cache.mutex);
        // Scratch arrays of the grid's layout, the external samples at their own alignment
        // (FFTW keys plans, and wisdom, by it): MEASURE overwrites what it plans on.
        const std::size_t n_spec = std::size_t(2 * (d[0] / 2 + 1)) * d[1] * d[2];
        std::unique_ptr<T, void (*)(void*)> spec(allocate_grid<T>(n_spec), F::free);
        std::unique_ptr<T, void (*)(void*)> ext(nullptr, F::free);
        T* x = spec.get();
        if (samples) {
            const std::size_t n = std::size_t(d[0]) * d[1] * d[2];
            ext.reset(allocate_grid<T>(n + 64 / sizeof(T)));
            x = ext.get() + F::alignment_of(const_cast<T*>(samples)) / sizeof(T);
        }
        if (cache.threads) F::plan_with_nthreads(threads_for(d));
        auto* c = reinterpret_cast<typename F::Cplx*>(spec.get());
        for (typename F::Plan p : {F::r2c(d, x, c, FFTW_MEASURE | kPlanFlags), F::c2r(d, c, x, FFTW_MEASURE | kPlanFlags)}) {
            if (!p) throw std::bad_alloc();
            F::destroy(p);  // its wisdom stays
        }
    }
    // Saved for later runs; a failure costs them the measurement only, so it warns.
    const std::string path = fft_wisdom_path(std::is_same_v<T, float> ? Precision::Single : Precision::Double);
    try {
        if (path.empty()) throw Error("no $XDG_CACHE_HOME or $HOME to keep it in");
        // The folders; the first that cannot be made names the reason (a read-only mount is
        // EROFS, not the ENOENT the write would report).
        for (std::size_t at = path.find('/', 1); at != std::string::npos; at = path.find('/', at + 1)) {
            const std::string folder = path.substr(0, at);
            if (mkdir(folder.c_str(), 0755) != 0 && errno != EEXIST)
                throw Error("cannot make the folder '" + folder + "': " + std::strerror(errno));
        }
        AtomicFile out(path);
        std::lock_guard<std::mutex> lock(cache.mutex);
        if (!F::export_wisdom(out.path().c_str())) throw Error("cannot write '" + out.path() + "'");
        out.commit();
    } catch (const Error& e) {
        if (sink) sink->warning(std::string("FFTW wisdom not saved: ") + e.what());
        return "";
    }
    return path;
}

template std::size_t measure_fft_bytes<double>(const std::array<int, 3>&, bool);
template std::size_t measure_fft_bytes<float>(const std::array<int, 3>&, bool);
template std::string measure_fft<double>(const std::array<int, 3>&, const double*, ProgressSink*);
template std::string measure_fft<float>(const std::array<int, 3>&, const float*, ProgressSink*);

template <class T>
void load_fft_wisdom(ProgressSink* sink) {
    plan_cache<T>(sink);
}
template void load_fft_wisdom<double>(ProgressSink*);
template void load_fft_wisdom<float>(ProgressSink*);

void for_each_spectrum_row(const std::array<int, 3>& dims, const std::function<void(int, int)>& fn) {
    const int ny = dims[1];
    tbb::parallel_for(tbb::blocked_range<int>(0, ny * dims[2]), [&](const tbb::blocked_range<int>& r) {
        for (int s = r.begin(); s != r.end(); ++s) fn(s % ny, s / ny);
    });
}

template <class T>
void cc_filter(RealGridT<T>& g, const typename NonDeduced<CcRowFilterT<T>>::type& fn, Progress& progress) {
    load_fft_wisdom<T>(progress.sink());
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
