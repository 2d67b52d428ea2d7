#include <bccvol/kernels/bcc_bsplines.h>
#include <bccvol/kernels/bcc_cosine_weighted.h>
#include <bccvol/kernels/bcc_dc_spline.h>
#include <bccvol/kernels/box_spline.h>
#include <bccvol/kernels/cc_kernels.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/kernels/tensor_profile.h>
#include <bccvol/util/error.h>
#include <bccvol/util/suggest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

namespace bcc {

const char* to_string(Form f) { return f == Form::PP ? "pp" : "b"; }

Form parse_form(const std::string& s) {
    if (s == "pp") return Form::PP;
    if (s == "b") return Form::B;
    throw UsageError("unknown form '" + s + "'" + did_you_mean(s, {"pp", "b"}) + " (expected pp or b)");
}

const char* to_string(Fetch f) { return f == Fetch::LIN ? "lin" : "nn"; }

Fetch parse_fetch(const std::string& s) {
    if (s == "nn") return Fetch::NN;
    if (s == "lin") return Fetch::LIN;
    throw UsageError("unknown fetch '" + s + "' (expected nn or lin)");
}

const char* to_string(Family f) {
    switch (f) {
        case Family::Nearest: return "nearest";
        case Family::TensorBSpline: return "tensor-bspline";
        case Family::BoxSpline: return "box-spline";
        case Family::TwoCosetBSpline: return "two-coset-bspline";
        case Family::CosineWeighted: return "cosine-weighted";
        case Family::DcSpline: return "dc-spline";
    }
    return "?";
}

std::string knots_string(unsigned knots) {
    std::string s;
    if (knots & kAxisKnots) s = "axis";
    if (knots & kDiagonalKnots) s += s.empty() ? "diagonal" : "+diagonal";
    return s.empty() ? "none" : s;
}

const char* to_string(Alternating a) {
    switch (a) {
        case Alternating::NotApplicable: return "n/a";
        case Alternating::Oscillates: return "oscillates";
        case Alternating::Constant: return "constant";
    }
    return "?";
}

// The one table (docs/DESIGN.md §kernels). The fields are named (kernel.h says what each
// means); tests/test_kernels.cpp checks every row against properties it cannot tune.
// Designated initialisers: standard C++20, accepted by GCC and Clang in C++17 mode.
const std::vector<Kernel>& kernels() {
    static const std::vector<Kernel> table = {
        {.name = "cc-nearest", .lattice = LatticeKind::CC, .family = Family::Nearest,
         .description = "nearest neighbour", .support_radius = 0.5, .degree = 0, .continuity = -1,
         .interpolating = true, .points = 1, .fetch_nn = 1, .fetch_lin = 0, .knots = kNoKnots,
         .tensor = &nearest_profile,
         .pp = cc_nearest, .pp_taps = cc_nearest_taps, .bform = cc_nearest, .value = cc_nearest_value, .glsl = "cc_nearest"},
        {.name = "cc-trilinear", .lattice = LatticeKind::CC, .family = Family::TensorBSpline,
         .description = "trilinear B-spline", .support_radius = 1.0, .degree = 1, .continuity = 0,
         .interpolating = true, .points = 8, .fetch_nn = 8, .fetch_lin = 1, .knots = kAxisKnots,
         .tensor = &linear_profile,
         .pp = cc_trilinear_pp, .pp_block = cc_trilinear_pp_block, .pp_taps = cc_trilinear_pp_taps,
         .bform = cc_trilinear_b, .value = cc_trilinear_value, .glsl = "cc_trilinear"},
        {.name = "cc-tricubic", .lattice = LatticeKind::CC, .family = Family::TensorBSpline,
         .description = "tricubic B-spline", .support_radius = 2.0, .degree = 3, .continuity = 2,
         .interpolating = false, .points = 64, .fetch_nn = 64, .fetch_lin = 8, .knots = kAxisKnots,
         .mirror_boundary = true, .prefilter_precision = Precision::Single, .tensor = &cubic_profile,
         .pp = cc_tricubic_pp, .pp_block = cc_tricubic_pp_block, .pp_taps = cc_tricubic_pp_taps,
         .bform = cc_tricubic_b, .value = cc_tricubic_value, .glsl = "cc_tricubic"},
        {.name = "bcc-nearest", .lattice = LatticeKind::BCC, .family = Family::Nearest,
         .description = "nearest neighbour (Voronoi cell)", .support_radius = 1.0, .degree = 0, .continuity = -1,
         .interpolating = true, .points = 1, .fetch_nn = 1, .fetch_lin = 0, .knots = kNoKnots,
         .alternating = Alternating::Oscillates, .cc_counterpart = "cc-nearest",
         .pp = bcc_nearest, .pp_taps = bcc_nearest_taps, .bform = bcc_nearest, .value = bcc_nearest_value, .glsl = "bcc_nearest"},
        {.name = "bcc-linear", .lattice = LatticeKind::BCC, .family = Family::BoxSpline,
         .description = "linear box spline", .support_radius = 2.0, .degree = 1, .continuity = 0,
         .interpolating = true, .points = 4, .fetch_nn = 4, .fetch_lin = 2, .knots = kDiagonalKnots,
         .alternating = Alternating::Oscillates, .cc_counterpart = "cc-trilinear",
         .pp = bcc_linear_pp, .pp_block = bcc_linear_pp_block, .pp_taps = bcc_linear_pp_taps,
         .bform = bcc_linear_b, .value = bsp_linear, .glsl = "bcc_linear"},
        {.name = "bcc-quintic", .lattice = LatticeKind::BCC, .family = Family::BoxSpline,
         .description = "quintic box spline", .support_radius = 4.0, .degree = 5, .continuity = 2,
         .interpolating = false, .points = 32, .fetch_nn = 32, .fetch_lin = 16, .knots = kDiagonalKnots,
         .prefilter_precision = Precision::Single, .quasi_filters = "n8,n6", .alternating = Alternating::Oscillates,
         .cc_counterpart = "cc-tricubic",
         .pp = bcc_quintic_pp, .pp_block = bcc_quintic_pp_block, .pp_taps = bcc_quintic_pp_taps,
         .bform = bcc_quintic_b, .value = bsp_quintic, .glsl = "bcc_quintic"},
        {.name = "bcc-quartic", .lattice = LatticeKind::BCC, .family = Family::BoxSpline,
         .description = "7-direction quartic box spline", .support_radius = 3.0, .degree = 4, .continuity = 2,
         .interpolating = false, .points = 30, .fetch_nn = 30, .fetch_lin = 16, .knots = kAxisKnots | kDiagonalKnots,
         .default_epsilon = 0.01, .prefilter_precision = Precision::Single, .quasi_filters = "n8,n6",
         .alternating = Alternating::Constant,
         .cc_counterpart = "cc-tricubic",
         .pp = bcc_quartic_pp, .pp_block = bcc_quartic_pp_block, .pp_taps = bcc_quartic_pp_taps,
         .bform = bcc_quartic_b, .value = bsp_quartic, .glsl = "bcc_quartic"},
        {.name = "bcc-trilinear", .lattice = LatticeKind::BCC, .family = Family::TwoCosetBSpline,
         .description = "trilinear BCC B-spline (two cosets)", .support_radius = 2.0, .degree = 1, .continuity = 0,
         .interpolating = false, .points = 16, .fetch_nn = 16, .fetch_lin = 2, .knots = kAxisKnots,
         .default_epsilon = 0.01, .prefilter_precision = Precision::Single, .alternating = Alternating::Constant,
         .cc_counterpart = "cc-trilinear",
         .pp = bcc_trilinear_pp, .pp_block = bcc_trilinear_pp_block, .pp_taps = bcc_trilinear_pp_taps,
         .bform = bcc_trilinear_b, .value = bcc_trilinear_value, .glsl = "bcc_trilinear"},
        {.name = "bcc-tricubic", .lattice = LatticeKind::BCC, .family = Family::TwoCosetBSpline,
         .description = "tricubic BCC B-spline (two cosets)", .support_radius = 4.0, .degree = 3, .continuity = 2,
         .interpolating = false, .points = 128, .fetch_nn = 128, .fetch_lin = 16, .knots = kAxisKnots,
         .default_epsilon = 0.01, .prefilter_precision = Precision::Single, .alternating = Alternating::Constant,
         .cc_counterpart = "cc-tricubic",
         .pp = bcc_tricubic_pp, .pp_block = bcc_tricubic_pp_block, .pp_taps = bcc_tricubic_pp_taps,
         .bform = bcc_tricubic_b, .value = bcc_tricubic_value, .glsl = "bcc_tricubic"},
        {.name = "bcc-cwlb", .lattice = LatticeKind::BCC, .family = Family::CosineWeighted,
         .description = "cosine-weighted trilinear B-spline", .support_radius = 2.0, .degree = 1, .continuity = 0,
         .interpolating = true, .points = 16, .fetch_nn = 16, .fetch_lin = 2, .knots = kAxisKnots,
         .alternating = Alternating::Oscillates, .cc_counterpart = "cc-trilinear",
         .pp = bcc_cwlb_pp, .bform = bcc_cwlb_b, .value = bcc_cwlb_value, .glsl = "bcc_cwlb"},
        {.name = "bcc-cwcb", .lattice = LatticeKind::BCC, .family = Family::CosineWeighted,
         .description = "cosine-weighted tricubic B-spline", .support_radius = 4.0, .degree = 3, .continuity = 2,
         .interpolating = false, .points = 128, .fetch_nn = 128, .fetch_lin = 16, .knots = kAxisKnots,
         .prefilter_precision = Precision::Single, .alternating = Alternating::Oscillates,
         .cc_counterpart = "cc-tricubic",
         .pp = bcc_cwcb_pp, .bform = bcc_cwcb_b, .value = bcc_cwcb_value, .glsl = "bcc_cwcb"},
        {.name = "bcc-dc", .lattice = LatticeKind::BCC, .family = Family::DcSpline,
         .description = "DC-spline (trilinear on the doubled grid)", .support_radius = 2.0, .degree = 1, .continuity = 0,
         .interpolating = true, .points = 8, .fetch_nn = 8, .fetch_lin = 6, .knots = kAxisKnots,
         .alternating = Alternating::Oscillates, .cc_counterpart = "cc-trilinear",
         .pp = bcc_dc_pp, .bform = bcc_dc_b, .value = bcc_dc_value, .glsl = "bcc_dc"},
    };
    return table;
}

std::string kernel_names() {
    std::string s;
    for (const Kernel& k : kernels()) s += (s.empty() ? "" : ", ") + std::string(k.name);
    return s;
}

const Kernel& find_kernel(const std::string& name) {
    for (const Kernel& k : kernels())
        if (name == k.name) return k;
    std::vector<std::string> names;
    for (const Kernel& k : kernels()) names.push_back(k.name);
    throw UsageError("unknown kernel '" + name + "'" + did_you_mean(name, names) + " (expected one of: " +
                     kernel_names() + ")");
}

// The paper's CC reference: C2, and the cubic the scans' own tools (Teem) reconstruct with.
const Kernel& default_resample_kernel() { return find_kernel("cc-tricubic"); }

std::string nonzero_default_epsilons() {
    std::vector<std::pair<double, std::vector<std::string>>> groups;
    for (const Kernel& k : kernels()) {
        if (k.default_epsilon == 0) continue;
        auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == k.default_epsilon; });
        if (it == groups.end()) it = groups.insert(groups.end(), {k.default_epsilon, {}});
        it->second.push_back(k.name);
    }
    std::string s;
    for (const auto& [eps, names] : groups) {
        char b[32];
        std::snprintf(b, sizeof b, "%g", eps);
        std::string list;
        for (std::size_t i = 0; i < names.size(); ++i)
            list += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
        s += (s.empty() ? "" : "; ") + std::string(b) + " for " + list;
    }
    return s;
}

