#pragma once
// The cheapest setting for a scene: for every kernel (prefiltered where that is an
// option, and quasi-interpolated where its registry row names a quasi filter), the smallest isotropic lattice whose error against the source — an analytic
// function or a scan (plan_source.h) — meets a target, then the candidate with the fewest
// samples, the one that reconstructs fastest, and the BCC/CC sample ratio at the target
// error. Everything is measured in-process: resample, prefilter, eval.
#include <bccvol/eval/error_metric.h>
#include <bccvol/eval/plan_source.h>
#include <bccvol/prefilter/quasi_filter.h>
#include <bccvol/util/progress.h>

#include <cstdint>
#include <string>
#include <vector>

namespace bcc {

struct PlanOptions {
    double target = 1e-3;
    ErrorMetric metric = ErrorMetric::L2;
    std::uint64_t eval_samples = 20000;  // plan(Function): random points per evaluation
    std::uint64_t seed = 1;              // plan(Function): their seed
    int pad = kDefaultPad;
    double max_samples = 16.8e6;  // the largest lattice tried (about 256^3)
    int bisections = 4;           // between the last miss and the first hit
    // Least-squares candidates (issue 19, DESIGN §resample): every kernel's coefficients fitted by
    // least squares, searched after the other candidates and only up to the fewest samples
    // any other candidate of the same lattice needs (beyond it, a least-squares row can be
    // neither its lattice's best nor the pick), each fit capped at this many iterations
    // (the conjugate gradients; the separable solve is exact) and, for a function, over its
    // CC sampling `least_squares_dense` times the lattice's resolution (resample --dense).
    bool least_squares = true;
    int least_squares_iterations = 10;
    int least_squares_dense = 2;
    // Told after every lattice measured: candidates done of all candidates, and the one
    // under way (candidate_label and the lattice). nullptr: nothing is reported.
    ProgressSink* progress = nullptr;
};

// One lattice measured: its sample count and error (NaN: not measurable there).
struct PlanTrial {
    std::uint64_t samples = 0;
    double error = 0;
};

struct PlanRow {
    const Kernel* kernel = nullptr;
    bool prefiltered = false;  // the exact (FFT) prefilter, default epsilon and precision (as bccvol prefilter)
    // Quasi-interpolated with this filter (the kernel's default quasi filter) instead; then
    // prefiltered is false. nullptr: the samples, or the exact prefilter.
    const QuasiFilter* quasi = nullptr;
    // Least-squares coefficients (resample --filter least-squares --for kernel); then
    // prefiltered is false and quasi nullptr.
    bool least_squares = false;
    double searched_up_to = 0;  // the largest sample count the search could try (its cap)
    bool reached = false;
    // On the source's own grid from its samples: the source itself, not a conversion of it,
    // so never the fastest answer (it is the fastest only because nothing was done).
    bool untouched = false;
    LatticeSpec spec;     // the smallest lattice tried that meets the target (or the largest tried)
    double error = 0;     // its error in the chosen metric
    double ns_per_eval = 0;  // CPU reconstruction cost on that lattice, all threads
    int lattices_tried = 0;
    std::vector<PlanTrial> trials;  // every lattice measured, in the order tried
    // The sample count at exactly the target error: log-log interpolation between the
    // last miss and the first hit (for PSNR, linear in dB against log samples, the same
    // as log-log in the mean squared error); NaN when the search did not bracket it.
    double samples_at_target = 0;
};

// A BCC candidate and the CC candidate it is compared with: the BCC kernel's
// cc_counterpart, prefiltered when both can be (an interpolating kernel's samples are its
// coefficients). A quasi-interpolated BCC candidate is compared with the counterpart's
// quasi-interpolated one where it has one, else with its prefiltered one (made
// coefficients against made coefficients). ratio = BCC samples_at_target / CC samples_at_target.
struct EqualError {
    int bcc = -1, cc = -1;  // indices into rows
    double ratio = 0;       // NaN when either did not bracket the target
};

struct PlanResult {
    std::vector<PlanRow> rows;
    int fewest = -1;   // index into rows, -1 when nothing reaches the target
    int fastest = -1;  // the fastest reconstruction among those that reach, untouched rows aside
    std::vector<EqualError> pairs;  // one per BCC candidate that has a CC counterpart
    // The BCC candidate and the CC candidate with the fewest samples at the target error,
    // and their ratio (NaN, indices -1 when a lattice has no bracketed candidate).
    EqualError best;
};

PlanResult plan(const PlanSource& src, const PlanOptions& opt);
// "samples" | "fft" | "quasi:<filter>" | "least-squares": how the row's coefficients are made (the
// bccvol:prefilter_method of its volume when it has one).
std::string method_string(const PlanRow& row);
// The kernel and how its coefficients are made, so that variants of one kernel are told
// apart in every line: "bcc-quintic (samples)", "(prefiltered)", "(quasi n8)", "(least squares)".
std::string candidate_label(const PlanRow& row);
// How many candidates plan() measures: every kernel's variants (least squares included
// unless `least_squares` is false).
int plan_candidate_total(bool least_squares = true);
// The analytic planner: FunctionSource(f, opt.eval_samples, opt.seed).
PlanResult plan(const Function& f, const PlanOptions& opt);

// The volume a row stands for: the source on its lattice, prefiltered (default epsilon)
// or quasi-interpolated, or fitted by least squares (opt's iterations and dense) when the row
// says so. For timing a candidate further (e.g. a rendered frame).
Volume candidate_volume(const PlanSource& src, const PlanRow& row, const PlanOptions& opt = PlanOptions{});
Volume candidate_volume(const Function& f, const PlanRow& row, const PlanOptions& opt = PlanOptions{});
// The least-squares options plan fits with: opt's iteration cap, the default tolerance.
LeastSquaresOptions plan_least_squares_options(const PlanOptions& opt, ProgressSink* diagnostics);

// The sample count where the error crosses `target`, interpolated between a miss
// (n0, e0) and a hit (n1, e1) as PlanRow::samples_at_target says.
double samples_at_error(double n0, double e0, double n1, double e1, double target, ErrorMetric m);

}  // namespace bcc
