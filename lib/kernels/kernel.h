#pragma once
// A kernel is data (docs/DESIGN.md §kernels): one descriptor per kernel, read by the CLI, eval,
// render, prefilter, the tests and (through `bccvol kernels --json`) the scripts. Nothing
// outside the registry decides by a kernel's name: what differs between kernels is a
// field here. Evaluators take lattice coordinates (CC index space; BCC doubled-grid
// units) and views of the cosets, and run in double precision.
#include <bccvol/lattice/volume.h>
#include <bccvol/util/precision.h>

#include <cstddef>
#include <string>
#include <vector>

namespace bcc {

struct TensorProfile;  // kernels/tensor_profile.h

enum class Form { PP, B };
const char* to_string(Form f);
Form parse_form(const std::string& s);  // "pp" | "b"
// A GPU variant's texture fetches (Table 1: the registry's fetch_nn and fetch_lin): here
// rather than in lib/gl, so that the library without GL (plan's frame choice,
// lib/eval/plan_frames.h) can name the variant it asks for.
enum class Fetch { NN, LIN };
const char* to_string(Fetch f);
Fetch parse_fetch(const std::string& s);  // "nn" | "lin"; UsageError

// Reconstruction at continuous lattice coordinate p from the samples (coefficients) in cs.
using EvalFn = double (*)(const CosetView* cs, const Vec3& p);
// The same at n points given as structure of arrays (lattice coordinates x[j], y[j], z[j]):
// out[j] = what EvalFn gives at (x[j], y[j], z[j]), to 1e-12. Any n >= 0; the arrays may not
// overlap out. One call pays the indirect call, the lookup of the coset strides and the
// kernel's setup once for the block, and lets the inner loops run across points.
using BlockFn = void (*)(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                         double* out);
// A block evaluator's loops run across points and vectorise; on x86-64 GCC builds each
// one marked with this twice (baseline and AVX2, which doubles the lanes; no FMA, so both
// compute the same doubles) and picks one at load time.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BCC_BLOCK_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define BCC_BLOCK_CLONES
#endif
// The transposed form of a block evaluator: the coefficients a block of points reads and
// their weights, which the adjoint of a reconstruction at fixed points (splatting values
// back onto the coefficients: lib/resample/least_squares.cpp) needs. For point j < n <=
// kTapBlock and tap t < the kernel's `points`: tap[t * kTapBlock + j] is the flat index of
// the coefficient (coset c's stored index + c x coset 0's stored count, as the views lay it
// out), weight[t * kTapBlock + j] its weight (0 with index 0: a spare tap). The taps are
// clamped to the views as the evaluator's fetches are, so sum_t weight c[tap] is what the
// BlockFn gives, to 1e-12.
inline constexpr std::size_t kTapBlock = 64;
using BlockTapsFn = void (*)(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                             std::ptrdiff_t* tap, double* weight);
// Kernel value at an offset (lattice coordinates) from a lattice point: the kernel
// itself, for property tests (partition of unity, continuity, symmetry) and the prefilter.
using KernelFn = double (*)(const Vec3& offset);

// How a kernel is built; the scripts group and compare kernels by it.
enum class Family {
    Nearest,          // the lattice's Voronoi cell
    TensorBSpline,    // a tensor-product B-spline on one CC grid
    BoxSpline,        // a box spline on the BCC lattice
    TwoCosetBSpline,  // one tensor B-spline per BCC coset, averaged (Csébfalvi-Hadwiger)
    CosineWeighted,   // one tensor B-spline per BCC coset, blended by a cosine weight (Csébfalvi 2013):
                      // piecewise polynomial times an analytic weight, not piecewise polynomial
    DcSpline,         // trilinear on the doubled grid after a discrete filter (Domonkos-Csébfalvi)
};
// "nearest" | "tensor-bspline" | "box-spline" | "two-coset-bspline" | "cosine-weighted" | "dc-spline"
const char* to_string(Family f);

// The planes where the kernel's polynomial pieces meet (lattice coordinates), which the
// continuity tests walk across. A bit set: a kernel's knots may be of several kinds.
enum KnotPlanes : unsigned {
    kNoKnots = 0,           // piecewise constant: jumps between cells are the kernel itself
    kAxisKnots = 1u << 0,   // x_a in Z for every axis a
    kDiagonalKnots = 1u << 1,  // x_a + x_b and x_a - x_b in 2Z for every pair a < b
};
std::string knots_string(unsigned knots);  // "axis", "diagonal", "axis+diagonal", "none"

// What the kernel makes of the coset-alternating pattern (primary 1, secondary 0) when it
// reconstructs the samples as they are: the paper's §2 example. Not applicable on CC.
enum class Alternating { NotApplicable, Oscillates, Constant };
const char* to_string(Alternating a);  // "n/a" | "oscillates" | "constant"

struct Kernel {
    const char* name = nullptr;
    LatticeKind lattice = LatticeKind::CC;
    Family family = Family::Nearest;
    const char* description = "";
    double support_radius = 0;  // L-inf half-width, lattice units (CC index, BCC doubled grid)
    int degree = 0;
    int continuity = -1;        // C^k; -1: discontinuous
    bool interpolating = false;  // false: reconstruct from its own prefilter's coefficients
    int points = 0;             // lattice points weighted per evaluation
    int fetch_nn = 0;           // Table 1: nearest-neighbour texture fetches
    int fetch_lin = 0;          // Table 1: trilinear texture fetches; 0 = n.a.
    unsigned knots = kNoKnots;  // KnotPlanes
    // Prefilter: the epsilon lifting used when the user gives none (a fraction of G(0));
    // nonzero exactly where G vanishes somewhere, so that the default prefilter works.
    double default_epsilon = 0;
    bool mirror_boundary = false;  // has the recursive causal/anti-causal (mirror) prefilter
    // The FFT prefilter's default precision: Single where every Table 4 entry (the paper's
    // lattices, pad 0 and 4, ML) of the single-precision prefilter is within 1e-5 relative
    // of the double one, else Double (tests/test_kernel_traits.cpp measures it). Double
    // for the interpolating kernels, which have no prefilter.
    Precision prefilter_precision = Precision::Double;
    // Quasi-interpolation (prefilter --method quasi): the short discrete filters, by name in
    // lib/prefilter/quasi_filter.cpp, that give this kernel approximation order 4, comma
    // separated, the default first ("n8,n6"); "" = none.
    const char* quasi_filters = "";
    Alternating alternating = Alternating::NotApplicable;
    const char* cc_counterpart = "";  // BCC kernels: the CC kernel the sweeps compare it with
    // The 1-D factor of a tensor-product CC kernel: resampling then filters axis by axis
    // (lib/resample/separable.cpp); nullptr for every other kernel.
    const TensorProfile* tensor = nullptr;
    EvalFn pp = nullptr;        // piecewise-polynomial form (one sort / separable weights)
    // pp-form at a block of points; nullptr: the generic loop over `pp` (block_evaluator), so a
    // new kernel gets the block path without writing one.
    BlockFn pp_block = nullptr;
    // The pp-form's transposed form (BlockTapsFn); nullptr: the generic one from `value` at the
    // lattice points within support_radius (block_taps), exact but slower.
    BlockTapsFn pp_taps = nullptr;
    EvalFn bform = nullptr;     // B-form: the kernel evaluated at each neighbour, summed
    KernelFn value = nullptr;   // the kernel at an offset
    const char* glsl = nullptr;  // GLSL function name, and shaders/<glsl>.glsl
};

const std::vector<Kernel>& kernels();
// Throws UsageError: "unknown kernel 'x' (expected one of: cc-nearest, ...)".
const Kernel& find_kernel(const std::string& name);
std::string kernel_names();
// What resample (and plan's --resample-kernel) reconstructs a volume with when no --kernel
// is given: one place, so the two commands and their help cannot disagree.
const Kernel& default_resample_kernel();
// "0.01 for bcc-quartic, bcc-trilinear and bcc-tricubic": the nonzero default epsilons by
// value, in registry order, for help text ("" when every kernel's is 0).
std::string nonzero_default_epsilons();

EvalFn evaluator(const Kernel& k, Form f);

// A kernel form's block path: the row's own block evaluator where it has one (pp_block for
// the pp-form), otherwise `scalar` called point by point. Callers use it and never ask which.
struct BlockEvaluator {
    BlockFn block = nullptr;
    EvalFn scalar = nullptr;
    void operator()(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                    double* out) const {
        if (block) return block(cs, x, y, z, n, out);
        for (std::size_t j = 0; j < n; ++j) out[j] = scalar(cs, {x[j], y[j], z[j]});
    }
};
BlockEvaluator block_evaluator(const Kernel& k, Form f);
// The pp-form's taps (BlockTapsFn): the row's own where it has one, else the generic loop
// over `value` (the lattice points within support_radius whose value is nonzero, at most
// `points` of them a point). Callers use it and never ask which.
struct BlockTaps {
    BlockTapsFn fn = nullptr;
    const Kernel* kernel = nullptr;
    int taps = 0;  // taps a point: the kernel's `points`
    void operator()(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                    std::ptrdiff_t* tap, double* weight) const;
};
BlockTaps block_taps(const Kernel& k);
// Throws Error when the kernel's lattice is not the volume's.
void check_lattice(const Kernel& k, const LatticeSpec& spec, const std::string& what);

}  // namespace bcc