EvalFn evaluator(const Kernel& k, Form f) { return f == Form::PP ? k.pp : k.bform; }

BlockEvaluator block_evaluator(const Kernel& k, Form f) {
    return {f == Form::PP ? k.pp_block : nullptr, evaluator(k, f)};
}

void BlockTaps::operator()(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                           std::ptrdiff_t* tap, double* weight) const {
    if (fn) return fn(cs, x, y, z, n, tap, weight);
    // The generic form: K's value at every lattice point within the support (one spare a
    // side: the test decides), clamped to the views as CosetView's fetch clamps.
    const Kernel& k = *kernel;
    const double R = k.support_radius;
    const bool bcc = k.lattice == LatticeKind::BCC;
    const std::ptrdiff_t size0 = std::ptrdiff_t(cs[0].n[0]) * cs[0].n[1] * cs[0].n[2];
    const double* q[3] = {x, y, z};
    for (std::size_t j = 0; j < n; ++j) {
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a) lo[a] = int(std::ceil(q[a][j] - R)) - 1, hi[a] = int(std::floor(q[a][j] + R)) + 1;
        int t = 0;
        for (int w = lo[2]; w <= hi[2]; ++w)
            for (int v = lo[1]; v <= hi[1]; ++v)
                for (int u = lo[0]; u <= hi[0]; ++u) {
                    if (bcc && ((u & 1) != (v & 1) || (v & 1) != (w & 1))) continue;  // not a BCC point
                    const double d[3] = {q[0][j] - u, q[1][j] - v, q[2][j] - w};
                    if (!(std::fabs(d[0]) <= R && std::fabs(d[1]) <= R && std::fabs(d[2]) <= R)) continue;
                    const double wt = k.value({d[0], d[1], d[2]});
                    if (wt == 0) continue;
                    if (t == taps)
                        throw Error("kernel '" + std::string(k.name) + "': more than its " + std::to_string(taps) +
                                    " points nonzero at one position; expected at most `points`");
                    const int c = bcc ? (u & 1) : 0;
                    const CosetView& cv = cs[c];
                    const int g[3] = {bcc ? (u - c) >> 1 : u, bcc ? (v - c) >> 1 : v, bcc ? (w - c) >> 1 : w};
                    std::ptrdiff_t idx = 0;
                    for (int a = 2; a >= 0; --a) idx = idx * cv.n[a] + (std::clamp(g[a], cv.lo, cv.hi[a]) - cv.lo);
                    tap[std::size_t(t) * kTapBlock + j] = c * size0 + idx;
                    weight[std::size_t(t) * kTapBlock + j] = wt;
                    ++t;
                }
        for (; t < taps; ++t) tap[std::size_t(t) * kTapBlock + j] = 0, weight[std::size_t(t) * kTapBlock + j] = 0.0;
    }
}

BlockTaps block_taps(const Kernel& k) { return {k.pp_taps, &k, k.points}; }

void check_lattice(const Kernel& k, const LatticeSpec& spec, const std::string& what) {
    if (k.lattice != spec.kind)
        throw Error("kernel '" + std::string(k.name) + "' expects a " + to_string(k.lattice) + " lattice; " + what +
                    " is " + to_string(spec.kind) + " (" + spec.size_string() + ")");
}

}  // namespace bcc
