#include <bccvol/eval/reference_error.h>
#include <bccvol/functions/function.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/real_grid.h>
#include <bccvol/prefilter/bcc_dft.h>
#include <bccvol/util/progress.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/resample/least_squares.h>
#include <bccvol/resample/least_squares_separable.h>
#include <bccvol/resample/nyquist_zone.h>
#include <bccvol/util/error.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace bcc {

namespace {

std::string number(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
}

int ceil_int(double x) { return int(std::ceil(x)); }
int floor_int_(double x) { return int(std::floor(x)); }

// Fixed-size chunks summed in order: the same doubles for any thread count.
constexpr std::size_t kChunk = 1 << 14;

template <class F>
double deterministic_sum(std::size_t n, F&& term) {
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    std::vector<double> part(chunks, 0.0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t c = r.begin(); c != r.end(); ++c) {
            double s = 0;
            const std::size_t end = std::min(n, (c + 1) * kChunk);
            for (std::size_t i = c * kChunk; i < end; ++i) s += term(i);
            part[c] = s;
        }
    });
    double s = 0;
    for (double x : part) s += x;
    return s;
}

template <class F>
void parallel_each(std::size_t n, F&& f) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kChunk), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
    });
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
    return deterministic_sum(a.size(), [&](std::size_t i) { return a[i] * b[i]; });
}

}  // namespace

LeastSquaresProblem::LeastSquaresProblem(const Volume& scan, const Kernel& k, const LatticeSpec& target,
                                         const LeastSquaresOptions& o, const std::string& scan_name)
    : k_(&k), target_(target) {
    check_lattice(k, target, "the target");
    if (!scan.holds.is_samples())
        throw Error("least squares: '" + scan_name + "' holds coefficients for " + scan.holds.name() +
                    ", expected samples (the data to fit)");
    if (scan.spec.kind == LatticeKind::CC) check_covers(scan.spec, target, scan_name);
    if (o.margin && !(*o.margin >= 0 && std::isfinite(*o.margin)))
        throw UsageError("--margin: expected a world distance >= 0, given " + number(*o.margin));
    default_margin_ = !o.margin;
    margin_ = o.margin ? *o.margin : bcc::default_margin(k, target, scan.spec);
    region_ = inner_box(target.box, margin_);

    const Vec3 sstep = scan.spec.step();
    const auto sd = scan.spec.coset_dims();
    const int sp = scan.spec.pad;
    const double cstep = scan.spec.kind == LatticeKind::BCC ? 2.0 : 1.0;
    for (int c = 0; c < scan.spec.coset_count(); ++c) {
        PointGrid g;
        g.origin = scan.spec.sample_world(c, 0, 0, 0);
        int last[3];
        for (int a = 0; a < 3; ++a) {
            g.step[a] = cstep * sstep[a];
            // As reference_points: lattice-exact in index space, a face on a point keeps it.
            const double t0 = (region_.lo[a] - g.origin[a]) / g.step[a], t1 = (region_.hi[a] - g.origin[a]) / g.step[a];
            g.first[a] = std::max(-sp, ceil_int(t0 - 1e-9));
            last[a] = std::min(sd[a] - 1 + sp, floor_int_(t1 + 1e-9));
            g.dims[a] = std::max(0, last[a] - g.first[a] + 1);
        }
        const std::size_t n = std::size_t(g.dims[0]) * g.dims[1] * g.dims[2];
        if (n == 0) continue;
        g.value.resize(n);
        g.used.resize(n);
        std::size_t s = 0;
        for (int kk = 0; kk < g.dims[2]; ++kk)
            for (int jj = 0; jj < g.dims[1]; ++jj)
                for (int ii = 0; ii < g.dims[0]; ++ii, ++s) {
                    const float v = scan.at(c, g.first[0] + ii, g.first[1] + jj, g.first[2] + kk);
                    g.value[s] = v;
                    g.used[s] = !o.mask_above || v >= *o.mask_above;
                    used_points_ += g.used[s];
                }
        g.offset = slots_;
        slots_ += n;
        grids_.push_back(std::move(g));
    }
    if (used_points_ == 0)
        throw Error("least squares: no grid point of '" + scan_name + "' inside the target's box less the margin " +
                    number(margin_) + (o.mask_above ? " with a value >= the mask" : "") +
                    "; expected at least one (a smaller --margin?)");

    // Lattice coordinates of every grid index; then the pad that holds every tap of every
    // region point, so that no tap reaches the evaluator's clamp (the products would then
    // not be each other's transpose).
    const Vec3 tstep = target.step();
    const double R = k.support_radius;
    std::array<int, 3> tap_lo{0, 0, 0}, tap_hi{0, 0, 0};
    bool any = false;
    for (const PointGrid& g : grids_) {
        std::array<std::vector<double>, 3> lat;
        for (int a = 0; a < 3; ++a) {
            lat[a].resize(g.dims[a]);
            for (int n = 0; n < g.dims[a]; ++n)
                lat[a][n] = (g.origin[a] + double(g.first[a] + n) * g.step[a] - target.box.lo[a]) / tstep[a];
            const int lo = ceil_int(lat[a].front() - R) - 1, hi = floor_int_(lat[a].back() + R) + 1;
            tap_lo[a] = any ? std::min(tap_lo[a], lo) : lo;
            tap_hi[a] = any ? std::max(tap_hi[a], hi) : hi;
        }
        any = true;
        lat_.push_back(std::move(lat));
    }
    const auto td = target.coset_dims();
    int pad = target.pad;
    for (int a = 0; a < 3; ++a) {
        int lo = tap_lo[a], hi = tap_hi[a];
        if (target.kind == LatticeKind::BCC) {  // coset index of doubled-grid coordinate u: floor(u / 2)
            lo = floor_int_(lo / 2.0);
            hi = floor_int_(hi / 2.0);
        }
        pad = std::max({pad, -lo, hi - (td[a] - 1)});
    }
    target_.pad = pad;
    validate_spec(target_);
    unknowns_ = target_.stored_count();
    // A target denser than the source has more unknowns than the points that fix them: the
    // fit is underdetermined, and point sampling of the reconstruction is the conversion.
    if (sample_density(target) > sample_density(scan.spec) * (1 + 1e-9))
        throw Error("least squares: the target " + std::string(to_string(target.kind)) + " " + target.size_string() +
                    " is denser than '" + scan_name + "' (" + std::string(to_string(scan.spec.kind)) + " " +
                    scan.spec.size_string() + "): more unknowns than points; expected a coarser target, or --filter point");
}

