#include <bccvol/prefilter/bcc_dft.h>
#include <bccvol/resample/lowpass.h>
#include <bccvol/util/fftw_threads.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/progress.h>

#include <fftw3.h>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <new>
#include <thread>

namespace bcc {

namespace {

const double kPi = 3.14159265358979323846;

void require_memory(double bytes, const LatticeSpec& s) {
    bcc::require_memory(bytes, "low-pass " + s.size_string(), "its working copy in doubles");
}

struct FftwFree {
    void operator()(double* p) const { fftw_free(p); }
};

// Planning goes under a lock (and FFTW's own, made thread-safe here) because FFTW's
// planner is not reentrant; ESTIMATE leaves the data untouched.
fftw_plan dct_plan(const std::array<int, 3>& d, double* data, const std::array<fftw_r2r_kind, 3>& kind) {
    static std::mutex mutex;
    static const int threads = fftw_threads();
    std::lock_guard<std::mutex> lock(mutex);
    const long n = long(d[0]) * d[1] * d[2];
    const long hw = std::max(1u, std::thread::hardware_concurrency());
    if (threads) fftw_plan_with_nthreads(int(std::clamp(n / 32768, 1L, hw)));
    fftw_plan p = fftw_plan_r2r_3d(d[2], d[1], d[0], data, data, kind[2], kind[1], kind[0], FFTW_ESTIMATE);
    if (!p) throw std::bad_alloc();
    return p;
}

int largest_prime_factor(int n) {
    int f = 1;
    for (int p = 2; p * p <= n; ++p)
        while (n % p == 0) f = p, n /= p;
    return n > 1 ? std::max(f, n) : f;
}

using Plan = std::unique_ptr<std::remove_pointer_t<fftw_plan>, void (*)(fftw_plan)>;

LowpassStats lowpass_cc(Volume& v, const NyquistZone& zone, ProgressSink* sink) {
    const auto d = v.spec.stored_dims();
    const std::size_t n = std::size_t(d[0]) * d[1] * d[2];
    require_memory(8.0 * double(n), v.spec);
    std::unique_ptr<double, FftwFree> buf(static_cast<double*>(fftw_malloc(n * sizeof(double))));
    if (!buf) throw std::bad_alloc();
    double* g = buf.get();
    // Per axis the DCT of its even extension (lowpass.h): DCT-I (REDFT00, its own inverse)
    // or DCT-II there and DCT-III back (REDFT10, REDFT01).
    std::array<fftw_r2r_kind, 3> forward, backward;
    for (int a = 0; a < 3; ++a) {
        const bool half = lowpass_half_sample(d[a]);
        forward[a] = half ? FFTW_REDFT10 : FFTW_REDFT00;
        backward[a] = half ? FFTW_REDFT01 : FFTW_REDFT00;
    }
    const Plan there(dct_plan(d, g, forward), fftw_destroy_plan);
    const Plan back(backward == forward ? nullptr : dct_plan(d, g, backward), fftw_destroy_plan);
    Progress progress(sink, "low-pass", 4);
    const float* f = v.coset[0].data();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t s = r.begin(); s != r.end(); ++s) g[s] = f[s];
    });
    fftw_execute(there.get());
    progress.add(1);
    // Frequency k_a of n_a samples, k_a = 0..n_a-1, up to the source's own Nyquist
    // frequency: DCT-I xi_a = pi k_a / ((n_a - 1) h_a), there and back scaling by
    // 2(n_a - 1); DCT-II/III xi_a = pi k_a / (n_a h_a), scaling by 2 n_a.
    const Vec3 h = v.spec.step();
    double scale = 1;
    Vec3 dxi;
    for (int a = 0; a < 3; ++a) {
        const int period = lowpass_half_sample(d[a]) ? d[a] : d[a] - 1;
        scale *= 2.0 * period;
        dxi[a] = kPi / (period * h[a]);
    }
    tbb::combinable<std::uint64_t> removed(0);
    tbb::parallel_for(tbb::blocked_range<int>(0, d[1] * d[2]), [&](const tbb::blocked_range<int>& r) {
        for (int s = r.begin(); s != r.end(); ++s) {
            const int ky = s % d[1], kz = s / d[1];
            double* row = g + std::size_t(s) * d[0];
            for (int kx = 0; kx < d[0]; ++kx) {
                if (zone.contains({kx * dxi[0], ky * dxi[1], kz * dxi[2]})) {
                    row[kx] /= scale;
                } else {
                    row[kx] = 0;
                    ++removed.local();
                }
            }
        }
    });
    progress.add(1);
    fftw_execute(back ? back.get() : there.get());
    progress.add(1);
    float* out = v.coset[0].data();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t s = r.begin(); s != r.end(); ++s) out[s] = float(g[s]);
    });
    progress.add(1);
    return {n, removed.combine(std::plus<std::uint64_t>())};
}

