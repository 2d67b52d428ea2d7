#pragma once
// Generalized interpolation (Blu et al.; Finkbeiner et al. 2010 §4.2; docs/DESIGN.md §prefilter): the
// coefficients c with sum_k c_k K(x_j - k) = f_j at every stored sample, padding included,
// so that reconstructing c with K interpolates f. By default (Boundary::Reflect) the samples
// are first extended past every face by their mirror image, so that the periodic FFT's seam
// (C = F / G with the lattice's DFT) falls outside the data instead of wrapping each face
// into the opposite one (Boundary::Clamp extends by the edge value instead); Boundary::Periodic
// is the paper's filter over the stored array as it is (with --pad the wrap-around error lands
// in the pad); Boundary::Mirror, for the cubic B-spline, the recursive filter. In double or single precision (PrefilterOptions::precision;
// the kernel's default is its registry trait).
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/boundary.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/prefilter/real_grid.h>
#include <bccvol/util/progress.h>

#include <array>
#include <string>
#include <vector>

namespace bcc {

// Reflect and Clamp: the Volume overload extends the samples past the faces before the FFT.
bool extends_samples(Boundary b);

// Reflect and Clamp: samples of the working copy beyond the stored ones on every side
// (docs/DESIGN.md §lattices): the kernel's support in coset samples, so that reconstructing at a
// stored sample never reaches the extension's end, plus 8 for the seam, whose effect on the
// coefficients decays geometrically (for the cubic B-spline by 0.268 a sample, 2.6e-5 after
// 8). resample's in-run prefilter extends by the same.
int prefilter_extension(const Kernel& k);
// The padding Reflect and Clamp keep of that extension (at least the volume's own): the
// coefficients that reconstruction anywhere in the box reads, the support in coset samples.
int coefficient_reach(const Kernel& k);
// v with `extra` more samples of padding on every side. Reflect: whole-sample symmetric about
// the outermost lattice plane on each side, the doubled grid's for BCC (one coset's face, the
// other's half a coset step inside), so that both cosets continue one field; Clamp: each
// coset's edge value, which on BCC puts a step of the normal gradient between the cosets
// beyond a face, at the coset-alternating frequency, where BCC spectra are smallest (the
// quintic's min |G| = 0.2: a gain of 5) or vanish (docs/results/2026-12-25-faces2.md).
Volume extended(const Volume& v, int extra, Boundary how = Boundary::Reflect);

// fft: generalized interpolation, below (the default). quasi: one pass of a short filter
// for the kernels whose registry row names one (quasi.h); epsilon, lambda and the boundary
// do not apply to it.
enum class Method { Fft, Quasi };
const char* to_string(Method m);                // "fft" | "quasi"
Method parse_method(const std::string& s);  // else UsageError

// Stabilizers are explicit: with G_e = G + epsilon G(0) the coefficients are
// C = F G_e / (G_e^2 + lambda) (G is real: every kernel is symmetric); both 0 is the
// exact inverse C = F / G.
struct PrefilterOptions {
    double epsilon = 0;
    double lambda = 0;
    Boundary boundary = Boundary::Reflect;
    ProgressSink* progress = nullptr;  // the caller's (util/progress.h); null: silent
    Method method = Method::Fft;
    const char* filter = "";  // quasi: one of the kernel's quasi_filters (quasi_filter.h); "" = its default
    // fft: the real type of the working copy and the transforms (the Volume overload; the
    // core below computes in the type of the grids it is given).
    Precision precision = Precision::Double;
    // fft: plan the transforms with FFTW_MEASURE first and keep the wisdom for later runs
    // (measure_fft in real_grid.h); the result is the same to rounding.
    bool measure_fft = false;
};

// The registry's default epsilon: 0.01 (Csébfalvi et al.'s and the paper's 1%) for the
// kernels whose spectrum vanishes at the coset-alternating frequency, 0 for the others
// (tests/test_kernels.cpp checks the field against the spectrum).
double default_epsilon(const Kernel& k);
// The registry's prefilter_precision: the precision the prefilter uses when the user gives none.
Precision default_precision(const Kernel& k);

// UsageError for negative or non-finite stabilizers, and for mirror boundaries with a
// kernel that has no recursive filter (Kernel::mirror_boundary) or with stabilizers (the
// recursive filter is the exact inverse). Quasi: a kernel without that filter, or any
// stabilizer or mirror boundary; fft: a filter name.
void validate(const Kernel& k, const PrefilterOptions& o);

// The spectrum of the problem the prefilter solves, over all its frequencies: periodic,
// the stored dims (BCC: doubled grid, twice the coset dims); reflect and clamp, those dims extended by
// prefilter_extension on every side; mirror, the period 2(n-1) of the whole-sample
// symmetric extension. Frequencies are integers modulo `period`.
struct SpectrumStats {
    std::array<int, 3> period{0, 0, 0};
    double g0 = 0;                  // G(0)
    double min_g = 0, max_g = 0;    // |G|
    std::array<int, 3> min_g_at{0, 0, 0};
    double min_eff = 0;             // |G + epsilon G(0)|
    std::array<int, 3> min_eff_at{0, 0, 0};
    // max |G_e| times the largest gain |G_e / (G_e^2 + lambda)|: max|G|/min|G|
    // without stabilizers, bounded by max|G_e| / (2 sqrt(lambda)) with Tikhonov.
    double condition = 0;
    double noise_gain = 0;  // ||c|| / ||f|| for white noise f: RMS of that gain
    bool admissible = false;  // lambda > 0, or min_eff >= 1e-8 |G_e(0)|
};

// "(fx,fy,fz)", as the error and the report print a frequency.
std::string frequency_string(const std::array<int, 3>& f);

// `dims`: the stored dims of one coset.
SpectrumStats spectrum_stats(const Kernel& k, const std::array<int, 3>& dims, const PrefilterOptions& o);
// Throws the one-line bcc::Error naming min |G| and the frequency where it occurs.
void require_admissible(const Kernel& k, const SpectrumStats& s, const PrefilterOptions& o);

// The core, in the grids' precision (double or float; o.precision is not read): cosets[c]
// holds coset c's stored samples (x fastest, padding included) and is overwritten by its
// coefficients. Periodic or mirror over the grids as given: Reflect and Clamp, which grow
// the array, are the Volume overload's (an Error here). Throws before any work when the options are invalid or the spectrum has a
// zero that nothing stabilizes. The FFT method only (this, spectrum_stats and the Volume
// overload refuse Method::Quasi: quasi.h). G and the stabilized inverse are computed in
// double either way; only the transforms and the working copy are in the grids' type.
SpectrumStats prefilter(const Kernel& k, std::vector<RealGrid>& cosets, const PrefilterOptions& o);
SpectrumStats prefilter(const Kernel& k, std::vector<RealGridF>& cosets, const PrefilterOptions& o);

// The float volume in place, through the core in o.precision; with Reflect or Clamp the
// result keeps max(pad, coefficient_reach(k)) samples of padding, the coefficients beyond
// the faces that reconstruction in the box reads (so the faces interpolate exactly). Sets
// v.holds to the kernel's coefficients made by FftPrefilter (the options and the spectrum's
// statistics), replacing whatever it held; keeps the provenance (v.meta).
SpectrumStats prefilter(Volume& v, const Kernel& k, const PrefilterOptions& o);

// Bytes a sample the Volume overload holds at its peak in precision p (the float volume
// plus the working copy, FFTW rows padded), which it checks against the memory budget.
double prefilter_bytes_per_sample(Precision p);

// A volume's cosets (x fastest, padding included) as the grids the core works on (double
// unless asked for float), and back (rounded to float).
template <class T = double>
std::vector<RealGridT<T>> load_cosets(const Volume& v);
template <class T>
void store_cosets(const std::vector<RealGridT<T>>& g, Volume& v);

}  // namespace bcc
