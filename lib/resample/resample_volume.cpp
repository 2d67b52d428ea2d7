#include <io/volume_file.h>
#include <kernels/coefficients.h>
#include <prefilter/prefilter.h>
#include <resample/lowpass.h>
#include <resample/resample.h>
#include <resample/resample_volume.h>
#include <util/error.h>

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
    throw UsageError("--filter: expected point or lowpass, given '" + s + "'");
}

Filter default_filter(const LatticeSpec& source, const LatticeSpec& target) {
    // The tolerance keeps a lattice's own spacing, recomputed from its box, from counting
    // as a downsampling.
    return sample_density(target) < sample_density(source) * (1 - 1e-9) ? Filter::Lowpass : Filter::Point;
}

int prefilter_extension(const Kernel& k) {
    // The support in coset samples, so that reconstructing at a stored sample never reaches
    // the clamp; plus 8 for the seam: the coefficients' response to it decays
    // geometrically (for the cubic B-spline by 0.268 a sample, 2.6e-5 after 8).
    const double per_coset = k.lattice == LatticeKind::BCC ? 2.0 : 1.0;
    return int(std::ceil(k.support_radius / per_coset)) + 8;
}

namespace {

std::string number(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
}

// src with `extra` more samples of padding on every side, clamped to its edge per coset.
Volume extended(const Volume& src, int extra) {
    LatticeSpec s = src.spec;
    s.pad += extra;
    Volume out(s);
    out.meta = src.meta;
    out.frame = src.frame;
    out.stored = src.stored;
    const auto d = s.stored_dims();
    const int p = s.pad;
    for (int c = 0; c < s.coset_count(); ++c) {
        const CosetView v = src.view(c);
        tbb::parallel_for(tbb::blocked_range<int>(-p, d[2] - p), [&](const tbb::blocked_range<int>& r) {
            for (int k = r.begin(); k != r.end(); ++k)
                for (int j = -p; j < d[1] - p; ++j)
                    for (int i = -p; i < d[0] - p; ++i) out.at(c, i, j, k) = float(v(i, j, k));
        });
    }
    return out;
}

}  // namespace

Volume resample_volume(Volume src, const Kernel& k, const LatticeSpec& target, const ResampleOptions& o) {
    check_lattice(k, src.spec, "'" + o.source_name + "'");
    const std::string holds = src.coefficients();
    // The coefficient rule refuses samples for a kernel that does not interpolate; resample
    // makes the coefficients itself instead. Everything else is the rule's to decide.
    const bool prefilter_first = !o.force && holds == "samples" && !k.interpolating;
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
        lowpass(src, zone, o.quiet);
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
        po.quiet = o.quiet;
        src = extended(src, prefilter_extension(k));
        prefilter(src, k, po);
        reconstruction = "prefiltered for " + std::string(k.name) + " (epsilon " + number(po.epsilon) + ")";
        steps.push_back(reconstruction);
    } else if (o.force && holds != k.name && !(holds == "samples" && k.interpolating)) {
        reconstruction = "--force: " + (holds == "samples" ? std::string("samples") : holds + " coefficients") +
                         " reconstructed as they are";
    } else {
        reconstruction = holds == "samples" ? "samples (" + std::string(k.name) + " interpolates)"
                                            : holds + " coefficients as stored";
    }
    // The reconstruction step appends " reconstructed with K on ...".
    for (std::size_t i = 0; i < steps.size(); ++i) chain += (i == 0 ? " " : ", ") + steps[i];
    if (!steps.empty()) chain += " and";
    src.meta["bccvol:source"] = chain;

    Volume out = resample_volume(src, k, target, o.quiet);
    out.meta["bccvol:filter"] = filter_meta;
    out.meta["bccvol:reconstruction"] = reconstruction;
    return out;
}

}  // namespace bcc
