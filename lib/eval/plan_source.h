#pragma once
// What the planner's candidates are made from and measured against (docs/DESIGN.md §plan):
// an analytic function (sampled on each lattice, error at random points), or a scan
// (reconstructed onto each lattice, error at the scan's own grid points).
#include <bccvol/eval/error_metric.h>
#include <bccvol/eval/reference_error.h>
#include <bccvol/functions/function.h>
#include <bccvol/resample/least_squares.h>

#include <cstdint>
#include <string>

namespace bcc {

class PlanSource {
public:
    virtual ~PlanSource() = default;
    virtual Box box() const = 0;                                // every candidate lattice spans it
    virtual std::string describe() const = 0;                   // for the report: "ml", "scan 'x.nhdr'"
    virtual Volume samples(const LatticeSpec& spec) const = 0;  // the lattice's samples of the source
    // The error of v reconstructed with k, in the metric; NaN where it cannot be measured
    // (a scan with no grid point left inside the lattice's box less the margin).
    virtual double error(const Volume& v, const Kernel& k, ErrorMetric m) const = 0;
    // Before any work: throws when the source cannot give metric m.
    virtual void check_metric(ErrorMetric m) const = 0;
    // Whether spec is the source's own grid: its samples there are the source untouched.
    virtual bool is_source_grid(const LatticeSpec&) const { return false; }
    // K's least-squares coefficients on spec (issue 19, DESIGN §resample), as `bccvol resample
    // ... --filter least-squares --for K` makes them with o's iteration cap and tolerance
    // (and, for a function, --dense `dense`); the region is the one error() measures.
    virtual Volume least_squares(const LatticeSpec& spec, const Kernel& k, const LeastSquaresOptions& o,
                                 int dense) const = 0;
};

class FunctionSource final : public PlanSource {
public:
    // `points` seeded random points per evaluation (eval_points). PSNR is refused: a
    // function has no peak.
    FunctionSource(const Function& f, std::uint64_t points, std::uint64_t seed);
    Box box() const override { return f_.box; }
    std::string describe() const override { return f_.name; }
    Volume samples(const LatticeSpec& spec) const override;
    double error(const Volume& v, const Kernel& k, ErrorMetric m) const override;
    void check_metric(ErrorMetric m) const override;  // UsageError for PSNR
    // Over the dense CC sampling of the function (least_squares_function, margin 0).
    Volume least_squares(const LatticeSpec& spec, const Kernel& k, const LeastSquaresOptions& o,
                         int dense) const override;

private:
    const Function& f_;
    EvalOptions eval_;
};

class ScanSource final : public PlanSource {
public:
    // `scan`: a CC volume of samples (check_reference), which must outlive this. Each
    // candidate lattice is made from it as `bccvol resample` makes it (resample_volume with
    // `resample_kernel` and the default options: a low-pass to the candidate's Nyquist zone
    // when it is coarser, the prefilter the kernel needs). `eval` gives the margin, the
    // mask and the points of each evaluation (eval_reference).
    ScanSource(const Volume& scan, const std::string& name, const Kernel& resample_kernel, ReferenceOptions eval);
    Box box() const override { return scan_.spec.box; }
    std::string describe() const override { return "scan '" + name_ + "'"; }
    Volume samples(const LatticeSpec& spec) const override;
    double error(const Volume& v, const Kernel& k, ErrorMetric m) const override;
    void check_metric(ErrorMetric m) const override;  // Error for PSNR on a constant scan
    bool is_source_grid(const LatticeSpec& spec) const override {
        return spec.kind == scan_.spec.kind && spec.size == scan_.spec.size && spec.box == scan_.spec.box;
    }
    double peak() const { return ref_.peak; }
    // Over the scan's points in eval's region (its margin and mask; every point, not the
    // subset eval measures), started from resample's default with the resample kernel.
    Volume least_squares(const LatticeSpec& spec, const Kernel& k, const LeastSquaresOptions& o,
                         int dense) const override;

private:
    const Volume& scan_;
    std::string name_;
    const Kernel& kernel_;
    ReferenceOptions eval_;
    Reference ref_;
};

}  // namespace bcc
