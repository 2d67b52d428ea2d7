#pragma once
// Summary of an angular-error image (the paper's Figures 7-8): over the pixels where the
// ray hit the iso-surface, the mean, median and 95th percentile angle in degrees.
#include <cstddef>
#include <vector>

namespace bcc {

struct AngleStats {
    std::size_t hits = 0;
    double mean = 0, median = 0, p95 = 0, max = 0;
};

// angle[i] is used where hit[i] > 0.5. Percentiles by nearest rank.
AngleStats angle_stats(const std::vector<float>& angle, const std::vector<float>& hit);

}  // namespace bcc
