#pragma once
// A kernel is data (DESIGN.md §4): one descriptor per kernel, read by the CLI, eval,
// render, prefilter and the table scripts. Evaluators take lattice coordinates (CC index
// space; BCC doubled-grid units) and views of the cosets, and run in double precision.
#include <lattice/volume.h>

#include <string>
#include <vector>

namespace bcc {

struct TensorProfile;  // kernels/tensor_profile.h

enum class Form { PP, B };
const char* to_string(Form f);
Form parse_form(const std::string& s);  // "pp" | "b"

// Reconstruction at continuous lattice coordinate p from the samples (coefficients) in cs.
using EvalFn = double (*)(const CosetView* cs, const Vec3& p);
// Kernel value at an offset (lattice coordinates) from a lattice point: the kernel
// itself, for property tests (partition of unity, continuity, symmetry).
using KernelFn = double (*)(const Vec3& offset);

struct Kernel {
    const char* name;
    LatticeKind lattice;
    const char* description;
    double support_radius;  // lattice units: CC index, BCC doubled grid
    int degree;
    int continuity;         // C^k
    bool interpolating;
    const char* prefilter;  // which prefilter makes it interpolate ("" when it already does)
    int points;             // lattice points weighted per evaluation
    int fetch_nn;           // Table 1: nearest-neighbour texture fetches
    int fetch_lin;          // Table 1: trilinear texture fetches; 0 = n.a.
    EvalFn pp;              // piecewise-polynomial form (one sort / separable weights)
    EvalFn bform;           // B-form: the kernel evaluated at each neighbour, summed
    KernelFn value;         // the kernel at an offset
    const char* glsl;       // GLSL function name in shaders/
    // The 1-D factor of a tensor-product CC kernel (resampling filters axis by axis);
    // nullptr for every other kernel.
    const TensorProfile* tensor = nullptr;
};

const std::vector<Kernel>& kernels();
// Throws UsageError: "unknown kernel 'x' (expected one of: cc-nearest, ...)".
const Kernel& find_kernel(const std::string& name);
std::string kernel_names();

EvalFn evaluator(const Kernel& k, Form f);
// Throws Error when the kernel's lattice is not the volume's.
void check_lattice(const Kernel& k, const LatticeSpec& spec, const std::string& what);

}  // namespace bcc
