#pragma once
// Which GLSL a kernel runs as: its function in shaders/<glsl>.glsl (the registry's `glsl`
// field), in pp-form or B-form, with NN or LIN texture fetches (Table 1), chosen by
// preamble #defines (FORM_B, FETCH_LIN) and named RECONSTRUCT for the program around it.
#include <bccvol/kernels/kernel.h>

#include <string>

namespace bcc {

// Fetch (NN | LIN) is declared with Form in kernels/kernel.h.
struct KernelVariant {
    const Kernel& kernel;
    Form form;
    Fetch fetch;
};

// UsageError where the variant does not exist: LIN where Table 1 has n.a., or LIN with the
// B-form (LIN is one variant, named pp: it merges the weights that the pp-form computes, or,
// for the box splines, the kernel's values, into fewer fetches).
void check_variant(const KernelVariant& v);
std::string variant_defines(const KernelVariant& v);
std::string kernel_shader_file(const Kernel& k);  // "<glsl>.glsl"
std::string to_string(const KernelVariant& v);    // "bcc-quintic pp nn"

}  // namespace bcc
