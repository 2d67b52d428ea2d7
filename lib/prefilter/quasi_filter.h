#pragma once
// Quasi-interpolation filters (docs/DESIGN.md §prefilter): short discrete filters q = sum_t w_t c(p + o_t)
// that, applied to the samples, make a kernel's reconstruction reproduce every polynomial of
// degree <= 3 (approximation order 4) instead of interpolating. A filter is data, like a
// kernel: one row of the table in quasi_filter.cpp. Which kernels a filter serves is the
// kernel's registry field `quasi_filters` (kernel.h); tests/test_quasi.cpp proves order 4
// for every pairing the registry states.
#include <bccvol/kernels/kernel.h>

#include <array>
#include <string>
#include <vector>

namespace bcc {

struct QuasiTap {
    std::array<int, 3> offset;  // lattice coordinates (BCC: doubled grid), a lattice vector
    double weight;
};

struct QuasiFilter {
    const char* name;         // the --filter value and bccvol:prefilter_method's "quasi:<name>"
    const char* description;  // one line for help and messages
    LatticeKind lattice;
    std::vector<QuasiTap> taps;  // the centre (0,0,0) first
};

const std::vector<QuasiFilter>& quasi_filters();

// The filters the kernel's row names, in its order (the first is the default); empty when
// it has none. Throws Error when the row names a filter the table lacks.
std::vector<const QuasiFilter*> quasi_filters_of(const Kernel& k);
// "bcc-quintic, ..." : the kernels that have a quasi filter (for messages).
std::string quasi_kernel_names();
// The kernel's filter `name` ("" = its default). UsageError when the kernel has none (naming
// the kernels that have one) or does not offer `name` (naming the ones it does).
const QuasiFilter& quasi_filter_for(const Kernel& k, const std::string& name);

// ||q|| / ||c|| for white noise c away from the edges: sqrt(sum_t w_t^2).
double noise_gain(const QuasiFilter& f);
// max over the taps of |offset_z| (lattice units): the slices a filtered slice reads.
int z_reach(const QuasiFilter& f);

}  // namespace bcc
