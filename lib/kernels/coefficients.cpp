#include <bccvol/kernels/coefficients.h>
#include <bccvol/util/error.h>

namespace bcc {

void check_coefficients(const Volume& v, const Kernel& k, const std::string& file, bool force) {
    const Holds& h = v.holds;
    if (force || h.coefficients_for(k.name) || (h.is_samples() && k.interpolating)) return;
    const std::string run = "run 'bccvol prefilter " + file + " --kernel " + k.name + " -o OUT.vdb'";
    if (h.is_samples())
        throw Error(std::string(k.name) + " does not interpolate and '" + file +
                    "' holds samples: expected coefficients for " + k.name + "; " + run +
                    " first, or --force to reconstruct from the samples as they are");
    throw Error("'" + file + "' holds coefficients for " + h.kernel + ", expected " +
                (k.interpolating ? std::string("samples") : "coefficients for " + std::string(k.name)) +
                "; prefilter the samples for " + k.name + " instead, or --force");
}

}  // namespace bcc
