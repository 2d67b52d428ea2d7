#pragma once
// Numerical error of a reconstruction against an analytic truth (DESIGN.md §6; the
// paper's Eqs. 20-23): e_i = |f - f_r|^i at points uniform in the function's box.
#include <functions/function.h>
#include <kernels/kernel.h>

#include <cstdint>
#include <vector>

namespace bcc {

struct EvalOptions {
    std::uint64_t samples = 100000;
    std::uint64_t seed = 1;
    Form form = Form::PP;
};

struct EvalResult {
    std::uint64_t samples = 0;
    double l1_mean = 0, l1_std = 0;  // mu_1, sqrt(sigma_1)
    double l2_mean = 0, l2_std = 0;  // mu_2, sqrt(sigma_2)
    double max_error = 0;
    double seconds = 0;  // reconstruction only (points and truth are made before timing)
    double evals_per_second = 0;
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

EvalResult eval_cpu(const Volume& v, const Kernel& k, const Function& f, const EvalOptions& opt);

}  // namespace bcc