namespace {

// The target's coset views as the taps address them (their data is not read).
void layout(const LatticeSpec& t, CosetView* cs) {
    for (int c = 0; c < 2; ++c) {
        cs[c].lo = -t.pad;
        cs[c].n = t.stored_dims();
        const auto d = t.coset_dims();
        for (int a = 0; a < 3; ++a) cs[c].hi[a] = d[a] - 1 + t.pad;
    }
}

}  // namespace

// Both products take each point's taps and weights from the kernel's transposed form
// (block_taps: the forward evaluator's weights, kernel.h), so they are each other's exact
// transpose up to rounding, in double throughout.
template <class Row>
void LeastSquaresProblem::for_rows(int g, int k, Row&& row) const {
    const PointGrid& G = grids_[g];
    const auto& lat = lat_[g];
    CosetView cs[2];
    layout(target_, cs);
    const BlockTaps taps = block_taps(*k_);
    const std::size_t T = std::size_t(taps.taps);
    thread_local std::vector<std::ptrdiff_t> tap;
    thread_local std::vector<double> weight;
    if (tap.size() < T * kTapBlock) tap.resize(T * kTapBlock), weight.resize(T * kTapBlock);
    double y[kTapBlock], z[kTapBlock];
    std::fill(z, z + kTapBlock, lat[2][k]);
    for (int j = 0; j < G.dims[1]; ++j) {
        std::fill(y, y + kTapBlock, lat[1][j]);
        const std::size_t first = (std::size_t(k) * G.dims[1] + j) * G.dims[0];
        for (int i0 = 0; i0 < G.dims[0]; i0 += int(kTapBlock)) {
            const std::size_t m = std::min<std::size_t>(kTapBlock, std::size_t(G.dims[0] - i0));
            taps(cs, lat[0].data() + i0, y, z, m, tap.data(), weight.data());
            row(first + std::size_t(i0), m, T, tap.data(), weight.data());
        }
    }
}

void LeastSquaresProblem::forward(const std::vector<double>& c, std::vector<double>& out) const {
    out.resize(slots_);
    for (int g = 0; g < int(grids_.size()); ++g) {
        const PointGrid& G = grids_[g];
        tbb::parallel_for(tbb::blocked_range<int>(0, G.dims[2], 1), [&](const tbb::blocked_range<int>& r) {
            for (int k = r.begin(); k != r.end(); ++k)
                for_rows(g, k, [&](std::size_t s0, std::size_t m, std::size_t T, const std::ptrdiff_t* tap, const double* w) {
                    double acc[kTapBlock] = {};
                    for (std::size_t t = 0; t < T; ++t)
                        for (std::size_t j = 0; j < m; ++j) acc[j] += w[t * kTapBlock + j] * c[tap[t * kTapBlock + j]];
                    for (std::size_t j = 0; j < m; ++j) out[G.offset + s0 + j] = G.used[s0 + j] ? acc[j] : 0.0;
                });
        });
    }
}

