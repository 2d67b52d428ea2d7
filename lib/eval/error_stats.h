#pragma once
// Numerical error of a reconstruction against an analytic truth (docs/DESIGN.md §eval; the
// paper's Eqs. 20-23): e_i = |f - f_r|^i at points uniform in the function's box.
#include <bccvol/functions/function.h>
#include <bccvol/kernels/kernel.h>

#include <cstdint>
#include <vector>

namespace bcc {

struct EvalOptions {
    std::uint64_t samples = 100000;
    std::uint64_t seed = 1;
    Form form = Form::PP;
    int profile_bins = 0;  // > 0: eval_cpu also fills EvalResult::profile (eval_gl does not)
};

// One bin of error_profile (below).
struct ProfileBin {
    double distance_lo = 0, distance_hi = 0;
    std::uint64_t points = 0;
    double l1_mean = 0, l2_mean = 0;  // 0 for an empty bin
};

struct EvalResult {
    std::uint64_t samples = 0;
    double l1_mean = 0, l1_std = 0;  // mu_1, sqrt(sigma_1)
    double l2_mean = 0, l2_std = 0;  // mu_2, sqrt(sigma_2)
    double max_error = 0;
    double seconds = 0;  // reconstruction only (points and truth are made before timing)
    double evals_per_second = 0;
    std::vector<ProfileBin> profile;  // eval_cpu with profile_bins > 0; empty otherwise
};

// Point j of a run: a pure function of (seed, j), so any thread order and any kernel
// sees the same points (the paper evaluates every filter on identical samples).
Vec3 eval_point(std::uint64_t seed, std::uint64_t j, const Box& box);

// The points of a run and the truth there, made before any timing; shared by the backends.
// Throws UsageError for a sample count outside 2..1e8.
struct EvalPoints {
    std::vector<Vec3> x;
    std::vector<double> truth;
};
EvalPoints eval_points(const Function& f, const EvalOptions& opt);

// The statistics of e = |truth - recon|, summed sequentially in a fixed order so that they
// do not depend on thread timing; seconds is the reconstruction's time.
EvalResult error_statistics(const std::vector<double>& truth, const std::vector<double>& recon, double seconds);

// The reconstruction at each point, in parallel (TBB), double precision; `seconds`, when
// given, receives the wall time of the loop alone.
std::vector<double> reconstruct_cpu(const Volume& v, const Kernel& k, Form form, const std::vector<Vec3>& x,
                                    double* seconds = nullptr);
// The same into caller-owned memory (out[j] for x[j], j < n): the Python module's buffers.
void reconstruct_cpu(const Volume& v, const Kernel& k, Form form, const Vec3* x, std::size_t n, double* out,
                     double* seconds = nullptr);

EvalResult eval_cpu(const Volume& v, const Kernel& k, const Function& f, const EvalOptions& opt);

// Error against the distance of a point from the nearest face of `box`, in `bins` equal
// bins from 0 to the half-width (the smallest half extent): where a periodic prefilter's
// wrap-around error (or clamp-to-edge) lives and how far inward it spreads. Bins sum the
// points in index order, like error_statistics. UsageError for bins outside 1..10000.
std::vector<ProfileBin> error_profile(const EvalPoints& pts, const std::vector<double>& recon, const Box& box,
                                      int bins);

}  // namespace bcc
