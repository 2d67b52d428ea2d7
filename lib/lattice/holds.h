#pragma once
// What a volume's values are (docs/DESIGN.md §files and §kernels): samples, or the coefficients one
// kernel reconstructs, together with how they were made. One value, replaced whole by every
// step that changes it, so no parameter of an earlier method survives a later one (issue
// 18: a linear copy of quintic coefficients kept the quintic's epsilon and condition).
// The `bccvol:*` keys it is stored as are lib/io's business (io/holds_keys.h).
#include <bccvol/lattice/boundary.h>
#include <bccvol/util/precision.h>

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace bcc {

// A number an older file may not have recorded; a name not recorded is "".
using Recorded = std::optional<double>;

// Generalized interpolation by FFT (prefilter --method fft, docs/DESIGN.md §prefilter).
struct FftPrefilter {
    std::optional<Precision> precision;  // unset: an older file did not record it
    std::optional<Boundary> boundary;
    Recorded epsilon, lambda;
    Recorded min_g, max_g, condition, noise_gain;  // the spectrum's statistics
};

// Quasi-interpolation with one of the kernel's filters (prefilter --method quasi).
struct QuasiPrefilter {
    std::string filter;  // n8, n6, ...
    Recorded noise_gain;
};

// A least-squares fit to a scan (resample --least-squares); region and rmse are in the
// provenance text (bccvol:filter), which nothing decides on.
struct LeastSquaresFit {
    Recorded residual;    // the relative normal-equation residual
    Recorded iterations;  // 0: the exact separable solve
};

// Coefficients whose method a file does not say, or names one this version does not know:
// the method's text is kept, so it is written back as read.
struct UnknownMethod {
    std::string name;  // "" = not recorded
};

using CoefficientMethod = std::variant<UnknownMethod, FftPrefilter, QuasiPrefilter, LeastSquaresFit>;

struct Holds {
    std::string kernel;  // "" = samples
    CoefficientMethod method;

    static Holds samples() { return Holds{}; }
    static Holds coefficients(std::string k, CoefficientMethod m) { return Holds{std::move(k), std::move(m)}; }

    bool is_samples() const { return kernel.empty(); }
    bool coefficients_for(const std::string& k) const { return !kernel.empty() && kernel == k; }
    // "samples" or the kernel's name: what messages, info and the Python module print.
    std::string name() const { return kernel.empty() ? "samples" : kernel; }
};

}  // namespace bcc