template <class Point>
void LeastSquaresProblem::sweep(Point&& point, double* sum) const {
    // Slabs of point rows (z) at least W lattice units thick, W beyond the taps' reach of
    // two points in one slab; the even slabs touch disjoint coefficients, then the odd ones:
    // each slab adds its points in order, so the sums do not depend on the threads. `sum`
    // (point's last argument) is summed per slab, then over the slabs in order.
    const double W = 2 * k_->support_radius + 2;
    double total = 0;
    for (int g = 0; g < int(grids_.size()); ++g) {
        const PointGrid& G = grids_[g];
        const auto& zl = lat_[g][2];
        std::vector<int> starts{0};
        for (int k = 1; k < G.dims[2]; ++k)
            if (zl[k] - zl[starts.back()] >= W) starts.push_back(k);
        starts.push_back(G.dims[2]);
        const int slabs = int(starts.size()) - 1;
        std::vector<double> part(std::size_t(std::max(0, slabs)), 0.0);
        for (int colour = 0; colour < 2; ++colour) {
            const int count = (slabs - colour + 1) / 2;
            tbb::parallel_for(tbb::blocked_range<int>(0, std::max(0, count), 1), [&](const tbb::blocked_range<int>& rr) {
                for (int q = rr.begin(); q != rr.end(); ++q) {
                    const int sl = 2 * q + colour;
                    double acc = 0;
                    for (int k = starts[sl]; k < starts[sl + 1]; ++k)
                        for_rows(g, k, [&](std::size_t s0, std::size_t m, std::size_t T, const std::ptrdiff_t* tap,
                                           const double* w) { point(G, s0, m, T, tap, w, acc); });
                    part[std::size_t(sl)] = acc;
                }
            });
        }
        for (double x : part) total += x;
    }
    if (sum) *sum = total;
}

void LeastSquaresProblem::adjoint(const std::vector<double>& r, std::vector<double>& out) const {
    out.assign(unknowns_, 0.0);
    sweep([&](const PointGrid& G, std::size_t s0, std::size_t m, std::size_t T, const std::ptrdiff_t* tap,
              const double* w, double&) {
        for (std::size_t j = 0; j < m; ++j) {
            const double v = G.used[s0 + j] ? r[G.offset + s0 + j] : 0.0;
            if (v == 0) continue;
            for (std::size_t t = 0; t < T; ++t) out[tap[t * kTapBlock + j]] += v * w[t * kTapBlock + j];
        }
    }, nullptr);
}

std::vector<double> LeastSquaresProblem::gram_diagonal() const {
    std::vector<double> out(unknowns_, 0.0);
    sweep([&](const PointGrid& G, std::size_t s0, std::size_t m, std::size_t T, const std::ptrdiff_t* tap,
              const double* w, double&) {
        for (std::size_t j = 0; j < m; ++j) {
            if (!G.used[s0 + j]) continue;
            for (std::size_t t = 0; t < T; ++t) out[tap[t * kTapBlock + j]] += w[t * kTapBlock + j] * w[t * kTapBlock + j];
        }
    }, nullptr);
    return out;
}

void LeastSquaresProblem::normal(const std::vector<double>& x, std::vector<double>& out, bool data, double* sse) const {
    out.assign(unknowns_, 0.0);
    sweep([&](const PointGrid& G, std::size_t s0, std::size_t m, std::size_t T, const std::ptrdiff_t* tap,
              const double* w, double& acc) {
        double v[kTapBlock] = {};
        for (std::size_t t = 0; t < T; ++t)
            for (std::size_t j = 0; j < m; ++j) v[j] += w[t * kTapBlock + j] * x[tap[t * kTapBlock + j]];
        for (std::size_t j = 0; j < m; ++j) {
            if (!G.used[s0 + j]) continue;
            const double e = data ? double(G.value[s0 + j]) - v[j] : v[j];
            acc += e * e;
            for (std::size_t t = 0; t < T; ++t) out[tap[t * kTapBlock + j]] += e * w[t * kTapBlock + j];
        }
    }, sse);
}

void LeastSquaresProblem::start(const std::vector<double>& x, std::vector<double>& diag, std::vector<double>& atb,
                                std::vector<double>& res) const {
    diag.assign(unknowns_, 0.0);
    atb.assign(unknowns_, 0.0);
    res.assign(unknowns_, 0.0);
    sweep([&](const PointGrid& G, std::size_t s0, std::size_t m, std::size_t T, const std::ptrdiff_t* tap,
              const double* w, double&) {
        double v[kTapBlock] = {};
        for (std::size_t t = 0; t < T; ++t)
            for (std::size_t j = 0; j < m; ++j) v[j] += w[t * kTapBlock + j] * x[tap[t * kTapBlock + j]];
        for (std::size_t j = 0; j < m; ++j) {
            if (!G.used[s0 + j]) continue;
            const double b = G.value[s0 + j], e = b - v[j];
            for (std::size_t t = 0; t < T; ++t) {
                const std::ptrdiff_t i = tap[t * kTapBlock + j];
                const double wt = w[t * kTapBlock + j];
                diag[i] += wt * wt;
                atb[i] += b * wt;
                res[i] += e * wt;
            }
        }
    }, nullptr);
}

