#include <bccvol/io/volume_file.h>
#include <bccvol/kernels/coefficients.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/lowpass.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/util/error.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>

namespace bcc {

const char* to_string(Filter f) {
    switch (f) {
        case Filter::Point: return "point";
        case Filter::Lowpass: return "lowpass";
        default: return "auto";
    }
}

Filter parse_filter(const std::string& s) {
    if (s == "point") return Filter::Point;
    if (s == "lowpass") return Filter::Lowpass;
    throw UsageError("--filter: expected point, lowpass or least-squares, given '" + s + "'");
}

Filter default_filter(const LatticeSpec& source, const LatticeSpec& target) {
    // The tolerance keeps a lattice's own spacing, recomputed from its box, from counting
    // as a downsampling.
    return sample_density(target) < sample_density(source) * (1 - 1e-9) ? Filter::Lowpass : Filter::Point;
}

namespace {

std::string number(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
}

}  // namespace

Volume resample_volume(Volume src, const Kernel& k, const LatticeSpec& target, const ResampleOptions& o) {
    check_lattice(k, src.spec, "'" + o.source_name + "'");
    const Holds holds = src.holds;
    // The coefficient rule refuses samples for a kernel that does not interpolate; resample
    // makes the coefficients itself instead. Everything else is the rule's to decide.
    const bool prefilter_first = !o.force && holds.is_samples() && !k.interpolating;
    if (!prefilter_first) check_coefficients(src, k, o.source_name, o.force);
    const Filter filter = o.filter == Filter::Auto ? default_filter(src.spec, target) : o.filter;
    const bool lowpassed = filter == Filter::Lowpass;
    if (lowpassed || prefilter_first) {
        std::string hint;
        if (lowpassed) hint = "the low-pass would spread them over every sample; use --filter point";
        if (prefilter_first)
            hint += std::string(lowpassed ? ", and " : "") + "prefiltering for " + k.name +
                    " would spread them over every coefficient; use --force to reconstruct the samples as they are";
        check_finite(src, o.source_name, hint);
    }

    auto it = src.meta.find("bccvol:source");
    std::string chain = it != src.meta.end() ? it->second : std::string("volume");
    std::vector<std::string> steps;
    std::string filter_meta = "point";
    if (lowpassed) {
        const NyquistZone zone = nyquist_zone(target);
        lowpass(src, zone, o.progress);
        std::string shape = zone.shape();
        steps.push_back("low-passed to the " + shape + " of " + to_string(target.kind) + " " + target.size_string());
        for (char& ch : shape)
            if (ch == ' ') ch = '-';
        filter_meta = "lowpass " + shape;
    }
    std::string reconstruction;
    if (prefilter_first) {
        PrefilterOptions po;
        po.epsilon = default_epsilon(k);
        po.progress = o.progress;
        // The default boundary (reflect), extended here and kept whole: a padded target reads beyond the
        // coefficients the library's Boundary::Reflect would keep.
        po.boundary = Boundary::Periodic;
        src = extended(src, prefilter_extension(k));
        prefilter(src, k, po);
        reconstruction = "prefiltered for " + std::string(k.name) + " (epsilon " + number(po.epsilon) + ")";
        steps.push_back(reconstruction);
    } else if (o.force && !holds.coefficients_for(k.name) && !(holds.is_samples() && k.interpolating)) {
        reconstruction = "--force: " + (holds.is_samples() ? std::string("samples") : holds.kernel + " coefficients") +
                         " reconstructed as they are";
    } else {
        reconstruction = holds.is_samples() ? "samples (" + std::string(k.name) + " interpolates)"
                                            : holds.kernel + " coefficients as stored";
    }
    // The reconstruction step appends " reconstructed with K on ...".
    for (std::size_t i = 0; i < steps.size(); ++i) chain += (i == 0 ? " " : ", ") + steps[i];
    if (!steps.empty()) chain += " and";
    src.meta["bccvol:source"] = chain;

    Volume out = resample_volume(src, k, target, o.progress);
    out.meta["bccvol:filter"] = filter_meta;
    out.meta["bccvol:reconstruction"] = reconstruction;
    return out;
}

}  // namespace bcc
