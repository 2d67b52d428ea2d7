#include <bccvol/eval/plan_source.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/util/error.h>
#include <bccvol/util/progress.h>

#include <cmath>

namespace bcc {

FunctionSource::FunctionSource(const Function& f, std::uint64_t points, std::uint64_t seed) : f_(f) {
    eval_.samples = points;
    eval_.seed = seed;
}

Volume FunctionSource::samples(const LatticeSpec& spec) const { return resample_function(f_, spec); }

double FunctionSource::error(const Volume& v, const Kernel& k, ErrorMetric m) const {
    return metric_value(eval_cpu(v, k, f_, eval_), m, 0);
}

Volume FunctionSource::least_squares(const LatticeSpec& spec, const Kernel& k, const LeastSquaresOptions& o,
                                     int dense) const {
    return least_squares_function(f_, k, spec, dense, o, nullptr);
}

void FunctionSource::check_metric(ErrorMetric m) const {
    if (m == ErrorMetric::PSNR)
        throw UsageError("--metric psnr: expected --reference SCAN (PSNR's peak is the scan's value range; a function has none)");
}

ScanSource::ScanSource(const Volume& scan, const std::string& name, const Kernel& resample_kernel,
                       ReferenceOptions eval)
    : scan_(scan), name_(name), kernel_(resample_kernel), eval_(std::move(eval)), ref_(make_reference(scan, name)) {
    check_lattice(kernel_, scan.spec, "the scan '" + name + "' (reconstructed onto every candidate)");
}

Volume ScanSource::samples(const LatticeSpec& spec) const {
    // As `bccvol resample SCAN --kernel K` makes it: the default filter (a low-pass onto a
    // coarser lattice), then the prefilter the kernel needs, per candidate, since the
    // low-pass depends on the candidate's zone.
    ResampleOptions o;
    o.source_name = name_;
    return resample_volume(scan_, kernel_, spec, o);
}

Volume ScanSource::least_squares(const LatticeSpec& spec, const Kernel& k, const LeastSquaresOptions& o,
                                 int) const {
    LeastSquaresOptions lo = o;
    lo.margin = eval_.margin;
    lo.mask_above = eval_.mask_above;
    return least_squares_volume(scan_, kernel_, k, spec, lo, name_, nullptr);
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