std::vector<double> LeastSquaresProblem::data() const {
    std::vector<double> b(slots_, 0.0);
    for (const PointGrid& g : grids_)
        for (std::size_t s = 0; s < g.value.size(); ++s) b[g.offset + s] = g.used[s] ? g.value[s] : 0.0;
    return b;
}

std::vector<double> LeastSquaresProblem::flatten(const Volume& v) const {
    if (!(v.spec == target_)) throw Error("least squares: the initial coefficients are not on the problem's target");
    std::vector<double> c;
    c.reserve(unknowns_);
    for (int k = 0; k < target_.coset_count(); ++k) c.insert(c.end(), v.coset[k].begin(), v.coset[k].end());
    return c;
}

Volume LeastSquaresProblem::to_volume(const std::vector<double>& c) const {
    Volume v(target_);
    std::size_t s = 0;
    for (int k = 0; k < target_.coset_count(); ++k)
        for (float& x : v.coset[k]) x = float(c[s++]);
    return v;
}

namespace {

// A circulant's symbol over the stored array, in FFTW's half spectrum: CC one array,
// BCC a[k] = C(k) and b[k] = C(k + Mx e_x) as bcc_filter hands them out.
struct GramSymbol {
    std::vector<double> sym[2];
    double d_ref = 1;  // the circulant's diagonal: what the diagonal correction scales to
};

std::size_t half_index(const std::array<int, 3>& dims, int ky, int kz, int kx) {
    return (std::size_t(kz) * dims[1] + ky) * std::size_t(dims[0] / 2 + 1) + kx;
}

// g <- C^-1 g, C the circulant of symbol s (periodic over the grid), in single precision:
// a preconditioner needs no more, and the FFT is most of an iteration's cost.
void divide_by_symbol(LatticeKind kind, std::vector<RealGridF>& g, const GramSymbol& s, ProgressSink* sink) {
    using C = std::complex<float>;
    const auto dims = g[0].dims();
    // The caller's warnings and cancellation; its progress counts iterations, not transforms.
    DiagnosticsOf diagnostics(sink);
    Progress progress(&diagnostics, "least squares", 5);
    if (kind == LatticeKind::CC) {
        cc_filter(g[0], [&](int ky, int kz, C* a, int n) {
            for (int kx = 0; kx < n; ++kx) a[kx] /= float(s.sym[0][half_index(dims, ky, kz, kx)]);
        }, progress);
        return;
    }
    bcc_filter(g[0], g[1], [&](int ky, int kz, C* a, C* b, int n) {
        for (int kx = 0; kx < n; ++kx) {
            const std::size_t h = half_index(dims, ky, kz, kx);
            a[kx] /= float(s.sym[0][h]);
            b[kx] /= float(s.sym[1][h]);
        }
    }, progress);
}

// The preconditioner's periodic grid: the stored array's dims raised to the next size with
// no prime factor above 7, where FFTW is fastest (an odd prime like 29 costs it 2-3x).
std::array<int, 3> fft_dims(const std::array<int, 3>& d) {
    std::array<int, 3> out;
    for (int a = 0; a < 3; ++a) {
        int m = d[a];
        for (;; ++m) {
            int r = m;
            for (int f : {2, 3, 5, 7})
                while (r % f == 0) r /= f;
            if (r == 1) break;
        }
        out[a] = m;
    }
    return out;
}

// s <- the DFT of g, which holds a symmetric stencil (so the spectrum is real).
void record_symbol(LatticeKind kind, std::vector<RealGrid>& g, GramSymbol& s, ProgressSink* sink) {
    using C = std::complex<double>;
    const auto dims = g[0].dims();
    const std::size_t half = std::size_t(dims[0] / 2 + 1) * dims[1] * dims[2];
    DiagnosticsOf diagnostics(sink);
    Progress progress(&diagnostics, "least squares", 5);
    for (int c = 0; c < int(g.size()); ++c) s.sym[c].assign(half, 0.0);
    if (kind == LatticeKind::CC) {
        cc_filter(g[0], [&](int ky, int kz, C* a, int n) {
            for (int kx = 0; kx < n; ++kx) s.sym[0][half_index(dims, ky, kz, kx)] = a[kx].real();
        }, progress);
        return;
    }
    bcc_filter(g[0], g[1], [&](int ky, int kz, C* a, C* b, int n) {
        for (int kx = 0; kx < n; ++kx) {
            const std::size_t h = half_index(dims, ky, kz, kx);
            s.sym[0][h] = a[kx].real();
            s.sym[1][h] = b[kx].real();
        }
    }, progress);
}

// The symbol is raised to this fraction of its largest value. The interior of A^T A is the
// continuous Gram only on average: at about two points per unknown the scan aliases
// high-frequency coefficient patterns, so A^T A is larger there than the Gram says, and
// where the Gram nearly vanishes (bcc-tricubic's reaches 0) its inverse would amplify them
// without bound. 5e-2 measured best of 1e-8, 1e-2, 5e-2 over the BCC kernels on a CT head
// crop (docs/results/2026-12-25-least-squares.md).
constexpr double kSymbolFloor = 5e-2;

void floor_symbol(GramSymbol& s) {
    double top = 0;
    for (const auto& v : s.sym)
        for (double x : v) top = std::max(top, std::fabs(x));
    for (auto& v : s.sym)
        for (double& x : v) x = std::max(x, kSymbolFloor * top);
}

// The Gram of K's shifts on the target lattice, G(q) = integral of K(x) K(x - q) dx (the
// normal matrix's interior for points of uniform density, up to that density, which the
// diagonal correction's d_ref cancels), by a midpoint sum on a grid m to the lattice unit:
// the kernel sampled once, each q a shift of that array. Its DFT is the symbol.
GramSymbol continuous_gram(const LeastSquaresProblem& P, const std::array<int, 3>& dims, ProgressSink* sink) {
    const LatticeSpec& t = P.target();
    const bool bcc = t.kind == LatticeKind::BCC;
    const Kernel& k = P.kernel();
    const double R = k.support_radius;
    constexpr int m = 4;
    const int h = int(std::ceil(R * m));  // samples -h..h-1 per axis, at (j + 1/2) / m
    const int n = 2 * h;
    std::vector<double> kv(std::size_t(n) * n * n);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                kv[(std::size_t(z) * n + y) * n + x] =
                    k.value({(x - h + 0.5) / m, (y - h + 0.5) / m, (z - h + 0.5) / m});
    const int qr = int(std::floor(2 * R));  // |q_a| <= 2R
    auto gram_at = [&](int qx, int qy, int qz) {
        const int sx = qx * m, sy = qy * m, sz = qz * m;
        double sum = 0;
        for (int z = std::max(0, sz); z < std::min(n, n + sz); ++z)
            for (int y = std::max(0, sy); y < std::min(n, n + sy); ++y) {
                const double* a = &kv[(std::size_t(z) * n + y) * n];
                const double* b = &kv[(std::size_t(z - sz) * n + (y - sy)) * n];
                for (int x = std::max(0, sx); x < std::min(n, n + sx); ++x) sum += a[x] * b[x - sx];
            }
        return sum / (double(m) * m * m);
    };
    std::vector<RealGrid> grids;
    for (int c = 0; c < t.coset_count(); ++c) {
        grids.emplace_back(dims, RealGrid::Uninitialized{});
        for (int kk = 0; kk < dims[2]; ++kk)
            for (int j = 0; j < dims[1]; ++j)
                for (int i = 0; i < dims[0]; ++i) grids[c](i, j, kk) = 0;
    }
    auto wrap = [&](int d, int a) { return ((d % dims[a]) + dims[a]) % dims[a]; };
    GramSymbol s;
    // Every kernel is symmetric under axis reflections: one q per orbit, q >= 0.
    for (int qz = 0; qz <= qr; ++qz)
        for (int qy = 0; qy <= qr; ++qy)
            for (int qx = 0; qx <= qr; ++qx) {
                if (bcc && !((qx % 2 == qy % 2) && (qy % 2 == qz % 2))) continue;  // not a BCC point
                const double v = gram_at(qx, qy, qz);
                if (qx == 0 && qy == 0 && qz == 0) s.d_ref = v;
                if (v == 0) continue;
                const int c = bcc ? qx % 2 : 0;
                for (int fz = -1; fz <= 1; fz += 2)
                    for (int fy = -1; fy <= 1; fy += 2)
                        for (int fx = -1; fx <= 1; fx += 2) {
                            if ((fx < 0 && qx == 0) || (fy < 0 && qy == 0) || (fz < 0 && qz == 0)) continue;
                            const int ux = fx * qx, uy = fy * qy, uz = fz * qz;
                            // coset c's index of doubled point u: (u - c) / 2
                            const int ix = bcc ? (ux - c) / 2 - ((ux - c) < 0 && (ux - c) % 2 ? 1 : 0) : ux;
                            const int iy = bcc ? (uy - c) / 2 - ((uy - c) < 0 && (uy - c) % 2 ? 1 : 0) : uy;
                            const int iz = bcc ? (uz - c) / 2 - ((uz - c) < 0 && (uz - c) % 2 ? 1 : 0) : uz;
                            grids[c](wrap(ix, 0), wrap(iy, 1), wrap(iz, 2)) += v;
                        }
            }
    record_symbol(t.kind, grids, s, sink);
    floor_symbol(s);
    return s;
}

}  // namespace

