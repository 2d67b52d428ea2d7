#include <eval/plan_source.h>
#include <prefilter/prefilter.h>
#include <resample/resample.h>
#include <util/error.h>
#include <util/progress.h>

#include <cmath>
#include <cstdio>

namespace bcc {

FunctionSource::FunctionSource(const Function& f, std::uint64_t points, std::uint64_t seed) : f_(f) {
    eval_.samples = points;
    eval_.seed = seed;
}

Volume FunctionSource::samples(const LatticeSpec& spec) const { return resample_function(f_, spec, true); }

double FunctionSource::error(const Volume& v, const Kernel& k, ErrorMetric m) const {
    return metric_value(eval_cpu(v, k, f_, eval_), m, 0);
}

void FunctionSource::check_metric(ErrorMetric m) const {
    if (m == ErrorMetric::PSNR)
        throw UsageError("--metric psnr: expected --reference SCAN (PSNR's peak is the scan's value range; a function has none)");
}

ScanSource::ScanSource(const Volume& scan, const std::string& name, const Kernel& resample_kernel,
                       ReferenceOptions eval, bool quiet)
    : scan_(scan), name_(name), kernel_(resample_kernel), eval_(std::move(eval)), ref_(make_reference(scan, name)) {
    check_lattice(kernel_, scan.spec, "the scan '" + name + "' (reconstructed onto every candidate)");
    if (kernel_.interpolating) {
        coefficients_ = std::shared_ptr<const Volume>(&scan_, [](const Volume*) {});
        return;
    }
    if (!quiet && Progress::stderr_is_terminal())
        std::fprintf(stderr, "plan: prefiltering the scan for %s (once, for every candidate)\n", kernel_.name);
    auto c = std::make_shared<Volume>(scan_);
    PrefilterOptions po;
    po.epsilon = default_epsilon(kernel_);
    if (kernel_.mirror_boundary && po.epsilon == 0) po.boundary = Boundary::Mirror;
    prefilter(*c, kernel_, po);
    coefficients_ = std::move(c);
}

Volume ScanSource::samples(const LatticeSpec& spec) const {
    // MERGE(h/scan-resample): the one call to switch to the new resample API, i.e.
    // resample_volume(*coefficients_, kernel_, spec, ResampleOptions{/* filter = default */}),
    // so that candidates are made as `bccvol resample` makes them (low-pass when coarser).
    Volume v = resample_volume(*coefficients_, kernel_, spec, true);
    v.meta["bccvol:coefficients"] = "samples";
    return v;
}

void ScanSource::check_metric(ErrorMetric m) const {
    if (m == ErrorMetric::PSNR && !(ref_.peak > 0))
        throw Error("--metric psnr: the scan '" + name_ + "' is constant (no peak); expected another metric");
}

double ScanSource::error(const Volume& v, const Kernel& k, ErrorMetric m) const {
    const std::optional<ReferenceResult> r = try_eval_reference(v, k, ref_, eval_);
    if (!r) return std::nan("");
    return metric_value(r->stats, m, ref_.peak);
}

}  // namespace bcc
