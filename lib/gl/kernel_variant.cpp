#include <bccvol/gl/kernel_variant.h>
#include <bccvol/util/error.h>

namespace bcc {

void check_variant(const KernelVariant& v) {
    if (v.fetch != Fetch::LIN) return;
    if (v.kernel.fetch_lin == 0)
        throw UsageError("kernel '" + std::string(v.kernel.name) +
                         "' has no LIN-fetch form (Table 1: n.a.); expected --fetch nn");
    if (v.form == Form::B)
        throw UsageError("--fetch lin is a variant of its own (the weights merged per fetch), run as --form pp; "
                         "expected --form pp with --fetch lin");
}

std::string variant_defines(const KernelVariant& v) {
    std::string s = "#define RECONSTRUCT " + std::string(v.kernel.glsl) + "\n";
    if (v.form == Form::B) s += "#define FORM_B\n";
    if (v.fetch == Fetch::LIN) s += "#define FETCH_LIN\n";
    return s;
}

std::string kernel_shader_file(const Kernel& k) { return std::string(k.glsl) + ".glsl"; }

std::string to_string(const KernelVariant& v) {
    return std::string(v.kernel.name) + " " + to_string(v.form) + " " + to_string(v.fetch);
}

}  // namespace bcc