LeastSquaresResult solve_least_squares(const LeastSquaresProblem& P, const Volume& initial, const LeastSquaresOptions& o) {
    // Memory, per unknown (docs/algorithms.md "Least squares"): CG's d, r, z, p and q = A^T A p
    // in double (40 B), c0 as given (float), the preconditioner's scale (float) and the pull's
    // class (a byte), and the preconditioner's FFT grid (8 B); nothing per point (the products
    // are fused: normal()). The start's diag and A^T b live only until the scale is known.
    const std::size_t n = P.unknowns();
    const LatticeSpec& t = P.target();
    if (!(initial.spec == t)) throw Error("least squares: the initial coefficients are not on the problem's target");
    std::vector<float> c0;
    c0.reserve(n);
    for (int k = 0; k < t.coset_count(); ++k) c0.insert(c0.end(), initial.coset[k].begin(), initial.coset[k].end());
    std::vector<double> d(c0.begin(), c0.end()), r;  // d holds c0 for the start, then the step from it
    double atb_norm = 0, dmax = 0;
    std::vector<unsigned char> weak(n);
    std::vector<float> scale_s(n);
    const GramSymbol gram =
        o.preconditioner == LeastSquaresOptions::Preconditioner::Jacobi ? GramSymbol{} : continuous_gram(P, fft_dims(t.stored_dims()), o.progress);
    const bool spectral = !gram.sym[0].empty();
    {
        std::vector<double> diag, atb;
        P.start(d, diag, atb, r);
        atb_norm = std::sqrt(dot(atb, atb));
        for (double x : diag) dmax = std::max(dmax, x);
        if (!(dmax > 0)) dmax = 1;
        for (std::size_t i = 0; i < n; ++i) {
            weak[i] = diag[i] < o.weak_below * dmax;
            const double lam = (weak[i] ? o.weak : o.floor) * dmax;
            scale_s[i] = float(std::sqrt((spectral ? gram.d_ref : 1.0) / (diag[i] + lam)));
        }
    }
    const double lam_weak = o.weak * dmax, lam_floor = o.floor * dmax;
    auto lam = [&](std::size_t i) { return weak[i] ? lam_weak : lam_floor; };
    std::fill(d.begin(), d.end(), 0.0);
    const auto dims = t.stored_dims();
    const std::size_t per = std::size_t(dims[0]) * dims[1] * dims[2];
    // The stored array sits at the grid's origin, zeros beyond it (restricted to the array,
    // C^-1 stays symmetric positive definite).
    const auto fdims = fft_dims(dims);
    std::vector<RealGridF> grid;
    if (spectral)
        for (int c = 0; c < t.coset_count(); ++c) grid.emplace_back(fdims, RealGridF::Uninitialized{});
    // z = S C^-1 S r, C the circulant with the symbol.
    auto precondition = [&](const std::vector<double>& r, std::vector<double>& z) {
        if (!spectral) {
            parallel_each(n, [&](std::size_t i) { z[i] = double(scale_s[i]) * scale_s[i] * r[i]; });
            return;
        }
        for (int c = 0; c < t.coset_count(); ++c)
            tbb::parallel_for(tbb::blocked_range<int>(0, fdims[2]), [&](const tbb::blocked_range<int>& rr) {
                for (int kk = rr.begin(); kk != rr.end(); ++kk)
                    for (int j = 0; j < fdims[1]; ++j) {
                        float* g = grid[c].row(j, kk);
                        if (kk >= dims[2] || j >= dims[1]) {
                            std::fill(g, g + fdims[0], 0.0f);
                            continue;
                        }
                        const std::size_t row = c * per + (std::size_t(kk) * dims[1] + j) * dims[0];
                        for (int i = 0; i < dims[0]; ++i) g[i] = float(scale_s[row + i] * r[row + i]);
                        std::fill(g + dims[0], g + fdims[0], 0.0f);
                    }
            });
        divide_by_symbol(t.kind, grid, gram, o.progress);
        for (int c = 0; c < t.coset_count(); ++c)
            tbb::parallel_for(tbb::blocked_range<int>(0, dims[2]), [&](const tbb::blocked_range<int>& rr) {
                for (int kk = rr.begin(); kk != rr.end(); ++kk)
                    for (int j = 0; j < dims[1]; ++j) {
                        const std::size_t row = c * per + (std::size_t(kk) * dims[1] + j) * dims[0];
                        const float* g = grid[c].row(j, kk);
                        for (int i = 0; i < dims[0]; ++i) z[row + i] = double(scale_s[row + i]) * g[i];
                    }
            });
    };

    LeastSquaresResult R;
    const double scale = atb_norm > 0 ? atb_norm : 1.0;
    double rnorm = std::sqrt(dot(r, r));  // r = A^T (b - A c0): the normal residual at d = 0
    R.initial_residual = rnorm / scale;
    std::vector<double> z(n), p(n), q(n);
    precondition(r, z);
    p = z;
    double rz = dot(r, z);
    int it = 0;
    Progress iterations(o.progress, "least squares", std::uint64_t(std::max(o.max_iterations, 1)));
    iterations.add(0);  // each add throws Cancelled when the caller asks
    while (rnorm > o.tolerance * scale && it < o.max_iterations) {
        P.normal(p, q, false);
        parallel_each(n, [&](std::size_t i) { q[i] += lam(i) * p[i]; });
        const double pq = dot(p, q);
        if (!(pq > 0)) break;
        const double alpha = rz / pq;
        parallel_each(n, [&](std::size_t i) {
            d[i] += alpha * p[i];
            r[i] -= alpha * q[i];
        });
        precondition(r, z);
        ++it;
        rnorm = std::sqrt(dot(r, r));
        const double rz_new = dot(r, z);
        const double beta = rz_new / rz;
        rz = rz_new;
        parallel_each(n, [&](std::size_t i) { p[i] = z[i] + beta * p[i]; });
        iterations.add(1);
    }
    // The recurrence drifts from the true residual by rounding: report the true one,
    // A^T (b - A (c0 + d)) - lambda d, at c = c0 + d (in p, free now).
    parallel_each(n, [&](std::size_t i) { p[i] = double(c0[i]) + d[i]; });
    double sse = 0;
    P.normal(p, r, true, &sse);
    parallel_each(n, [&](std::size_t i) { r[i] -= lam(i) * d[i]; });
    R.residual = std::sqrt(dot(r, r)) / scale;
    R.iterations = it;
    R.rmse = std::sqrt(sse / double(P.points()));
    R.exact = std::move(p);
    R.coefficients = P.to_volume(R.exact);
    return R;
}

