#pragma once
// The one number a search compares with its target: mu_1, mu_2 (the mean squared error),
// RMSE, the largest error, or PSNR (higher is better; needs a peak, a reference's range).
#include <bccvol/eval/error_stats.h>

#include <string>

namespace bcc {

enum class ErrorMetric { L1, L2, RMSE, Max, PSNR };
ErrorMetric parse_metric(const std::string& s);  // l1 | l2 | rmse | max | psnr, else UsageError
const char* to_string(ErrorMetric m);
bool higher_is_better(ErrorMetric m);  // PSNR only

// The metric of a result; `peak` is used by PSNR alone (psnr_db: NaN without a peak).
double metric_value(const EvalResult& r, ErrorMetric m, double peak);
// Whether `value` meets `target` (<=, or >= for PSNR); NaN meets nothing.
bool meets(double value, double target, ErrorMetric m);

}  // namespace bcc
