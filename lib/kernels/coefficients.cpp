#include <kernels/coefficients.h>
#include <util/error.h>

namespace bcc {

void check_coefficients(const Volume& v, const Kernel& k, const std::string& file, bool force) {
    const std::string c = v.coefficients();
    if (force || c == k.name || (c == "samples" && k.interpolating)) return;
    const std::string run = "run 'bccvol prefilter " + file + " --kernel " + k.name + " -o OUT.vdb'";
    if (c == "samples")
        throw Error(std::string(k.name) + " does not interpolate and '" + file +
                    "' holds samples: expected coefficients for " + k.name + "; " + run +
                    " first, or --force to reconstruct from the samples as they are");
    throw Error("'" + file + "' holds coefficients for " + c + ", expected " +
                (k.interpolating ? std::string("samples") : "coefficients for " + std::string(k.name)) +
                "; prefilter the samples for " + k.name + " instead, or --force");
}

}  // namespace bcc
