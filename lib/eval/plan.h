#pragma once
// The cheapest setting for a scene: for every kernel (prefiltered where that is an
// option), the smallest isotropic lattice whose error against the analytic function
// meets a target, then the candidate with the fewest samples and the one that
// reconstructs fastest. Everything is measured in-process: resample, prefilter, eval.
#include <eval/error_stats.h>

#include <string>
#include <vector>

namespace bcc {

enum class ErrorMetric { L1, L2, Max };
ErrorMetric parse_metric(const std::string& s);  // l1 | l2 | max
const char* to_string(ErrorMetric m);

struct PlanOptions {
    double target = 1e-3;
    ErrorMetric metric = ErrorMetric::L2;
    std::uint64_t eval_samples = 20000;
    std::uint64_t seed = 1;
    int pad = 4;
    double max_samples = 16.8e6;  // the largest lattice tried (about 256^3)
    bool quiet = true;
};

struct PlanRow {
    const Kernel* kernel = nullptr;
    bool prefiltered = false;
    bool reached = false;
    LatticeSpec spec;     // the smallest lattice tried that meets the target (or the largest tried)
    double error = 0;     // its error in the chosen metric
    double ns_per_eval = 0;  // CPU reconstruction cost on that lattice, all threads
    int lattices_tried = 0;
};

struct PlanResult {
    std::vector<PlanRow> rows;
    int fewest = -1;   // index into rows, -1 when nothing reaches the target
    int fastest = -1;
};

PlanResult plan(const Function& f, const PlanOptions& opt);

// The volume a row stands for: f sampled on its lattice, prefiltered (default epsilon)
// when the row says so. For timing a candidate further (e.g. a rendered frame).
Volume candidate_volume(const Function& f, const PlanRow& row);

}  // namespace bcc