namespace {

// K's default coefficients from samples on the target: the samples themselves where K
// interpolates, else K's default prefilter (as `bccvol prefilter` runs it).
void default_coefficients(Volume& v, const Kernel& k) {
    if (k.interpolating) return;
    PrefilterOptions po;
    po.epsilon = default_epsilon(k);
    po.precision = default_precision(k);
    const LatticeSpec spec = v.spec;
    prefilter(v, k, po);
    // The clamp boundary keeps the coefficients beyond the faces as padding (docs/DESIGN.md
    // §prefilter); the solve's unknowns are the target's own stored coefficients, so the start and
    // the prior are cut back to the target's pad.
    if (v.spec.pad == spec.pad) return;
    Volume c(spec);
    c.holds = v.holds;
    c.meta = v.meta;
    c.frame = v.frame;
    const auto d = spec.stored_dims();
    const int p = spec.pad;
    for (int cs = 0; cs < spec.coset_count(); ++cs)
        for (int kk = -p; kk < d[2] - p; ++kk)
            for (int j = -p; j < d[1] - p; ++j)
                for (int i = -p; i < d[0] - p; ++i) c.at(cs, i, j, kk) = v.at(cs, i, j, kk);
    v = std::move(c);
}

std::string box_text(const Box& b) {
    char t[200];
    std::snprintf(t, sizeof t, "[%g, %g] x [%g, %g] x [%g, %g]", b.lo[0], b.hi[0], b.lo[1], b.hi[1], b.lo[2], b.hi[2]);
    return t;
}

Volume finish(const LeastSquaresProblem& P, const Volume& initial, const Kernel& k, const LeastSquaresOptions& o,
              const std::string& chain, LeastSquaresSummary* summary) {
    LeastSquaresResult r = solve_least_squares(P, initial, o);
    Volume out = std::move(r.coefficients);
    out.frame = initial.frame;  // the scan's box coordinates, so its scanner map
    char t[400];
    std::snprintf(t, sizeof t, "least-squares for %s: region %s (margin %g%s%s), %llu points, normal residual %.3g after %d iterations, rmse %.9g",
                  k.name, box_text(P.region()).c_str(), P.margin(), P.default_margin() ? ", default" : "",
                  o.mask_above ? (", mask >= " + number(*o.mask_above)).c_str() : "", (unsigned long long)P.points(),
                  r.residual, r.iterations, r.rmse);
    out.holds = Holds::coefficients(k.name, LeastSquaresFit{r.residual, double(r.iterations)});
    out.meta["bccvol:filter"] = t;
    out.meta["bccvol:reconstruction"] = "least-squares coefficients for " + std::string(k.name);
    out.meta["bccvol:source"] = chain + " fitted by least squares for " + k.name + " on " + to_string(P.target().kind) +
                                " " + P.target().size_string();
    if (summary) {
        summary->margin = P.margin();
        summary->default_margin = P.default_margin();
        summary->region = P.region();
        summary->points = P.points();
        summary->pad = P.target().pad;
        summary->solve = std::move(r);
        summary->solve.coefficients = Volume();
    }
    return out;
}

}  // namespace

