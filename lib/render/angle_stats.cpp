#include <bccvol/render/angle_stats.h>

#include <algorithm>
#include <cmath>

namespace bcc {

AngleStats angle_stats(const std::vector<float>& angle, const std::vector<float>& hit) {
    std::vector<double> v;
    for (std::size_t i = 0; i < angle.size() && i < hit.size(); ++i)
        if (hit[i] > 0.5f) v.push_back(angle[i]);
    AngleStats s;
    s.hits = v.size();
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    double sum = 0;
    for (double x : v) sum += x;
    s.mean = sum / v.size();
    auto rank = [&](double q) { return v[std::min(v.size() - 1, std::size_t(std::ceil(q * v.size())) - (q > 0 ? 1 : 0))]; };
    s.median = rank(0.5);
    s.p95 = rank(0.95);
    s.max = v.back();
    return s;
}

}  // namespace bcc
