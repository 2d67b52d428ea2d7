#include <kernels/bcc_bsplines.h>
#include <kernels/box_spline.h>
#include <kernels/cc_kernels.h>
#include <kernels/kernel.h>
#include <kernels/tensor_profile.h>
#include <util/error.h>

namespace bcc {

const char* to_string(Form f) { return f == Form::PP ? "pp" : "b"; }

Form parse_form(const std::string& s) {
    if (s == "pp") return Form::PP;
    if (s == "b") return Form::B;
    throw UsageError("unknown form '" + s + "' (expected pp or b)");
}

// The one table (DESIGN.md §4). Columns: name, lattice, description, support (L-inf
// half-width, lattice units), degree, C^k, interpolating, prefilter, points weighted,
// Table 1 NN fetches, LIN fetches (0 = n.a.), pp-form, B-form, kernel, GLSL function, 1-D tensor
// profile (CC tensor-product kernels only).
const std::vector<Kernel>& kernels() {
    static const std::vector<Kernel> table = {
        {"cc-nearest", LatticeKind::CC, "nearest neighbour", 0.5, 0, -1, true, "", 1, 1, 0,
         cc_nearest, cc_nearest, cc_nearest_value, "cc_nearest", &nearest_profile},
        {"cc-trilinear", LatticeKind::CC, "trilinear B-spline", 1.0, 1, 0, true, "", 8, 8, 1,
         cc_trilinear_pp, cc_trilinear_b, cc_trilinear_value, "cc_trilinear", &linear_profile},
        {"cc-tricubic", LatticeKind::CC, "tricubic B-spline", 2.0, 3, 2, false, "cc-tricubic", 64, 64, 8,
         cc_tricubic_pp, cc_tricubic_b, cc_tricubic_value, "cc_tricubic", &cubic_profile},
        {"bcc-nearest", LatticeKind::BCC, "nearest neighbour (Voronoi cell)", 1.0, 0, -1, true, "", 1, 1, 0,
         bcc_nearest, bcc_nearest, bcc_nearest_value, "bcc_nearest"},
        {"bcc-linear", LatticeKind::BCC, "linear box spline", 2.0, 1, 0, true, "", 4, 4, 0,
         bcc_linear_pp, bcc_linear_b, bsp_linear, "bcc_linear"},
        {"bcc-quintic", LatticeKind::BCC, "quintic box spline", 4.0, 5, 2, false, "bcc-quintic", 32, 32, 0,
         bcc_quintic_pp, bcc_quintic_b, bsp_quintic, "bcc_quintic"},
        {"bcc-trilinear", LatticeKind::BCC, "trilinear BCC B-spline (two cosets)", 2.0, 1, 0, false,
         "bcc-trilinear", 16, 16, 2, bcc_trilinear_pp, bcc_trilinear_b, bcc_trilinear_value, "bcc_trilinear"},
        {"bcc-tricubic", LatticeKind::BCC, "tricubic BCC B-spline (two cosets)", 4.0, 3, 2, false,
         "bcc-tricubic", 128, 128, 16, bcc_tricubic_pp, bcc_tricubic_b, bcc_tricubic_value, "bcc_tricubic"},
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
    throw UsageError("unknown kernel '" + name + "' (expected one of: " + kernel_names() + ")");
}

EvalFn evaluator(const Kernel& k, Form f) { return f == Form::PP ? k.pp : k.bform; }

void check_lattice(const Kernel& k, const LatticeSpec& spec, const std::string& what) {
    if (k.lattice != spec.kind)
        throw Error("kernel '" + std::string(k.name) + "' expects a " + to_string(k.lattice) + " lattice; " + what +
                    " is " + to_string(spec.kind) + " (" + spec.size_string() + ")");
}

}  // namespace bcc