Volume least_squares_volume(const Volume& scan, const Kernel& source_kernel, const Kernel& k, const LatticeSpec& target,
                            const LeastSquaresOptions& o, const std::string& scan_name, LeastSquaresSummary* summary) {
    check_lattice(source_kernel, scan.spec, "'" + scan_name + "'");
    const LeastSquaresProblem P(scan, k, target, o, scan_name);
    ResampleOptions ro;
    ro.source_name = scan_name;
    auto it = scan.meta.find("bccvol:source");
    const std::string chain = it != scan.meta.end() ? it->second : std::string("volume");
    if (o.separable && P.grids().size() == 1 && separable_least_squares_applies(scan, k, target, bool(o.mask_above))) {
        // The exact Kronecker solve on the target as given (it folds the clamp in); the pull
        // toward the default coefficients: `floor` of the largest diagonal as one scalar (a
        // tensor kernel's bound of 1 puts it below points / unknowns), and `weak` axis by axis
        // on the coefficients each axis sees less than `weak_below` as well as its best seen one
        // (least_squares_separable.h), which holds the margin ring's coefficients near the
        // default ones (CT head: [-146445, 264545] without it, [-3465, 4752]).
        Volume prior = resample_volume(scan, source_kernel, target, ro);
        default_coefficients(prior, k);
        const PointGrid& g = P.grids()[0];
        std::array<int, 3> lo, hi;
        for (int a = 0; a < 3; ++a) lo[a] = g.first[a], hi[a] = g.first[a] + g.dims[a] - 1;
        const double lambda = o.floor * double(P.points()) / double(target.sample_count());
        SeparableLeastSquaresReport rep;
        Volume out = least_squares_separable(scan, k, target, lo, hi, &prior, lambda, &rep, o.weak, o.weak_below);
        out.frame = scan.frame;
        char t[400];
        std::snprintf(t, sizeof t, "least-squares for %s: region %s (margin %g%s), %llu points, normal residual %.3g, exact separable solve, rmse %.9g",
                      k.name, box_text(P.region()).c_str(), P.margin(), P.default_margin() ? ", default" : "",
                      (unsigned long long)P.points(), rep.relative_normal_residual, rep.residual_rms);
        out.holds = Holds::coefficients(k.name, LeastSquaresFit{rep.relative_normal_residual, 0.0});
        out.meta["bccvol:filter"] = t;
        out.meta["bccvol:reconstruction"] = "least-squares coefficients for " + std::string(k.name);
        out.meta["bccvol:source"] = chain + " fitted by least squares for " + k.name + " on " + to_string(target.kind) +
                                    " " + target.size_string();
        if (summary) {
            summary->margin = P.margin();
            summary->default_margin = P.default_margin();
            summary->region = P.region();
            summary->points = P.points();
            summary->pad = target.pad;
            summary->separable = true;
            summary->solve.residual = rep.relative_normal_residual;
            summary->solve.rmse = rep.residual_rms;
        }
        return out;
    }
    Volume initial = resample_volume(scan, source_kernel, P.target(), ro);
    default_coefficients(initial, k);
    return finish(P, initial, k, o, chain, summary);
}

Volume least_squares_function(const Function& f, const Kernel& k, const LatticeSpec& target, int dense,
                              const LeastSquaresOptions& o, LeastSquaresSummary* summary) {
    if (dense < 1) throw UsageError("--dense: expected an integer >= 1, given " + std::to_string(dense));
    LatticeSpec d;
    d.kind = LatticeKind::CC;
    d.box = target.box;
    const Vec3 h = target.step();
    const double cstep = target.kind == LatticeKind::BCC ? 2.0 : 1.0;
    for (int a = 0; a < 3; ++a)
        d.size[a] = int(std::lround(dense * (target.box.hi[a] - target.box.lo[a]) / (cstep * h[a]))) + 1;
    validate_spec(d);
    const Volume samples = resample_function(f, d);
    LeastSquaresOptions oo = o;
    if (!oo.margin) oo.margin = 0.0;
    const LeastSquaresProblem P(samples, k, target, oo, std::string(f.name) + " on cc " + d.size_string());
    Volume initial = resample_function(f, P.target());
    default_coefficients(initial, k);
    return finish(P, initial, k, oo, std::string(f.name) + " sampled on cc " + d.size_string(), summary);
}

}  // namespace bcc
