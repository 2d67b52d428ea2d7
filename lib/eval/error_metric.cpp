#include <bccvol/eval/error_metric.h>
#include <bccvol/eval/reference_error.h>
#include <bccvol/util/error.h>

#include <cmath>

namespace bcc {

ErrorMetric parse_metric(const std::string& s) {
    if (s == "l1") return ErrorMetric::L1;
    if (s == "l2") return ErrorMetric::L2;
    if (s == "rmse") return ErrorMetric::RMSE;
    if (s == "max") return ErrorMetric::Max;
    if (s == "psnr") return ErrorMetric::PSNR;
    throw UsageError("unknown metric '" + s + "' (expected l1, l2, rmse, max or psnr)");
}

const char* to_string(ErrorMetric m) {
    switch (m) {
        case ErrorMetric::L1: return "l1";
        case ErrorMetric::L2: return "l2";
        case ErrorMetric::RMSE: return "rmse";
        case ErrorMetric::Max: return "max";
        case ErrorMetric::PSNR: return "psnr";
    }
    return "?";
}

bool higher_is_better(ErrorMetric m) { return m == ErrorMetric::PSNR; }

double metric_value(const EvalResult& r, ErrorMetric m, double peak) {
    switch (m) {
        case ErrorMetric::L1: return r.l1_mean;
        case ErrorMetric::L2: return r.l2_mean;
        case ErrorMetric::RMSE: return std::sqrt(r.l2_mean);
        case ErrorMetric::Max: return r.max_error;
        case ErrorMetric::PSNR: return psnr_db(r.l2_mean, peak);
    }
    return 0;
}

bool meets(double value, double target, ErrorMetric m) {
    return higher_is_better(m) ? value >= target : value <= target;
}

}  // namespace bcc
