#pragma once
// What the single-precision FFT prefilter changes in the paper's Table 4, per kernel: the
// measure behind the registry's prefilter_precision trait (docs/DESIGN.md §prefilter), shared by
// its test (tests/test_kernel_traits.cpp) and the prefilter bench (bench/bench_prefilter.cpp).
// Table 4's setting, as scripts/table4.sh runs it: ML sampled on CC 40^3 or BCC 31x31x62
// over [-1,1]^3, pad 0 and 4, the kernel's default epsilon, eval's 100000 points, seed 1.
#include <bccvol/kernels/kernel.h>

#include <cstdint>
#include <vector>

namespace bcc {

struct PrecisionLoss {
    int pad = 0;
    // mu_1, sqrt(sigma_1), mu_2, sqrt(sigma_2) (Table 4's columns), double and single.
    double doubled[4] = {0, 0, 0, 0}, single[4] = {0, 0, 0, 0};
    double max_relative = 0;  // max over the four of |single - double| / |double|
};

// One entry per pad (0, 4) for a kernel that needs a prefilter; `samples` points each.
std::vector<PrecisionLoss> table4_precision_loss(const Kernel& k, std::uint64_t samples = 100000);

// The bound the trait is decided by: Single iff every entry's max_relative is within it.
constexpr double kTable4PrecisionBound = 1e-5;

}  // namespace bcc