// Reflects doubled-grid coordinate u into [lo, hi] (lo a primary, hi a secondary point:
// whole-sample mirrors at both ends, which map each coset onto itself).
int mirror(int u, int lo, int hi) {
    const int period = 2 * (hi - lo);
    int r = (u - lo) % period;
    if (r < 0) r += period;
    return lo + (r <= hi - lo ? r : period - r);
}

// The whole-sample even extension of a BCC volume over its stored samples, mirrored at the
// first (primary) and the last (secondary) sample of every axis, is periodic with 2M-1
// samples per coset and axis (M the stored coset dims): the grids hold exactly one period,
// (M-1)/2 samples before the data and the rest after, so the two-coset DFT of them is the
// extension's own and opposite faces never meet.
LowpassStats lowpass_bcc(Volume& v, const NyquistZone& zone, ProgressSink* sink) {
    const int p = v.spec.pad;
    const auto sd = v.spec.stored_dims();
    std::array<int, 3> ed, e, ulo, uhi;
    for (int a = 0; a < 3; ++a) {
        ed[a] = 2 * sd[a] - 1;
        e[a] = (sd[a] - 1) / 2;
        ulo[a] = -2 * p;
        uhi[a] = 2 * (sd[a] - 1 - p) + 1;
    }
    require_memory(2 * 8.2 * double(ed[0]) * ed[1] * ed[2], v.spec);
    Progress progress(sink, "low-pass", 7);
    std::vector<RealGrid> g;
    for (int c = 0; c < 2; ++c) g.emplace_back(ed);
    const CosetView cs[2] = {v.view(0), v.view(1)};
    for (int c = 0; c < 2; ++c)
        tbb::parallel_for(tbb::blocked_range<int>(0, ed[1] * ed[2]), [&](const tbb::blocked_range<int>& r) {
            for (int s = r.begin(); s != r.end(); ++s) {
                const int j = s % ed[1] - p - e[1], k = s / ed[1] - p - e[2];
                double* row = g[c].row(s % ed[1], s / ed[1]);
                const int mv = mirror(2 * j + c, ulo[1], uhi[1]), mw = mirror(2 * k + c, ulo[2], uhi[2]);
                for (int x = 0; x < ed[0]; ++x)
                    row[x] = bcc_fetch(cs, mirror(2 * (x - p - e[0]) + c, ulo[0], uhi[0]), mv, mw);
            }
        });
    progress.add(1);
    // Coset-grid frequency k (period M = ed) is the doubled-grid frequency t_a = k_a / M_a
    // in lattice units (nyquist_zone.h); bcc_filter's second row is k + M_x e_x. Each is
    // taken to its representative in the source's own zone before the mask is asked.
    const Vec3 h = v.spec.step();
    auto keep = [&](const Vec3& t) {
        const Vec3 r = reduce_to_bcc_zone(t);
        return zone.contains({kPi * r[0] / h[0], kPi * r[1] / h[1], kPi * r[2] / h[2]});
    };
    tbb::combinable<std::uint64_t> removed(0);
    bcc_filter(g[0], g[1], [&](int ky, int kz, Complex* a, Complex* b, int n) {
        const double ty = double(ky) / ed[1], tz = double(kz) / ed[2];
        for (int kx = 0; kx < n; ++kx) {
            const double tx = double(kx) / ed[0];
            if (!keep({tx, ty, tz})) a[kx] = 0, ++removed.local();
            if (!keep({tx + 1, ty, tz})) b[kx] = 0, ++removed.local();
        }
    }, progress);
    for (int c = 0; c < 2; ++c)
        tbb::parallel_for(tbb::blocked_range<int>(0, sd[1] * sd[2]), [&](const tbb::blocked_range<int>& r) {
            for (int s = r.begin(); s != r.end(); ++s) {
                const int j = s % sd[1], k = s / sd[1];
                const double* row = g[c].row(j + e[1], k + e[2]) + e[0];
                float* out = v.coset[c].data() + std::size_t(s) * sd[0];
                for (int x = 0; x < sd[0]; ++x) out[x] = float(row[x]);
            }
        });
    progress.add(1);
    return {2 * std::uint64_t(ed[0] / 2 + 1) * ed[1] * ed[2], removed.combine(std::plus<std::uint64_t>())};
}

}  // namespace

bool lowpass_half_sample(int n) {
    // FFTW computes REDFT00 of n through a real DFT of n - 1 and REDFT10/01 through one of
    // n; a large prime factor costs (Rader, Bluestein) a multiple of a smooth size.
    return n < 2 || largest_prime_factor(n) < largest_prime_factor(n - 1);
}

LowpassStats lowpass(Volume& v, const NyquistZone& zone, ProgressSink* sink) {
    return v.spec.kind == LatticeKind::CC ? lowpass_cc(v, zone, sink) : lowpass_bcc(v, zone, sink);
}

}  // namespace bcc
