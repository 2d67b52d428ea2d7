#include <bccvol/prefilter/bcc_dft.h>
#include <bccvol/prefilter/bcc_shear.h>
#include <bccvol/prefilter/kernel_spectrum.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/quasi_filter.h>
#include <bccvol/prefilter/recursive_bspline.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/progress.h>

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <limits>
#include <type_traits>

namespace bcc {

const char* to_string(Method m) { return m == Method::Quasi ? "quasi" : "fft"; }

Method parse_method(const std::string& s) {
    if (s == "fft") return Method::Fft;
    if (s == "quasi") return Method::Quasi;
    throw UsageError("unknown method '" + s + "' (expected fft or quasi)");
}

bool extends_samples(Boundary b) { return b == Boundary::Reflect || b == Boundary::Clamp; }

int coefficient_reach(const Kernel& k) {
    const double per_coset = k.lattice == LatticeKind::BCC ? 2.0 : 1.0;
    return int(std::ceil(k.support_radius / per_coset));
}

int prefilter_extension(const Kernel& k) { return coefficient_reach(k) + 8; }

namespace {

// Zeroed storage for s carrying everything else v has (what it holds, provenance, world frame,
// stored type): the extended and cropped copies are the same volume with other padding.
Volume same_state(const Volume& v, const LatticeSpec& s) {
    Volume out(s);
    out.holds = v.holds;
    out.meta = v.meta;
    out.frame = v.frame;
    out.stored = v.stored;
    return out;
}

}  // namespace

Volume extended(const Volume& src, int extra, Boundary how) {
    // Mirrored (an even extension: values the data hold, never beyond their range), not
    // reflected through the edge (2 f(e) - f(e + t), which continues a linear trend): on the CT
    // head a cut through bone at the bottom face went that way to values 390 HU below the
    // scan's minimum, and the round trip's RMSE grew 5% (docs/results/2026-12-25-faces.md).
    if (!extends_samples(how)) throw Error(std::string("extended: expected reflect or clamp, given ") + to_string(how));
    LatticeSpec s = src.spec;
    s.pad += extra;
    Volume out = same_state(src, s);
    const auto d = s.stored_dims();
    const int p = s.pad;
    const bool mirror = how == Boundary::Reflect;
    const bool bcc = s.kind == LatticeKind::BCC;
    const int m = bcc ? 2 : 1, sp = src.spec.pad;
    const auto cd = src.spec.coset_dims();
    for (int c = 0; c < s.coset_count(); ++c) {
        const CosetView v = src.view(c);
        const int off = bcc ? c : 0;
        // Index i of coset c on axis a is doubled-grid coordinate m i + c; reflected about the
        // outermost planes lo and hi of either coset (period 2 (hi - lo)), its parity, and so
        // its coset, stays. Clamp: the view clamps per coset.
        auto reflect = [&](int i, int a) {
            if (!mirror) return i;
            const int lo = -m * sp, hi = m * (cd[a] - 1 + sp) + (bcc ? 1 : 0), period = 2 * (hi - lo);
            if (period == 0) return lo;  // one CC sample across: it is the whole axis
            int r = ((m * i + off - lo) % period + period) % period;
            if (r > hi - lo) r = period - r;
            return (lo + r - off) / m;
        };
        tbb::parallel_for(tbb::blocked_range<int>(-p, d[2] - p), [&](const tbb::blocked_range<int>& r) {
            for (int k = r.begin(); k != r.end(); ++k)
                for (int j = -p; j < d[1] - p; ++j)
                    for (int i = -p; i < d[0] - p; ++i)
                        out.at(c, i, j, k) = float(v(reflect(i, 0), reflect(j, 1), reflect(k, 2)));
        });
    }
    return out;
}

namespace {

// The inner `pad` samples of padding of w, whose padding is at least that.
Volume cropped(const Volume& w, int pad) {
    LatticeSpec s = w.spec;
    s.pad = pad;
    Volume out = same_state(w, s);
    const auto d = s.stored_dims();
    for (int c = 0; c < s.coset_count(); ++c)
        tbb::parallel_for(tbb::blocked_range<int>(-pad, d[2] - pad), [&](const tbb::blocked_range<int>& r) {
            for (int k = r.begin(); k != r.end(); ++k)
                for (int j = -pad; j < d[1] - pad; ++j)
                    for (int i = -pad; i < d[0] - pad; ++i) out.at(c, i, j, k) = w.at(c, i, j, k);
        });
    return out;
}

}  // namespace

namespace {

const double kZeroThreshold = 1e-8;  // relative to |G_e(0)|

// The stabilized inverse filter at one frequency: G_e / (G_e^2 + lambda), G real.
struct Inverse {
    double eps_g0, lambda;
    double g_e(double g) const { return g + eps_g0; }
    double operator()(double g) const {
        const double ge = g_e(g);
        return ge / (ge * ge + lambda);
    }
};

Inverse inverse_for(const KernelSpectrum& s, const PrefilterOptions& o) { return {o.epsilon * s.dc(), o.lambda}; }

// Weight of frequency index f in [0, n/2], standing for itself and its reflection n - f.
double orbit_weight(int f, int n) { return (f == 0 || 2 * f == n) ? 1.0 : 2.0; }

// Visits one frequency of every orbit of the axis reflections (G is even in each xi_a) as
// fn(local, fx, fy, fz, G, weight), the weight counting the orbit, local the thread's
// element of `locals` (looked up once a row: a lookup per frequency cost as much as the
// rest of the pass). BCC: each coset frequency k stands for xi = k and xi = k + Mx e_x; a
// reflection maps that pair onto the pair of the reflected k (the two swapped), so the
// weights hold for both.
template <class Local, class Fn>
void for_each_frequency(const KernelSpectrum& s, LatticeKind kind, const std::array<int, 3>& n,
                        tbb::combinable<Local>& locals, Fn&& fn) {
    const std::array<int, 3> half{n[0] / 2 + 1, n[1] / 2 + 1, n[2] / 2 + 1};
    for_each_spectrum_row(half, [&](int ky, int kz) {
        Local& local = locals.local();
        const KernelSpectrum::Row row = s.row(ky, kz);
        const double wyz = orbit_weight(ky, n[1]) * orbit_weight(kz, n[2]);
        for (int kx = 0; kx < half[0]; ++kx) {
            const double w = wyz * orbit_weight(kx, n[0]);
            fn(local, kx, ky, kz, row(kx), w);
            if (kind == LatticeKind::BCC) fn(local, kx + n[0], ky, kz, row(kx + n[0]), w);
        }
    });
}

// Ties go to the lowest frequency, so that where a minimum is reported does not depend
// on the order the threads ran in.
void take_min(double x, const std::array<int, 3>& at, double& m, std::array<int, 3>& m_at) {
    if (x < m || (x == m && at < m_at)) m = x, m_at = at;
}

struct Accumulator {
    double min_g = std::numeric_limits<double>::infinity(), max_g = 0;
    double min_eff = std::numeric_limits<double>::infinity(), max_eff = 0;
    double max_gain = 0, sum_gain2 = 0, weight = 0;
    std::array<int, 3> min_g_at{0, 0, 0}, min_eff_at{0, 0, 0};
    void merge(const Accumulator& o) {
        take_min(o.min_g, o.min_g_at, min_g, min_g_at);
        take_min(o.min_eff, o.min_eff_at, min_eff, min_eff_at);
        max_g = std::max(max_g, o.max_g);
        max_eff = std::max(max_eff, o.max_eff);
        max_gain = std::max(max_gain, o.max_gain);
        sum_gain2 += o.sum_gain2;
        weight += o.weight;
    }
};

std::string num(double x, const char* fmt = "%.6g") {
    char b[40];
    std::snprintf(b, sizeof b, fmt, x);
    return b;
}

// The filter itself, once the options and the spectrum have been checked, in the grids'
// precision. G and the inverse filter are double; each complex value is scaled by the
// inverse rounded to T.
template <class T>
void apply(const Kernel& k, const SpectrumStats& st, const PrefilterOptions& o, std::vector<RealGridT<T>>& cosets) {
    using C = std::complex<T>;
    if (o.boundary == Boundary::Mirror) {
        Progress progress(o.progress, "prefilter", 1);
        cubic_bspline_prefilter_mirror(cosets[0]);
        progress.add(1);
        return;
    }
    const KernelSpectrum spec(k, st.period);
    const Inverse inv = inverse_for(spec, o);
    if (k.lattice == LatticeKind::CC) {
        Progress progress(o.progress, "prefilter", 3);
        cc_filter(cosets[0], [&](int ky, int kz, C* a, int n) {
            const KernelSpectrum::Row row = spec.row(ky, kz);
            for (int kx = 0; kx < n; ++kx) a[kx] *= T(inv(row(kx)));
        }, progress);
        return;
    }
    Progress progress(o.progress, "prefilter", 5);
    const int mx = cosets[0].dims()[0];
    bcc_filter(cosets[0], cosets[1], [&](int ky, int kz, C* a, C* b, int n) {
        const KernelSpectrum::Row row = spec.row(ky, kz);
        for (int kx = 0; kx < n; ++kx) {
            a[kx] *= T(inv(row(kx)));
            b[kx] *= T(inv(row(kx + mx)));
        }
    }, progress);
}

// The BCC filter on the sheared grid (bcc_shear.h): one even-length real FFT each way.
template <class T>
void apply_sheared(const Kernel& k, const SpectrumStats& st, const PrefilterOptions& o, const BccShear& sh, Volume& v) {
    using C = std::complex<T>;
    const KernelSpectrum spec(k, st.period);
    const Inverse inv = inverse_for(spec, o);
    const int period = st.period[sh.axis];
    Progress progress(o.progress, "prefilter", 5);
    bcc_shear_filter<T>(sh, v.coset[0].data(), v.coset[1].data(), [&](int xi1, int xi2, int shift, C* a, int n) {
        const KernelSpectrum::Row row = spec.row_along(sh.axis, xi1, xi2);
        for (int r = 0, f = shift; r < n; ++r) {
            a[r] *= T(inv(row(f)));
            if (++f == period) f = 0;
        }
    }, progress);
}

template <class T>
SpectrumStats prefilter_grids(const Kernel& k, std::vector<RealGridT<T>>& cosets, const PrefilterOptions& o) {
    if (extends_samples(o.boundary))
        throw Error("prefilter: the grid core filters the grids as given, expected Boundary::Periodic or Mirror "
                    "(the Volume overload extends them for Boundary::Reflect and Clamp)");
    const int expected = k.lattice == LatticeKind::BCC ? 2 : 1;
    if (int(cosets.size()) != expected)
        throw Error(std::string("prefilter: kernel '") + k.name + "' expects " + std::to_string(expected) +
                    " coset(s), given " + std::to_string(cosets.size()));
    const SpectrumStats st = spectrum_stats(k, cosets[0].dims(), o);
    require_admissible(k, st, o);
    apply(k, st, o, cosets);
    return st;
}

template <class T>
void prefilter_volume(Volume& v, const Kernel& k, const SpectrumStats& st, const PrefilterOptions& o) {
    const std::optional<BccShear> sh =
        k.lattice == LatticeKind::BCC && o.boundary == Boundary::Periodic ? bcc_shear(v.spec.stored_dims()) : std::nullopt;
    // The grids' own layout: the sheared grid, the float volume's samples (external), or
    // the in-place copy.
    const bool external = !sh && std::is_same_v<T, float> && o.boundary == Boundary::Periodic;
    if (o.measure_fft && o.boundary == Boundary::Periodic) {
        const auto dims = sh ? sh->grid() : v.spec.stored_dims();
        const double held = 4.0 * double(v.spec.stored_count());
        require_memory(held + double(measure_fft_bytes<T>(dims, external)), "--fft-plan measure " + v.spec.size_string(),
                       "the float volume and scratch arrays of the transform's size");
        for (int c = 0; c < (external ? v.spec.coset_count() : 1); ++c)
            measure_fft<T>(dims, external ? reinterpret_cast<const T*>(v.coset[c].data()) : nullptr, o.progress);
    }
    if (sh) {
        apply_sheared<T>(k, st, o, *sh, v);
        return;
    }
    std::vector<RealGridT<T>> g;
    if constexpr (std::is_same_v<T, float>) {
        // The FFTs read the float volume and write the coefficients back into it: no copy
        // in or out, only the spectra are allocated. (The mirror filter works in place on
        // padded rows, so it takes the copy below.)
        if (external) {
            for (int c = 0; c < v.spec.coset_count(); ++c) g.emplace_back(v.spec.stored_dims(), v.coset[c].data());
            apply(k, st, o, g);
            return;
        }
    }
    g = load_cosets<T>(v);
    apply(k, st, o, g);
    store_cosets(g, v);
}

}  // namespace

double default_epsilon(const Kernel& k) { return k.default_epsilon; }

Precision default_precision(const Kernel& k) { return k.prefilter_precision; }

// The float volume (4 B a sample, held) and the working copy (8 or 4 B), FFTW's padded rows
// and the allocator's slack included.
double prefilter_bytes_per_sample(Precision p) { return p == Precision::Single ? 8.2 : 12.2; }

// The kernels that have a recursive (mirror-boundary) prefilter, for the refusal below.
static std::string mirror_kernels() {
    std::string s;
    for (const Kernel& m : kernels())
        if (m.mirror_boundary) s += (s.empty() ? "" : ", ") + std::string(m.name);
    return s;
}

void validate(const Kernel& k, const PrefilterOptions& o) {
    if (o.method == Method::Quasi) {
        quasi_filter_for(k, o.filter);  // throws for a kernel without it
        // The quasi filter clamps past the edge by its nature (DESIGN.md §prefilter): the default boundary only.
        if (o.epsilon != 0 || o.lambda != 0 || o.boundary != PrefilterOptions{}.boundary)
            throw UsageError("--method quasi is a fixed local filter; --epsilon, --lambda and --boundary go with "
                             "--method fft");
        return;
    }
    if (*o.filter) throw UsageError("--filter goes with --method quasi");
    if (!(o.epsilon >= 0) || !std::isfinite(o.epsilon))
        throw UsageError("--epsilon: expected a finite number >= 0, given " + num(o.epsilon));
    if (!(o.lambda >= 0) || !std::isfinite(o.lambda))
        throw UsageError("--lambda: expected a finite number >= 0, given " + num(o.lambda));
    if (o.boundary == Boundary::Mirror && !k.mirror_boundary)
        throw UsageError("--boundary mirror: the recursive filter is the cubic B-spline's; expected --kernel " +
                         mirror_kernels() + ", given " + std::string(k.name) +
                         " (the default, reflect, keeps the faces for every kernel)");
    if (o.boundary == Boundary::Mirror && (o.epsilon > 0 || o.lambda > 0))
        throw UsageError("--boundary mirror is the exact recursive inverse; expected --epsilon 0 and --lambda 0");
}

std::string frequency_string(const std::array<int, 3>& f) {
    return "(" + std::to_string(f[0]) + "," + std::to_string(f[1]) + "," + std::to_string(f[2]) + ")";
}

// The spectrum, the core and the Volume overload are the FFT method's.
static void require_fft(const PrefilterOptions& o) {
    if (o.method != Method::Fft)
        throw UsageError(std::string("--method ") + to_string(o.method) + " has no spectrum; quasi_prefilter applies it");
}

SpectrumStats spectrum_stats(const Kernel& k, const std::array<int, 3>& dims, const PrefilterOptions& o) {
    require_fft(o);
    validate(k, o);
    SpectrumStats st;
    std::array<int, 3> freqs = dims;  // coset frequencies per axis
    for (int a = 0; a < 3; ++a) {
        if (extends_samples(o.boundary)) freqs[a] = dims[a] + 2 * prefilter_extension(k);
        if (o.boundary == Boundary::Mirror) freqs[a] = std::max(1, 2 * (dims[a] - 1));
        st.period[a] = k.lattice == LatticeKind::BCC ? 2 * freqs[a] : freqs[a];
    }
    const KernelSpectrum spec(k, st.period);
    const Inverse inv = inverse_for(spec, o);
    tbb::combinable<Accumulator> acc;
    for_each_frequency(spec, k.lattice, freqs, acc, [&](Accumulator& a, int fx, int fy, int fz, double g, double w) {
        const double ag = std::fabs(g), ae = std::fabs(inv.g_e(g));
        const double gain = ae / (ae * ae + o.lambda);
        take_min(ag, {fx, fy, fz}, a.min_g, a.min_g_at);
        take_min(ae, {fx, fy, fz}, a.min_eff, a.min_eff_at);
        a.max_g = std::max(a.max_g, ag);
        a.max_eff = std::max(a.max_eff, ae);
        a.max_gain = std::max(a.max_gain, gain);
        a.sum_gain2 += w * gain * gain;
        a.weight += w;
    });
    Accumulator all;
    acc.combine_each([&](const Accumulator& a) { all.merge(a); });
    st.g0 = spec.dc();
    st.min_g = all.min_g;
    st.max_g = all.max_g;
    st.min_g_at = all.min_g_at;
    st.min_eff = all.min_eff;
    st.min_eff_at = all.min_eff_at;
    st.condition = all.max_eff * all.max_gain;
    st.noise_gain = std::sqrt(all.sum_gain2 / all.weight);
    st.admissible = o.lambda > 0 || all.min_eff >= kZeroThreshold * std::fabs(inv.g_e(st.g0));
    return st;
}

void require_admissible(const Kernel& k, const SpectrumStats& s, const PrefilterOptions& o) {
    if (s.admissible) return;
    const std::string period = std::to_string(s.period[0]) + "x" + std::to_string(s.period[1]) + "x" +
                               std::to_string(s.period[2]);
    const std::string g = o.epsilon > 0 ? "G + epsilon G(0)" : "G";
    throw Error(std::string(k.name) + ": " + g + " has a zero at frequency " + frequency_string(s.min_eff_at) + " of the " +
                period + "-periodic " + (k.lattice == LatticeKind::BCC ? "doubled grid" : "lattice") + " (min |" + g +
                "| = " + num(s.min_eff, "%.2g") +
                "); expected a kernel with nonzero spectrum, or --epsilon > 0 / --lambda > 0");
}

SpectrumStats prefilter(const Kernel& k, std::vector<RealGrid>& cosets, const PrefilterOptions& o) {
    return prefilter_grids(k, cosets, o);
}

SpectrumStats prefilter(const Kernel& k, std::vector<RealGridF>& cosets, const PrefilterOptions& o) {
    return prefilter_grids(k, cosets, o);
}

SpectrumStats prefilter(Volume& v, const Kernel& k, const PrefilterOptions& o) {
    check_lattice(k, v.spec, "the volume");
    if (extends_samples(o.boundary) && o.method == Method::Fft) {
        // Refuse on the options, the spectrum and the memory while v is still whole.
        require_admissible(k, spectrum_stats(k, v.spec.stored_dims(), o), o);
        LatticeSpec ext = v.spec;
        ext.pad += prefilter_extension(k);
        const double per_sample = prefilter_bytes_per_sample(o.precision);
        require_memory(per_sample * double(ext.stored_count()), "prefilter " + v.spec.size_string(),
                       num(per_sample, "%.1f") + " B a sample of the extension past the faces: the float volume and its " +
                           to_string(o.precision) + " working copy");
        // The periodic filter over the extension, then only the padding the box's
        // reconstruction reads: the seam and its decay stay outside the data.
        const int keep = std::max(v.spec.pad, coefficient_reach(k));
        Volume w = extended(v, prefilter_extension(k), o.boundary);
        v = Volume();  // the extension replaces it: one float volume held, not two
        PrefilterOptions periodic = o;
        periodic.boundary = Boundary::Periodic;
        const SpectrumStats st = prefilter(w, k, periodic);
        v = cropped(w, keep);
        std::get<FftPrefilter>(v.holds.method).boundary = o.boundary;
        return st;
    }
    // Fail on the options and the spectrum before the working copy is allocated.
    const SpectrumStats st = spectrum_stats(k, v.spec.stored_dims(), o);
    require_admissible(k, st, o);
    // The peak is the float volume (held) and its working copy: refuse before allocating
    // it rather than die half-way (DESIGN.md §errors-and-outputs).
    const bool single = o.precision == Precision::Single;
    const double per_sample = prefilter_bytes_per_sample(o.precision);
    require_memory(per_sample * double(v.spec.stored_count()), "prefilter " + v.spec.size_string(),
                   num(per_sample, "%.1f") + " B a sample: the float volume and its " + to_string(o.precision) +
                       " working copy");
    if (single)
        prefilter_volume<float>(v, k, st, o);
    else
        prefilter_volume<double>(v, k, st, o);
    v.holds = Holds::coefficients(k.name, FftPrefilter{o.precision, o.boundary, o.epsilon, o.lambda,
                                                       st.min_g, st.max_g, st.condition, st.noise_gain});
    return st;
}

template <class T>
std::vector<RealGridT<T>> load_cosets(const Volume& v) {
    const auto d = v.spec.stored_dims();
    std::vector<RealGridT<T>> g;
    for (int c = 0; c < v.spec.coset_count(); ++c) {
        g.emplace_back(d);
        tbb::parallel_for(tbb::blocked_range<int>(0, d[1] * d[2]), [&](const tbb::blocked_range<int>& r) {
            for (int s = r.begin(); s != r.end(); ++s) {
                const float* src = v.coset[c].data() + std::size_t(s) * d[0];
                T* dst = g[c].row(s % d[1], s / d[1]);
                for (int i = 0; i < d[0]; ++i) dst[i] = src[i];
            }
        });
    }
    return g;
}

template <class T>
void store_cosets(const std::vector<RealGridT<T>>& g, Volume& v) {
    const auto d = v.spec.stored_dims();
    for (int c = 0; c < v.spec.coset_count(); ++c)
        tbb::parallel_for(tbb::blocked_range<int>(0, d[1] * d[2]), [&](const tbb::blocked_range<int>& r) {
            for (int s = r.begin(); s != r.end(); ++s) {
                const T* src = g[c].row(s % d[1], s / d[1]);
                float* dst = v.coset[c].data() + std::size_t(s) * d[0];
                for (int i = 0; i < d[0]; ++i) dst[i] = float(src[i]);
            }
        });
}

template std::vector<RealGrid> load_cosets<double>(const Volume&);
template std::vector<RealGridF> load_cosets<float>(const Volume&);
template void store_cosets<double>(const std::vector<RealGrid>&, Volume&);
template void store_cosets<float>(const std::vector<RealGridF>&, Volume&);

}  // namespace bcc
